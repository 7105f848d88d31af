"""Static attitude stability of a closed mesh from the exact panel model (docs/stability.md).

Sign convention, derived from vleo.physics.frames (body axes, x from the nose to the tail, the gas moving
along +x at zero attitude):

* Pitch. chi turns the free stream u = (cos chi, sin chi, 0) about +z. Turning the body by +theta about
  +z gives, in the new body axes, the free stream at chi - theta. A positive M_z therefore *decreases* chi:
  at chi > 0 a restoring pitching moment is M_z > 0, and the body is statically stable in pitch when
  C_m_alpha = dC_pitch/dchi > 0 (C_pitch = M_z / (q A_ref L_ref)).
* Yaw. beta lifts u = (cos beta, 0, sin beta) towards +z. Turning the body by +theta about +y gives the
  free stream at beta + theta, so a positive M_y *increases* beta: at beta > 0 a restoring yawing moment is
  M_y < 0. We report C_n_beta = -dC_yaw/dbeta (C_yaw = M_y / (q A_ref L_ref)), so that, like C_m_alpha, it
  is positive when restoring, and C_n_beta = C_m_alpha for an axisymmetric body.

Both derivatives are per radian. The neutral point (the centre of pressure of the attitude increment) is
x_np = x_cg + (dM_z/dchi)/(dF_y/dchi) in pitch and x_cg - (dM_y/dbeta)/(dF_z/dbeta) in yaw; the static
margin is (x_np - x_cg)/L in % of L (positive: the neutral point lies aft of the CG, stable), and the CG
may sit at most at x_np for static stability."""

from __future__ import annotations

import warnings as _warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from vleo.aero.database import database
from vleo.aero.loads import AeroMesh, panel_loads
from vleo.errors import VleoInputError
from vleo.walls.maxwell_table import wall_table

DERIVATIVE_STEP_DEG = 0.25  # central difference of the exact (noise-free) model
# (chi, beta) where the roll moment is taken: off the symmetry planes of the square shapes (b), (c)
ROLL_ATTITUDES_DEG = ((10.0, 5.0), (5.0, 10.0), (10.0, 2.0), (2.0, 10.0), (10.0, -5.0), (-5.0, 10.0))
NEUTRAL_TOL = 1e-9  # |C_m_alpha|, |C_n_beta| (per rad) and moment coefficients below this count as zero


def transfer_moment(moment, force, from_point, to_point) -> np.ndarray:
    """The moment about `to_point` of loads with resultant `force` and moment `moment` about `from_point`:
    M_to = M_from + (r_from - r_to) x F (exact)."""
    return np.asarray(moment, float) + np.cross(np.asarray(from_point, float) - np.asarray(to_point, float),
                                                np.asarray(force, float))


def resolve_cg(mesh, cg=None, offset_pct_L: float | None = None):
    """The centre of mass: `cg` a point (x, y, z) in m, or the volume centroid shifted along +x by
    offset_pct_L % of the body length (both None: the volume centroid of a uniform body).

    Returns (point, source, warnings). A non-finite value raises VleoInputError naming it; a point outside
    the body is a legitimate what-if and only gives a warning (also issued through `warnings.warn`)."""
    am = AeroMesh.from_mesh(mesh)
    if cg is not None and offset_pct_L is not None:
        raise VleoInputError("give the CG as a point or as an offset along the axis, not both")
    if cg is not None:
        p = np.asarray(cg, dtype=float).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise VleoInputError(f"CG must be three finite numbers x,y,z in metres, got {cg!r}")
        source = "point"
    else:
        off = 0.0 if offset_pct_L is None else offset_pct_L
        if not np.isfinite(off):
            raise VleoInputError(f"CG offset must be a finite % of L, got {offset_pct_L!r}")
        p = am.volume_centroid_m + np.array([off / 100.0 * am.length_x_m, 0.0, 0.0])
        source = "volume centroid" if off == 0 else f"volume centroid {float(off):+g} % L along x"
    warn = []
    local, shift = am.local_mesh  # trimesh's contains casts rays in float32 (Embree): a far body near the origin
    if not bool(local.contains((p - shift)[None, :])[0]):
        warn.append(f"CG {np.round(p, 6).tolist()} m lies outside the body (a what-if; results are given)")
        for w in warn:
            _warnings.warn(w, stacklevel=2)
    return p, source, warn


