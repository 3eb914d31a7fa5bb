# Issue 9's maneuver: the steady-tow oracle's 1000 m bare cable and 0.736 m sphere (100 links) towed at
# 6 kn (3.084 m/s), one full 589 m diameter circle to starboard from t = 100 s, then straight to 2400 s.
name: turn-1000m
include: ../oracles/steady_tow_1000m.yaml
tow_point:
  motion: turn
  speed_m_s: 3.084
  turn: {diameter_m: 589, direction: starboard, start_s: 100, angle_deg: 360}
simulation: {duration_s: 2400, integrator: esdirk3, step_s: null, jacobian_refresh_steps: null}
output: {rate_hz: 1, shape_interval_s: 100}
