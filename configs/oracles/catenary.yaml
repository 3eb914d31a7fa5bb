# ORACLES.md 3: inextensible catenary, 200 m of cable between the tow point and an anchor 160 m away and
# 40 m deeper, in still water; drag only damps the motion toward the static shape.
name: oracle-catenary
cable: {include: ../cables/bare-17mm.yaml, length_m: 200, links: 100}
end_body:
  type: fixed
  fixed: {position_m: [160.0, 0.0, 40.0]}
tow_point: {motion: straight, speed_m_s: 0.0}
initial: {shape: arc}
simulation: {duration_s: 400, integrator: rk4, step_s: 0.01}
output: {rate_hz: 1}
