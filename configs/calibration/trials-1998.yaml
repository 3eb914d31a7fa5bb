# Calibrated values, written by `towsim calibrate studies/calibration.yaml -o configs/calibration/trials-1998.yaml` (towsim 0.1.0).
# Fitted by weighted least squares to trials cases 1, 3, 4, 6, 7, 9, 10, 12 of data/trials-table1-calibration.csv;
# sum of squared residuals 257.3 -> 48.29 over 40 residuals (converged).
# Acceptance bands: tension_top_level within 5 %, speed_level within 5 %, rpm_level within 1.5 %;
#   every case inside: the least squares within the bands, by COBYLA from the least-squares optimum, converged (parameter change below xtol_rel).
#   cable.loading.normal_drag_coeff = 0.638415 +- 0.024 (initial 0.5, range 0.15 to 1.2)
#   vehicle.hull.axial_drag_coeff = 0.237235 +- 0.026 (initial 0.35, range 0.05 to 0.8)
#   vehicle.propulsion.propeller.wageningen_b.pitch_ratio = 1.03065 +- 0.0098 (initial 1.1, range 0.8 to 1.4)
#   vehicle.control.depth.kp = 0.390162 +- 0.11 (initial 0.4, range 0.05 to 2)
#   vehicle.mass.fixed_mass_kg = 4604.17 +- 88 (initial 4650, range 4300 to 5000)
#   vehicle.propulsion.governor.ki_per_rpm_s = 1.06045e-05 +- 1.1e-05 (initial 5e-05, range 1e-06 to 0.0002)
#   vehicle.control.depth.ki = 0 (fixed, not fitted)
#   vehicle.propulsion.propeller.wageningen_b.area_ratio = 1.05 (fixed, not fitted)
# A configuration applies this file with `calibration: <this file>` (docs/calibration.md).
vehicle:
  control:
    depth:
      ki: 0
      kp: 0.390162
  propulsion:
    propeller:
      wageningen_b:
        area_ratio: 1.05
        pitch_ratio: 1.03065
    governor:
      ki_per_rpm_s: 1.06045e-05
  hull:
    axial_drag_coeff: 0.237235
  mass:
    fixed_mass_kg: 4604.17
cable:
  loading:
    normal_drag_coeff: 0.638415
