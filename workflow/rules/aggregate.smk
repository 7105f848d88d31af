TABLES = {
    "table6": "table6_reference",
    "table7": "table7_best_no_tail",
    "table8": "table8_best_tail25",
    "table9": "table9_ring2",
    "aoa": "angle_of_attack",
    "grid": "optimised_grid",
}
# The report shows every table as its HTML page (the CSV is embedded in it as the download); the label
# names and orders the entries of the report's Tables category.
TABLE_LABELS = {
    "table6": "Table 6: reference body",
    "table7": "Table 7: best bodies, no tail",
    "table8": "Table 8: best bodies, 25 % tail",
    "table9": "Table 9: ring geometry (2)",
    "aoa": "angle of attack",
    "grid": "optimised grid (every design)",
    "all_cases": "all cases",
    "paper_comparison": "paper comparison",
    "better_designs": "better designs (other objectives)",
    "runtimes": "runtimes of the steps (benchmarks)",
}
TABLE_REPORT = {
    key: dict(caption=f"../report/table_{key}.rst", category="Tables", labels={"table": label})
    for key, label in TABLE_LABELS.items()
}


rule aggregate_tables:
    """Canonical results table and the paper's Tables 6-9, angle of attack and the full grid. Builds the case
    records (ballistic coefficient Eq. 3, lifetime Eq. 4) of every case itself, as the `lifetime` rule does
    for one case: one process, not one job per case (docs/speed.md)."""
    input:
        dsmc=case_dsmc_jsons(CASES),
        meshes=case_mesh_jsons(CASES),
    output:
        **{f"{key}_{ext}": f"{RESULTS}/tables/{name}.{ext}" for key, name in TABLES.items() for ext in ("csv", "md")},
        **{f"{key}_html": report(f"{RESULTS}/tables/{name}.html", **TABLE_REPORT[key]) for key, name in TABLES.items()},
        all_cases=f"{RESULTS}/tables/all_cases.csv",
        all_cases_html=report(f"{RESULTS}/tables/all_cases.html", **TABLE_REPORT["all_cases"]),
    log:
        f"{RESULTS}/logs/aggregate_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/aggregate_tables.tsv"
    threads: 1
    params:
        aoa_surface=config["grid"]["aoa_surface"],
        cases=case_record_specs(CASES),
        altitude_km=config["lifetime"]["altitude_km"],
    script:
        "../scripts/aggregate_tables.py"


rule paper_comparison:
    """Every number and claim of the paper beside ours, with a within-band column."""
    input:
        all_cases=rules.aggregate_tables.output.all_cases,
    output:
        csv=f"{RESULTS}/tables/paper_comparison.csv",
        md=f"{RESULTS}/tables/paper_comparison.md",
        html=report(f"{RESULTS}/tables/paper_comparison.html", **TABLE_REPORT["paper_comparison"]),
    log:
        f"{RESULTS}/logs/paper_comparison.log",
    benchmark:
        f"{RESULTS}/benchmarks/paper_comparison.tsv"
    threads: 1
    params:
        aoa_surface=config["grid"]["aoa_surface"],
    script:
        "../scripts/paper_comparison.py"


rule better_designs:
    """Beyond the paper: the designs of other objectives (config better_designs, ordinary cases of the
    grid's rules) beside the paper-objective designs of the same shape, tail and surface."""
    input:
        all_cases=rules.aggregate_tables.output.all_cases,
    output:
        csv=f"{RESULTS}/tables/better_designs.csv",
        md=f"{RESULTS}/tables/better_designs.md",
        html=report(f"{RESULTS}/tables/better_designs.html", **TABLE_REPORT["better_designs"]),
    log:
        f"{RESULTS}/logs/better_designs.log",
    benchmark:
        f"{RESULTS}/benchmarks/better_designs.tsv"
    threads: 1
    script:
        "../scripts/better_designs.py"


rule runtime_table:
    """Wall and CPU time per step from the jobs' benchmark files, after every other job of the study (the
    report's own runtime plot is built from recorded start and end times, which --touch sets equal)."""
    input:
        rules.atmosphere_tables_html.output,
        rules.aggregate_tables.output,
        rules.paper_comparison.output,
        rules.better_designs.output,
        figure_targets(),
        field_targets(),
    output:
        csv=f"{RESULTS}/tables/runtimes.csv",
        html=report(f"{RESULTS}/tables/runtimes.html", **TABLE_REPORT["runtimes"]),
    log:
        f"{RESULTS}/logs/runtime_table.log",
    localrule: True
    threads: 1
    params:
        benchmarks=f"{RESULTS}/benchmarks",
    script:
        "../scripts/runtime_table.py"
