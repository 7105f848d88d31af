"""The workflow's runtime: the warm process, stale-lock recovery, config checks and the config
reference, the adapters' helpers. Snakemake's side of vleo; the library below never imports it."""
