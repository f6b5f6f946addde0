# The default study: Knuth et al. (2023), "Effects of rotation on the rolling noise radiated by
# wheelsets in high-speed railways". All values SI unless the key names another unit.
# Every key is described in workflow/schemas/config.schema.yaml.

study:
  name: knuth2023
  wheels: [straight_web, curved_web, wheelset]
  models: [nonrotating, moving_load, eulerian, eulerian_stress_stiffening, moving_load_rotating_frame]
  speeds_kmh: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160, 170, 180,
               190, 200, 210, 220, 230, 240, 250, 260, 270, 280, 290, 300, 310, 320, 330, 340,
               350, 360, 370, 380, 390, 400, 410, 420, 430, 440, 450, 460, 470, 480, 490, 500]
  campbell_speeds_kmh: [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160,
                        170, 180, 190, 200, 210, 220, 230, 240, 250, 260, 270, 280, 290, 300, 310,
                        320, 330, 340, 350, 360, 370, 380, 390, 400, 410, 420, 430, 440, 450, 460,
                        470, 480, 490, 500]

# wheel name -> profile file (config/wheels/{wheel}.yaml unless given here)
wheels_dir: config/wheels

frequency:
  min_hz: 10.0          # the analysis bands: nominal 10 Hz ... 10 kHz, each covered whole
  max_hz: 10000.0
  grid: adaptive        # adaptive: pole-aware quadrature per response job | uniform: step_hz bins
  adaptive:
    points_per_bandwidth: 4   # Gauss nodes per half-power bandwidth of every pole
    points_per_decade: 5      # Gauss nodes per decade of distance in a pole's tails
    max_width: 0.02           # widest panel, fraction of its frequency
  step_hz: 0.1          # uniform grid (the paper's 0.1 Hz) and the track dataset's grid

material:            # steel; the paper's "2.1 GPa" is a typo for 2.1e+11 Pa
  youngs_modulus: 2.1e+11
  poisson_ratio: 0.3
  density: 7850.0

mesh:
  max_size: 0.01     # m, largest element edge (paper: 1 cm)

harmonics:
  max: 10            # |n| <= max

modes:
  fmax_hz: 15000.0   # keep every non-rotating mode below this (1.5 x the analysis maximum)

campbell:            # critical speed search (rotation stage)
  critical_max_speed_kmh: 4000.0
  critical_step_kmh: 10.0

damping:             # modal damping ratios, paper eq. (25)
  n0: 1.0e-3
  n1: 1.0e-2
  n_ge2: 1.0e-4

# Wheelset rigid-body motion added to the contact mobility of hub-clamped wheels. Mass and roll
# inertia null: computed from the mesh of the study's wheelset profile (rule rigid_body,
# results/wheelset/rigid_body.nc: 1007 kg, 527 kg m^2), so that wheel and wheelset describe the
# same wheelset; a number overrides it (the mobility datasets record which was used).
wheelset_rigid_body:
  apply_to: [straight_web, curved_web]
  mass: null                    # kg
  roll_inertia: null            # kg m^2, about the track's longitudinal axis through the centre of mass
  # MODEL ASSUMPTION, used only by a study without a wheelset profile (e.g. one wheel alone):
  # representative high-speed wheelset values, not computed from our geometry.
  without_wheelset: {mass: 1300.0, roll_inertia: 500.0}
  contact_half_spacing: 0.75    # m, lateral distance of the contact from the wheelset centre
  axial_outward: true           # the wheel's +z points away from the wheelset centre (profiles)

# Paper Table 1. Rail properties per unit length; pad and ballast per sleeper (support spacing).
track:
  support_spacing: 0.6          # m
  sleeper_mass: 140.0           # kg, half sleeper
  rail_mass_per_length: 60.0    # kg/m
  rail_shear_stiffness: 6.17e+8  # N, G*A
  rail_shear_coefficient: 0.4   # kappa
  rail_loss_factor: 0.02
  pad_loss_factor: 0.2
  cross_factor: 0.2             # model assumption: Y_vl = c*sqrt(Y_v*Y_l) (TWINS factor not confirmed)
  vertical:
    rail_bending_stiffness: 6.42e+6   # N m^2
    rail_rotational_inertia: 0.24    # kg m (rho*I)
    pad_stiffness: 2.5e+8             # N/m per sleeper
    ballast_stiffness: 2.0e+8         # N/m per half sleeper
    ballast_loss_factor: 1.0
  lateral:
    rail_bending_stiffness: 1.07e+6   # N m^2
    rail_rotational_inertia: 0.04    # kg m
    pad_stiffness: 5.0e+7             # N/m per sleeper
    ballast_stiffness: 3.5e+7         # N/m per half sleeper
    ballast_loss_factor: 2.0
  # MODEL ASSUMPTION: the sleepers' radiating top face per rail (total rolling noise), half of a
  # 2.5 m x 0.25 m monobloc concrete sleeper (representative, not from a data sheet); radiates
  # as a baffled rectangular piston (rollnoise.rail.piston_radiation_efficiency).
  sleeper_radiation:
    length: 1.25                # m, along the sleeper (across the track), per rail
    width: 0.25                 # m, along the track

