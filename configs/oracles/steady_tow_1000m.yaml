# ORACLES.md 1: 1000 m bare cable, 100 links, 0.736 m sphere, 3.084 m/s (6 kn).
# Oracle: T_top 12113.22 N, phi_top 15.12 deg, layback 928.16 m, depth 329.44 m, T0 6874.38 N.
name: oracle-steady-tow
cable: {include: ../cables/bare-17mm.yaml, length_m: 1000, links: 100}
end_body:
  type: sphere
  sphere: {mass_kg: 1135, added_mass_kg: 107, wet_weight_N: 6686.35, drag_coeff: 0.77, diameter_m: 0.736}
tow_point: {motion: straight, speed_m_s: 3.084}
simulation: {duration_s: 1200, integrator: ros2, step_s: 0.1, jacobian_refresh_steps: 8}
output: {rate_hz: 1, shape_interval_s: 100}
