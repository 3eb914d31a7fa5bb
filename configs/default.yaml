# The built-in default: the coupled system of the paper. DOLPHIN Mk 2 at an engine rpm set point of
# 2437 rpm (about 10 kn), hull depth set point 3.0 m, towing the Aurora towfish at 100 m on 250 m of faired
# cable; a steady tow, then one 250 m diameter turn to starboard. The prescribed tow point (the infinitely
# large tow vehicle) stays a choice: configs/prescribed.yaml. The parameters fitted to the sea trials
# (cable drag, RMV drag, propeller pitch ratio, depth-loop gain and ballast, with the depth loop's integral
# off, and the rpm governor's integral) come from the calibration file; without that line the estimates of
# the part files apply (docs/calibration.md).
name: default-coupled-turn
calibration: calibration/trials-1998.yaml
top_end: {type: vehicle}
vehicle:
  include: vehicles/dolphin-mk2.yaml
  guidance: {heading_deg: 0, turn: {diameter_m: 250, direction: starboard, start_s: 60, angle_deg: 360}}
cable:
  include: cables/faired-17mm.yaml
  length_m: 250
  links: 50
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  control: {depth_setpoint_m: 100}
simulation:
  duration_s: 300
  integrator: esdirk3  # implicit, error-controlled: tolerances, never a step (docs/implicit.md)
output:
  rate_hz: 10
  shape_interval_s: 10
