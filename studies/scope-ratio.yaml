# Tied factors: the scope follows the depth set point (scope = 2.5 x depth), over depth and speed.
name: scope-ratio
base: ../configs/prescribed.yaml
set: {simulation.duration_s: 200, tow_point.turn.start_s: 30}
design: grid
factors:
  - {key: towfish.control.depth_setpoint_m, values: [40, 60, 80, 100, 120]}
  - {key: tow_point.speed_kn, values: [8, 9, 10]}
  - {key: cable.length_m, tie: {to: towfish.control.depth_setpoint_m, scale: 2.5, offset: 0}}
output: {rate_hz: 1}
