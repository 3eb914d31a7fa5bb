# The infinitely large tow vehicle (the former default): the Aurora towfish on 250 m of faired cable behind a prescribed tow point at 10 kn,
# 100 m depth set point, a steady tow and then one 250 m diameter turn to starboard.
# The cable's calibrated drag comes from the calibration of the whole system (its vehicle keys do not apply).
name: prescribed-aurora-turn
calibration: calibration/trials-1998.yaml
cable:
  include: cables/faired-17mm.yaml
  length_m: 250
  links: 50
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  control: {depth_setpoint_m: 100}
tow_point:
  motion: turn
  speed_kn: 10
  heading_deg: 0
  depth_m: 3.0
  turn: {diameter_m: 250, direction: starboard, start_s: 60, angle_deg: 360}
simulation:
  duration_s: 300
  integrator: esdirk3  # implicit, error-controlled: tolerances, never a step (docs/implicit.md)
output:
  rate_hz: 10
  shape_interval_s: 10
