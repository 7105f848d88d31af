# Local workflow profile, picked up automatically (snakemake looks for profiles/default beside the Snakefile).
cores: 2
rerun-incomplete: true
keep-going: true
printshellcmds: false
show-failed-logs: true
latency-wait: 5
scheduler: greedy
