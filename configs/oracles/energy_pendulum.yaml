# ORACLES.md 4: fluid loads off, a 100 m cable with the sphere swings from 30 deg below the horizontal
# under its wet weight; cable + body mechanical energy is conserved.
name: oracle-energy-pendulum
environment: {fluid_loads: false}
cable: {include: ../cables/bare-17mm.yaml, length_m: 100, links: 20}
end_body:
  type: sphere
  sphere: {mass_kg: 1135, added_mass_kg: 107, wet_weight_N: 6686.35, drag_coeff: 0.77, diameter_m: 0.736}
tow_point: {motion: straight, speed_m_s: 0.0}
initial: {shape: straight, angle_deg: 30}
simulation: {duration_s: 20, integrator: rk4, step_s: 0.002, constraint_rate_per_s: 0}
output: {rate_hz: 10}
