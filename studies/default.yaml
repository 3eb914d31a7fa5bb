# The built-in default study: the Aurora towfish at 10 kn behind a prescribed tow point, towfish depth
# 40-100 m x cable scope 160-400 m (49 cases), each trimmed, towed straight for 30 s and through a
# 250 m diameter turn. About 5 s on 2 cores. `towsim table results/default.h5` prints the Table 1 style
# summary; `towsim envelope results/default.h5 --x cable.length_m --y towfish.control.depth_setpoint_m
# --z tension_top_turn_max --png results/default-tension.png` draws the tension map.
name: default
base: ../configs/default.yaml
set: {simulation.duration_s: 220, simulation.step_s: 0.05, tow_point.turn.start_s: 30}
design: grid
factors:
  - {key: towfish.control.depth_setpoint_m, range: {from: 40, to: 100, step: 10}}
  - {key: cable.length_m, range: {from: 160, to: 400, step: 40}}
output: {rate_hz: 2}
