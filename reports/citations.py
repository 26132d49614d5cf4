"""How the report cites its sources: by author and title, never by a file name.

``calibration_data`` cites the thesis by author and title (``calibration_data._catalog.THESIS``);
:func:`cite` also rewrites the older form that named the file the tables were transcribed
from, so a caption pasted into a colleague's document always points to the publication.
"""

from __future__ import annotations

import re

from calibration_data._catalog import THESIS as THESIS_REFERENCE  # the thesis, as every table cites it

__all__ = ["THESIS_REFERENCE", "PAPER_D2_REFERENCE", "cite"]

#: Paper D.2 of the thesis.
PAPER_D2_REFERENCE = ('C. Sun, P. L. F. Kengne, A. Barrios, S. Mata, E. Ozturk, "Form error prediction in '
                      'robotic assisted milling", Procedia CIRP 82 (2019) 491-496')

#: The thesis as calibration_data names it: title in quotes, then the source file in brackets.
_THESIS_BY_FILE = re.compile(r'thesis\s+"Active form error control during robotic assisted milling"\s*'
                             r"\(seed text [^)]*\)", re.IGNORECASE)
_FILE_ONLY = re.compile(r"\s*\(seed text [^)]*\)", re.IGNORECASE)


def cite(text: str) -> str:
    """``text`` with every file-name citation of the thesis replaced by its reference. [-]"""
    return _FILE_ONLY.sub("", _THESIS_BY_FILE.sub(THESIS_REFERENCE, text))
