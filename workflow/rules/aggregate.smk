def _records(wildcards):
    return [f"{RESULTS}/lifetime/{c.body}/{c.stem}.json" for c in CASES]


TABLES = {
    "table6": "table6_reference",
    "table7": "table7_best_no_tail",
    "table8": "table8_best_tail25",
    "table9": "table9_ring2",
    "aoa": "angle_of_attack",
    "grid": "optimised_grid",
}


rule aggregate_tables:
    """Canonical results table and the paper's Tables 6-9, angle of attack and the full grid."""
    input:
        records=_records,
    params:
        aoa_surface=config["grid"]["aoa_surface"],
    output:
        all_cases=report(
            f"{RESULTS}/tables/all_cases.csv",
            caption="../report/all_cases.rst",
            category="Tables",
            labels={"table": "all cases"},
        ),
        **{
            f"{key}_{ext}": f"{RESULTS}/tables/{name}.{ext}"
            for key, name in TABLES.items()
            for ext in ("csv", "md")
        },
    log:
        f"{RESULTS}/logs/aggregate_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/aggregate_tables.tsv"
    threads: 1
    script:
        "../scripts/aggregate_tables.py"


rule paper_comparison:
    """Every number and claim of the paper beside ours, with a within-band column (issue: reproduction)."""
    input:
        all_cases=rules.aggregate_tables.output.all_cases,
    params:
        aoa_surface=config["grid"]["aoa_surface"],
    output:
        csv=f"{RESULTS}/tables/paper_comparison.csv",
        md=report(
            f"{RESULTS}/tables/paper_comparison.md",
            caption="../report/tables.rst",
            category="Tables",
            labels={"table": "paper comparison"},
        ),
    log:
        f"{RESULTS}/logs/paper_comparison.log",
    benchmark:
        f"{RESULTS}/benchmarks/paper_comparison.tsv"
    threads: 1
    script:
        "../scripts/paper_comparison.py"


rule better_designs:
    """Beyond the paper: designs optimised for the 3D body's Sentman drag, flown in DSMC beside the
    paper-objective designs of the same shape and tail."""
    input:
        all_cases=rules.aggregate_tables.output.all_cases,
        atmosphere=f"{RESULTS}/atmosphere.json",
    params:
        surfaces=config["grid"]["surfaces"],
        shapes=config["better_designs"]["shapes"],
        tails=config["better_designs"]["tails"],
        particles=config["dsmc"]["particles"]["optimised"],
        seed=config["dsmc"]["seed"],
        batches=config["dsmc"]["batches"],
        mesh=MESH_PARAMS,
        mass_kg=config["body"]["mass_kg"],
        altitude_km=config["lifetime"]["altitude_km"],
        optimise=dict(
            n_sections=config["optimise"]["n_sections"],
            gas_model=config["optimise"]["gas_model"],
            volume_m3=config["body"]["volume_m3"],
            length_m=config["body"]["length_m"],
            tail_angle_deg=config["body"]["tail_angle_deg"],
            wall_temperature_K=config["body"]["wall_temperature_K"],
        ),
    output:
        csv=f"{RESULTS}/tables/better_designs.csv",
        md=report(
            f"{RESULTS}/tables/better_designs.md",
            caption="../report/tables.rst",
            category="Tables",
            labels={"table": "better designs (3D objective)"},
        ),
    log:
        f"{RESULTS}/logs/better_designs.log",
    benchmark:
        f"{RESULTS}/benchmarks/better_designs.tsv"
    threads: 2
    script:
        "../scripts/better_designs.py"
