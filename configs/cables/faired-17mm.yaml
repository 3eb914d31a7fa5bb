# 17.3 mm electromechanical cable with a ribbon/hinged fairing (est., VEHICLES.md: "about 0.2 on its
# thickness"). Not calibrated: trimmed at the trials' depths it gives about 47 to 66 % of the trials
# tensions (configs/vehicles/aurora.md, open points), the bare cable 109 to 139 %. Side force off (no
# kiting) until calibrated on the trials cases.
diameter_m: 0.0173
mass_kg_m: 1.6
wet_weight_N_m: 9.0
added_mass_kg_m: 0.7
loading: {law: faired, normal_drag_coeff: 0.2, thickness_m: 0.03, tangential_drag_coeff: 0.03, side_force_coeff: 0.0}
