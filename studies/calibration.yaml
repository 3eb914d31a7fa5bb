# The calibration of the coupled system against the published sea-trials cases (docs/calibration.md):
# few, physically meaningful parameters, each one pinned by a different group of measurements.
#   `towsim calibrate studies/calibration.yaml -o configs/calibration/trials-1998.yaml`
name: trials-1998
study: table1.yaml
trials: {inputs: ../data/trials-table1-inputs.csv, measurements: ../data/trials-table1-calibration.csv}
parameters:
  # Level tension against towfish speed: the faired cable's normal drag (on the fairing thickness).
  - {key: cable.loading.normal_drag_coeff, initial: 0.5, lower: 0.15, upper: 1.2}
  # Speed at a given rpm and tow load: the RMV's own axial drag (hull, mast and appendages) sets how the
  # speed goes with rpm at a light tow (case 1) ...
  - {key: vehicle.hull.axial_drag_coeff, initial: 0.35, lower: 0.05, upper: 0.8}
  # ... and the propeller's thrust curve how it goes with the tow load: the pitch ratio of the B-series
  # screw that stands for the contra-rotating pair (estimate 1.0). The wake fraction acts like the drag
  # (their correlation was 0.99 in an earlier fit) and stays at its estimate, and so does the shaft and
  # gearbox efficiency (0.95): fitted beside the pitch ratio it ran to its bound of 1 at a correlation of
  # 0.94, and fixed it leaves the power limit of case 10 to the pitch ratio's torque. Start at 1.1: the
  # trials' rpm, speed and tension, put through the open-water curves, give the most consistent RMV
  # resistance there (docs/calibration.md); started at 1.0, BOBYQA stops in a worse local minimum.
  - {key: vehicle.propulsion.propeller.wageningen_b.pitch_ratio, initial: 1.1, lower: 0.8, upper: 1.4}
  # The depth loop's proportional gain and the fixed ballast. The trials RMV ran deeper the heavier the tow
  # (3.1 m at 600 lb to 3.65 m at 3 100 lb, set point 3.0 m), and rose in the turns by about as much as the
  # tow load fell: a steady depth error in proportion to the load, the mark of a depth loop without
  # integral action (fixed below). The gain sets how far the RMV sinks per unit of down force; the ballast
  # (mass at the fixed CG; the trials' ballast was set by hand and not logged) where it floats under none.
  - {key: vehicle.control.depth.kp, initial: 0.4, lower: 0.05, upper: 2.0}
  - {key: vehicle.mass.fixed_mass_kg, initial: 4650, lower: 4300, upper: 5000}
  # The rpm governor's integral gain. The trials' engine ran faster in the turns than its set point, by 7
  # to 122 rpm, as the tow load fell (all but the power-limited case 10), and held the set point in level
  # flight: an integral slow beside the turn's minute-long load change, as a governor with droop whose
  # speed an operator trims by hand would be. The estimate's integral time (kp / ki = 1 s) held the set point
  # within 2 rpm through every turn. Pinned by the turn-maximum rpm alone (below); kp stays at its estimate.
  - {key: vehicle.propulsion.governor.ki_per_rpm_s, initial: 0.00005, lower: 0.000001, upper: 0.0002}
# Settings the fit is made with and that the calibration file carries: the depth loop without integral,
# and the equivalent screw of the contra-rotating pair with the pair's blade area. Two rotors of the
# estimate's B4-70 hold about 1.4 times the disc's area in blades; the B-series ends at 1.05. Fitted free,
# the area ratio runs to that bound (sum of squares 31.0 -> 25.5; docs/calibration.md).
fixed:
  - {key: vehicle.control.depth.ki, value: 0}
  - {key: vehicle.propulsion.propeller.wageningen_b.area_ratio, value: 1.05}
# Level flight, which the first five parameters set, and the turn-maximum rpm, which only the governor's
# integral sets (the level rpm is its set point at any integral). The other turn extremes (minimum tension
# and towfish speed, RMV depth, pitch and roll) are left out of the fit and checked as predictions
# (docs/calibration.md). sigma: the trials scatter of a level value (about 3 % in tension, speed and RMV
# depth, 1 % in rpm), and 1 % for the turn-maximum rpm.
targets:
  - {quantity: tension_top_level, sigma: 0.03}
  - {quantity: speed_level, sigma: 0.03}
  - {quantity: rpm_level, sigma: 0.01}
  - {quantity: rmv_depth_level, sigma: 0.03}
  - {quantity: rpm_turn_max, sigma: 0.01}
# The level targets' acceptance bands: every published case within 5 % in tension and towfish speed and
# 1.5 % in rpm. The least-squares optimum missed two of them by 0.2 and 0.4 % (case 6's tension, case 1's
# speed), where values within one standard error of it keep all eight cases inside; the fit then takes the
# least sum of squares that does (docs/calibration.md, "Acceptance bands").
bands:
  - {quantity: tension_top_level, within: 0.05}
  - {quantity: speed_level, within: 0.05}
  - {quantity: rpm_level, within: 0.015}
# Six parameters: BOBYQA stops short at 100 evaluations (the same fit, but not converged).
optimizer: {max_evaluations: 200, xtol_rel: 2e-3}