def attitude_range(range_deg: float = 15.0, step_deg: float = 1.0) -> np.ndarray:
    """-range ... +range in steps (0 included)."""
    for name, v in (("stability range", range_deg), ("stability step", step_deg)):
        if not np.isfinite(v) or v <= 0:
            raise VleoInputError(f"{name} must be a finite number > 0 degrees, got {v!r}")
    if range_deg >= 90:
        raise VleoInputError(f"stability range must be < 90 degrees, got {range_deg!r}")
    n = int(np.floor(range_deg / step_deg + 1e-9))
    if n > 10000:
        raise VleoInputError(f"stability range {range_deg!r} / step {step_deg!r} gives too many attitudes")
    return np.round(step_deg * np.arange(-n, n + 1), 12)


def _trims(angle, moment, restoring_sign, zero):
    """Zero crossings of the moment curve (linear interpolation); a trim is stable when the slope there has
    the restoring sign. |moment| <= zero counts as 0; a curve that is 0 everywhere (neutral) has no trims.
    Returns (stable trims, unstable trims) in degrees, rounded to 1e-3."""
    stable, unstable = [], []
    n = len(angle)
    m = np.where(np.abs(moment) <= zero, 0.0, moment)
    if not np.any(m):
        return stable, unstable
    for i in range(n):
        if m[i] == 0.0:
            a, slope = angle[i], m[min(i + 1, n - 1)] - m[max(i - 1, 0)]
        elif i + 1 < n and m[i] * m[i + 1] < 0.0:
            a = angle[i] - m[i] * (angle[i + 1] - angle[i]) / (m[i + 1] - m[i])
            slope = m[i + 1] - m[i]
        else:
            continue
        (stable if slope * restoring_sign > 0 else unstable).append(round(float(a), 3))
    return sorted(set(stable)), sorted(set(unstable))


@dataclass
class Stability:
    """Static stability about `cg_m` (SI; body axes of vleo.physics.frames; derivatives per radian)."""

    cg_m: np.ndarray
    cg_source: str
    volume_centroid_m: np.ndarray
    length_m: float
    nose_x_m: float  # the body's most upstream x (0 for the study's bodies): the origin of the "% L from the nose"
    a_ref_m2: float
    l_ref_m: float
    q_Pa: float
    convex: bool
    cm_alpha_per_rad: float  # dC_pitch/dchi, > 0 restoring (module docstring)
    cn_beta_per_rad: float  # -dC_yaw/dbeta, > 0 restoring
    stiffness_pitch_Nm_per_rad: float  # dM_z/dchi at chi = 0 (> 0 restoring)
    stiffness_yaw_Nm_per_rad: float  # -dM_y/dbeta at beta = 0 (> 0 restoring)
    cp_x_m: float  # pitch neutral point (centre of pressure of small attitudes)
    cp_x_yaw_m: float
    cd0: float
    drag0_N: float
    max_abs_c_roll: float  # over ROLL_ATTITUDES_DEG
    max_abs_mx_Nm: float
    trim_aoa_deg: list
    unstable_trim_aoa_deg: list
    trim_sideslip_deg: list
    unstable_trim_sideslip_deg: list
    pitch: pd.DataFrame = field(repr=False)  # database over chi (beta = 0), moments about the CG
    yaw: pd.DataFrame = field(repr=False)  # database over beta (chi = 0)
    warnings: list = field(default_factory=list)

    @property
    def static_margin_pitch_pct_L(self) -> float:
        return 100.0 * (self.cp_x_m - self.cg_m[0]) / self.length_m

    @property
    def static_margin_yaw_pct_L(self) -> float:
        return 100.0 * (self.cp_x_yaw_m - self.cg_m[0]) / self.length_m

    @property
    def static_margin_pct_L(self) -> float:
        """The smaller of the pitch and yaw margins (positive: stable in both)."""
        return float(min(self.static_margin_pitch_pct_L, self.static_margin_yaw_pct_L))

    @property
    def cg_aft_limit_x_m(self) -> float:
        """The most aft CG (on the axis) that is still statically stable in pitch and yaw."""
        return float(min(self.cp_x_m, self.cp_x_yaw_m))

    @property
    def cg_shift_needed_pct_L(self) -> float:
        """How far forward the CG has to move to be neutrally stable (0 when already stable)."""
        return float(max(0.0, -self.static_margin_pct_L))

    @property
    def stable(self) -> bool:
        """Statically stable in pitch and yaw (both derivatives restoring, beyond NEUTRAL_TOL)."""
        return bool(self.cm_alpha_per_rad > NEUTRAL_TOL and self.cn_beta_per_rad > NEUTRAL_TOL)

    @property
    def verdict(self) -> str:
        """'stable', 'neutral' (a derivative within NEUTRAL_TOL of 0, none negative) or 'unstable'."""
        d = (self.cm_alpha_per_rad, self.cn_beta_per_rad)
        if all(v > NEUTRAL_TOL for v in d):
            return "stable"
        if all(v >= -NEUTRAL_TOL for v in d):
            return "neutral"
        return "unstable"

    def summary(self) -> dict:
        return {
            "cg_x_m": float(self.cg_m[0]), "cg_y_m": float(self.cg_m[1]), "cg_z_m": float(self.cg_m[2]),
            "cg_source": self.cg_source, "centroid_x_m": float(self.volume_centroid_m[0]),
            "length_m": self.length_m, "a_ref_m2": self.a_ref_m2, "l_ref_m": self.l_ref_m, "q_Pa": self.q_Pa,
            "convex": self.convex, "cp_x_m": self.cp_x_m, "cp_x_yaw_m": self.cp_x_yaw_m,
            "static_margin_pct_L": self.static_margin_pct_L,
            "static_margin_pitch_pct_L": self.static_margin_pitch_pct_L,
            "static_margin_yaw_pct_L": self.static_margin_yaw_pct_L,
            "cg_aft_limit_x_m": self.cg_aft_limit_x_m,
            "cg_aft_limit_pct_L": 100.0 * (self.cg_aft_limit_x_m - self.nose_x_m) / self.length_m,
            "cg_shift_needed_pct_L": self.cg_shift_needed_pct_L,
            "cm_alpha_per_rad": self.cm_alpha_per_rad, "cn_beta_per_rad": self.cn_beta_per_rad,
            "stiffness_Nm_per_rad": self.stiffness_pitch_Nm_per_rad,
            "stiffness_yaw_Nm_per_rad": self.stiffness_yaw_Nm_per_rad,
            "stable": self.stable, "verdict": self.verdict, "cd0": self.cd0, "drag0_N": self.drag0_N,
            "max_abs_c_roll": self.max_abs_c_roll, "max_abs_mx_Nm": self.max_abs_mx_Nm,
            "trim_aoa_deg": self.trim_aoa_deg, "unstable_trim_aoa_deg": self.unstable_trim_aoa_deg,
            "trim_sideslip_deg": self.trim_sideslip_deg, "unstable_trim_sideslip_deg": self.unstable_trim_sideslip_deg,
            "warnings": list(self.warnings),
        }


