# Appendages (config block `appendages`, docs/appendages.md): named configurations of solar-array wings,
# fins and booms on a body of the study, swept in cant, flown by the DSMC (all reflections, first hits only,
# per part) and by the exact shaded panel model (vleo.aero), at the block's surfaces and attitudes.
#
# Own case rule (app_dsmc) rather than the study's `dsmc`: every case needs the per-triangle part labels,
# per-part error bars and a paired first-hit-only run, none of which `dsmc` makes. The bare base body's drag
# (drag cost) is the study's own `dsmc` case of the base at the same surface and attitude.
rule mesh_appendage:
    """One appendage configuration at one cant, united with its base body; per-triangle part labels."""
    input:
        unpack(app_base_inputs),
    output:
        **_mesh_outputs("app-{app}-c{cant}"),
    log:
        f"{RESULTS}/logs/mesh/app-{{app}}-c{{cant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/app-{{app}}-c{{cant}}.tsv"
    wildcard_constraints:
        app=r"[a-z][a-z0-9]*(-[a-z0-9]+)*",
        cant=r"-?\d+",
    threads: 1
    params:
        spec=app_config,
    script:
        "../scripts/mesh_appendage.py"


rule app_dsmc:
    """One appendage case: DSMC with all reflections and with first hits only (paired), per-part drag with
    error bars from the full run's batches, the panel model (first hits, exact), and the bare base body's
    drag from the study's dsmc case."""
    input:
        mesh=f"{RESULTS}/meshes/app-{{app}}-c{{cant}}.stl",
        meta=f"{RESULTS}/meshes/app-{{app}}-c{{cant}}.json",
        base=app_base_stl,
        base_meta=app_base_json,
        base_dsmc=app_base_dsmc,
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        json=f"{RESULTS}/appendages/{{app}}/c{{cant}}_at{{alpha}}_g{{g}}_aoa{{aoa}}.json",
    log:
        f"{RESULTS}/logs/appendages/{{app}}/c{{cant}}_at{{alpha}}_g{{g}}_aoa{{aoa}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/appendages/{{app}}/c{{cant}}_at{{alpha}}_g{{g}}_aoa{{aoa}}.tsv"
    wildcard_constraints:
        app=r"[a-z][a-z0-9]*(-[a-z0-9]+)*",
        cant=r"-?\d+",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    params:
        particles=APP["particles"],
        seeds=APP["seeds"],
        variance_reduction=APP["variance_reduction"],
        seed=config["dsmc"]["seed"],
        batches=config["dsmc"]["batches"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/app_dsmc.py"


rule app_field:
    """Number density and mean velocity around one appendage configuration (mid-plane z), PNG + VTK."""
    input:
        mesh=f"{RESULTS}/meshes/app-{{app}}-c{{cant}}.stl",
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        vtk=f"{RESULTS}/fields/app-{{app}}-c{{cant}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.vtk",
        density=report(
            f"{RESULTS}/fields/app-{{app}}-c{{cant}}/at{{alpha}}_g{{g}}_aoa{{aoa}}_density.png",
            caption="../report/appendages_field.rst",
            category="Appendages",
            labels={"figure": "app-{app}-c{cant}", "alpha_T": "{alpha}", "g": "{g}", "map": "density"},
        ),
        velocity=report(
            f"{RESULTS}/fields/app-{{app}}-c{{cant}}/at{{alpha}}_g{{g}}_aoa{{aoa}}_velocity.png",
            caption="../report/appendages_field.rst",
            category="Appendages",
            labels={"figure": "app-{app}-c{cant}", "alpha_T": "{alpha}", "g": "{g}", "map": "velocity"},
        ),
    log:
        f"{RESULTS}/logs/app_field/app-{{app}}-c{{cant}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/app_field/app-{{app}}-c{{cant}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.tsv"
    wildcard_constraints:
        app=r"[a-z][a-z0-9]*(-[a-z0-9]+)*",
        cant=r"-?\d+",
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
        "../scripts/app_field.py"


rule app_species:
    """Panel model vs DSMC per species (free stream of one species alone) on one configuration."""
    input:
        mesh=app_species_mesh,
        meta=app_species_meta,
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        csv=f"{RESULTS}/tables/appendages_species.csv",
        md=report(
            f"{RESULTS}/tables/appendages_species.md",
            caption="../report/appendages_species.rst",
            category="Appendages",
            labels={"table": "panel vs DSMC per species"},
        ),
    log:
        f"{RESULTS}/logs/appendages/species.log",
    benchmark:
        f"{RESULTS}/benchmarks/appendages/species.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    params:
        species=APP["species"],
        particles=APP["particles"],
        seed=config["dsmc"]["seed"],
        batches=config["dsmc"]["batches"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/app_species.py"


rule app_tables:
    """Appendage cases -> results/tables/appendages.{csv,md}, the least-drag cant per surface and the
    static margin (panel model) against the drag cost."""
    input:
        cases=[app_case_path(*c) for c in app_cases()],
        meshes=app_meshes(),
        stls=app_stls(),
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        csv=f"{RESULTS}/tables/appendages.csv",
        md=report(
            f"{RESULTS}/tables/appendages.md",
            caption="../report/appendages_table.rst",
            category="Appendages",
            labels={"table": "appendages"},
        ),
        least=f"{RESULTS}/tables/appendages_least_drag.csv",
        margin=f"{RESULTS}/tables/appendages_margin.csv",
    log:
        f"{RESULTS}/logs/appendages/tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/appendages/tables.tsv"
    threads: 1
    params:
        cases=app_cases(),
        mesh_keys=app_mesh_keys(),
        margin_aoa_deg=APP["margin_aoa_deg"],
        length_m=config["body"]["length_m"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/app_tables.py"


rule app_figures:
    """Drag vs cant per surface with error bars, drag per part, shape renders of every configuration."""
    input:
        csv=rules.app_tables.output.csv,
        stls=rules.app_tables.input.stls,
    output:
        drag=report(
            f"{RESULTS}/figures/appendages_drag_vs_cant.png",
            caption="../report/appendages_drag.rst",
            category="Appendages",
            labels={"figure": "drag vs cant"},
        ),
        parts=report(
            f"{RESULTS}/figures/appendages_parts.png",
            caption="../report/appendages_parts.rst",
            category="Appendages",
            labels={"figure": "drag per part"},
        ),
        shapes=[f"{RESULTS}/figures/appendages_shapes_{n}.png" for n in APP["fly"]],
    log:
        f"{RESULTS}/logs/appendages/figures.log",
    benchmark:
        f"{RESULTS}/benchmarks/appendages/figures.tsv"
    threads: 1
    params:
        fly=APP["fly"],
        mesh_keys=app_mesh_keys(),
    script:
        "../scripts/app_figures.py"
