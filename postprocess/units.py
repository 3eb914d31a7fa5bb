"""Display units shared by the towsim plots, as the C++ summaries show them (engine/towsim/study/units.hpp).

si: as stored (N, m, m/s, rad); trials: force in lbf, speed in knots, angles in degrees; paper: the units of
the paper's Table 1 and Fig. 3 (tension in lb, angles in degrees, lengths in m, speeds in m/s).
"""
import math

_LB_PER_N = 1.0 / 4.4482216152605
_DEG_PER_RAD = 180.0 / math.pi
_SYSTEMS = {
    "trials": {"N": ("lbf", _LB_PER_N), "m/s": ("kn", 3600.0 / 1852.0), "rad": ("deg", _DEG_PER_RAD)},
    "paper": {"N": ("lbf", _LB_PER_N), "rad": ("deg", _DEG_PER_RAD)},
}


def display(units, system):
    """(shown units, scale): shown value = stored value * scale."""
    return _SYSTEMS.get(system, {}).get(units, (units, 1.0))
