$schema: "https://json-schema.org/draft/2020-12/schema"
# The one home of the study's defaults and of the meaning of every key: config/README.md is generated
# from this file (python -m vleo.runtime.config_doc) and tests/runtime/test_config_doc.py fails when the README,
# this schema or config/config.yaml (the paper's grid written out) disagree.
description: vleo study configuration (config/config.yaml). Unknown keys are errors.
type: object
additionalProperties: false
$defs:
  unit_interval: {type: number, minimum: 0, maximum: 1}
  positive: {type: number, exclusiveMinimum: 0}
  objective: {type: string, enum: [paper, body, piclas]}
properties:
  atmosphere:
    type: object
    default: {}
    additionalProperties: false
    properties:
      source:
        type: string
        enum: [table, msis]
        default: table
        description: "`table`: the paper's Table 3 (`atmosphere.table`); `msis`: NRLMSISE-00 via pymsis (`atmosphere.msis`)"
      table:
        type: object
        default: {}
        additionalProperties: false
        properties:
          altitude_km:
            $ref: "#/$defs/positive"
            default: 350.0
            description: altitude of the table (informative)
          temperature_K:
            $ref: "#/$defs/positive"
            default: 1056.6
            description: free-stream temperature T
          velocity_m_s:
            $ref: "#/$defs/positive"
            default: 7697.1
            description: relative velocity v_rel (inertial circular-orbit speed, no winds)
          number_density_m3:
            type: object
            default: {O: 2.64e+14, N2: 4.18e+13, He: 4.88e+12, N: 4.44e+12, O2: 1.09e+12, H: 8.53e+10, Ar: 8.63e+9}
            description: species number densities, 1/m³ (the paper's Table 3; drop a species to leave it out)
            additionalProperties: false
            minProperties: 1
            properties:
              O: {type: number, minimum: 0}
              N2: {type: number, minimum: 0}
              He: {type: number, minimum: 0}
              N: {type: number, minimum: 0}
              O2: {type: number, minimum: 0}
              H: {type: number, minimum: 0}
              Ar: {type: number, minimum: 0}
      msis:
        type: object
        default: {}
        additionalProperties: false
        properties:
          altitude_km:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 350.0
            description: MSIS altitude (0, 1000] km; v_rel is the circular speed there
          date:
            type: string
            default: "2009-06-21T12:00"
            description: UTC date and time (ISO 8601)
          latitude_deg:
            type: number
            minimum: -90
            maximum: 90
            default: 0.0
            description: geodetic latitude
          longitude_deg:
            type: number
            minimum: -360
            maximum: 360
            default: 0.0
            description: geodetic longitude
          f107:
            $ref: "#/$defs/positive"
            default: 140.0
            description: daily F10.7 (sfu); 140 is moderate activity (ISO 14222)
          f107a:
            $ref: "#/$defs/positive"
            default: 140.0
            description: 81-day mean F10.7 (sfu)
          ap:
            type: number
            minimum: 0
            default: 15.0
            description: daily Ap
  body:
    type: object
    default: {}
    additionalProperties: false
    properties:
      length_m:
        $ref: "#/$defs/positive"
        default: 0.5
        description: body length L (all bodies)
      volume_m3:
        $ref: "#/$defs/positive"
        default: 4.0e-3
        description: internal volume V (all bodies)
      mass_kg:
        $ref: "#/$defs/positive"
        default: 4.0
        description: mass m for β = m/(C_d A_ref)
      wall_temperature_K:
        $ref: "#/$defs/positive"
        default: 300.0
        description: wall temperature T_w (optimiser and DSMC)
      tail_angle_deg:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 45
        default: 8.0
        description: tail (refill) angle of the flattening rear section, degrees
      reference_radius:
        type: string
        enum: [constraint, paper]
        default: constraint
        description: "reference cylinder: `constraint` r = sqrt(V/(πL)) = 50.46 mm; `paper` r = 50 mm (the paper's A_ref = 7.9e-3 m², V = 3.93 dm³)"
  grid:
    type: object
    default: {}
    additionalProperties: false
    properties:
      surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.80, 0.65]
        description: α_T = g of the optimised bodies (each optimised for and flown at its surface) and of the reference
      shapes:
        type: array
        items: {type: string, enum: [a, b, c]}
        default: [a, b, c]
        description: (a) revolved, (b) square extrusion, (c) extrusion ∩ cylinder
      tails:
        type: array
        items: {type: integer, enum: [0, 25, 50, 75]}
        default: [0, 25, 50, 75]
        description: tail length in % of L
      rings:
        type: array
        items: {type: integer, enum: [1, 2, 3]}
        default: [1, 2, 3]
        description: ring bodies
      ring_surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.80, 0.65, 0.20, 0.00]
        description: α_T = g at which the rings are flown
      aoa_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 90}
        default: [1, 2, 3, 4]
        description: angles of attack χ, degrees (free stream rotated in the x-y plane)
      aoa_surface:
        $ref: "#/$defs/unit_interval"
        default: 0.95
        description: α_T = g of the angle-of-attack cases
      aoa_bodies:
        type: array
        items: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75))$"}
        default: [reference, opt-a-t0, opt-a-t25, opt-c-t0, opt-c-t25]
        description: bodies flown at angle of attack (optimised ones are the paper-objective designs for `aoa_surface`)
  optimise:
    type: object
    default: {}
    additionalProperties: false
    properties:
      n_sections:
        type: integer
        minimum: 4
        maximum: 400
        default: 40
        description: linear sections of the optimised part of the profile
      objectives:
        type: array
        items: {$ref: "#/$defs/objective"}
        contains: {const: paper}
        uniqueItems: true
        default: [paper, body, piclas]
        description: "objectives the workflow can optimise for, a wildcard of the optimise, mesh, DSMC and lifetime steps: `paper`, the paper's 2D drag function D (the study grid, plain ids `opt-a-t25-s0.95`); `body`, the Sentman drag of the 3D body (ids `opt-a-t25-s0.95-body`); `piclas`, the 3D body's drag under the DSMC's own wall kernel, the exact panel model of `vleo aero` (ids `opt-a-t25-s0.95-piclas`)"
      gas_model:
        type: string
        enum: [mixture, single]
        default: mixture
        description: "`mixture`: B summed over the species (ρ_i-weighted); `single`: one gas of the mean molar mass"
  mesh:
    type: object
    default: {}
    additionalProperties: false
    properties:
      n_around:
        type: integer
        minimum: 16
        maximum: 4096
        default: 192
        description: facets around the axis of revolved bodies, cylinders and rings
      n_along:
        type: integer
        minimum: 1
        maximum: 64
        default: 2
        description: mesh subdivisions per profile section along x
  dsmc:
    type: object
    default: {}
    additionalProperties: false
    properties:
      seed:
        type: integer
        minimum: 0
        default: 20240601
        description: base random seed (same seed → same numbers at any thread count)
      batches:
        type: integer
        minimum: 2
        maximum: 4096
        default: 32
        description: independent batches for the standard errors
      target_cd_rel_stderr:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.0015
        description: "each case runs until its C_d relative standard error reaches this: a pilot run estimates the error (∝ 1/√N) and sets N within [`min_particles`, `max_particles`]; 0 = fixed budgets (`dsmc.particles`)"
      pilot_particles:
        type: integer
        minimum: 1000
        default: 400000
        description: "particles of the pilot run; a case whose pilot already meets the target keeps the pilot as its result, so with `pilot_particles` = `min_particles` such a case costs one run, not two (docs/speed.md)"
      min_particles:
        type: integer
        minimum: 1000
        default: 400000
        description: lower bound on the chosen N
      max_particles:
        type: integer
        minimum: 1000
        default: 20000000
        description: upper bound on the chosen N
      particles:
        type: object
        default: {}
        additionalProperties: false
        properties:
          reference:
            type: integer
            minimum: 1000
            default: 1000000
            description: fixed budget of the reference cases (used when the target is 0)
          optimised:
            type: integer
            minimum: 1000
            default: 1000000
            description: fixed budget of the optimised cases, every objective (used when the target is 0)
          ring:
            type: integer
            minimum: 1000
            default: 4000000
            description: fixed budget of the ring cases (used when the target is 0)
          aoa:
            type: integer
            minimum: 1000
            default: 1000000
            description: fixed budget of the angle-of-attack cases (used when the target is 0)
      variance_reduction:
        type: array
        items: {type: string, enum: [wall, strata]}
        uniqueItems: true
        default: [wall, strata]
        description: "unbiased variance reduction of the DSMC cases (`run_dsmc(variance_reduction=...)`, docs/dsmc.md): `wall` tallies each Maxwell-wall hit with the kernel's expected re-emission (Rao-Blackwellised), `strata` runs a small pilot and gives the species x face-cell x speed-band strata Neyman-optimal particle counts; [] = the plain estimator (numbers bit-identical to the study before variance reduction); the CLL cases always use the plain estimator"
      field_particles:
        type: integer
        minimum: 1000
        default: 1000000
        description: particles of each flow-field run
      field:
        type: array
        items: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\\.\\d\\d(-[a-z]+)?|user-[a-z0-9]+(-[a-z0-9]+)*):[01]\\.\\d\\d(:\\d+(\\.\\d+)?)?$"}
        default: ["reference:0.95", "opt-a-t0-s0.95:0.95", "opt-a-t25-s0.95:0.95", "opt-a-t25-s0.95:0.95:4", "ring2:0.95", "ring2:0.00"]
        description: cases that also get density and velocity maps (PNG + VTK), as `body:surface[:aoa]` (the paper's Figs. 13-17; user bodies as `user-{name}`)
      field_cells:
        type: array
        items: {type: integer, minimum: 4, maximum: 2048}
        minItems: 2
        maxItems: 2
        default: [160, 64]
        description: flow-field grid cells along x and y
  lifetime:
    type: object
    default: {}
    additionalProperties: false
    properties:
      altitude_km:
        type: number
        minimum: 100
        maximum: 1000
        default: 350.0
        description: initial altitude for the lifetime (Vallado piecewise-exponential table, 100–1000 km)
      model:
        type: string
        enum: [paper, decay]
        default: decay
        description: "`paper`: the paper's Eq. (4) only (all_cases.csv and the reproduction tables always use it); `decay`: also the lifetime through a decaying orbit in NRLMSISE-00 under the solar scenarios of `lifetime.decay` (results/tables/decay_lifetimes.{csv,md}, decay_ranking.md, figures/decay_altitude.png)"
      decay:
        type: object
        default: {}
        additionalProperties: false
        description: the orbit-decay study (docs/orbit.md), used when `lifetime.model` is `decay`
        properties:
          scenarios:
            type: array
            items: {type: string, enum: [low, moderate, high, cycle]}
            minItems: 1
            uniqueItems: true
            default: [low, moderate, high, cycle]
            description: "solar and geomagnetic activity: constant ISO 14222 levels `low`, `moderate`, `high`, or `cycle` (the fitted solar-cycle model, valid 1957–2041)"
          start_kms:
            type: array
            items: {type: number, exclusiveMinimum: 60, maximum: 1000}
            minItems: 1
            default: [350.0]
            description: start altitudes of the circular orbit, km (each above `reentry_km`)
          start_date:
            type: string
            pattern: "^\\d{4}-\\d{2}-\\d{2}(T\\d{2}:\\d{2}(:\\d{2})?)?$"
            default: "2025-01-01"
            description: UTC start epoch (ISO); sets the season, and the phase of the solar cycle for `cycle`
          reentry_km:
            type: number
            minimum: 60
            maximum: 999
            default: 120.0
            description: altitude counted as re-entry, km
          inclination_deg:
            type: number
            minimum: 0
            maximum: 180
            default: 0.0
            description: orbit inclination for the orbit average of NRLMSISE-00 (0 = equatorial, local-time average only)
          panel:
            type: string
            enum: [aero, sentman]
            default: aero
            description: "drag model along the way: `aero`, the exact panel model of the DSMC's wall (vleo.aero), or `sentman` (the earlier stand-in); either is scaled to the body's DSMC C_D A at the study free stream"
      uncertainty:
        type: object
        default: {}
        additionalProperties: false
        description: "beyond the paper (issue 40, docs/uncertainty.md): every decay lifetime as a distribution over uncertain inputs, quasi-Monte Carlo through the DSMC-scaled panel model and a frozen-atmosphere decay anchored to the decay study (results/tables/lifetime_uncertainty.{csv,md}, sensitivity.{csv,md}, figures/lifetime_distributions.png, sobol_indices.png); used when `lifetime.model` is `decay`"
        properties:
          enabled:
            type: boolean
            default: true
            description: "false: no uncertainty step"
          n_samples:
            type: integer
            enum: [64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384]
            default: 4096
            description: "scrambled Sobol' points per body for the percentiles (a power of 2); the P5/P95 order-statistic interval narrows as 1/sqrt(n)"
          n_sobol:
            type: integer
            enum: [32, 64, 128, 256, 512, 1024, 2048, 4096]
            default: 1024
            description: "Saltelli base sample N per body for the Sobol indices (N × (inputs + 2) evaluations, a power of 2)"
          n_bootstrap:
            type: integer
            minimum: 10
            maximum: 10000
            default: 200
            description: bootstrap resamples for the Sobol indices' confidence intervals
          confidence:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.95
            description: confidence level of the percentile intervals and the Sobol intervals
          seed:
            type: integer
            minimum: 0
            default: 0
            description: seed of the Sobol' scrambling and the bootstrap
          n_f107:
            type: integer
            minimum: 1
            maximum: 65
            default: 9
            description: "F10.7 levels at which the atmosphere profile is tabulated (ln G cubic in between: ≤ 0.22 % at 9 levels over 65–250 sfu)"
          inputs:
            type: object
            default: {}
            additionalProperties: false
            description: "the uncertain inputs (a zero spread holds one at its nominal value); defaults and their sources in docs/uncertainty.md"
            properties:
              alpha_t:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  half_width: {type: number, minimum: 0, maximum: 1, default: 0.05, description: "α_T uniform within ± this of the design's surface, cut to [0, 1]"}
              g:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  half_width: {type: number, minimum: 0, maximum: 1, default: 0.05, description: "g uniform within ± this of the design's surface, cut to [0, 1]"}
              f107:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  low: {type: number, minimum: 60, maximum: 400, default: 65.0, description: "F10.7 = F10.7a uniform from this (sfu; Ap follows F10.7 through the ISO 14222 levels)"}
                  high: {type: number, minimum: 60, maximum: 400, default: 250.0, description: F10.7 upper end (sfu)}
              density_scale:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  sigma_ln: {type: number, minimum: 0, maximum: 1, default: 0.15, description: "atmosphere density scale factor lognormal with median 1 and this σ of its logarithm (NRLMSISE-00's ~15 % 1-σ at 200–400 km)"}
              mass:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  rel_sigma: {type: number, minimum: 0, maximum: 0.19, default: 0.02, description: mass normal with this relative 1-σ}
              start_km:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  half_width_km: {type: number, minimum: 0, maximum: 50, default: 5.0, description: "start altitude uniform within ± this (km) of the decay's first start altitude"}
              attitude_deg:
                type: object
                default: {}
                additionalProperties: false
                properties:
                  sigma_deg: {type: number, minimum: 0, maximum: 10, default: 2.0, description: "pointing error θ (pitch) half-normal with this σ (deg), cut at 15°, a typical small-satellite pointing budget; its drag factor C_D A(θ)/C_D A(0) is the panel model's (0: the aligned body)"}
  cll:
    type: object
    default: {}
    additionalProperties: false
    description: "beyond the paper: the Cercignani–Lampis–Lord wall (docs/cll.md). For each Maxwell surface α_T = g = s listed, the CLL wall that gives the reference body the same DSMC drag is solved (α_n at the given σ_t, exact CLL panel model on the reference mesh), the reference and the paper-objective designs of that surface are flown with it, and `results/tables/cll_ranking.{csv,md}` compares their Δt_L and ranking under both walls"
    properties:
      enabled:
        type: boolean
        default: true
        description: "false: no CLL section (no `cll_equivalent`, `dsmc_cll` or `cll_ranking` jobs), e.g. to run the paper's study alone (docs/speed.md)"
      surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.80, 0.65]
        description: Maxwell surfaces α_T = g mapped to CLL walls (multiples of 0.01; the reference's Maxwell DSMC at each is the drag target)
      sigma_t:
        $ref: "#/$defs/unit_interval"
        default: 1.0
        description: "tangential momentum accommodation σ_t of the mapped CLL walls (α_n is solved for). Not the diagonal α_n = σ_t: on the reference cylinder its drag is not monotone, so some surfaces have two equivalents or none (docs/cll.md)"
      shapes:
        type: array
        items: {type: string, enum: [a, b, c]}
        default: [a, b, c]
        description: shapes of the paper-objective designs flown with the CLL wall
      tails:
        type: array
        items: {type: integer, enum: [0, 25, 50, 75]}
        default: [0, 25, 50, 75]
        description: tails of those designs
  better_designs:
    type: object
    default: {}
    additionalProperties: false
    properties:
      objectives:
        type: array
        items: {$ref: "#/$defs/objective"}
        default: [body, piclas]
        description: "beyond the paper: objectives (besides `paper`, each listed in `optimise.objectives`) whose designs are flown like the grid's and compared with the paper-objective designs in `results/tables/better_designs.md`"
      shapes:
        type: array
        items: {type: string, enum: [a, b, c]}
        default: [a, c]
        description: shapes of those designs
      tails:
        type: array
        items: {type: integer, enum: [0, 25, 50, 75]}
        default: [0, 25]
        description: tails of those designs
      surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.80, 0.65]
        description: α_T = g each of those designs is optimised for and flown at
  custom_bodies:
    type: object
    default: {}
    description: "bring your own satellite: `{name: {mesh: path/to/sat.stl, ...}}`, each flown like the study's bodies as body id `user-{name}` (name: lower-case letters, digits, single `-`). Per body: `mesh` (STL, OBJ or PLY, relative to the working directory; an input of the DAG), `units` (`auto` (default: mm if larger than 50, else m), `m`, `mm`, `cm`, `in`), `axis` (the file's axis pointing from nose to tail, i.e. along the free stream: `+x` (default), `-x`, `±y`, `±z`), `rotate_deg` ([rx, ry, rz] about the file's x, y, z axes, applied first; default [0, 0, 0]), `mass_kg` (> 0; default `body.mass_kg`), `cg` (`centroid` (default) or [x, y, z] in the file's frame and units: the moment reference point), `a_ref_m2` and `l_ref_m` (`auto` (default: projected area on y-z, length along x) or a value), `label` (tables and figures; default the name), `surfaces` (default `grid.surfaces`), `aoa_deg` (at `grid.aoa_surface`; default `grid.aoa_deg`), `repair` (fix inconsistent or inward winding when unambiguous; default true). Bad meshes stop Snakemake with exit 2 before any job runs (docs/user_bodies.md)"
    propertyNames: {pattern: "^[a-z0-9]+(-[a-z0-9]+)*$", maxLength: 40}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [mesh]
      properties:
        mesh: {type: string, minLength: 1}
        units: {type: string, enum: [auto, m, mm, cm, in], default: auto}
        axis: {type: string, enum: ["+x", "-x", "+y", "-y", "+z", "-z"], default: "+x"}
        rotate_deg: {type: array, items: {type: number, minimum: -360, maximum: 360}, minItems: 3, maxItems: 3, default: [0, 0, 0]}
        mass_kg: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        cg:
          oneOf:
            - {const: centroid}
            - {type: array, items: {type: number}, minItems: 3, maxItems: 3}
          default: centroid
        a_ref_m2:
          oneOf: [{const: auto}, {$ref: "#/$defs/positive"}]
          default: auto
        l_ref_m:
          oneOf: [{const: auto}, {$ref: "#/$defs/positive"}]
          default: auto
        label: {type: string, minLength: 1, maxLength: 80}
        surfaces: {type: array, items: {$ref: "#/$defs/unit_interval"}}
        aoa_deg: {type: array, items: {type: number, minimum: 0, maximum: 90}}
        repair: {type: boolean, default: true}
  aero:
    type: object
    default: {}
    additionalProperties: false
    properties:
      aoa_deg:
        type: string
        pattern: "^ *-?[0-9.]+( *[:,] *-?[0-9.]+)* *$"
        default: "-10:10:1"
        description: "angles of attack of the panel-model databases `results/aero/{body}_at{α_T}_g{g}.csv` (one per body and surface of the aligned cases), degrees, as `vleo aero --aoa`: `start:stop:step`, a value or a comma list"
      sideslip_deg:
        type: string
        pattern: "^ *-?[0-9.]+( *[:,] *-?[0-9.]+)* *$"
        default: "0"
        description: "sideslip angles of those databases, degrees, as `vleo aero --sideslip`"
  stability:
    type: object
    default: {}
    additionalProperties: false
    properties:
      cg:
        oneOf:
          - {type: number, minimum: -100, maximum: 100}
          - type: array
            items: {type: number, minimum: -1.0e+7, maximum: 1.0e+7}
            minItems: 3
            maxItems: 3
        default: 0.0
        description: "centre of mass of every body: a number is an offset along +x (towards the tail) from the volume centroid of a uniform body, in % of L (0: the centroid); `[x, y, z]` a point in m (a CG outside a body is a warning, not an error)"
      range_deg:
        type: number
        exclusiveMinimum: 0
        maximum: 60
        default: 15.0
        description: "C_m(χ) and C_n(β) of the panel model over −range … +range, degrees"
      step_deg:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 1.0
        description: step of those curves, degrees
      dsmc_bodies:
        type: array
        items: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75))$"}
        default: [reference, opt-a-t25, opt-b-t25, opt-c-t25]
        description: "bodies whose C_m_alpha gets a DSMC error bar (optimised ones: the paper-objective designs for `stability.dsmc_surface`): cases `results/dsmc/{body}/at{s}_g{s}_aoa{χ}.json` of the `dsmc` rule; the study's angle-of-attack cases (`grid.aoa_*`) join these fits at no extra cost"
      dsmc_surface:
        $ref: "#/$defs/unit_interval"
        default: 0.95
        description: α_T = g of the DSMC moment checks
      dsmc_aoa_deg:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 60}
        default: [2, 5, 10]
        description: angles of attack of the DSMC moment checks (a weighted fit M_z = k₁χ + k₃χ³ gives C_m_alpha ± stderr)
      roll_total_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 60}
        minItems: 1
        default: [0, 4, 8, 12, 15]
        description: total angles θ between the free stream and the body axis of the roll-orientation sweep (shapes b, c)
      roll_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 90}
        minItems: 1
        default: [0, 22.5, 45]
        description: "roll orientations φ of that sweep (0: in the x-y plane, pure χ; 45: the diagonal; 90: pure sideslip); changes are against the smallest"
  appendages:
    type: object
    default: {}
    additionalProperties: false
    properties:
      configs:
        type: object
        default:
          two-wing:
            base: reference
            wings: {span_m: 0.2, chord_m: 0.1, thickness_m: 0.002, count: 2, hinge_x_m: 0.4, azimuth_deg: 0.0}
            cant_deg: [0, 30, 60, 90]
          shuttlecock:
            base: reference
            fins: {count: 4, length_m: 0.1, width_m: 0.05, thickness_m: 0.002, azimuth_deg: 45.0}
            cant_deg: [45, 60, 75]
        description: "named appendage configurations `{name: {base, wings, fins, booms, cant_deg}}`; `base`: `reference` or a body id of the study (e.g. `opt-a-t25-s0.95`, its mesh is built by the study's rules); `wings`: vleo.geometry.appendages.WingSpec keywords except `cant_deg` (span_m, chord_m, thickness_m, count, hinge_x_m, feather_deg, azimuth_deg, hinge_radius_m, embed_m); `fins`: FinSpec keywords except `flare_deg`; `booms`: list of BoomSpec keywords; `cant_deg`: the sweep, applied to every wing and fin (fins: flare = 90° − cant). Meshes `results/meshes/app-{name}-c{cant}.stl/.json/.png` (part labels per triangle under `face_part` in the JSON)"
        propertyNames: {pattern: "^[a-z][a-z0-9]*(-[a-z0-9]+)*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [base, cant_deg]
          properties:
            base: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\\.\\d\\d(-[a-z]+)?)$"}
            wings:
              type: object
              additionalProperties: false
              required: [span_m, chord_m]
              properties:
                span_m: {$ref: "#/$defs/positive"}
                chord_m: {$ref: "#/$defs/positive"}
                thickness_m: {$ref: "#/$defs/positive"}
                count: {type: integer, minimum: 1, maximum: 4}
                hinge_x_m: {type: number}
                feather_deg: {type: number, minimum: -90, maximum: 90}
                azimuth_deg: {type: number, minimum: -360, maximum: 360}
                hinge_radius_m: {$ref: "#/$defs/positive"}
                embed_m: {$ref: "#/$defs/positive"}
            fins:
              type: object
              additionalProperties: false
              required: [count, length_m, width_m]
              properties:
                count: {type: integer, minimum: 1, maximum: 12}
                length_m: {$ref: "#/$defs/positive"}
                width_m: {$ref: "#/$defs/positive"}
                thickness_m: {$ref: "#/$defs/positive"}
                azimuth_deg: {type: number, minimum: -360, maximum: 360}
            booms:
              type: array
              items:
                type: object
                additionalProperties: false
                required: [length_m, diameter_m]
                properties:
                  length_m: {$ref: "#/$defs/positive"}
                  diameter_m: {$ref: "#/$defs/positive"}
                  direction: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
                  origin_m: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
                  sections: {type: integer, minimum: 8, maximum: 512}
                  name: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
            cant_deg:
              type: array
              minItems: 1
              uniqueItems: true
              items: {type: integer, minimum: -90, maximum: 90}
      fly:
        type: array
        items: {type: string}
        uniqueItems: true
        default: [two-wing, shuttlecock]
        description: names of `appendages.configs` the workflow flies (a list, so a merged config file such as config/test.yaml can select a subset)
      surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.65, 0.20, 0.00]
        description: α_T = g of the appendage cases (every configuration, cant and attitude)
      aoa_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 90}
        minItems: 1
        default: [0, 4]
        description: angles of attack χ of the appendage cases, degrees
      particles:
        type: integer
        minimum: 1000
        default: 1000000
        description: "particles of each appendage case's paired runs (all reflections / first hit only, same particles; drag, multiple-reflection share, per-part drag and their error bars from the batches); with `appendages.seeds` >= 2 the per-part drag uses as many again, split over that many independent runs. The bare base body's drag comes from the study's `dsmc` case of the base (dsmc.target_cd_rel_stderr)"
      seeds:
        type: integer
        minimum: 0
        maximum: 64
        default: 0
        description: "0 (default): per-part drag error bars from the full run's own independent batch groups (`run_dsmc(face_groups=...)`, 16 at 32 batches; no extra run). >= 2: the former scheme, that many extra independent runs of `particles / seeds` each (same expectation, ~1.5 CPU s more per case at 1e6); 1 is refused"
      variance_reduction:
        type: array
        items: {type: string, enum: [wall, strata]}
        uniqueItems: true
        default: []
        description: "unbiased variance reduction of the DSMC runs of an appendage case on its appendage mesh (all reflections, first hits only, per-part seeds if any; `run_dsmc(variance_reduction=...)`, docs/dsmc.md and docs/appendages.md): `wall` = the Rao-Blackwellised Maxwell-wall tally, `strata` = pilot + Neyman-allocated strata (the first-hit run reuses the full run's strata, so the pair stays paired); [] = the plain estimator. Default [] because on these non-convex meshes the gain is mixed (measured: [wall, strata] needs 2.4x fewer particles for the sweep's largest C_d error bar, but raises the C_d error bar of two-wing at cant 0 up to 2x in variance, the multiple-reflection share's up to 2.8x and, from 4 seeds, the fins' per-part drag 2-5x; `wall` alone 1.0-1.3x)"
      margin_aoa_deg:
        type: number
        exclusiveMinimum: 0
        maximum: 30
        default: 2.0
        description: angle of attack at which the panel model's centre of pressure gives the static margin (x_cp − x_cg)/L, CG at the volume centroid
      field:
        type: array
        items: {type: string, pattern: "^[a-z][a-z0-9]*(-[a-z0-9]+)*:-?\\d+:[01]\\.\\d\\d$"}
        default: ["two-wing:0:0.95", "two-wing:60:0.00"]
        description: "density and velocity maps (PNG + VTK) of appendage configurations, as `name:cant:surface` (aoa 0; mid-plane z = const, so wings at azimuth 0 lie in it); `results/fields/app-{name}-c{cant}/at{s}_g{s}_aoa0_density.png`"
      species:
        type: object
        default: {config: two-wing, cant_deg: 0, surface: 0.95, species: [O, N2, He, H]}
        additionalProperties: false
        required: [config, cant_deg, surface, species]
        properties:
          config: {type: string}
          cant_deg: {type: integer, minimum: -90, maximum: 90}
          surface: {$ref: "#/$defs/unit_interval"}
          species: {type: array, items: {type: string, enum: [O, N2, He, N, O2, H, Ar]}, minItems: 1}
        description: "the panel-vs-DSMC comparison per species (free stream of that species alone, `Atmosphere.subset`) on one configuration: `results/tables/appendages_species.{csv,md}`"
  freeform:
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled:
        type: boolean
        default: true
        description: "beyond the paper (issue 14, docs/freeform.md): optimise free-form convex 3D bodies (`vleo.design.freeform`, exact panel-model drag under the DSMC's own wall) and fly them through the same `dsmc` and `lifetime` rules as every other body (ids `freeform-t{tail}-s{surface}`); table `results/tables/freeform_designs.{csv,md}`"
      surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.80, 0.65, 0.20, 0.00]
        description: α_T = g each free-form body is optimised for and flown at (aligned), compared there with the best paper-, body- and piclas-objective designs and the best ring
      tails:
        type: array
        items: {type: integer, enum: [0, 25, 50, 75]}
        default: [0]
        description: "tail constraint of the free-form bodies in % of L (the paper's tail at `tail_angle_deg`); 0: no tail constraint, the optimiser is free to taper the body"
      tail_angle_deg:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 45
        default: 8.0
        description: half-angle of an imposed tail, degrees (the paper's 8°)
      symmetry:
        type: string
        enum: [axisymmetric, quad, mirror, none]
        default: quad
        description: "symmetry of the support-function polytope: `axisymmetric` (revolved, like shape (a)), `quad` (mirror in x-y and x-z planes: contains (a), (b), (c) and the reference cylinder), `mirror` (x-y plane only), `none`"
      n_polar:
        type: integer
        minimum: 2
        maximum: 64
        default: 18
        description: "polar intervals per hemisphere: face-normal rings at 90° i / n_polar from the nose axis (resolution along x; with a tail, one tail ring replaces the leeward rings)"
      n_azimuth:
        type: integer
        minimum: 4
        maximum: 128
        default: 12
        description: "face normals per ring around the flow axis (`quad`: a multiple of 4, `mirror`: even)"
      payload:
        description: "optional payload envelope that must fit inside every free-form body, centred on the flow axis: `null` (none), `{box: [lx, ly, lz]}` or `{cylinder: [length, radius]}`, metres (lx, length along the flow); an envelope that cannot fit in a convex body of `body.length_m` and `body.volume_m3` stops Snakemake before any job"
        default: null
        oneOf:
          - type: "null"
          - type: object
            additionalProperties: false
            required: [box]
            properties:
              box: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 3, maxItems: 3}
          - type: object
            additionalProperties: false
            required: [cylinder]
            properties:
              cylinder: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2}
      chi_max_deg:
        type: number
        minimum: 0
        maximum: 30
        default: 0.0
        description: "robust design: the objective is the mean drag over angles of attack χ ∈ [0, chi_max_deg] (0: aligned flight only)"
      sideslip_max_deg:
        type: number
        minimum: 0
        maximum: 30
        default: 0.0
        description: robust design, sideslip β ∈ [0, sideslip_max_deg] in the same mean
      n_attitudes:
        type: integer
        minimum: 1
        maximum: 64
        default: 1
        description: attitudes of that mean per angle range (1 with both ranges 0)
      starts:
        type: integer
        minimum: 1
        maximum: 64
        default: 3
        description: "multi-start of each optimisation (the library's start points: the constraint cylinder, a box, then seeded random convex bodies); the best feasible optimum is kept"
      seed:
        type: integer
        minimum: 0
        maximum: 4294967295
        default: 0
        description: seed of the random starts
      resolutions:
        type: array
        items:
          type: array
          items: {type: integer, minimum: 2, maximum: 128}
          minItems: 2
          maxItems: 2
        default: [[6, 8], [12, 8], [18, 12]]
        description: "resolution study, `[n_polar, n_azimuth]` per level: the optimum at each level, symmetry of `resolution_symmetries` and surface of `resolution_surfaces` (panel model only, no DSMC), `results/tables/freeform_resolution.{csv,md}`"
      resolution_surfaces:
        type: array
        items: {$ref: "#/$defs/unit_interval"}
        default: [0.95, 0.20]
        description: surfaces of the resolution and multi-start study (empty for none)
      resolution_symmetries:
        type: array
        items: {type: string, enum: [axisymmetric, quad, mirror, none]}
        minItems: 1
        uniqueItems: true
        default: [axisymmetric, quad]
        description: "symmetries of the resolution study: each level is optimised once per symmetry, and the best non-axisymmetric drag against the axisymmetric one (`vleo.design.freeform_study.revolved_verdict`) answers \"is a revolved body optimal?\" per surface and level"
