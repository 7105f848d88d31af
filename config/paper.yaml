# The paper's study alone: config.yaml with every beyond-the-paper part switched off (issue 19's goal 1,
# docs/speed.md). Use as an overlay:  snakemake -j2 --configfile config/paper.yaml
# (the Snakefile loads config/config.yaml first; these keys replace its values).
lifetime: {model: paper}
better_designs: {objectives: []}
cll: {enabled: false}
appendages: {fly: [], field: []}
freeform: {enabled: false}
stability: {dsmc_bodies: []}
