# Free-form convex 3D bodies (issue 14, docs/freeform.md): optimise -> mesh -> the study's dsmc and lifetime
# rules (body ids freeform-t{tail}-s{surface}) -> table beside the best design of every other kind, figure,
# resolution / multi-start study.
FREEFORM_FF = r"t(0|25|50|75)-s[01]\.\d\d"
FREEFORM_REPORT = dict(category="Free-form bodies")


rule optimise_freeform:
    """Free-form convex body of the study's L and V with least panel-model drag (the DSMC's wall kernel) at
    one surface and tail constraint (vleo.design.freeform): support values of a fixed-normal polytope."""
    input:
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        json=f"{RESULTS}/freeform/freeform-{{ff}}.json",
    log:
        f"{RESULTS}/logs/freeform/freeform-{{ff}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/freeform/freeform-{{ff}}.tsv"
    wildcard_constraints:
        ff=FREEFORM_FF,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        spec=freeform_spec,
        surface=freeform_surface,
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/freeform_optimise.py"


rule optimise_freeform_resolution:
    """The same optimisation at another polytope resolution (n_polar, n_azimuth): the resolution study."""
    input:
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        json=f"{RESULTS}/freeform/resolution/{{ff}}_{{sym}}_p{{np}}_a{{na}}.json",
    log:
        f"{RESULTS}/logs/freeform/resolution/{{ff}}_{{sym}}_p{{np}}_a{{na}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/freeform/resolution/{{ff}}_{{sym}}_p{{np}}_a{{na}}.tsv"
    wildcard_constraints:
        ff=FREEFORM_FF,
        sym=r"axisymmetric|quad|mirror|none",
        np=r"\d+",
        na=r"\d+",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        spec=freeform_spec,
        surface=freeform_surface,
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/freeform_optimise_level.py"


rule mesh_freeform:
    """Closed convex mesh of a free-form optimum, in the study frame (nose at x = 0, flow along +x), with
    the facts every body has (V, L, A_ref, faces) and its rendering."""
    input:
        design=rules.optimise_freeform.output.json,
    output:
        **_mesh_outputs("freeform-{ff}"),
    log:
        f"{RESULTS}/logs/mesh/freeform-{{ff}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/freeform-{{ff}}.tsv"
    wildcard_constraints:
        ff=FREEFORM_FF,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        length_m=config["body"]["length_m"],
        volume_m3=config["body"]["volume_m3"],
    script:
        "../scripts/freeform_mesh.py"


rule freeform_table:
    """Per surface, each free-form optimum beside the best paper-, body- and piclas-objective designs, the
    best ring and the reference: DSMC Δt_L with error bars, C_d, A_ref, panel-model vs DSMC drag."""
    input:
        dsmc=freeform_dsmc,
        meshes=freeform_meshes,
        mesh_facts=lambda w: case_mesh_jsons(freeform_table_cases()),
        designs=freeform_designs,
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        csv=f"{RESULTS}/tables/freeform_designs.csv",
        md=f"{RESULTS}/tables/freeform_designs.md",
        html=report(
            f"{RESULTS}/tables/freeform_designs.html",
            caption="../report/freeform_designs.rst",
            labels={"table": "free-form designs"},
            **FREEFORM_REPORT,
        ),
    log:
        f"{RESULTS}/logs/freeform/table.log",
    benchmark:
        f"{RESULTS}/benchmarks/freeform/table.tsv"
    threads: 1
    params:
        cases=lambda w: case_record_specs(freeform_table_cases()),
        altitude_km=config["lifetime"]["altitude_km"],
        surfaces=FREEFORM_SURFACES,
        bodies=FREEFORM_BODIES,
        wall_temperature_K=config["body"]["wall_temperature_K"],
    script:
        "../scripts/freeform_table.py"


rule freeform_views:
    """Front, side and top views of every free-form optimum (one row per design)."""
    input:
        stls=freeform_stls,
        designs=freeform_designs,
    output:
        png=report(
            f"{RESULTS}/figures/freeform_views.png",
            caption="../report/freeform_views.rst",
            labels={"figure": "free-form optima, three views"},
            **FREEFORM_REPORT,
        ),
    log:
        f"{RESULTS}/logs/freeform/views.log",
    benchmark:
        f"{RESULTS}/benchmarks/freeform/views.tsv"
    threads: 1
    params:
        bodies=FREEFORM_BODIES,
    script:
        "../scripts/freeform_views.py"


rule freeform_resolution:
    """Resolution and multi-start study: the optimum's panel-model drag at each polytope resolution."""
    input:
        runs=freeform_resolution_runs,
    output:
        csv=f"{RESULTS}/tables/freeform_resolution.csv",
        md=f"{RESULTS}/tables/freeform_resolution.md",
        html=report(
            f"{RESULTS}/tables/freeform_resolution.html",
            caption="../report/freeform_resolution.rst",
            labels={"table": "free-form resolution study"},
            **FREEFORM_REPORT,
        ),
    log:
        f"{RESULTS}/logs/freeform/resolution.log",
    benchmark:
        f"{RESULTS}/benchmarks/freeform/resolution.tsv"
    threads: 1
    params:
        runs=freeform_resolution_keys(),
    script:
        "../scripts/freeform_resolution.py"
