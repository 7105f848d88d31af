$schema: "https://json-schema.org/draft/2020-12/schema"
description: vleo study configuration (config/config.yaml). Unknown keys are errors.
type: object
additionalProperties: false
$defs:
  unit_interval: {type: number, minimum: 0, maximum: 1}
  positive: {type: number, exclusiveMinimum: 0}
properties:
  atmosphere:
    type: object
    default: {}
    additionalProperties: false
    properties:
      source: {type: string, enum: [table, msis], default: table}
      table:
        type: object
        default: {}
        additionalProperties: false
        properties:
          altitude_km: {$ref: "#/$defs/positive", default: 350.0}
          temperature_K: {$ref: "#/$defs/positive", default: 1056.6}
          velocity_m_s: {$ref: "#/$defs/positive", default: 7697.1}
          number_density_m3:
            type: object
            default: {O: 2.64e+14, N2: 4.18e+13, He: 4.88e+12, N: 4.44e+12, O2: 1.09e+12, H: 8.53e+10, Ar: 8.63e+9}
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
          altitude_km: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 350.0}
          date: {type: string, default: "2009-06-21T12:00"}
          latitude_deg: {type: number, minimum: -90, maximum: 90, default: 0.0}
          longitude_deg: {type: number, minimum: -360, maximum: 360, default: 0.0}
          f107: {$ref: "#/$defs/positive", default: 140.0}
          f107a: {$ref: "#/$defs/positive", default: 140.0}
          ap: {type: number, minimum: 0, default: 15.0}
  body:
    type: object
    default: {}
    additionalProperties: false
    properties:
      length_m: {$ref: "#/$defs/positive", default: 0.5}
      volume_m3: {$ref: "#/$defs/positive", default: 4.0e-3}
      mass_kg: {$ref: "#/$defs/positive", default: 4.0}
      wall_temperature_K: {$ref: "#/$defs/positive", default: 300.0}
      tail_angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 45, default: 8.0}
      reference_radius: {type: string, enum: [constraint, paper], default: constraint}
  grid:
    type: object
    default: {}
    additionalProperties: false
    properties:
      surfaces: {type: array, items: {$ref: "#/$defs/unit_interval"}, default: [0.95, 0.80, 0.65]}
      shapes: {type: array, items: {type: string, enum: [a, b, c]}, default: [a, b, c]}
      tails: {type: array, items: {type: integer, enum: [0, 25, 50, 75]}, default: [0, 25, 50, 75]}
      rings: {type: array, items: {type: integer, enum: [1, 2, 3]}, default: [1, 2, 3]}
      ring_surfaces: {type: array, items: {$ref: "#/$defs/unit_interval"}, default: [0.95, 0.80, 0.65, 0.20, 0.00]}
      aoa_deg: {type: array, items: {type: number, minimum: 0, maximum: 90}, default: [1, 2, 3, 4]}
      aoa_surface: {$ref: "#/$defs/unit_interval", default: 0.95}
      aoa_bodies:
        type: array
        items: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75))$"}
        default: [reference, opt-a-t0, opt-a-t25, opt-c-t0, opt-c-t25]
  optimise:
    type: object
    default: {}
    additionalProperties: false
    properties:
      n_sections: {type: integer, minimum: 4, maximum: 400, default: 40}
      objective: {type: string, enum: [paper, body], default: paper}
      gas_model: {type: string, enum: [mixture, single], default: mixture}
  mesh:
    type: object
    default: {}
    additionalProperties: false
    properties:
      n_around: {type: integer, minimum: 16, maximum: 4096, default: 192}
      n_along: {type: integer, minimum: 1, maximum: 64, default: 2}
  dsmc:
    type: object
    default: {}
    additionalProperties: false
    properties:
      seed: {type: integer, minimum: 0, default: 20240601}
      batches: {type: integer, minimum: 2, maximum: 4096, default: 32}
      target_cd_rel_stderr: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.0015}
      pilot_particles: {type: integer, minimum: 1000, default: 100000}
      min_particles: {type: integer, minimum: 1000, default: 400000}
      max_particles: {type: integer, minimum: 1000, default: 20000000}
      particles:
        type: object
        default: {}
        additionalProperties: false
        properties:
          reference: {type: integer, minimum: 1000, default: 1000000}
          optimised: {type: integer, minimum: 1000, default: 1000000}
          ring: {type: integer, minimum: 1000, default: 4000000}
          aoa: {type: integer, minimum: 1000, default: 1000000}
      field_particles: {type: integer, minimum: 1000, default: 1000000}
      field:
        type: array
        items: {type: string, pattern: "^(reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\\.\\d\\d):[01]\\.\\d\\d(:\\d+(\\.\\d+)?)?$"}
        default: ["reference:0.95", "opt-a-t0-s0.95:0.95", "opt-a-t25-s0.95:0.95", "ring2:0.95", "ring2:0.00"]
      field_cells: {type: array, items: {type: integer, minimum: 4, maximum: 2048}, minItems: 2, maxItems: 2, default: [160, 64]}
  lifetime:
    type: object
    default: {}
    additionalProperties: false
    properties:
      altitude_km: {type: number, minimum: 100, maximum: 1000, default: 350.0}
  better_designs:
    type: object
    default: {}
    additionalProperties: false
    properties:
      shapes: {type: array, items: {type: string, enum: [a, b, c]}, default: [a, c]}
      tails: {type: array, items: {type: integer, enum: [0, 25, 50, 75]}, default: [0, 25]}
