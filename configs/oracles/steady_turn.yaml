# Steady circular turn behind a prescribed tow point (tests/test_turn_oracle.cpp): 200 m of bare 17 mm
# cable and a heavy, draggy sphere. Once steady, the cable and the sphere rotate rigidly about the turn's
# centre, and the shape is the static solution of the cable equations in the rotating frame.
name: oracle-steady-turn
cable: {include: ../cables/bare-17mm.yaml, length_m: 200, links: 100}
end_body:
  type: sphere
  sphere: {mass_kg: 500, added_mass_kg: 250, wet_weight_N: 3000, drag_coeff: 1.0, diameter_m: 1.0}
tow_point:
  motion: turn
  speed_m_s: 5
  heading_deg: 0
  depth_m: 0
  turn: {diameter_m: 250, direction: starboard, start_s: 60, angle_deg: 1440}
simulation: {duration_s: 680, integrator: esdirk3}
output: {rate_hz: 1, shape_interval_s: 10}
