# target-error budget (config dsmc); a constant when fixed budgets are used, so it cannot trigger reruns
DSMC_BUDGET = (
    {k: config["dsmc"][k] for k in ("target_cd_rel_stderr", "pilot_particles", "min_particles", "max_particles")}
    if config["dsmc"]["target_cd_rel_stderr"] > 0
    else {"target_cd_rel_stderr": 0}
)


rule dsmc:
    """Collisionless DSMC of one body at one surface (alpha_T, g) and angle of attack."""
    input:
        mesh=f"{RESULTS}/meshes/{{body}}.stl",
        meta=f"{RESULTS}/meshes/{{body}}.json",
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        json=f"{RESULTS}/dsmc/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.json",
        fdx=f"{RESULTS}/dsmc/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}_fdx.csv",
    log:
        f"{RESULTS}/logs/dsmc/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/dsmc/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.tsv"
    # one thread per job: on a grid, two single-threaded jobs overlap their start-up (same numbers at any
    # thread count; use --set-threads dsmc=N to speed up a single case)
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        particles=_particles,
        budget=DSMC_BUDGET,
        seed=config["dsmc"]["seed"],
        batches=config["dsmc"]["batches"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
        variance_reduction=config["dsmc"]["variance_reduction"],
    script:
        "../scripts/dsmc_case.py"


rule dsmc_field:
    """Number density and mean velocity around a body (the paper's flow-field maps), PNG + VTK."""
    input:
        mesh=f"{RESULTS}/meshes/{{body}}.stl",
        meta=f"{RESULTS}/meshes/{{body}}.json",
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        vtk=f"{RESULTS}/fields/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.vtk",
        density=report(
            f"{RESULTS}/fields/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}_density.png",
            caption="../report/field.rst",
            category="Flow fields",
            labels={"body": "{body}", "alpha_T": "{alpha}", "g": "{g}", "aoa": "{aoa}", "map": "density"},
        ),
        velocity=report(
            f"{RESULTS}/fields/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}_velocity.png",
            caption="../report/field.rst",
            category="Flow fields",
            labels={"body": "{body}", "alpha_T": "{alpha}", "g": "{g}", "aoa": "{aoa}", "map": "velocity"},
        ),
    log:
        f"{RESULTS}/logs/dsmc_field/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/dsmc_field/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.tsv"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        particles=config["dsmc"]["field_particles"],
        seed=config["dsmc"]["seed"],
        batches=config["dsmc"]["batches"],
        cells=config["dsmc"]["field_cells"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/dsmc_field.py"
