# User bodies (config custom_bodies, docs/user_bodies.md): a user's mesh file is checked and normalised to the
# study's body frame by mesh_user (results/meshes/user-{name}.stl + .json, like every body of the study) and
# then flies through the same dsmc and lifetime rules, into all_cases.csv and the user-body table and figure.
# Hook for later steps (vleo.aero attitude databases, stability, orbit decay): iterate USER_BODIES (body id ->
# vleo.geometry.user_mesh.UserBodySpec); the mesh JSON carries a_ref_m2, l_ref_m and cg_m (= moment_point_m).
rule example_mesh:
    """An example user body the project generates itself (vleo.geometry.examples), as a CAD export would be."""
    output:
        stl=f"{RESULTS}/examples/{{example}}.stl",
    log:
        f"{RESULTS}/logs/examples/{{example}}.log",
    wildcard_constraints:
        example="|".join(EXAMPLES),
    threads: 1
    script:
        "../scripts/example_mesh.py"


rule mesh_user:
    """A user's mesh (custom_bodies.{name}): hygiene checks, units, axis and rotation to the study frame (nose
    at x = 0, flow along +x), facts (V, wetted area, A_ref, L, convexity, watertightness, cg)."""
    input:
        mesh=_user_mesh_file,
    output:
        **_mesh_outputs("user-{name}"),
    log:
        f"{RESULTS}/logs/mesh/user-{{name}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/user-{{name}}.tsv"
    wildcard_constraints:
        name=r"[a-z0-9]+(-[a-z0-9]+)*",
    threads: 1
    resources:
        mem_mb=4000,
        runtime=10,
    params:
        geometry=_user_geometry,
    script:
        "../scripts/mesh_user.py"


rule user_bodies_table:
    """Every user body beside the reference and the best optimised design at the same surface: mesh facts,
    C_d, drag, beta and lifetime with error bars (table), drag area and lifetime change (figure)."""
    input:
        all_cases=rules.aggregate_tables.output.all_cases,
        meta=lambda w: [f"{RESULTS}/meshes/{b}.json" for b in USER_BODIES],
    output:
        csv=f"{RESULTS}/tables/user_bodies.csv",
        md=report(
            f"{RESULTS}/tables/user_bodies.md",
            caption="../report/user_bodies.rst",
            category="Tables",
            labels={"table": "user bodies"},
        ),
        png=report(
            f"{RESULTS}/figures/user_bodies.png",
            caption="../report/user_bodies.rst",
            category="Figures",
            labels={"figure": "user bodies"},
        ),
    log:
        f"{RESULTS}/logs/user_bodies_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/user_bodies_table.tsv"
    threads: 1
    script:
        "../scripts/user_bodies_table.py"
