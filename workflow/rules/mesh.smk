MESH_PARAMS = dict(n_around=config["mesh"]["n_around"], n_along=config["mesh"]["n_along"])


rule mesh_optimised:
    """2D profile optimisation (paper Section 4, Appendix C) for one shape, tail, surface and objective, and its 3D
    body: (a) revolved, (b) square extrusion, (c) extrusion ∩ cylinder. One job, not two: the optimisation takes
    ~0.1 s and a process of its own ~1.7 s of start-up and imports (docs/speed.md)."""
    input:
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        **_mesh_outputs("opt-{shape}-t{tail}-s{design}{objective}"),
        profile_csv=f"{RESULTS}/profiles/{{shape}}-t{{tail}}-s{{design}}{{objective}}.csv",
        profile_json=f"{RESULTS}/profiles/{{shape}}-t{{tail}}-s{{design}}{{objective}}.json",
        profile_png=report(
            f"{RESULTS}/profiles/{{shape}}-t{{tail}}-s{{design}}{{objective}}.png",
            caption="../report/profile.rst",
            category="Profiles",
            subcategory="alpha_T = g = {design}",
            labels=lambda w: {
                "shape": w.shape,
                "tail %": w.tail,
                "alpha_T = g": w.design,
                "objective": objective_name(w),
            },
        ),
    log:
        f"{RESULTS}/logs/mesh/opt-{{shape}}-t{{tail}}-s{{design}}{{objective}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/opt-{{shape}}-t{{tail}}-s{{design}}{{objective}}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        mesh=MESH_PARAMS,
        objective=objective_name,
        n_sections=config["optimise"]["n_sections"],
        gas_model=config["optimise"]["gas_model"],
        length_m=config["body"]["length_m"],
        volume_m3=config["body"]["volume_m3"],
        wall_temperature_K=config["body"]["wall_temperature_K"],
        tail_angle_deg=config["body"]["tail_angle_deg"],
    script:
        "../scripts/mesh_optimised.py"


rule mesh_reference:
    """The cylindrical reference body (GOCE-like, L = 0.5 m, V = 4 dm^3)."""
    output:
        **_mesh_outputs("reference"),
    log:
        f"{RESULTS}/logs/mesh/reference.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/reference.tsv"
    threads: 1
    params:
        mesh=MESH_PARAMS,
        length_m=config["body"]["length_m"],
        volume_m3=config["body"]["volume_m3"],
        reference_radius=config["body"]["reference_radius"],
    script:
        "../scripts/mesh_reference.py"


rule mesh_ring:
    """Ring bodies (1), (2), (3) for specular surfaces, solved for L and V; ring (2)'s free tube length
    minimises its fully specular drag in the study's atmosphere."""
    input:
        atmosphere=f"{RESULTS}/atmosphere.json",
    output:
        **_mesh_outputs("ring{ring}"),
    log:
        f"{RESULTS}/logs/mesh/ring{{ring}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/ring{{ring}}.tsv"
    wildcard_constraints:
        ring=r"[123]",
    threads: 1
    params:
        mesh=MESH_PARAMS,
        length_m=config["body"]["length_m"],
        volume_m3=config["body"]["volume_m3"],
    script:
        "../scripts/mesh_ring.py"
