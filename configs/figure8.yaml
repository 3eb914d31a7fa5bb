# The trials maneuver: a straight leg, a 250 m diameter circle to starboard, one to port, the leg again
# (the coupled default system). Phases and the Table 1 level and turn values come from the guidance.
# studies/table1.yaml flies it beginning to port, the direction the trials' roll signs point to
# (docs/calibration.md, "The sign").
include: default.yaml
name: figure8
vehicle:
  guidance:
    mode: figure8
    turn: null
    figure8: {turn_diameter_m: 250, leg_length_m: 400, direction: starboard}
simulation: {duration_s: 420}
