# The appendage sweep of docs/appendages.md ("Results of the workflow"): config/config.yaml's two
# configurations at three surfaces, aligned flight, 2e5 particles per paired run. Only the appendage targets:
#   snakemake -j2 --configfile config/appendages-demo.yaml -- results/tables/appendages.csv \
#     results/tables/appendages_species.csv results/figures/appendages_drag_vs_cant.png \
#     results/fields/app-two-wing-c0/at0.95_g0.95_aoa0_density.png
appendages:
  surfaces: [0.95, 0.20, 0.00]
  aoa_deg: [0]
  particles: 200000
  seeds: 4                       # the per-part scheme of the documented run (0: from the batches)
  field: ["two-wing:0:0.95"]
dsmc:
  field_particles: 400000
  field_cells: [80, 40]
