# vleo study configuration: the paper's full grid, written out for readability. Every value here is the
# schema's default (workflow/schemas/config.schema.yaml, the one home of defaults and meanings; checked by
# tests/runtime/test_config_doc.py); config/README.md, generated from the schema, documents every key.

atmosphere:
  source: table            # table: the paper's Table 3 below; msis: NRLMSISE-00 via pymsis (block `msis`)
  table:
    altitude_km: 350.0
    temperature_K: 1056.6
    velocity_m_s: 7697.1
    number_density_m3:
      O: 2.64e+14
      N2: 4.18e+13
      He: 4.88e+12
      N: 4.44e+12
      O2: 1.09e+12
      H: 8.53e+10
      Ar: 8.63e+9
  msis:
    altitude_km: 350.0
    date: "2009-06-21T12:00"
    latitude_deg: 0.0
    longitude_deg: 0.0
    f107: 140.0            # moderate solar activity (ISO 14222)
    f107a: 140.0
    ap: 15.0

body:
  length_m: 0.5
  volume_m3: 4.0e-3
  mass_kg: 4.0
  wall_temperature_K: 300.0
  tail_angle_deg: 8.0
  reference_radius: constraint   # constraint: r = sqrt(V/(pi L)); paper: r = 0.05 m (A_ref = 7.9e-3 m^2)

grid:
  surfaces: [0.95, 0.80, 0.65]     # alpha_T = g for the optimised bodies and the reference
  shapes: [a, b, c]
  tails: [0, 25, 50, 75]
  rings: [1, 2, 3]
  ring_surfaces: [0.95, 0.80, 0.65, 0.20, 0.00]
  aoa_deg: [1, 2, 3, 4]
  aoa_surface: 0.95
  aoa_bodies: [reference, opt-a-t0, opt-a-t25, opt-c-t0, opt-c-t25]

optimise:
  n_sections: 40
  objectives: [paper, body, piclas] # paper: the paper's 2D D (the grid); body: 3D Sentman drag; piclas: 3D drag, exact DSMC wall
  gas_model: mixture               # mixture: B summed over the seven species; single: one gas of M = 0.0174

mesh:
  n_around: 192                    # facets around the axis (revolved bodies, rings, cylinders)
  n_along: 2                       # subdivisions per profile section along x

dsmc:
  seed: 20240601
  batches: 32
  # Each case runs until its C_d error bar reaches the target: a pilot run estimates the error, which falls
  # as 1/sqrt(N), and sets N within [min_particles, max_particles]. 0 = fixed budgets (`particles`).
  target_cd_rel_stderr: 0.0015
  pilot_particles: 400000
  min_particles: 400000
  max_particles: 20000000
  particles:                       # fixed budgets per case and group, used when target_cd_rel_stderr is 0
    reference: 1000000
    optimised: 1000000
    ring: 4000000
    aoa: 1000000
  variance_reduction: [wall, strata]  # unbiased; the specular rings reach the target with ~3-5x fewer particles
  field_particles: 1000000         # flow-field maps (separate runs)
  # cases that also get density/velocity maps, as body:alpha_T=g[:aoa] (the paper's Figs. 13-17)
  field: ["reference:0.95", "opt-a-t0-s0.95:0.95", "opt-a-t25-s0.95:0.95", "opt-a-t25-s0.95:0.95:4", "ring2:0.95", "ring2:0.00"]
  field_cells: [160, 64]

lifetime:
  altitude_km: 350.0
  uncertainty:                   # beyond the paper: lifetimes as distributions (docs/uncertainty.md)
    n_samples: 4096
    n_sobol: 1024

better_designs:                  # beyond the paper: designs of other objectives, flown beside the paper's
  objectives: [body, piclas]
  shapes: [a, c]
  tails: [0, 25]
  surfaces: [0.95, 0.80, 0.65]

# bring your own satellite (docs/user_bodies.md, config/examples/cubesat.yaml): {name: {mesh: sat.stl, ...}}
custom_bodies: {}
aero:                            # exact panel model (vleo aero): databases of every aligned body and surface
  aoa_deg: "-10:10:1"            # as `vleo aero --aoa`: start:stop:step, a value or a comma list
  sideslip_deg: "0"
stability:                       # beyond the paper: static attitude stability (docs/stability.md)
  cg: 0.0                        # offset from the volume centroid along +x, % L (or [x, y, z] in m)
  range_deg: 15.0
  step_deg: 1.0
  dsmc_bodies: [reference, opt-a-t25, opt-b-t25, opt-c-t25]
  dsmc_surface: 0.95
  dsmc_aoa_deg: [2, 5, 10]
  roll_total_deg: [0, 4, 8, 12, 15]
  roll_deg: [0, 22.5, 45]
appendages:                      # beyond the paper: solar-array wings, fins and booms (docs/appendages.md)
  configs:
    two-wing:                    # two solar-array wings at +-y on the reference cylinder, swept in cant
      base: reference
      wings: {span_m: 0.2, chord_m: 0.1, thickness_m: 0.002, count: 2, hinge_x_m: 0.4, azimuth_deg: 0.0}
      cant_deg: [0, 30, 60, 90]
    shuttlecock:                 # four rear fins, flare = 90 - cant
      base: reference
      fins: {count: 4, length_m: 0.1, width_m: 0.05, thickness_m: 0.002, azimuth_deg: 45.0}
      cant_deg: [45, 60, 75]
  fly: [two-wing, shuttlecock]
  surfaces: [0.95, 0.65, 0.20, 0.00]
  aoa_deg: [0, 4]
  particles: 1000000
  seeds: 0                       # per-part error bars from the full run's batches (no extra runs)
  variance_reduction: []         # appendage meshes: mixed gains, kept plain (docs/appendages.md, Variance reduction)
  # the bare base body's drag: the study's own dsmc case of the base
  margin_aoa_deg: 2.0
  field: ["two-wing:0:0.95", "two-wing:60:0.00"]
  species: {config: two-wing, cant_deg: 0, surface: 0.95, species: [O, N2, He, H]}
freeform:                        # beyond the paper: free-form convex 3D bodies (issue 14, docs/freeform.md)
  enabled: true
  surfaces: [0.95, 0.80, 0.65, 0.20, 0.00]
  tails: [0]                     # % of L at tail_angle_deg; 0: no imposed tail
  tail_angle_deg: 8.0
  symmetry: quad                 # axisymmetric | quad | mirror | none
  n_polar: 18
  n_azimuth: 12
  payload: null                  # or {box: [lx, ly, lz]} / {cylinder: [length, radius]}, m
  chi_max_deg: 0.0
  sideslip_max_deg: 0.0
  n_attitudes: 1
  starts: 3
  seed: 0
  resolutions: [[6, 8], [12, 8], [18, 12]]
  resolution_surfaces: [0.95, 0.20]
  resolution_symmetries: [axisymmetric, quad]
