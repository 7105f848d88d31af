# Shared helpers: the case grid (from vleo.study.grid), the objective wildcard and wildcard constraints.
from types import SimpleNamespace

from vleo.study.grid import USER_BODY_RE, PAPER_OBJECTIVE, fmt_aoa, fmt_surface, objective_suffix, study_cases
from vleo.study.grid import FREEFORM_BODY_RE

RESULTS = "results"
CASES = study_cases(config["grid"], config["better_designs"], config["custom_bodies"])

# The design objective is a wildcard of mesh_optimised (optimisation and mesh; and, through the body id, of
# dsmc and lifetime). Its value is the suffix of file names and body ids: '' for the paper's objective
# (results/profiles/a-t25-s0.95.csv, body opt-a-t25-s0.95), '-body' for objective body
# (results/profiles/a-t25-s0.95-body.csv, body opt-a-t25-s0.95-body).
OBJECTIVES = config["optimise"]["objectives"]
_unknown = set(config["better_designs"]["objectives"]) - set(OBJECTIVES)
if _unknown:
    raise ValueError(f"better_designs.objectives {sorted(_unknown)} are not in optimise.objectives {OBJECTIVES}")
OBJECTIVE_RE = "(" + "|".join(objective_suffix(o) for o in OBJECTIVES) + ")"


def objective_name(wildcards):
    """The objective of a wildcard suffix: '' -> paper, '-body' -> body."""
    return wildcards.objective[1:] or PAPER_OBJECTIVE


wildcard_constraints:
    body=rf"reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\.\d\d{OBJECTIVE_RE}|{USER_BODY_RE}|{FREEFORM_BODY_RE}",
    shape=r"[abc]",
    tail=r"0|25|50|75",
    design=r"[01]\.\d\d",
    objective=OBJECTIVE_RE,
    alpha=r"[01]\.\d\d",
    g=r"[01]\.\d\d",
    aoa=r"\d+(\.\d+)?",


def field_targets():
    """Flow-field maps requested by config dsmc.field ("body:surface[:aoa]")."""
    out = []
    for item in config["dsmc"]["field"]:
        body, surf, *aoa = item.split(":")
        stem = f"at{fmt_surface(surf)}_g{fmt_surface(surf)}_aoa{fmt_aoa(aoa[0] if aoa else 0)}"
        out.append(f"{RESULTS}/fields/{body}/{stem}_density.png")
    return out


# (tail, surface) of every 3D-shapes figure, drawn by one job (rule figure_shapes, docs/speed.md)
SHAPE_FIGURES = [(t, fmt_surface(s)) for s in config["grid"]["surfaces"] for t in config["grid"]["tails"]]


def shape_figure_pngs():
    """The shapes figures as report items, labelled per file (the batch job has no wildcards to label them by)."""
    flag = report  # (a line may not start with `report`: Snakemake would read its directive)
    return [
        flag(
            f"{RESULTS}/figures/shapes_t{t}_s{d}.png",
            caption="../report/figure_shapes.rst",
            category="Figures",
            # label values as strings: the report's menu does not render a category with numbers in it
            labels={"figure": "3D shapes", "tail %": str(t), "alpha_T = g": d},
        )
        for t, d in SHAPE_FIGURES
    ]


def figure_targets():
    g = config["grid"]
    out = [f"{RESULTS}/figures/profiles_s{fmt_surface(s)}.png" for s in g["surfaces"]]
    if "a" in g["shapes"]:
        out += [f"{RESULTS}/figures/fd_over_x_s{fmt_surface(s)}.png" for s in g["surfaces"]]
    out += [f"{RESULTS}/figures/shapes_t{t}_s{fmt_surface(s)}.png" for s in g["surfaces"] for t in g["tails"]]
    out += [f"{RESULTS}/figures/angle_of_attack.png", f"{RESULTS}/figures/lifetime_change.png"]
    return out


# --- input, output and params functions of the rules (snakemake --lint: functions live here) ---


def _mesh_outputs(stem):
    return dict(
        stl=f"{RESULTS}/meshes/{stem}.stl",
        json=f"{RESULTS}/meshes/{stem}.json",
        png=report(
            f"{RESULTS}/meshes/{stem}.png",
            caption="../report/body.rst",
            category="3D bodies",
            labels={"body": stem},
        ),
    )


def _particles(wildcards):
    """Fixed particle budget of the case's group (config dsmc.particles, when no target error is set)."""
    if config["dsmc"]["target_cd_rel_stderr"] > 0:
        return 0  # budgets come from the target error bar; a constant keeps params from triggering reruns
    p = config["dsmc"]["particles"]
    if float(wildcards.aoa) != 0.0:
        return p["aoa"]
    if wildcards.body == "reference":
        return p["reference"]
    if wildcards.body.startswith("ring"):
        return p["ring"]
    return p["optimised"]


def _user_entry(body):
    """The config entry of a user body id (`user-{name}` -> custom_bodies.{name}); None for the study's bodies."""
    return config["custom_bodies"].get(body[len("user-") :]) if body.startswith("user-") else None


def _mass_kg(wildcards):
    """Mass of the case's body for beta (Eq. 3): custom_bodies.{name}.mass_kg for a user body, else body.mass_kg."""
    entry = _user_entry(wildcards.body)
    return float(entry.get("mass_kg", config["body"]["mass_kg"])) if entry else config["body"]["mass_kg"]


def user_masses(bodies):
    """{body id: custom_bodies.{name}.mass_kg} of the user bodies among `bodies` (the study's bodies keep
    body.mass_kg): what the decay and stability rules pass to their tables."""
    out = {}
    for body in bodies:
        entry = _user_entry(body)
        if entry:
            out[body] = float(entry.get("mass_kg", config["body"]["mass_kg"]))
    return out


def _label(wildcards):
    """Label of a user body in tables and figures (custom_bodies.{name}.label, default its name); '' otherwise."""
    entry = _user_entry(wildcards.body)
    return str(entry.get("label") or wildcards.body[len("user-") :]) if entry else ""


def case_record_specs(cases):
    """[body id, case stem, mass_kg, label] of each case: what the lifetime step takes from its wildcards and
    params, for the steps that build many case records in one process (vleo.study.case_rows.case_records)."""
    return [
        [c.body, c.stem, _mass_kg(SimpleNamespace(body=c.body)), _label(SimpleNamespace(body=c.body))] for c in cases
    ]


def case_dsmc_jsons(cases):
    return [f"{RESULTS}/dsmc/{c.body}/{c.stem}.json" for c in cases]


def case_mesh_jsons(cases):
    """Each case body's mesh facts, once per body, in first-use order."""
    return [f"{RESULTS}/meshes/{b}.json" for b in dict.fromkeys(c.body for c in cases)]


def _grid_profiles(wildcards):
    """(shape, tail) of every paper-objective profile at one surface, in input order."""
    return [(s, t) for s in config["grid"]["shapes"] for t in config["grid"]["tails"]]
