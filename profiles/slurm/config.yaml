# SLURM profile (snakemake-executor-plugin-slurm):  snakemake --workflow-profile profiles/slurm
#
# Works out of the box on a cluster with or without accounting:
# - CPUs per job come from each rule's `threads:` (the plugin asks for --cpus-per-task = threads), memory
#   and wall time from its `resources:`; nothing here asks for more than a small node has.
# - Job status comes from `squeue`, which every SLURM answers; `sacct` needs an accounting database
#   (slurmdbd) and otherwise answers "accounting storage is disabled" forever. With accounting you may
#   switch to `slurm-status-command: sacct`. squeue forgets finished jobs after the cluster's MinJobAge
#   (default 300 s), far longer than a status poll.
# - Account and partition: the plugin guesses your default account from the accounting database; on a
#   cluster without one add `--slurm-no-account`. Uncomment and edit to choose them yourself:
#     default-resources: {slurm_account: "my_account", slurm_partition: "compute"}
# Light steps (tables, figures, lifetime) run on the submitting host (`localrules` in the Snakefile).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
keep-going: true
retries: 1
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
seconds-between-status-checks: 5
default-resources:
  mem_mb: 2000
  runtime: 20
set-resources:
  dsmc:
    mem_mb: 4000
    runtime: 60
  dsmc_field:
    mem_mb: 4000
    runtime: 60
  mesh_optimised:
    mem_mb: 4000
