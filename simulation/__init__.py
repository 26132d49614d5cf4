"""Virtual machining: a time-domain simulation of the supported peripheral pass.

Rung 2.5 of the import ladder, above ``forcecoef`` and ``stiffness`` and below ``sle_models``
(whose registry scores it as one more SLE model, :mod:`sle_models.simulated`) and ``stability``:
it reuses the force model (``forcecoef``); the wall's modes and the support's contact numbers are
passed in by the caller; a support controller (``controllers``, a rung above) is
passed in by the caller as an object (``simulation.contact.SupportController``).
"""

from simulation.chatter import ChatterVerdict, detect_chatter
from simulation.contact import SupportController, SupportHead
from simulation.machining import PassResult, minimum_steps_per_tooth, simulate_pass
from simulation.wall import ModalWall, check_time_step

__all__ = ["simulate_pass", "PassResult", "minimum_steps_per_tooth", "ModalWall", "SupportHead", "SupportController", "ChatterVerdict",
           "detect_chatter", "check_time_step"]
