"""The study grid: which bodies are simulated at which surface and angle of attack.

Snakemake's rules and the aggregation both enumerate cases from here, so the grid is defined once.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from vleo.physics.atmosphere import Atmosphere

BASELINE = ("reference", 0.95, 0.95, 0.0)  # dlifetime is against the reference at alpha_T = g = 0.95, aoa 0
# Design objectives of the optimiser. The paper's (the study grid) keeps the plain ids and file names
# (`opt-a-t25-s0.95`, `results/profiles/a-t25-s0.95.csv`); any other objective appends `-{objective}`
# (`opt-a-t25-s0.95-body`, `results/profiles/a-t25-s0.95-body.csv`).
PAPER_OBJECTIVE = "paper"
# user bodies (config custom_bodies, vleo.geometry.user_mesh): `user-{name}`, name lower-case letters, digits, '-'
USER_BODY_RE = r"user-[a-z0-9]+(-[a-z0-9]+)*"
# free-form convex bodies (config freeform, vleo.design.freeform): `freeform-t{tail}-s{surface}`, objective `freeform`
FREEFORM_BODY_RE = r"freeform-t(0|25|50|75)-s[01]\.\d\d"
FREEFORM_OBJECTIVE = "freeform"
BODY_RE = re.compile(rf"^(reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\.\d\d(-[a-z]+)?|{USER_BODY_RE}"
                     rf"|{FREEFORM_BODY_RE})$")


def fmt_surface(v: float) -> str:
    return f"{float(v):.2f}"


def fmt_aoa(v: float) -> str:
    return f"{float(v):g}"


def objective_suffix(objective: str = PAPER_OBJECTIVE) -> str:
    """'' for the paper's objective, '-{objective}' otherwise (the tail of body ids and profile names)."""
    return "" if objective == PAPER_OBJECTIVE else f"-{objective}"


def optimised_body(shape: str, tail: int, surface: float, objective: str = PAPER_OBJECTIVE) -> str:
    return f"opt-{shape}-t{int(tail)}-s{fmt_surface(surface)}{objective_suffix(objective)}"


def freeform_body(tail: int, surface: float) -> str:
    """Body id of the free-form optimum for one tail constraint (% of L, 0: none) and surface."""
    return f"freeform-t{int(tail)}-s{fmt_surface(surface)}"


def parse_body(body: str) -> dict:
    """Split a body id into its kind and parameters (`opt-a-t25-s0.95[-body]`, `ring2`, `reference`,
    `freeform-t0-s0.95`).

    `objective` is the optimiser's objective of an optimised body and '' for the reference and rings."""
    if not BODY_RE.match(body):
        raise ValueError(f"not a body id: {body!r}")
    if body.startswith("user-"):
        return {"body": "user", "shape": "", "tail_pct": "", "ring": "", "design_surface": None, "objective": ""}
    if body.startswith("freeform-"):
        _, tail, surf = body.split("-")
        return {"body": "freeform", "shape": "", "tail_pct": int(tail[1:]), "ring": "",
                "design_surface": float(surf[1:]), "objective": FREEFORM_OBJECTIVE}
    if body == "reference":
        return {"body": "reference", "shape": "", "tail_pct": 0, "ring": "", "design_surface": None,
                "objective": ""}
    if body.startswith("ring"):
        return {"body": body, "shape": "", "tail_pct": 0, "ring": int(body[4]), "design_surface": None,
                "objective": ""}
    _, shape, tail, surf, *objective = body.split("-")
    return {"body": "optimised", "shape": shape, "tail_pct": int(tail[1:]), "ring": "",
            "design_surface": float(surf[1:]), "objective": objective[0] if objective else PAPER_OBJECTIVE}


@dataclass(frozen=True)
class Case:
    body: str
    alpha_t: float
    g: float
    aoa_deg: float
    group: str  # reference | optimised | ring | aoa | user (free-form bodies: optimised): the particle budget

    @property
    def stem(self) -> str:
        return f"at{fmt_surface(self.alpha_t)}_g{fmt_surface(self.g)}_aoa{fmt_aoa(self.aoa_deg)}"

    @property
    def case_id(self) -> str:
        return f"{self.body}_{self.stem}"


