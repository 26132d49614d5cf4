"""thinwall: milling thin-walled parts with a support robot.

The installable distribution holds the top-level packages ``forcecoef``,
``stiffness``, ``sle_models``, ``controllers``, ``calibration_data`` and
``reports``; this small package holds what they share (errors, units, atomic
output) and the ``thinwall`` console command.
"""

__version__ = "0.1.0"
__all__ = ["__version__"]
