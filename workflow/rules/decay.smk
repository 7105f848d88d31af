# Lifetime through a decaying orbit (NRLMSISE-00, solar scenarios; docs/orbit.md): every aligned body of the
# grid at its surface, drag from the exact panel model scaled to the body's DSMC C_D A at the study free stream.
from vleo.study.decay_lifetimes import decay_cases

DECAY_CASES = decay_cases(CASES)


# the decay study's outputs when config lifetime.model is `decay` (a list, not a function: rule all's input)
DECAY_TARGETS = (
    [
        f"{RESULTS}/tables/decay_lifetimes.csv",
        f"{RESULTS}/tables/decay_lifetimes.md",
        f"{RESULTS}/tables/decay_ranking.md",
        f"{RESULTS}/figures/decay_altitude.png",
    ]
    if config["lifetime"]["model"] == "decay"
    else []
)


rule decay_panels:
    """The DSMC-independent part of every aligned body's decay drag: the exact panel model's incidence classes
    and per-species drag at the (T, V) interpolation nodes on each mesh (vleo.orbit.aero_drag). It needs only
    the meshes, so it runs beside the DSMC cases, and the per-scenario jobs read it instead of each
    rebuilding it."""
    input:
        meshes=[f"{RESULTS}/meshes/{c.body}.stl" for c in DECAY_CASES],
    output:
        f"{RESULTS}/decay/panels.npz",
    log:
        f"{RESULTS}/logs/decay/panels.log",
    benchmark:
        f"{RESULTS}/benchmarks/decay/panels.tsv"
    threads: 1
    params:
        cases=[(c.body, c.alpha_t, c.g) for c in DECAY_CASES],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/decay_panels.py"


rule decay_scenario:
    """Every aligned body flown from each start altitude to re-entry under one solar scenario (the scenarios are
    independent, so they run in parallel): the table's rows without the reference comparisons, and the
    altitude curves."""
    input:
        dsmc=[f"{RESULTS}/dsmc/{c.body}/{c.stem}.json" for c in DECAY_CASES],
        meshes=[f"{RESULTS}/meshes/{c.body}.stl" for c in DECAY_CASES],
        panels=([f"{RESULTS}/decay/panels.npz"] if config["lifetime"]["decay"]["panel"] == "aero" else []),
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        rows=f"{RESULTS}/decay/{{scenario}}.json",
        curves=f"{RESULTS}/decay/{{scenario}}_curves.npz",
    log:
        f"{RESULTS}/logs/decay/{{scenario}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/decay/{{scenario}}.tsv"
    wildcard_constraints:
        scenario="low|moderate|high|cycle",
    threads: 1
    params:
        cases=[(c.body, c.alpha_t, c.g) for c in DECAY_CASES],
        mass_kg=config["body"]["mass_kg"],
        masses=user_masses(c.body for c in DECAY_CASES),
        eq4_altitude_km=config["lifetime"]["altitude_km"],
        decay=config["lifetime"]["decay"],
    script:
        "../scripts/decay_scenario.py"


rule decay_lifetimes:
    """Decay lifetimes of every aligned body under each solar scenario, their rank correlation across
    scenarios and the altitude curves of the reference and the best designs (moderate activity)."""
    input:
        rows=expand(f"{RESULTS}/decay/{{scenario}}.json", scenario=config["lifetime"]["decay"]["scenarios"]),
        curves=expand(
            f"{RESULTS}/decay/{{scenario}}_curves.npz",
            scenario=config["lifetime"]["decay"]["scenarios"],
        ),
    output:
        csv=f"{RESULTS}/tables/decay_lifetimes.csv",
        md=report(
            f"{RESULTS}/tables/decay_lifetimes.md",
            caption="../report/decay_lifetimes.rst",
            category="Tables",
            labels={"table": "decay lifetimes"},
        ),
        ranking=report(
            f"{RESULTS}/tables/decay_ranking.md",
            caption="../report/decay_ranking.rst",
            category="Tables",
            labels={"table": "decay ranking"},
        ),
        png=report(
            f"{RESULTS}/figures/decay_altitude.png",
            caption="../report/figure_decay_altitude.rst",
            category="Figures",
            labels={"figure": "decay altitude"},
        ),
    log:
        f"{RESULTS}/logs/decay_lifetimes.log",
    benchmark:
        f"{RESULTS}/benchmarks/decay_lifetimes.tsv"
    threads: 1
    params:
        start_kms=config["lifetime"]["decay"]["start_kms"],
        scenarios=config["lifetime"]["decay"]["scenarios"],
    script:
        "../scripts/decay_lifetimes.py"
