# Quick first look (make quick, or snakemake -c all --configfile config/quick.yaml): the real
# wheels and all models of config/config.yaml, merged over it, with coarse speeds, fewer
# harmonics, a coarser mesh and a 1 Hz frequency step. Runs in minutes; for the paper's numbers
# use config/config.yaml.
study:
  name: quick
  wheels: [straight_web, curved_web, wheelset]
  models: [nonrotating, moving_load, eulerian, eulerian_stress_stiffening, moving_load_rotating_frame]
  speeds_kmh: [100, 200, 300, 400, 500]
  campbell_speeds_kmh: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]

frequency:
  min_hz: 50.0
  max_hz: 5000.0
  step_hz: 1.0

mesh:
  max_size: 0.02     # m

harmonics:
  max: 5

modes:
  fmax_hz: 7500.0    # 1.5 x frequency.max_hz
