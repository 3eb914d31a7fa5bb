# ORACLES.md 3: still water, the sphere hangs straight down; T_top = W_b + w L = 6686.35 + 8.89 * 1000 N.
name: oracle-vertical-hang
cable: {include: ../cables/bare-17mm.yaml, length_m: 1000, links: 100}
end_body:
  type: sphere
  sphere: {mass_kg: 1135, added_mass_kg: 107, wet_weight_N: 6686.35, drag_coeff: 0.77, diameter_m: 0.736}
tow_point: {motion: straight, speed_m_s: 0.0}
initial: {shape: straight, angle_deg: 80}
simulation: {duration_s: 600, integrator: rk4, step_s: 0.02}
output: {rate_hz: 1}
