# Bare armoured electromechanical cable, 17.3 mm (ORACLES.md case 1; VEHICLES.md cable estimate).
diameter_m: 0.0173
mass_kg_m: 1.12
wet_weight_N_m: 8.89
added_mass_kg_m: 0.24
loading: {law: bare, normal_drag_coeff: 1.5, tangential_drag_coeff: 0.01}
