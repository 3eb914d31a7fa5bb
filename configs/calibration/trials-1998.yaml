# Calibrated values, written by `towsim calibrate studies/calibration.yaml -o configs/calibration/trials-1998.yaml` (towsim 0.1.0).
# Fitted by weighted least squares to trials cases 1, 3, 4, 6, 7, 9, 10, 12 of data/trials-table1-calibration.csv;
# sum of squared residuals 212.1 -> 25.72 over 32 residuals (converged).
# Acceptance bands: tension_top_level within 5 %, speed_level within 5 %, rpm_level within 1.5 %;
#   every case inside: the least squares within the bands, by COBYLA from the least-squares optimum, stopped at max_evaluations.
#   cable.loading.normal_drag_coeff = 0.635076 +- 0.02 (initial 0.5, range 0.15 to 1.2)
#   vehicle.hull.axial_drag_coeff = 0.242628 +- 0.022 (initial 0.35, range 0.05 to 0.8)
#   vehicle.propulsion.propeller.wageningen_b.pitch_ratio = 1.03387 +- 0.0082 (initial 1.1, range 0.8 to 1.4)
#   vehicle.control.depth.kp = 0.391573 +- 0.091 (initial 0.4, range 0.05 to 2)
#   vehicle.mass.fixed_mass_kg = 4606.61 +- 73 (initial 4650, range 4300 to 5000)
#   vehicle.control.depth.ki = 0 (fixed, not fitted)
#   vehicle.propulsion.propeller.wageningen_b.area_ratio = 1.05 (fixed, not fitted)
# A configuration applies this file with `calibration: <this file>` (docs/calibration.md).
vehicle:
  control:
    depth:
      ki: 0
      kp: 0.391573
  propulsion:
    propeller:
      wageningen_b:
        area_ratio: 1.05
        pitch_ratio: 1.03387
  hull:
    axial_drag_coeff: 0.242628
  mass:
    fixed_mass_kg: 4606.61
cable:
  loading:
    normal_drag_coeff: 0.635076
