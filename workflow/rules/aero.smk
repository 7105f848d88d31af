# Exact panel model of the DSMC's wall (vleo.aero): attitude databases of every aligned body and surface, and
# the panel model beside the DSMC for every case of the study.
rule aero_databases:
    """Forces, moments and coefficients over config aero.aoa_deg x aero.sideslip_deg (`vleo aero`'s files) of
    every aligned body and surface, in one process (a single database asked for rebuilds them all)."""
    input:
        meshes=[f"{RESULTS}/meshes/{b}.stl" for b, _, _ in AERO_DBS],
        metas=[f"{RESULTS}/meshes/{b}.json" for b, _, _ in AERO_DBS],
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        csv=[f"{stem}.csv" for stem in aero_db_stems()],
        json=[f"{stem}.json" for stem in aero_db_stems()],
        png=aero_db_pngs(),
    log:
        f"{RESULTS}/logs/aero/databases.log",
    benchmark:
        f"{RESULTS}/benchmarks/aero/databases.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        databases=AERO_DBS,
        aoa=config["aero"]["aoa_deg"],
        sideslip=config["aero"]["sideslip_deg"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/aero_database.py"


rule aero_vs_dsmc:
    """The exact panel model (and Sentman with Appendix B) beside the DSMC, one row per case."""
    input:
        dsmc=[f"{RESULTS}/dsmc/{c.body}/{c.stem}.json" for c in CASES],
        meshes=[f"{RESULTS}/meshes/{c.body}.stl" for c in CASES],
        metas=[f"{RESULTS}/meshes/{c.body}.json" for c in CASES],
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        csv=f"{RESULTS}/tables/aero_vs_dsmc.csv",
        md=report(
            f"{RESULTS}/tables/aero_vs_dsmc.md",
            caption="../report/aero_vs_dsmc.rst",
            category="Panel model",
            labels={"table": "panel model vs DSMC"},
        ),
    log:
        f"{RESULTS}/logs/aero_vs_dsmc.log",
    benchmark:
        f"{RESULTS}/benchmarks/aero_vs_dsmc.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        case_ids=[c.case_id for c in CASES],
        bodies=[c.body for c in CASES],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/aero_vs_dsmc.py"
