# Operating envelope of the Aurora tow behind a prescribed tow point: towfish depth x cable scope x tow
# speed (11 x 11 x 9 = 1089 cases), each a steady tow and a 250 m diameter turn. Cases whose depth the
# wing cannot reach with that scope are recorded as infeasible; a towfish that leaves its depth by more
# than limits.towfish_depth_error_m (10 m) in the turn, as long scopes at shallow depths do, as
# lost_control. Map it (the envelope over the speeds) with e.g.
#   towsim envelope results/envelope.h5 --x cable.length_m --y towfish.control.depth_setpoint_m \
#     --z tension_top_turn_max --reduce max --png results/envelope-tension.png
name: envelope
base: ../configs/prescribed.yaml
set: {simulation.duration_s: 220, tow_point.turn.start_s: 30}
design: grid
factors:
  - {key: towfish.control.depth_setpoint_m, range: {from: 20, to: 120, step: 10}}
  - {key: cable.length_m, range: {from: 100, to: 400, step: 30}}
  - {key: tow_point.speed_kn, range: {from: 6, to: 10, step: 0.5}}
output: {rate_hz: 1}
