"""The exceptions fuzzy_l1 raises on purpose.

Every class derives from :class:`FuzzyL1Error` and from the built-in exception that fits,
so ``except ValueError`` keeps working for callers that do not know this package.
The Rust core reports errors as a typed enum; the binding layer maps each variant to
one of these classes, by name, at the boundary.
"""

from __future__ import annotations

__all__ = [
    "FuzzyL1Error",
    "ConfigError",
    "NonFiniteError",
    "OutOfRangeError",
    "ShapeError",
    "DesignError",
    "CheckpointError",
    "ScenarioFileError",
    "FuzzyFileError",
    "OutputError",
    "InputFileError",
    "DrawError",
]


class FuzzyL1Error(Exception):
    """Base of every error fuzzy_l1 raises on purpose.

    ``field`` is the dotted name of the offending input (``"plant.A"``, ``"dt"``), or
    ``None`` when the error is not about one field.
    """

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field


class ConfigError(FuzzyL1Error, ValueError):
    """A scenario, gain or optimiser setting is invalid."""


class NonFiniteError(ConfigError):
    """A value that must be finite is NaN or infinite."""


class OutOfRangeError(ConfigError):
    """A scalar lies outside its allowed range."""


class ShapeError(ConfigError):
    """An array or list has the wrong shape or length."""


class DesignError(ConfigError):
    """The L1 controller cannot be designed for the plant (non-Hurwitz ``Am``,
    uncontrollable pair, undefined feedforward gain ``kg``)."""


class CheckpointError(FuzzyL1Error, ValueError):
    """A checkpoint file is corrupt or does not match the requested run."""


class OutputError(ConfigError):
    """An output path cannot be written safely: its folder is missing or not writable, a
    folder, link or special file is in the way, or the file there was not written by
    fuzzy_l1 (it is never replaced). Nothing was written."""


class InputFileError(ConfigError):
    """A data file cannot be read: missing, not a regular file, over the size limit, not
    UTF-8, not valid JSON or CSV, nested too deeply, or of the wrong layout. ``field``
    names the argument the file came from."""


class ScenarioFileError(ConfigError):
    """A scenario file cannot be read: TOML syntax, an unknown or misplaced key, a value
    of the wrong type, a missing section. ``path`` is the file; ``field`` the dotted key.

    (Errors found when the scenario is validated keep their own class, e.g.
    :class:`DesignError`, and also carry ``path``; their message starts with the file.)
    """

    def __init__(self, message: str, field: str | None = None, path: str | None = None) -> None:
        super().__init__(message, field)
        self.path = path


class FuzzyFileError(ScenarioFileError):
    """A fuzzy-system file (MATLAB/Octave ``.fis``, fuzzylite ``.fll``) cannot be read or
    written: syntax, an unsupported construct (Sugeno type, unknown membership function
    or method), a wrong parameter count, a rule naming a missing term, a non-finite
    number, a duplicate section, a truncated or oversized file, bytes that are not UTF-8.

    ``path`` is the file, ``line`` the 1-based line number (``None`` when the error is
    about the whole file) and ``field`` the key (``"Input1.MF2"``, ``"Rules[3]"``).
    The message starts with ``path:line:``.
    """

    def __init__(
        self,
        message: str,
        field: str | None = None,
        path: str | None = None,
        line: int | None = None,
    ):
        where = f"{path}:{line}: " if line is not None else f"{path}: "
        super().__init__(where + message, field, path)
        self.line = line


class DrawError(ConfigError):
    """A draw of an uncertainty gives an invalid scenario; ``field`` is the uncertain path
    responsible (the message shows the values drawn and the scenario's own error)."""
