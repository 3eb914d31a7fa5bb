# Calibrated values, written by `towsim calibrate studies/calibration.yaml -o configs/calibration/trials-1998.yaml` (towsim 0.1.0).
# Fitted by weighted least squares to trials cases 1, 3, 4, 6, 7, 9, 10, 12 of data/trials-table1-calibration.csv;
# sum of squared residuals 175.3 -> 40.06 over 32 residuals (converged (parameter change below xtol_rel)).
#   cable.loading.normal_drag_coeff = 0.6198 +- 0.024 (initial 0.5, range 0.15 to 1.2)
#   vehicle.hull.axial_drag_coeff = 0.2489 +- 0.024 (initial 0.35, range 0.05 to 0.8)
#   vehicle.propulsion.propeller.wageningen_b.pitch_ratio = 1.075 +- 0.011 (initial 1.1, range 0.8 to 1.4)
#   vehicle.control.depth.integrator_limit_deg = 2.459 +- 0.57 (initial 3, range 0.05 to 20)
# A configuration applies this file with `calibration: <this file>` (docs/calibration.md).
cable:
  loading:
    normal_drag_coeff: 0.6198
vehicle:
  hull:
    axial_drag_coeff: 0.2489
  propulsion:
    propeller:
      wageningen_b:
        pitch_ratio: 1.075
  control:
    depth:
      integrator_limit_deg: 2.459
