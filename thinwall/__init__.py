"""thinwall: milling thin-walled parts with a support robot.

The installable distribution holds the top-level packages ``forcecoef``,
``stiffness``, ``sle_models``, ``controllers``, ``calibration_data`` and
``reports`` on the ground package ``thinwall_base`` (errors, units, atomic
output, JSON encoding); this package is the roof: the ``thinwall`` command,
the pipelines and the public API.
"""

from thinwall_base import __version__

__all__ = ["__version__"]
