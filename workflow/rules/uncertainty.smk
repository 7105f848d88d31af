# Lifetimes as distributions (issue 40, docs/uncertainty.md): every aligned body of the decay study sampled over
# the uncertain inputs of `lifetime.uncertainty`, through its DSMC-scaled panel model and a frozen-atmosphere
# decay anchored to the decay study's own lifetime; percentiles, rankings as probabilities, Sobol indices.

UNCERTAINTY_ON = config["lifetime"]["model"] == "decay" and config["lifetime"]["uncertainty"]["enabled"]

# the uncertainty step's outputs (a list, not a function: rule all's input)
UNCERTAINTY_TARGETS = (
    [
        f"{RESULTS}/tables/lifetime_uncertainty.csv",
        f"{RESULTS}/tables/lifetime_uncertainty.md",
        f"{RESULTS}/tables/sensitivity.csv",
        f"{RESULTS}/tables/sensitivity.md",
        f"{RESULTS}/figures/lifetime_distributions.png",
        f"{RESULTS}/figures/sobol_indices.png",
    ]
    if UNCERTAINTY_ON
    else []
)


rule lifetime_uncertainty:
    """P5/P50/P95 of every aligned body's lifetime with their intervals, P(outlives the reference) and
    P(longest-lived at its surface), and the first-order and total Sobol indices of each uncertain input."""
    input:
        dsmc=[f"{RESULTS}/dsmc/{c.body}/{c.stem}.json" for c in DECAY_CASES],
        meshes=[f"{RESULTS}/meshes/{c.body}.stl" for c in DECAY_CASES],
        panels=([f"{RESULTS}/decay/panels.npz"] if config["lifetime"]["decay"]["panel"] == "aero" else []),
        atmosphere=f"{RESULTS}/atmosphere.json",
        decay=f"{RESULTS}/tables/decay_lifetimes.csv",
    output:
        csv=f"{RESULTS}/tables/lifetime_uncertainty.csv",
        md=report(
            f"{RESULTS}/tables/lifetime_uncertainty.md",
            caption="../report/lifetime_uncertainty.rst",
            category="Tables",
            labels={"table": "lifetime uncertainty"},
        ),
        sens_csv=f"{RESULTS}/tables/sensitivity.csv",
        sens_md=report(
            f"{RESULTS}/tables/sensitivity.md",
            caption="../report/sensitivity.rst",
            category="Tables",
            labels={"table": "sensitivity"},
        ),
        dist_png=report(
            f"{RESULTS}/figures/lifetime_distributions.png",
            caption="../report/figure_lifetime_distributions.rst",
            category="Figures",
            labels={"figure": "lifetime distributions"},
        ),
        sobol_png=report(
            f"{RESULTS}/figures/sobol_indices.png",
            caption="../report/figure_sobol_indices.rst",
            category="Figures",
            labels={"figure": "Sobol indices"},
        ),
    log:
        f"{RESULTS}/logs/lifetime_uncertainty.log",
    benchmark:
        f"{RESULTS}/benchmarks/lifetime_uncertainty.tsv"
    threads: 1
    params:
        cases=[(c.body, c.alpha_t, c.g) for c in DECAY_CASES],
        mass_kg=config["body"]["mass_kg"],
        masses=user_masses(c.body for c in DECAY_CASES),
        wall_temperature_K=config["body"]["wall_temperature_K"],
        panel=config["lifetime"]["decay"]["panel"],
        start_km=config["lifetime"]["decay"]["start_kms"][0],
        start_date=config["lifetime"]["decay"]["start_date"],
        reentry_km=config["lifetime"]["decay"]["reentry_km"],
        inclination_deg=config["lifetime"]["decay"]["inclination_deg"],
        uncertainty=config["lifetime"]["uncertainty"],
    script:
        "../scripts/lifetime_uncertainty.py"
