# Aurora-class active towfish (VDT). Estimated parameters; the derivation of every number is in
# configs/vehicles/aurora.md. Body origin at the centre of buoyancy; x forward, y starboard, z down.
mass_kg: 530                     # 400 kg dry + entrained water
displaced_volume_m3: 0.4878      # wet weight +300 N (slightly heavy)
cg_m: [0.0, 0.0, 0.04]           # BG 0.04 m
inertia_kg_m2: [150, 350, 350]   # about the CG; Ixx includes the 2.4 m wing
added_mass:                      # hull only (strip theory); see aurora.md on the wing's share
  surge_kg: 22
  sway_kg: 460
  heave_kg: 460
  roll_kg_m2: 150
  pitch_kg_m2: 440
  yaw_kg_m2: 440
tow_point_m: [0.05, 0.0, -0.35]
hull:
  length_m: 3.2
  diameter_m: 0.5
  nose_length_m: 0.5
  tail_length_m: 0.9
  tail_diameter_m: 0.15
  axial_drag_coeff: 0.15         # on the frontal area, with sonar and fittings
  crossflow_drag_coeff: 1.1
  body_lift_coeff: 1.5
  body_lift_x_m: -1.2
  roll_damping_N_m_s2: 50
wing:                            # active depressor: positive deflection = more downforce
  position_m: [0.0, 0.0, 0.0]
  normal: [0, 0, 1]
  area_m2: 0.96
  aspect_ratio: 6.0
  lift_slope_per_rad: 4.53
  crossflow_drag_coeff: 0.0
  stall_angle_deg: 16             # C_L about 1.2 at the 15 deg limit: attached over the whole range (aurora.md)
  drag_coeff_zero: 0.012
  oswald: 0.8
  actuator: {natural_frequency_rad_s: 8.0, damping: 0.8, rate_limit_deg_s: 20, deflection_limit_deg: 15}
fin:                             # common to the four tail fins
  area_m2: 0.06
  aspect_ratio: 2.1
  lift_slope_per_rad: 2.53
  crossflow_drag_coeff: 0.56
  stall_angle_deg: 20
  drag_coeff_zero: 0.01
  oswald: 0.8
  actuator: {natural_frequency_rad_s: 8.0, damping: 0.8, rate_limit_deg_s: 30, deflection_limit_deg: 25}
fins:                            # normal: lift direction at positive deflection
  - {name: fin_stbd, position_m: [-1.35, 0.37, 0.0], normal: [0, 0, -1]}
  - {name: fin_port, position_m: [-1.35, -0.37, 0.0], normal: [0, 0, -1]}
  - {name: fin_top, position_m: [-1.35, 0.0, -0.37], normal: [0, 1, 0]}
  - {name: fin_bottom, position_m: [-1.35, 0.0, 0.37], normal: [0, 1, 0]}
control:
  depth_setpoint_m: 100
  pitch_setpoint_deg: 0
  roll_setpoint_deg: 0
  depth: {kp: 0.02, ki: 0.002, kd: 0.05, integrator_limit_deg: 15}
  pitch: {kp: 2.0, ki: 0.5, kd: 0.5, integrator_limit_deg: 20}
  roll: {kp: 1.5, ki: 0.3, kd: 0.5, integrator_limit_deg: 20}
  yaw: {kp: 2.0, kd: 0.5}
  # The fin loops' gains are for 10 kn; above it their P and D terms scale with (5.14 m/s / u)^2
  # (aurora.md, "Gain schedule"): unscheduled, the roll loop rang in a limit cycle from about 7 m/s.
  gain_schedule: {speed_m_s: 5.14, max_factor: 1}
