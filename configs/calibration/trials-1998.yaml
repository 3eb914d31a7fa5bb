# Calibrated values, written by `towsim calibrate studies/calibration.yaml -o configs/calibration/trials-1998.yaml` (towsim 0.1.0).
# Fitted by weighted least squares to trials cases 1, 3, 4, 6, 7, 9, 10, 12 of data/trials-table1-calibration.csv;
# sum of squared residuals 212.1 -> 25.51 over 32 residuals (converged).
#   cable.loading.normal_drag_coeff = 0.6276 +- 0.02 (initial 0.5, range 0.15 to 1.2)
#   vehicle.hull.axial_drag_coeff = 0.2353 +- 0.022 (initial 0.35, range 0.05 to 0.8)
#   vehicle.propulsion.propeller.wageningen_b.pitch_ratio = 1.033 +- 0.0082 (initial 1.1, range 0.8 to 1.4)
#   vehicle.control.depth.kp = 0.4017 +- 0.095 (initial 0.4, range 0.05 to 2)
#   vehicle.mass.fixed_mass_kg = 4618 +- 76 (initial 4650, range 4300 to 5000)
#   vehicle.control.depth.ki = 0 (fixed, not fitted)
#   vehicle.propulsion.propeller.wageningen_b.area_ratio = 1.05 (fixed, not fitted)
# A configuration applies this file with `calibration: <this file>` (docs/calibration.md).
vehicle:
  control:
    depth:
      ki: 0
      kp: 0.4017
  propulsion:
    propeller:
      wageningen_b:
        area_ratio: 1.05
        pitch_ratio: 1.033
  hull:
    axial_drag_coeff: 0.2353
  mass:
    fixed_mass_kg: 4618
cable:
  loading:
    normal_drag_coeff: 0.6276
