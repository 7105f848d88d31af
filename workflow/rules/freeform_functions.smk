# Functions and constants of freeform.smk (kept apart from its rules: snakemake --lint).
# Free-form convex bodies (config freeform, vleo.design.freeform, docs/freeform.md): optimised per surface and
# tail constraint, meshed like every body (results/meshes/freeform-t{tail}-s{surface}.{stl,json,png}), flown
# aligned at their design surface through the same dsmc and lifetime rules and budgets as the optimised designs.
from vleo.study.freeform_study import spec_config
from vleo.study.grid import freeform_cases

FREEFORM = config["freeform"]  # checked before any rule by vleo.runtime.config_check
FREEFORM_CASES = freeform_cases(FREEFORM)
FREEFORM_BODIES = list(dict.fromkeys(c.body for c in FREEFORM_CASES))
FREEFORM_SURFACES = [float(s) for s in FREEFORM["surfaces"]] if FREEFORM_CASES else []


def _freeform_parts(wildcards):
    """(tail %, surface) of a free-form wildcard `t{tail}-s{surface}`."""
    tail, surf = wildcards.ff.split("-")
    return int(tail[1:]), float(surf[1:])


def freeform_spec(wildcards):
    """FreeformSpec.from_config input of one design (resolution wildcards: another n_polar, n_azimuth)."""
    tail, _ = _freeform_parts(wildcards)
    if not hasattr(wildcards, "np"):
        return spec_config(FREEFORM, config["body"], tail)
    return spec_config(FREEFORM, config["body"], tail, (int(wildcards.np), int(wildcards.na)), wildcards.sym)


def freeform_surface(wildcards):
    return _freeform_parts(wildcards)[1]


def _compared_cases():
    """The study's aligned cases at the free-form surfaces (candidates of the comparison) and the baseline."""
    keys = {fmt_surface(s) for s in FREEFORM_SURFACES}
    return [
        c
        for c in CASES
        if c.aoa_deg == 0
        and fmt_surface(c.alpha_t) == fmt_surface(c.g)
        and (fmt_surface(c.alpha_t) in keys or c is CASES[0])
    ]


def freeform_table_cases():
    """Every case the free-form table reads: the compared cases, then the free-form bodies' own."""
    return _compared_cases() + FREEFORM_CASES


def _case_files(kind):
    def files(wildcards):
        out = []
        for c in freeform_table_cases():
            out.append(
                {
                    "dsmc": f"{RESULTS}/dsmc/{c.body}/{c.stem}.json",
                    "meshes": f"{RESULTS}/meshes/{c.body}.stl",
                }[kind]
            )
        return out

    return files


freeform_dsmc = _case_files("dsmc")
freeform_meshes = _case_files("meshes")


def freeform_designs(wildcards=None):
    return [f"{RESULTS}/freeform/{b}.json" for b in FREEFORM_BODIES]


def freeform_stls(wildcards=None):
    return [f"{RESULTS}/meshes/{b}.stl" for b in FREEFORM_BODIES]


def freeform_resolution_keys():
    """(surface, tail %, symmetry, (n_polar, n_azimuth)) of every run of the resolution study, in input order."""
    return [
        (float(s), int(t), sym, tuple(r))
        for s in FREEFORM["resolution_surfaces"]
        for t in FREEFORM["tails"]
        for sym in FREEFORM["resolution_symmetries"]
        for r in FREEFORM["resolutions"]
    ]


def freeform_resolution_run(surface, tail, sym, level):
    """The optimum of one resolution-study run. The level whose spec is a main design's (config freeform's
    symmetry, n_polar x n_azimuth, at one of its surfaces) is that design's own file, not a second
    optimisation of the same spec (docs/freeform.md, *Speed*; the optimiser is deterministic, so the row is
    the same)."""
    main = spec_config(FREEFORM, config["body"], tail)
    if spec_config(FREEFORM, config["body"], tail, level, sym) == main and fmt_surface(surface) in {
        fmt_surface(s) for s in FREEFORM_SURFACES
    }:
        return f"{RESULTS}/freeform/freeform-t{tail}-s{fmt_surface(surface)}.json"
    return f"{RESULTS}/freeform/resolution/t{tail}-s{fmt_surface(surface)}_{sym}_p{level[0]}_a{level[1]}.json"


def freeform_resolution_runs(wildcards=None):
    return [freeform_resolution_run(*key) for key in freeform_resolution_keys()]


def freeform_targets():
    """The free-form table, the three-view figure, the resolution table (nothing when disabled)."""
    if not FREEFORM_CASES:
        return []
    out = [
        f"{RESULTS}/tables/freeform_designs.csv",
        f"{RESULTS}/tables/freeform_designs.md",
        f"{RESULTS}/tables/freeform_designs.html",
        f"{RESULTS}/figures/freeform_views.png",
    ]
    if FREEFORM["resolution_surfaces"]:
        out += [f"{RESULTS}/tables/freeform_resolution.{ext}" for ext in ("csv", "md", "html")]
    return out
