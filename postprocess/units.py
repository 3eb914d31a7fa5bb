"""Display units shared by the towsim plots, as the C++ summaries show them (engine/towsim/study/units.hpp).

si: as stored (N, m, m/s, rad); trials: force in lbf, speed in knots, angles in degrees.
"""
import math

_TRIALS = {"N": ("lbf", 1.0 / 4.4482216152605), "m/s": ("kn", 3600.0 / 1852.0), "rad": ("deg", 180.0 / math.pi)}


def display(units, system):
    """(shown units, scale): shown value = stored value * scale."""
    if system == "trials" and units in _TRIALS:
        return _TRIALS[units]
    return units, 1.0
