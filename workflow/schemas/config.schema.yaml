$schema: "https://json-schema.org/draft/2020-12/schema"
description: rollnoise study configuration (SI units unless a key names another)
type: object
additionalProperties: false
required: [study, frequency, material, mesh, harmonics, modes, damping]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonneg: {type: number, minimum: 0}
  loss_factor: {type: number, minimum: 0, description: "loss factor (1)"}
properties:
  results_dir: {type: string, default: results, description: folder of generated results}
  wheels_dir: {type: string, default: config/wheels, description: folder of wheel profile files}
  study:
    type: object
    additionalProperties: false
    required: [wheels, models, speeds_kmh]
    properties:
      name: {type: string, description: study label used in archive names}
      wheels:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
        description: wheel profile names (files {wheels_dir}/{name}.yaml)
      models:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          enum: [nonrotating, moving_load, eulerian, eulerian_stress_stiffening,
                 moving_load_rotating_frame]
        description: wheel models for the rolling-noise stages
      speeds_kmh:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        description: train speeds (km/h) for mobility, response and SWL
      campbell_speeds_kmh:
        type: array
        uniqueItems: true
        items: {type: number, minimum: 0}
        description: train speeds (km/h) for natural frequencies versus speed
  frequency:
    type: object
    additionalProperties: false
    required: [min_hz, max_hz, step_hz]
    properties:
      min_hz: {$ref: "#/$defs/positive", description: lowest analysis frequency (Hz)}
      max_hz: {$ref: "#/$defs/positive", description: highest analysis frequency (Hz)}
      step_hz: {$ref: "#/$defs/positive", description: narrowband frequency step (Hz)}
  material:
    type: object
    additionalProperties: false
    required: [youngs_modulus, poisson_ratio, density]
    properties:
      youngs_modulus: {$ref: "#/$defs/positive", description: "Young's modulus (Pa); steel 2.1e11"}
      poisson_ratio: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, description: "Poisson ratio (1)"}
      density: {$ref: "#/$defs/positive", description: "density (kg/m^3)"}
  mesh:
    type: object
    additionalProperties: false
    required: [max_size]
    properties:
      max_size: {$ref: "#/$defs/positive", description: largest element size (m)}
  harmonics:
    type: object
    additionalProperties: false
    required: [max]
    properties:
      max: {type: integer, minimum: 0, description: "largest |n| (nodal diameters)"}
  modes:
    type: object
    additionalProperties: false
    required: [fmax_hz]
    properties:
      fmax_hz: {$ref: "#/$defs/positive", description: keep non-rotating modes below this (Hz)}
  damping:
    type: object
    additionalProperties: false
    required: [n0, n1, n_ge2]
    description: modal damping ratios of paper eq. (25), per |n|
    properties:
      n0: {type: number, minimum: 0, exclusiveMaximum: 1}
      n1: {type: number, minimum: 0, exclusiveMaximum: 1}
      n_ge2: {type: number, minimum: 0, exclusiveMaximum: 1}
  campbell:
    type: object
    additionalProperties: false
    description: natural frequencies versus speed and critical speeds (rotation stage)
    properties:
      critical_max_speed_kmh: {$ref: "#/$defs/positive", default: 4000.0, description: "highest train speed (km/h) searched for a critical speed"}
      critical_step_kmh: {$ref: "#/$defs/positive", default: 10.0, description: "speed step (km/h) of the bracketing grid of the critical-speed search"}
  wheelset_rigid_body:
    type: object
    additionalProperties: false
    required: [apply_to, mass, roll_inertia, contact_half_spacing]
    description: wheelset rigid-body terms added to hub-clamped wheels (PHYSICS.md)
    properties:
      apply_to: {type: array, items: {type: string}, description: wheels that get the terms}
      mass: {$ref: "#/$defs/positive", description: "wheelset mass (kg)"}
      roll_inertia: {$ref: "#/$defs/positive", description: "roll inertia about the longitudinal axis (kg m^2)"}
      contact_half_spacing: {$ref: "#/$defs/positive", description: "lateral distance of the contact point from the wheelset centre (m)"}
      axial_outward: {type: boolean, default: true, description: "the wheel's +z axis points away from the wheelset centre"}
  track:
    type: object
    description: paper Table 1; rail per unit length, pad and ballast per support spacing
  contact:
    type: object
    description: Hertz contact, lateral contact and contact filter
  roughness:
    type: object
    description: combined wheel and rail roughness
  radiation:
    type: object
    description: sound radiation model and air properties
