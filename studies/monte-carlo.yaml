# Uncertainty of the 100 m / 250 m Aurora tow through a 250 m turn: faired-cable drag, towfish mass
# (ballast, entrained water) and depressor lift slope. Summarise with
#   towsim table results/monte-carlo.h5 --stats --exceed tension_top_turn_max=13500
name: monte-carlo
base: ../configs/prescribed.yaml
set: {simulation.duration_s: 220, tow_point.turn.start_s: 30}
design: monte_carlo
samples: 200
seed: 20261213
factors:
  # The faired cable's drag about its calibrated value and standard error (configs/calibration/trials-1998.yaml)
  - {key: cable.loading.normal_drag_coeff, distribution: {type: normal, mean: 0.638, sd: 0.024}}
  - {key: towfish.mass_kg, distribution: {type: truncated_normal, mean: 530, sd: 15, low: 500, high: 560}}
  - {key: towfish.wing.lift_slope_per_rad, distribution: {type: uniform, low: 4.0, high: 5.0}}
output: {rate_hz: 1}
