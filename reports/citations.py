"""How the report cites its sources: by author and title, never by a file name.

``calibration_data`` names the thesis with the file it was transcribed from;
the report replaces that with the full reference, so a caption pasted into a
colleague's document points to the publication.
"""

from __future__ import annotations

import re

__all__ = ["THESIS_REFERENCE", "PAPER_D2_REFERENCE", "cite"]

#: The thesis every shipped table comes from.
THESIS_REFERENCE = ('P. L. Fomo Kengne, "Active form error control during robotic assisted milling", '
                    "PhD thesis")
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
