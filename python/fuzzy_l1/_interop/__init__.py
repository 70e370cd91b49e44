"""Readers and writers of fuzzy-system files: MATLAB/Octave ``.fis`` and fuzzylite
``.fll``.

Both work on a neutral *description*, a plain dict (see :mod:`._describe`), which is
what :class:`fuzzy_l1.FuzzyGain` builds from and compiles into the core; nothing here
knows about gain schedules.
"""

from ._describe import check_description
from .fis import dumps_fis, loads_fis, read_fis, write_fis
from .fll import dumps_fll, loads_fll, read_fll, write_fll

__all__ = [
    "check_description",
    "dumps_fis",
    "loads_fis",
    "read_fis",
    "write_fis",
    "dumps_fll",
    "loads_fll",
    "read_fll",
    "write_fll",
]
