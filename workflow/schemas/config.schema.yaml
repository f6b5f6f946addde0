$schema: "https://json-schema.org/draft/2020-12/schema"
description: rollnoise study configuration (SI units unless a key names another)
type: object
additionalProperties: false
required: [study, frequency, material, mesh, harmonics, modes, damping]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonneg: {type: number, minimum: 0}
  loss_factor: {type: number, minimum: 0, description: "loss factor (1)"}
  track_direction:
    type: object
    additionalProperties: false
    required: [rail_bending_stiffness, rail_rotational_inertia, pad_stiffness,
               ballast_stiffness, ballast_loss_factor]
    properties:
      rail_bending_stiffness: {$ref: "#/$defs/positive", description: "rail bending stiffness EI (N m^2)"}
      rail_rotational_inertia: {$ref: "#/$defs/positive", description: "rail rotational inertia rho*I (kg m)"}
      pad_stiffness: {$ref: "#/$defs/positive", description: "rail pad stiffness per support k_p (N/m)"}
      ballast_stiffness: {$ref: "#/$defs/positive", description: "ballast stiffness per half sleeper k_b (N/m)"}
      ballast_loss_factor: {$ref: "#/$defs/loss_factor", description: "ballast loss factor eta_b (1)"}
properties:
  results_dir: {type: string, default: results, description: folder of generated results}
  wheels_dir: {type: string, default: config/wheels, description: folder of wheel profile files}
  studies_dir: {type: string, default: config/studies, description: "folder of parameter-study tables ({name}.tsv)"}
  studies:
    type: array
    uniqueItems: true
    default: []
    items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
    description: "parameter studies ({studies_dir}/{name}.tsv) that rule all also builds"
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
      step_hz: {$ref: "#/$defs/positive", description: "narrowband step (Hz) of the uniform grid (grid: uniform) and of the track dataset"}
      grid: {enum: [adaptive, uniform], default: adaptive, description: "frequency rule of the response stage: adaptive (pole-aware quadrature) or uniform (bins of step_hz, the paper's method)"}
      adaptive:
        type: object
        additionalProperties: false
        default: {}
        description: parameters of the adaptive frequency rule (grid adaptive)
        properties:
          points_per_bandwidth: {type: number, minimum: 1, maximum: 64, default: 4, description: "Gauss nodes per half-power bandwidth 2*gamma around every pole"}
          points_per_decade: {type: number, minimum: 1, maximum: 64, default: 5, description: "Gauss nodes per decade of distance from a pole in its tails"}
          max_width: {type: number, minimum: 1.0e-4, maximum: 0.25, default: 0.02, description: "widest panel as a fraction of its frequency"}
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
  figures:
    type: object
    additionalProperties: false
    description: the wheels and speeds of the single-wheel figures
    properties:
      wheel: {type: string, default: straight_web, description: "wheel of Figs 2, 3, 5 (drawn if it is a study wheel), Fig. 11 and the contact forces (else the first study wheel)"}
      wheelset: {type: string, default: wheelset, description: "wheelset of Fig. 4 (drawn if it is a study wheel)"}
      speed_kmh: {$ref: "#/$defs/positive", default: 350.0, description: "train speed (km/h) of Fig. 5 and of the contact-force figure"}
      frames_speeds_kmh: {type: array, items: {$ref: "#/$defs/positive"}, default: [80.0, 350.0], description: "train speeds (km/h) of Fig. 11 (those the study computes, else its highest)"}
  wheelset_rigid_body:
    type: object
    additionalProperties: false
    required: [apply_to, contact_half_spacing]
    description: wheelset rigid-body terms added to hub-clamped wheels; mass and roll inertia from the study's wheelset mesh unless given
    properties:
      apply_to: {type: array, items: {type: string}, description: wheels that get the terms}
      mass: {type: ["number", "null"], exclusiveMinimum: 0, default: null, description: "wheelset mass (kg); null: 2 pi int rho r dA of the mesh of the study's wheelset profile (rule rigid_body)"}
      roll_inertia: {type: ["number", "null"], exclusiveMinimum: 0, default: null, description: "roll inertia about the track's longitudinal axis through the centre of mass (kg m^2); null: from the mesh of the study's wheelset profile"}
      without_wheelset:
        type: object
        additionalProperties: false
        description: "mass and roll inertia for a study without a wheelset profile (null values above are then taken from here; recorded as the rigid-body source)"
        properties:
          mass: {$ref: "#/$defs/positive", description: "wheelset mass (kg)"}
          roll_inertia: {$ref: "#/$defs/positive", description: "roll inertia (kg m^2)"}
      contact_half_spacing: {$ref: "#/$defs/positive", description: "lateral distance of the contact point from the wheelset centre (m)"}
      axial_outward: {type: boolean, default: true, description: "the wheel's +z axis points away from the wheelset centre"}
  track:
    type: object
    additionalProperties: false
    description: >-
      paper Table 1: infinite Timoshenko rail on a continuous pad-sleeper-ballast support;
      rail properties per unit length, pad and ballast per support (sleeper) spacing
    required: [support_spacing, sleeper_mass, rail_mass_per_length, rail_shear_stiffness,
               rail_shear_coefficient, rail_loss_factor, pad_loss_factor, cross_factor,
               vertical, lateral, sleeper_radiation]
    properties:
      support_spacing: {$ref: "#/$defs/positive", description: "sleeper spacing d (m)"}
      sleeper_mass: {$ref: "#/$defs/positive", description: "half-sleeper mass M_s (kg)"}
      rail_mass_per_length: {$ref: "#/$defs/positive", description: "rail mass per length rho*A (kg/m)"}
      rail_shear_stiffness: {$ref: "#/$defs/positive", description: "rail shear stiffness G*A (N)"}
      rail_shear_coefficient: {$ref: "#/$defs/positive", description: "Timoshenko shear coefficient kappa (1)"}
      rail_loss_factor: {$ref: "#/$defs/loss_factor", description: "rail material loss factor eta_r: EI(1 + i eta_r) and kappa GA(1 + i eta_r) (1)"}
      pad_loss_factor: {$ref: "#/$defs/loss_factor", description: "rail pad loss factor eta_p (1)"}
      cross_factor:
        type: number
        minimum: 0
        maximum: 1
        description: "c in the cross mobility Y_vl = c*sqrt(Y_v*Y_l) (1); model assumption"
      vertical: {$ref: "#/$defs/track_direction", description: vertical bending and support}
      lateral: {$ref: "#/$defs/track_direction", description: lateral bending and support}
      sleeper_radiation:
        type: object
        additionalProperties: false
        description: >-
          the sleepers' radiating top face per rail (a baffled rectangular piston; total
          rolling noise only); model assumption
        required: [length, width]
        properties:
          length: {$ref: "#/$defs/positive", description: "radiating length of the (half) sleeper per rail, across the track (m)"}
          width: {$ref: "#/$defs/positive", description: "radiating width of the sleeper, along the track (m)"}
  contact:
    type: object
    additionalProperties: false
    description: Hertz contact, lateral contact (spring and creep) and contact filter
    required: [load, wheel_rolling_radius, rail_head_radius, wheel_transverse_radius,
               creep_coefficient_c22, filter]
    properties:
      load: {$ref: "#/$defs/positive", description: "static normal load per wheel P (N)"}
      wheel_rolling_radius: {$ref: "#/$defs/positive", description: "wheel radius at the contact (m)"}
      rail_head_radius: {$ref: "#/$defs/positive", description: "transverse rail head radius (m)"}
      wheel_transverse_radius: {$ref: "#/$defs/positive", description: "transverse tread radius (m); .inf for a conical tread"}
      creep_coefficient_c22: {$ref: "#/$defs/positive", description: "Kalker creep coefficient C22 (1)"}
      filter:
        type: object
        additionalProperties: false
        description: contact filter |H|^2 per wavelength band (rollnoise.contact_filter)
        required: [method, lateral_correlation, grid, dprs_2d]
        properties:
          method: {enum: [dprs_2d, dprs_linear, analytic, table, dprs], description: "contact filter applied by the response stage: dprs_2d (two-dimensional nonlinear DPRS), dprs_linear (small-roughness limit of a Hertz-pressure-weighted bed), analytic (3(sin q - q cos q)/q^3), table (CSV); dprs alone names no method and is rejected with advice"}
          table: {type: ["string", "null"], default: null, description: "CSV wavelength_m,filter_db (dB per wavelength) for method table"}
          table_extrapolation: {enum: [constant, none], default: constant, description: "outside the table's wavelengths: end values held, or an error"}
          lateral_correlation: {enum: [fully_correlated, isotropic], description: lateral roughness correlation of the dprs_linear filter}
          correlation_length: {type: ["number", "null"], exclusiveMinimum: 0, description: "dprs_linear isotropic correlation length (m)"}
          grid: {type: integer, minimum: 11, description: "dprs_linear springs (cells) per patch axis (1)"}
          band_samples: {type: integer, minimum: 8, default: 64, description: "wavenumbers per band for the linear band averages (1)"}
          dprs_2d:
            type: object
            additionalProperties: false
            description: two-dimensional nonlinear DPRS (Remington & Webb 1996) on synthetic roughness
            required: [coherence_decay, realisations, seed, levels]
            properties:
              coherence_decay: {type: number, minimum: 0, description: "alpha of the lateral coherence exp(-alpha |k_x| |dy|) (1); 0 = fully correlated"}
              realisations: {type: integer, minimum: 1, description: "roughness realisations averaged per grid (1)"}
              seed: {type: integer, minimum: 0, description: "random seed (a fixed seed gives a bit-identical filter)"}
              levels:
                type: array
                minItems: 1
                description: "grids: spring and roughness spacing (m) and periodic record length (m); each band uses the finest grid that covers it"
                items:
                  type: object
                  additionalProperties: false
                  required: [spacing, length]
                  properties:
                    spacing: {$ref: "#/$defs/positive", description: "spring and roughness grid spacing (m)"}
                    length: {$ref: "#/$defs/positive", description: "periodic roughness record length (m)"}
              points_per_wavelength: {type: number, exclusiveMinimum: 0, default: 4, description: "a grid covers a band if its spacing is at most the band's lower-edge wavelength over this (1)"}
              cycles_per_record: {type: number, exclusiveMinimum: 0, default: 8, description: "a grid covers a band if its record holds the band's upper-edge wavelength this many times (1)"}
  roughness:
    type: object
    additionalProperties: false
    description: combined wheel and rail roughness in one-third-octave wavelength bands
    required: [spectrum, extrapolation, wavelength_min_m, wavelength_max_m]
    properties:
      spectrum: {enum: [iso3095_2013, file], description: "main spectrum: ISO 3095:2013 limit or a CSV file"}
      file: {type: ["string", "null"], description: "CSV (wavelength_m, level_db in dB re 1 um) when spectrum is file"}
      wheel_file: {type: ["string", "null"], description: "optional second spectrum CSV, added energetically"}
      extrapolation: {enum: [constant, slope, none], description: "outside the given wavelengths: end levels, end slope, or an error"}
      wavelength_min_m: {$ref: "#/$defs/positive", description: "shortest nominal band-centre wavelength (m)"}
      wavelength_max_m: {$ref: "#/$defs/positive", description: "longest nominal band-centre wavelength (m)"}
  radiation:
    type: object
    description: sound radiation model and air properties
    additionalProperties: false
    properties:
      model: {enum: [efficiency, modal], default: efficiency, description: "efficiency (eq. 36 with the BEM sigma_r,n, sigma_z,n) or modal (modal radiation resistance R_n)"}
      table: {type: ["string", "null"], default: null, description: "CSV of user sigma_r,n / sigma_z,n used instead of the BEM efficiencies"}
      air_density: {$ref: "#/$defs/positive", default: 1.2, description: "rho0 (kg/m^3)"}
      sound_speed: {$ref: "#/$defs/positive", default: 343.0, description: "c0 (m/s)"}
      elements_per_wavelength: {type: number, minimum: 2, default: 6, description: "BEM boundary elements per acoustic wavelength at each frequency (mesh edges are the coarsest)"}
      efficiencies_from: {type: object, additionalProperties: {type: string}, default: {}, description: "wheel -> wheel whose radiation.nc (sigma_r,n, sigma_z,n) eq. (36) uses for it; the paper uses the single wheel's efficiencies for the full wheelset (section 5.2)"}
  rail_radiation:
    type: object
    additionalProperties: false
    default: {}
    description: rail radiation efficiency from a 2.5-D boundary-element model of the rail section (rule rail_radiation)
    properties:
      profile: {type: string, default: config/rails/60E1.csv, description: "CSV of the rail section: one row per vertex y_m,z_m,tag (m; y lateral, z upward), the tag naming the edge to the next vertex"}
      radiating_tags: {type: array, minItems: 1, uniqueItems: true, items: {type: string}, default: [head, web, foot, foot_underside], description: "profile tags whose surface moves with the rail section; other edges are held still (v_n = 0)"}
      elements_per_wavelength: {type: number, minimum: 2, default: 6, description: "boundary elements per acoustic wavelength at each frequency (1)"}
      max_element_length: {$ref: "#/$defs/positive", default: 0.01, description: "longest boundary element (m), the geometric resolution at low frequency"}
      wavenumber_ratios:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.99, 1.01, 1.2, 1.5, 2.0]
        description: "table of beta = k_x/k (structural over acoustic wavenumber) at which sigma is computed; 0 is always added; values above 1 radiate nothing"
      ground_distance: {type: ["number", "null"], exclusiveMinimum: 0, default: null, description: "rigid ground plane this far below the rail foot (m) for radiation_efficiency; null: free field"}
      comparison_ground_distance: {$ref: "#/$defs/positive", default: 0.05, description: "ground plane distance below the rail foot (m) of the comparison curves when ground_distance is null"}
