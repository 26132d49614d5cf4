"""Virtual machining: a time-domain simulation of the supported peripheral pass.

Rung 3 of the import ladder, beside ``stability``: it reuses the force model
(``forcecoef``), the wall's modes (``stiffness``) and the contact numbers of
``stability.support``; a support controller (``controllers``, a rung above) is
passed in by the caller as an object (``simulation.contact.SupportController``).
"""

from simulation.chatter import ChatterVerdict, detect_chatter
from simulation.contact import SupportController, SupportHead
from simulation.machining import PassResult, simulate_pass
from simulation.wall import ModalWall, check_time_step

__all__ = ["simulate_pass", "PassResult", "ModalWall", "SupportHead", "SupportController", "ChatterVerdict",
           "detect_chatter", "check_time_step"]
