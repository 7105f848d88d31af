rule lifetime:
    """Ballistic coefficient (Eq. 3) and orbital lifetime (Eq. 4) of one DSMC case, as a file of its own, on
    request (`snakemake results/lifetime/ring2/at0.95_g0.95_aoa0.json`). The study's tables build every case's
    record in their own process (vleo.study.case_rows.case_records, the same numbers): one job per case cost
    ~0.6 s of process start and scheduling for 0.01 s of work (docs/speed.md)."""
    input:
        dsmc=rules.dsmc.output.json,
        meta=f"{RESULTS}/meshes/{{body}}.json",
    output:
        json=f"{RESULTS}/lifetime/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.json",
    log:
        f"{RESULTS}/logs/lifetime/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/lifetime/{{body}}/at{{alpha}}_g{{g}}_aoa{{aoa}}.tsv"
    threads: 1
    params:
        mass_kg=_mass_kg,
        label=_label,
        altitude_km=config["lifetime"]["altitude_km"],
    script:
        "../scripts/lifetime.py"