contact:
  load: 5.0e+4                  # N, static normal load per wheel
  wheel_rolling_radius: 0.435   # m, wheel radius at the contact (= r0 of the wheel profiles)
  rail_head_radius: 0.3         # m, transverse radius of the rail head (model assumption)
  wheel_transverse_radius: .inf # m, transverse radius of the wheel tread (conical: infinite)
  creep_coefficient_c22: 4.11   # Kalker C22 for nu = 0.3, a/b = 1.28
  filter:
    # Contact filter the response stage applies (rollnoise.contact_filter):
    #   dprs_2d     Remington & Webb's DPRS rolled over a 2-D roughness with the study's spectrum
    #               and springs that separate (nonlinear; the paper's method)
    #   dprs_linear small-roughness limit of a Hertz-pressure-weighted spring bed
    #   analytic    3(sin q - q cos q)/q^3, q = k a (the dprs_linear fully correlated limit)
    #   table       a CSV wavelength_m,filter_db (table below)
    method: dprs_2d
    table: null                 # CSV for method table, e.g. config/contact_filters/cnossos_eu_920mm_50kN.csv
    table_extrapolation: constant  # constant (end values held) | none (error outside the table)
    lateral_correlation: fully_correlated   # dprs_linear: fully_correlated | isotropic
    correlation_length: null    # m, dprs_linear isotropic only: exponential correlation length
    grid: 801                   # dprs_linear: springs (cells) per patch axis
    band_samples: 64            # Gauss-Legendre wavenumbers per band for the linear band averages
    dprs_2d:
      # MODEL ASSUMPTION: lateral coherence exp(-alpha |k_x| |dy|) of the roughness component
      # of wavenumber k_x between lines dy apart (Remington 1987; Remington & Webb 1996)
      coherence_decay: 0.5      # alpha (1); 0 = fully correlated across the width
      realisations: 16          # synthetic roughness realisations averaged per grid
      seed: 1996                # random seed: a fixed seed gives a bit-identical filter
      levels:                   # grids: spring/roughness spacing and periodic record length (m)
        - {spacing: 4.0e-5, length: 0.02}   # bands 0.2-2.5 mm
        - {spacing: 2.5e-4, length: 1.0}    # bands 1-100 mm; longer: small-roughness limit
      points_per_wavelength: 4  # a grid covers a band if spacing <= lower edge / this
      cycles_per_record: 8      # ... and the record holds the upper edge this many times

roughness:
  spectrum: iso3095_2013        # iso3095_2013 | file: the combined (or rail) roughness
  file: null                    # CSV: wavelength_m, level_db (dB re 1 um), wavelengths increasing
  wheel_file: null              # optional CSV of a second (wheel) spectrum, added energetically
  extrapolation: constant       # constant | slope | none, outside the given wavelengths
  wavelength_min_m: 2.0e-4      # nominal centre of the shortest wavelength band (m)
  wavelength_max_m: 16.0        # nominal centre of the longest wavelength band (m)

figures:                        # the single-wheel figures
  wheel: straight_web           # Figs 2, 3, 5, 11 and the contact forces
  wheelset: wheelset            # Fig. 4
  speed_kmh: 350.0              # Fig. 5 and the contact forces
  frames_speeds_kmh: [80.0, 350.0]   # Fig. 11

radiation:
  model: efficiency             # efficiency (eq. 36 with BEM sigma) | modal (radiation resistance)
  table: null                   # CSV of user sigma_r,n / sigma_z,n instead of the BEM
  air_density: 1.2
  sound_speed: 343.0
  elements_per_wavelength: 6
  efficiencies_from:            # eq. (36) efficiencies of another wheel (paper 5.2: the wheel's
    wheelset: straight_web      # efficiencies are used for the full wheelset); {} = own BEM

# Rail radiation efficiency: 2.5-D boundary-element model of the rail section (rule
# rail_radiation, docs/bem.md), tabulated over beta = k_x/k for the total-noise stage.
rail_radiation:
  profile: config/rails/60E1.csv  # 60E1-like section (EN 13674-1 principal dimensions)
  radiating_tags: [head, web, foot, foot_underside]  # the rigid section moves as a whole
  elements_per_wavelength: 6
  max_element_length: 0.01      # m
  wavenumber_ratios: [0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.99, 1.01, 1.2, 1.5, 2.0]
  ground_distance: null         # m below the rail foot; null: free field
  comparison_ground_distance: 0.05  # m, ground plane of the comparison curves (figure)
