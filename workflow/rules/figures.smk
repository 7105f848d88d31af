rule figure_profiles:
    """Optimised profiles of every shape and tail at one surface (paper Figs. 8, 18-21)."""
    input:
        profiles=lambda w: [f"{RESULTS}/profiles/{shape}-t{tail}-s{w.design}.csv" for shape, tail in _grid_profiles(w)],
        reference=f"{RESULTS}/meshes/reference.json",
    output:
        png=report(
            f"{RESULTS}/figures/profiles_s{{design}}.png",
            caption="../report/figure_profiles.rst",
            category="Figures",
            labels={"figure": "profiles", "alpha_T = g": "{design}"},
        ),
    log:
        f"{RESULTS}/logs/figures/profiles_s{{design}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figures/profiles_s{{design}}.tsv"
    threads: 1
    params:
        profiles=_grid_profiles,
        length_m=config["body"]["length_m"],
    script:
        "../scripts/figure_profiles.py"


rule figure_shapes:
    """The three 3D shapes of each surface and tail side by side (paper Figs. 9, 10), all in one job (one process
    each cost more than drawing; nothing reads the figures, so drawing them together reruns nothing else)."""
    input:
        meshes=[f"{RESULTS}/meshes/opt-{s}-t{t}-s{d}.stl" for t, d in SHAPE_FIGURES for s in config["grid"]["shapes"]],
    output:
        png=shape_figure_pngs(),
    log:
        f"{RESULTS}/logs/figures/shapes.log",
    benchmark:
        f"{RESULTS}/benchmarks/figures/shapes.tsv"
    threads: 1
    params:
        figures=SHAPE_FIGURES,
        shapes=config["grid"]["shapes"],
    script:
        "../scripts/figure_shapes.py"


rule figure_fd_over_x:
    """F_d/A along the body: reference vs shape (a) with every tail (paper Fig. 16)."""
    input:
        reference=f"{RESULTS}/dsmc/reference/at{{design}}_g{{design}}_aoa0_fdx.csv",
        bodies=lambda w: [
            f"{RESULTS}/dsmc/opt-a-t{tail}-s{w.design}/at{w.design}_g{w.design}_aoa0_fdx.csv"
            for tail in config["grid"]["tails"]
        ],
    output:
        png=report(
            f"{RESULTS}/figures/fd_over_x_s{{design}}.png",
            caption="../report/figure_fd_over_x.rst",
            category="Figures",
            labels={"figure": "F_d/A over x", "alpha_T = g": "{design}"},
        ),
    log:
        f"{RESULTS}/logs/figures/fd_over_x_s{{design}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figures/fd_over_x_s{{design}}.tsv"
    threads: 1
    params:
        tails=config["grid"]["tails"],
    script:
        "../scripts/figure_fd_over_x.py"


rule figure_study:
    """Drag and lift over the angle of attack; lifetime change of every case."""
    input:
        aoa=rules.aggregate_tables.output.aoa_csv,
        all_cases=rules.aggregate_tables.output.all_cases,
    output:
        aoa=report(
            f"{RESULTS}/figures/angle_of_attack.png",
            caption="../report/figure_aoa.rst",
            category="Figures",
            labels={"figure": "angle of attack"},
        ),
        lifetime=report(
            f"{RESULTS}/figures/lifetime_change.png",
            caption="../report/figure_lifetime.rst",
            category="Figures",
            labels={"figure": "lifetime change"},
        ),
    log:
        f"{RESULTS}/logs/figures/study.log",
    benchmark:
        f"{RESULTS}/benchmarks/figures/study.tsv"
    threads: 1
    params:
        aoa_surface=config["grid"]["aoa_surface"],
    script:
        "../scripts/figure_study.py"
