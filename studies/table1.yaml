# The sea-trials cases of the paper's Table 1 (data/trials-table1-inputs.csv): DOLPHIN Mk 2 towing Aurora
# through a figure 8 (a straight leg, a full circle to port, one to starboard) at each case's towfish
# depth, cable scope, turn diameter and rpm set point; RMV depth set point 3.0 m, pitch 0 deg. The base
# carries the calibration fitted to the published cases (configs/calibration/trials-1998.yaml,
# docs/calibration.md); `towsim table results/table1.h5` prints Tables 1a-1c against the trials and SIMRMS.
# The turn direction was not logged. Port first is chosen from the published signs: the trials' RMV roll
# turn extremes are positive in all 8 published cases, and towsim's are positive in all 8 when the figure
# 8 begins to port, negative in all 8 when it begins to starboard (docs/calibration.md, "The sign").
# Study case ids count from 0: case id k is trials case k + 1.
name: table1
base: ../configs/figure8.yaml
set: {simulation.duration_s: 620, vehicle.guidance.figure8.leg_length_m: 400, vehicle.guidance.figure8.direction: port}
design: list
factors:
  - {key: towfish.control.depth_setpoint_m, values: [20, 40, 60, 80, 80, 100, 100, 100, 100, 120, 120, 120]}
  - {key: cable.length_m, values: [50, 100, 120, 160, 240, 200, 200, 250, 250, 260, 300, 300]}
  - {key: cable.links, values: [10, 20, 24, 32, 48, 40, 40, 50, 50, 52, 60, 60]}      # 5 m links
  - {key: vehicle.guidance.figure8.turn_diameter_m, values: [250, 250, 250, 250, 250, 250, 300, 250, 300, 250, 300, 400]}
  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [1895, 1837, 2102, 2215, 2290, 2335, 2437, 2437, 2437, 2637, 2582, 2475]}
output: {rate_hz: 2}
