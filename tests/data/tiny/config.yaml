# Tiny study for the workflow tests: merged over config/config.yaml (snakemake --configfile
# tests/data/tiny/config.yaml); one coarse wheel, two speeds, two models, |n| <= 5, a narrow
# frequency range at a coarse step. Every stage runs in seconds; the numbers are not physical
# results.
study:
  name: tiny
  wheels: [straight_web]
  models: [nonrotating, eulerian]
  speeds_kmh: [100, 200]
  campbell_speeds_kmh: [0, 100, 200]

wheels_dir: tests/data/tiny/wheels
studies_dir: tests/data/tiny/studies

frequency:
  min_hz: 100.0
  max_hz: 2000.0
  step_hz: 5.0

mesh:
  max_size: 0.04

harmonics:
  max: 5             # the rotation figures (paper Figs 2-3) draw n = 1..5

modes:
  fmax_hz: 3000.0

contact:
  filter:
    method: dprs_2d
    lateral_correlation: fully_correlated
    correlation_length: null
    grid: 41
    band_samples: 8
    dprs_2d:
      coherence_decay: 0.5
      realisations: 1
      seed: 1
      levels:
        - {spacing: 4.0e-5, length: 0.0128}
        - {spacing: 5.0e-4, length: 0.128}

# the tiny study has no wheelset profile: the hub-clamped wheel's rigid body from config values
wheelset_rigid_body:
  mass: 1007.0
  roll_inertia: 527.0

# the rail BEM on a short wavenumber table and coarse elements (seconds)
rail_radiation:
  wavenumber_ratios: [0.0, 0.5, 0.9, 1.5]
  max_element_length: 0.02
