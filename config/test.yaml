# Reduced grid for CI and the end-to-end test (tests/workflow/test_workflow_e2e.py): every step and every table of
# the study, at low particle counts and mesh resolution. Merged over config/config.yaml:
#   snakemake -j2 --configfile config/test.yaml
grid:
  surfaces: [0.95, 0.65]
  shapes: [a, c]
  tails: [0, 25]
  rings: [2]
  ring_surfaces: [0.95, 0.00]
  aoa_deg: [4]
  aoa_surface: 0.95
  aoa_bodies: [reference, opt-a-t25]

lifetime:
  uncertainty:                   # small samples: the percentile intervals and Sobol intervals are wide
    n_samples: 256
    n_sobol: 64
    n_bootstrap: 50

optimise:
  n_sections: 20

mesh:
  n_around: 48
  n_along: 1

dsmc:
  batches: 8
  target_cd_rel_stderr: 0.01
  pilot_particles: 10000
  min_particles: 20000
  max_particles: 100000
  particles:
    reference: 40000
    optimised: 40000
    ring: 40000
    aoa: 40000
  field_particles: 40000
  field: ["reference:0.95"]
  field_cells: [40, 16]

better_designs:                  # one design per other objective: opt-a-t25-s0.95-body, opt-a-t25-s0.95-piclas
  shapes: [a]
  tails: [25]
  surfaces: [0.95]

cll:                             # one surface, the reference and two designs (opt-a-t25-s0.95, opt-c-t25-s0.95)
  surfaces: [0.95]
  shapes: [a, c]
  tails: [25]
stability:                       # DSMC moment checks: the reference and one design per shape
  dsmc_bodies: [reference, opt-a-t25, opt-c-t25]
appendages:                      # one configuration, two cants, two surfaces, aligned flight
  configs:
    two-wing:
      base: reference
      wings: {span_m: 0.2, chord_m: 0.1, thickness_m: 0.002, count: 2, hinge_x_m: 0.4, azimuth_deg: 0.0}
      cant_deg: [0, 60]
  fly: [two-wing]
  surfaces: [0.95, 0.00]
  aoa_deg: [0]
  particles: 40000
  seeds: 0
  field: ["two-wing:0:0.95"]
  species: {config: two-wing, cant_deg: 0, surface: 0.95, species: [O, He, H]}
freeform:                        # one design per kind of surface, coarse polytope, one start, a payload box
  surfaces: [0.95, 0.00]
  n_polar: 4
  n_azimuth: 8
  starts: 1
  resolutions: [[3, 8], [4, 8]]
  resolution_surfaces: [0.95]
  resolution_symmetries: [axisymmetric, quad]
  payload: {box: [0.3, 0.06, 0.06]}  # must fit inside each body (tests/workflow/test_workflow_freeform.py)