def user_cases(custom_bodies: dict | None, grid: dict) -> list[Case]:
    """Cases of the user bodies (config key `custom_bodies`): each aligned at its `surfaces` (default
    grid.surfaces) and, when it has angles (`aoa_deg`, default grid.aoa_deg), aligned and at each angle at
    grid.aoa_surface, like the grid's angle-of-attack bodies."""
    cases = []
    for name, entry in (custom_bodies or {}).items():
        body = f"user-{name}"
        cases += [Case(body, s, s, 0.0, "user") for s in entry.get("surfaces", grid["surfaces"])]
        angles = entry.get("aoa_deg", grid["aoa_deg"])
        s = grid["aoa_surface"]
        if angles:
            cases += [Case(body, s, s, a, "user") for a in [0.0, *(float(a) for a in angles)]]
    return cases


def study_cases(grid: dict, better_designs: dict | None = None, custom_bodies: dict | None = None) -> list[Case]:
    """Every case of the grid (config key `grid`), the baseline first, without duplicates.

    With `better_designs` (config key of that name: shapes, tails, surfaces, objectives), the designs of
    the other objectives follow, each flown aligned at its design surface like the grid's designs; with
    `custom_bodies` (config key of that name), the user bodies' cases follow (`user_cases`)."""
    cases = [Case(BASELINE[0], BASELINE[1], BASELINE[2], BASELINE[3], "reference")]
    cases += [Case("reference", s, s, 0.0, "reference") for s in grid["surfaces"]]
    cases += [Case(optimised_body(shape, tail, s), s, s, 0.0, "optimised")
              for s in grid["surfaces"] for shape in grid["shapes"] for tail in grid["tails"]]
    cases += [Case(f"ring{k}", s, s, 0.0, "ring") for k in grid["rings"] for s in grid["ring_surfaces"]]
    s = grid["aoa_surface"]
    for b in grid["aoa_bodies"]:
        body = b if (b == "reference" or b.startswith("ring")) else f"{b}-s{fmt_surface(s)}"
        cases += [Case(body, s, s, float(a), "aoa") for a in grid["aoa_deg"]]
    if better_designs:
        cases += [Case(optimised_body(shape, tail, s, objective), s, s, 0.0, "optimised")
                  for objective in better_designs["objectives"] if objective != PAPER_OBJECTIVE
                  for s in better_designs["surfaces"] for shape in better_designs["shapes"]
                  for tail in better_designs["tails"]]
    cases += user_cases(custom_bodies, grid)
    seen, unique = set(), []
    for c in cases:
        key = (c.body, fmt_surface(c.alpha_t), fmt_surface(c.g), fmt_aoa(c.aoa_deg))
        if key not in seen:
            seen.add(key)
            unique.append(c)
    return unique


def atmosphere_from_config(atm_cfg: dict) -> Atmosphere:
    """The free stream selected by the config block `atmosphere`."""
    if atm_cfg.get("source", "table") == "msis":
        m = atm_cfg["msis"]
        return Atmosphere.from_msis(m["altitude_km"], m["date"], m["latitude_deg"], m["longitude_deg"],
                                    m["f107"], m["f107a"], m["ap"])
    return Atmosphere.from_table(atm_cfg["table"])


def freeform_cases(freeform: dict | None) -> list[Case]:
    """The free-form bodies (config key `freeform`), each flown aligned at its design surface with the
    particle budget of the optimised designs; kept out of `study_cases` so that the study's own tables,
    panel-model databases and decay runs do not wait for them (the free-form table joins the two)."""
    if not freeform or not freeform.get("enabled", True):
        return []
    return [Case(freeform_body(t, s), s, s, 0.0, "optimised") for s in freeform["surfaces"] for t in freeform["tails"]]
