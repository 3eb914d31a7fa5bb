# ORACLES.md 2: the same cable with no body hangs straight at the critical angle, 15.10 deg at 6 kn.
name: oracle-critical-angle
cable: {include: ../cables/bare-17mm.yaml, length_m: 1000, links: 100}
end_body: {type: none}
tow_point: {motion: straight, speed_m_s: 3.084}
simulation: {duration_s: 600, integrator: rk4, step_s: 0.02}
output: {rate_hz: 1}
