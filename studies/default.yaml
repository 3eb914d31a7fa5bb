# The built-in default study: the coupled system (DOLPHIN Mk 2 + faired cable + Aurora) over the design
# card's factors: cable scope, towfish depth, turn diameter, engine rpm set point, fuel fill and bow
# ballast (64 cases). Each case is trimmed at its rpm set point, flown straight for 30 s and through a
# turn; `towsim table results/default.h5` prints the Table 1 style summary, with the power-limited
# fraction of each case in the study file's results.
name: default
base: ../configs/default.yaml
set: {simulation.duration_s: 200, vehicle.guidance.turn.start_s: 30}
design: grid
factors:
  - {key: cable.length_m, values: [160, 250]}
  - {key: towfish.control.depth_setpoint_m, values: [60, 100]}
  - {key: vehicle.guidance.turn.diameter_m, values: [250, 400]}
  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [2300, 2600]}
  - {key: vehicle.fuel.fill, values: [0.1, 0.9]}
  - {key: vehicle.tanks.0.fill, values: [0.2, 0.8]}
output: {rate_hz: 2}
