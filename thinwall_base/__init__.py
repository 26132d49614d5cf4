"""The ground floor of thinwall: errors, units, atomic outputs and JSON encoding.

It imports nothing of the other thinwall packages, so every one of them can
import it (``forcecoef``, ``stiffness``, ``sle_models``, ``controllers``,
``calibration_data``, ``reports`` and the ``thinwall`` command on top). The
name carries the distribution's prefix so that it cannot clash with another
package on the registry.
"""

__version__ = "0.1.0"
__all__ = ["__version__"]
