# Sobol sensitivity of the turn extremes to the same three uncertain parameters: Saltelli design with
# N = 128 base samples, N (d + 2) = 640 runs. Then: towsim sobol results/sobol.h5 --z tension_top_turn_max
name: sobol
base: ../configs/prescribed.yaml
set: {simulation.duration_s: 220, tow_point.turn.start_s: 30}
design: saltelli
samples: 128
seed: 7
factors:
  # The faired cable's drag within two standard errors of its calibrated value (configs/calibration/trials-1998.yaml)
  - {key: cable.loading.normal_drag_coeff, distribution: {type: uniform, low: 0.59, high: 0.686}}
  - {key: towfish.mass_kg, distribution: {type: uniform, low: 500, high: 560}}
  - {key: towfish.wing.lift_slope_per_rad, distribution: {type: uniform, low: 4.0, high: 5.0}}
output: {rate_hz: 1}
