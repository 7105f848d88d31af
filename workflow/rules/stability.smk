# Static attitude stability of every body of the study (docs/stability.md): the exact panel model about the
# CG, DSMC moment checks as ordinary cases of the `dsmc` rule, the roll-orientation sweep of shapes (b), (c).
from vleo.study.stability_table import dsmc_check_cases, stability_cases

STABILITY_CASES = stability_cases(config)
STABILITY_BODIES = list(dict.fromkeys(c.body for c in STABILITY_CASES))
STABILITY_DSMC = [c for c in dsmc_check_cases(config) if c[0] in STABILITY_BODIES]


rule stability_table:
    """Pitch and yaw stability (C_m(χ), C_n(β), C_m_alpha ± DSMC stderr, neutral point, static margin,
    stiffness, trims, roll moment) of every body and surface; roll-orientation sweep; C_m(χ) figure."""
    input:
        meshes=[f"{RESULTS}/meshes/{b}.stl" for b in STABILITY_BODIES],
        metas=[f"{RESULTS}/meshes/{b}.json" for b in STABILITY_BODIES],
        atmosphere=f"{RESULTS}/atmosphere.json",
        dsmc=[
            f"{RESULTS}/dsmc/{b}/at{fmt_surface(s)}_g{fmt_surface(s)}_aoa{fmt_aoa(a)}.json"
            for b, s, a in STABILITY_DSMC
        ],
    output:
        csv=f"{RESULTS}/tables/stability.csv",
        md=report(
            f"{RESULTS}/tables/stability.md",
            caption="../report/stability.rst",
            category="Tables",
            labels={"table": "attitude stability"},
        ),
        dsmc=f"{RESULTS}/tables/stability_dsmc.csv",
        roll=f"{RESULTS}/tables/stability_roll.csv",
        curves=f"{RESULTS}/stability/curves.csv",
        png=report(
            f"{RESULTS}/figures/stability_cm.png",
            caption="../report/stability.rst",
            category="Figures",
            labels={"figure": "C_m(chi) per family"},
        ),
    log:
        f"{RESULTS}/logs/stability_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/stability_table.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cases=[(c.body, c.surface) for c in STABILITY_CASES],
        dsmc=STABILITY_DSMC,
        stability=config["stability"],
        mass_kg=config["body"]["mass_kg"],
        masses=user_masses(c.body for c in STABILITY_CASES),
        altitude_km=config["lifetime"]["altitude_km"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/stability_table.py"
