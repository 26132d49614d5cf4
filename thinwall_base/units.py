"""Named unit conversions, so no bare factor appears inside the physics.

thinwall works in mm, N, s, MPa (N/mm^2) and tonne (t/mm^3 for density);
stiffness is N/mm, receptance mm/N. Angles are degrees at the public boundary
and radians inside; spindle speed is rpm at the boundary.
"""

import math

__all__ = [
    "RPM_TO_RAD_PER_S", "SECONDS_PER_MINUTE", "N_MM_PER_S_TO_W", "UM_PER_MM", "MM_PER_M",
    "N_PER_M_TO_N_PER_MM", "KG_PER_M3_TO_T_PER_MM3", "GPA_TO_MPA", "deg2rad", "rad2deg",
]

RPM_TO_RAD_PER_S = 2.0 * math.pi / 60.0   #: rev/min -> rad/s
SECONDS_PER_MINUTE = 60.0                  #: rev/min / SECONDS_PER_MINUTE -> rev/s
N_MM_PER_S_TO_W = 1e-3                     #: N*mm/s -> W (N*m/s)
UM_PER_MM = 1e3                            #: micrometres in one millimetre
MM_PER_M = 1e3                             #: millimetres in one metre
N_PER_M_TO_N_PER_MM = 1e-3                 #: N/m -> N/mm
KG_PER_M3_TO_T_PER_MM3 = 1e-12             #: kg/m^3 -> t/mm^3 (consistent with N, mm, s)
GPA_TO_MPA = 1e3                           #: GPa -> MPa (N/mm^2)


def deg2rad(angle_deg):
    """Degrees to radians (works on arrays). [rad]"""
    return angle_deg * (math.pi / 180.0)


def rad2deg(angle_rad):
    """Radians to degrees (works on arrays). [deg]"""
    return angle_rad * (180.0 / math.pi)
