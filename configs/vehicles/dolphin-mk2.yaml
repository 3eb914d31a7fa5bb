# DOLPHIN Mk 2 class semi-submersible tow vehicle (RMV). Estimated parameters; the derivation of every
# number is in configs/vehicles/dolphin-mk2.md. Body origin at the hull's centre of buoyancy (the loader
# places the nose so); x forward, y starboard, z down.
mass:                            # dry vehicle + entrained water + fixed ballast (tanks and fuel apart)
  fixed_mass_kg: 4493
  fixed_cg_m: [-0.017, 0.0, 0.257]
  fixed_inertia_kg_m2: [500, 22000, 22000]
hull:
  length_m: 8.5
  diameter_m: 1.0
  nose_length_m: 1.5
  tail_length_m: 2.5
  tail_diameter_m: 0.30
  axial_drag_coeff: 0.35         # on the frontal area, with appendages (near-surface drag apart)
  crossflow_drag_coeff: 1.1
  body_lift_coeff: 1.0
  body_lift_x_m: -3.0
  roll_damping_N_m_s2: 500
added_mass: {from_strips: true, roll_kg_m2: 1500}   # hull and mast strips; roll from mast and planes
tow_point_m: [-0.5, 0.0, 0.5]    # under the hull, just aft of the centre of buoyancy
mast:
  x_m: 0.5
  height_m: 4.5
  chord_m: 0.70
  thickness_m: 0.14
  lift_slope_per_rad: 1.0        # low-aspect strut with self-aligning fairing segments (calibration term)
  crossflow_drag_coeff: 1.1
  drag_coeff: 0.1
near_surface:                    # calibration terms (Froude number about 0.56 at 10 kn)
  wave_drag_coeff: 0.5
  suction_coeff: 0.0
  pitch_moment_coeff: 0.0
  decay_length_m: 2.0
foils:
  bow: {area_m2: 0.15, aspect_ratio: 2.0, lift_slope_per_rad: 2.5, stall_angle_deg: 22, drag_coeff_zero: 0.01,
        actuator: {natural_frequency_rad_s: 8.0, damping: 0.8, rate_limit_deg_s: 25, deflection_limit_deg: 25}}
  stern: {area_m2: 0.30, aspect_ratio: 2.0, lift_slope_per_rad: 2.5, stall_angle_deg: 22, drag_coeff_zero: 0.01,
          actuator: {natural_frequency_rad_s: 8.0, damping: 0.8, rate_limit_deg_s: 25, deflection_limit_deg: 25}}
  rudder: {area_m2: 0.30, aspect_ratio: 2.0, lift_slope_per_rad: 2.5, stall_angle_deg: 22, drag_coeff_zero: 0.01,
           actuator: {natural_frequency_rad_s: 8.0, damping: 0.8, rate_limit_deg_s: 25, deflection_limit_deg: 25}}
surfaces:                        # normal: lift direction at positive deflection; allocation per channel
  - {name: bow_stbd, foil: bow, position_m: [3.0, 0.70, 0.0], normal: [0, 0, 1], allocation: {roll: 0.5, depth: 1.0}}
  - {name: bow_port, foil: bow, position_m: [3.0, -0.70, 0.0], normal: [0, 0, 1], allocation: {roll: -0.5, depth: 1.0}}
  - {name: stern_stbd, foil: stern, position_m: [-3.6, 0.75, 0.0], normal: [0, 0, 1], allocation: {pitch: 1.0}}
  - {name: stern_port, foil: stern, position_m: [-3.6, -0.75, 0.0], normal: [0, 0, 1], allocation: {pitch: 1.0}}
  - {name: rudder, foil: rudder, position_m: [-3.6, 0.0, 0.75], normal: [0, 1, 0], allocation: {yaw: -1.0}}
propulsion:
  propeller:                     # equivalent single screw for the contra-rotating pair
    diameter_m: 0.70
    rotors: 1
    contra_rotating: true
    wageningen_b: {blades: 4, area_ratio: 0.70, pitch_ratio: 1.0}
    wake_fraction: 0.20
    thrust_deduction: 0.15
    crossflow_loss: 0.5
    position_m: [-4.4, 0.0, 0.0]
  engine:
    power_curve:                 # 350 hp at 2700 rpm (manufacturer-style curve, est.)
      rpm: [800, 1200, 1600, 2000, 2400, 2700, 2800]
      power_kW: [55, 95, 145, 195, 240, 261, 261]
    gear_ratio: 2.7
    efficiency: 0.95
    shaft_inertia_kg_m2: 8.0
    sfc_kg_kWh: 0.25
  governor: {rpm_setpoint: 2437, kp_per_rpm: 0.002, ki_per_rpm_s: 0.002}
tanks:
  - {name: bow, position_m: [2.8, 0.0, 0.1], capacity_m3: 0.2, fill: 0.5}
  - {name: stern, position_m: [-3.2, 0.0, 0.1], capacity_m3: 0.2, fill: 0.5}
fuel: {volume_m3: 0.75, fill: 0.5, density_kg_m3: 800, position_m: [0.3, 0.0, 0.25]}
control:
  depth_setpoint_m: 3.0
  pitch_setpoint_deg: 0
  roll_setpoint_deg: 0
  roll: {kp: 1.0, ki: 0.2, kd: 0.3, integrator_limit_deg: 10}
  pitch: {kp: 1.5, ki: 0.3, kd: 1.0, integrator_limit_deg: 20}
  depth: {kp: 0.15, ki: 0.03, kd: 0.3, integrator_limit_deg: 20}
  yaw: {kp: 1.0, ki: 0.02, kd: 2.0, integrator_limit_deg: 10}
guidance: {heading_deg: 0}
limits: {roll_deg: 45}