def stability(mesh, atm, surface, cg=None, offset_pct_L: float | None = None, range_deg: float = 15.0,
              step_deg: float = 1.0, table=None, shading="auto", a_ref_m2=None, l_ref_m=None) -> Stability:
    """Static stability of a closed mesh about its CG (`resolve_cg`): C_m(chi), C_n(beta) over
    -range..range, derivatives, neutral points, stiffness, trims and the roll moment (exact panel model)."""
    am = AeroMesh.from_mesh(mesh)
    cg_m, source, warn = resolve_cg(am, cg, offset_pct_L)
    angles = attitude_range(range_deg, step_deg)
    if table is None:
        table = wall_table(atm, surface)
    kw = dict(model="maxwell", ref_point=cg_m, a_ref_m2=a_ref_m2, l_ref_m=l_ref_m, shading=shading, table=table)
    pitch = database(am, atm, surface, angles, 0.0, **kw)
    yaw = database(am, atm, surface, 0.0, angles, **kw)
    h = DERIVATIVE_STEP_DEG
    lp = [panel_loads(am, atm, surface, a, b, **kw) for a, b in ((h, 0), (-h, 0), (0, h), (0, -h), (0, 0))]
    dchi = np.radians(2 * h)
    dmz = (lp[0].moment_Nm[2] - lp[1].moment_Nm[2]) / dchi
    dfy = (lp[0].force_N[1] - lp[1].force_N[1]) / dchi
    dmy = (lp[2].moment_Nm[1] - lp[3].moment_Nm[1]) / dchi
    dfz = (lp[2].force_N[2] - lp[3].force_N[2]) / dchi
    zero_att = lp[4]
    qal = zero_att.q_Pa * zero_att.a_ref_m2 * zero_att.l_ref_m
    roll = [panel_loads(am, atm, surface, a, b, **kw).moment_Nm[0] for a, b in ROLL_ATTITUDES_DEG]
    max_mx = float(np.max(np.abs(roll)))
    zero = NEUTRAL_TOL * qal
    t_a, u_a = _trims(pitch["aoa_deg"].to_numpy(), pitch["mz_Nm"].to_numpy(), +1, zero)
    t_b, u_b = _trims(yaw["sideslip_deg"].to_numpy(), yaw["my_Nm"].to_numpy(), -1, zero)
    return Stability(
        cg_m=cg_m, cg_source=source, volume_centroid_m=am.volume_centroid_m, length_m=am.length_x_m,
        nose_x_m=float(am.bounds[0, 0]),
        a_ref_m2=zero_att.a_ref_m2, l_ref_m=zero_att.l_ref_m, q_Pa=zero_att.q_Pa, convex=am.convex,
        cm_alpha_per_rad=float(dmz / qal), cn_beta_per_rad=float(-dmy / qal),
        stiffness_pitch_Nm_per_rad=float(dmz), stiffness_yaw_Nm_per_rad=float(-dmy),
        cp_x_m=float(cg_m[0] + dmz / dfy) if dfy != 0 else float("nan"),
        cp_x_yaw_m=float(cg_m[0] - dmy / dfz) if dfz != 0 else float("nan"),
        cd0=zero_att.cd, drag0_N=zero_att.drag_N, max_abs_c_roll=max_mx / qal, max_abs_mx_Nm=max_mx,
        trim_aoa_deg=t_a, unstable_trim_aoa_deg=u_a, trim_sideslip_deg=t_b, unstable_trim_sideslip_deg=u_b,
        pitch=pitch, yaw=yaw, warnings=warn)


