# 17.3 mm electromechanical cable with a ribbon/hinged fairing (est., VEHICLES.md): the trials tensions
# (about 12 kN at 100 m depth on 250 m of scope at 10 kn) are far below what a bare cable of this
# size would carry (C_n = 1.5 on 17 mm gives about 36 kN of normal drag alone), so the Aurora cases use
# a faired cable: normal drag 0.2 on the 30 mm fairing thickness, higher tangential drag; side force off (no kiting) until calibrated.
diameter_m: 0.0173
mass_kg_m: 1.6
wet_weight_N_m: 9.0
added_mass_kg_m: 0.7
loading: {law: faired, normal_drag_coeff: 0.2, thickness_m: 0.03, tangential_drag_coeff: 0.03, side_force_coeff: 0.0}
