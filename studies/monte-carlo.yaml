# Uncertainty of the 100 m / 250 m Aurora tow through a 250 m turn: faired-cable drag, towfish mass
# (ballast, entrained water) and depressor lift slope. Summarise with
#   towsim table results/monte-carlo.h5 --stats --exceed tension_top_level=13500
# The tow point keeps its speed through the turn, which only slackens the cable: from the turn's start on the
# largest tension is the level tension there (tension_top_turn_max = tension_top_level in all 200 cases,
# 2026-12-25), so the steady tow's load is the one that can exceed a limit.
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
