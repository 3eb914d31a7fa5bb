# Preview mode: the coupled default system flies a generated minehunting survey (the paper's Fig. 2).
# Lanes 100 m apart are closer than the 250 m minimum turn diameter allows, so they are interleaved.
# `towsim preview configs/survey.yaml --png results/survey.png` writes and draws the waypoints.
include: default.yaml
name: survey
vehicle:
  guidance:
    mode: preview
    turn: null
    survey: {lane_spacing_m: 100, min_turn_diameter_m: 250, swath_length_m: 1500, speed_kn: 10.8,
             waypoint_spacing_m: 50, sweeps: 6}
simulation: {duration_s: 2400}
output: {rate_hz: 2, shape_interval_s: 60}