def roll_orientation(total_deg, roll_deg) -> tuple[np.ndarray, np.ndarray]:
    """(chi, beta) of the free stream at total angle theta off the axis and roll orientation phi
    (phi = 0: in the x-y plane, pure chi; 90: pure beta): u = (cos th, sin th cos phi, sin th sin phi)."""
    th, ph = np.radians(np.asarray(total_deg, float)), np.radians(np.asarray(roll_deg, float))
    beta = np.degrees(np.arcsin(np.sin(th) * np.sin(ph)))
    chi = np.degrees(np.arctan2(np.sin(th) * np.cos(ph), np.cos(th)))
    return chi, beta


def roll_sweep(mesh, atm, surface, total_deg, roll_deg, table=None, ref_point=None, a_ref_m2=None) -> pd.DataFrame:
    """Drag, lift (transverse force in the wind frame, |lift, side|) and C_D at every (total angle, roll
    orientation): does the drag of a non-axisymmetric body depend on how it is rolled?"""
    am = AeroMesh.from_mesh(mesh)
    if table is None:
        table = wall_table(atm, surface)
    rows = []
    for th in np.atleast_1d(total_deg):
        for ph in np.atleast_1d(roll_deg):
            chi, beta = roll_orientation(th, ph)
            r = panel_loads(am, atm, surface, float(chi), float(beta), ref_point=ref_point, a_ref_m2=a_ref_m2,
                            table=table)
            rows.append({"total_deg": float(th), "roll_deg": float(ph), "aoa_deg": float(chi),
                         "sideslip_deg": float(beta), "drag_N": r.drag_N, "lift_N": r.lift_N, "side_N": r.side_N,
                         "transverse_N": float(np.hypot(r.lift_N, r.side_N)), "cd": r.cd,
                         "mx_Nm": r.moment_Nm[0], "my_Nm": r.moment_Nm[1], "mz_Nm": r.moment_Nm[2]})
    return pd.DataFrame(rows)


def fit_dsmc_slope(aoa_deg, mz_Nm, mz_stderr_Nm, qal: float):
    """Weighted least-squares fit of M_z(chi) = k1 chi + k3 chi^3 (chi in rad; odd: bodies symmetric about
    the x-z plane) to DSMC moments with error bars. Returns (C_m_alpha, its stderr, chi2/dof) per rad; with
    a single point the cubic is dropped. The stderr is the fit's (from the given error bars)."""
    chi = np.radians(np.asarray(aoa_deg, float))
    y, s = np.asarray(mz_Nm, float), np.asarray(mz_stderr_Nm, float)
    ok = np.isfinite(y) & np.isfinite(s) & (s > 0) & (chi != 0)
    chi, y, s = chi[ok], y[ok], s[ok]
    if len(chi) == 0:
        return float("nan"), float("nan"), float("nan")
    basis = np.stack([chi, chi**3], axis=1) if len(chi) >= 3 else chi[:, None]
    a = basis / s[:, None]
    cov = np.linalg.inv(a.T @ a)
    coef = cov @ (a.T @ (y / s))
    dof = len(chi) - basis.shape[1]
    chi2 = float(np.sum(((basis @ coef - y) / s) ** 2) / dof) if dof > 0 else float("nan")
    return float(coef[0] / qal), float(np.sqrt(cov[0, 0]) / qal), chi2
