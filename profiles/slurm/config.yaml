# SLURM profile (snakemake-executor-plugin-slurm). Use:  snakemake --workflow-profile profiles/slurm
# Edit the account and partition for your cluster; per-rule resources below.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
keep-going: true
retries: 1
default-resources:
  slurm_account: "my_account"
  slurm_partition: "compute"
  mem_mb: 2000
  runtime: 20
  cpus_per_task: 1
set-threads:
  dsmc: 16
  dsmc_field: 16
set-resources:
  dsmc:
    mem_mb: 4000
    runtime: 60
    cpus_per_task: 16
  dsmc_field:
    mem_mb: 8000
    runtime: 60
    cpus_per_task: 16
  optimise_profile:
    runtime: 10
  mesh_optimised:
    mem_mb: 4000
