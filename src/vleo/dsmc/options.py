"""The options of `run_dsmc`, grouped by meaning in three frozen records, and the adapter that builds them from
run_dsmc's flat keywords (aoa_deg=..., batches=..., field=..., ...), which the callers keep using.

Attitude: where the free stream comes from. Sampling: how the particles are traced (the estimator and its cost).
Outputs: what is tallied and reported beside the forces."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

DEFAULT_MAX_REFLECTIONS = 100_000


@dataclass(frozen=True)
class Attitude:
    """Free stream u = (cos chi cos beta, sin chi cos beta, sin beta) (vleo.physics.frames), angles in degrees."""

    aoa_deg: float = 0.0
    sideslip_deg: float = 0.0


@dataclass(frozen=True)
class Sampling:
    """How the particles are traced (run_dsmc's docstring says what each does)."""

    threads: int | None = None
    batches: int = 32
    max_reflections: int = DEFAULT_MAX_REFLECTIONS
    inject_faces: str = "all"
    convex_shortcut: bool = True
    variance_reduction: object = None
    pilot_max_reflections: int | None = None


@dataclass(frozen=True)
class Outputs:
    """What is tallied and reported beside the forces (run_dsmc's docstring says what each does)."""

    a_ref_m2: float | None = None
    moment_point: object = None
    field: object = None  # a vleo.dsmc.field.FieldSpec
    profile_bins: int = 50
    face_groups: object = None
    first_hits: bool = False
    progress: bool = False


_RECORDS = {cls: {f.name for f in dataclasses.fields(cls)} for cls in (Attitude, Sampling, Outputs)}
WALL_KEYWORDS = ("wall_model", "alpha_n", "sigma_t")  # run_dsmc's wall given by name (api._resolve_surface)


def options_from_keywords(attitude: Attitude, sampling: Sampling, outputs: Outputs, keywords: dict):
    """(attitude, sampling, outputs, wall keywords) with run_dsmc's flat keywords applied to the given records.
    TypeError for a keyword that belongs to no record, as for an unknown argument."""
    records = {Attitude: attitude, Sampling: sampling, Outputs: outputs}
    wall = {k: keywords[k] for k in WALL_KEYWORDS if k in keywords}
    rest = {k: v for k, v in keywords.items() if k not in wall}
    for cls, names in _RECORDS.items():
        mine = {k: rest.pop(k) for k in list(rest) if k in names}
        if mine:
            records[cls] = dataclasses.replace(records[cls], **mine)
    if rest:
        raise TypeError(f"run_dsmc() got an unexpected keyword argument {sorted(rest)[0]!r}")
    return records[Attitude], records[Sampling], records[Outputs], wall
