"""Exceptions raised by :mod:`stitch`.

Each carries the one-line message the ``stitch`` command line prints after
``error:`` for the same mistake (it names the offending field, or the file and line).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Optional

if TYPE_CHECKING:  # pragma: no cover
    from ._run import RunResult

__all__ = [
    "StitchError",
    "InvalidInputError",
    "ParseError",
    "StepFailedError",
    "StudyError",
    "FileError",
    "Interrupted",
]


class StitchError(Exception):
    """Base class of every error raised by the stitch library."""


class InvalidInputError(StitchError, ValueError):
    """A value out of range or inconsistent; the message names the field, e.g.
    ``invalid value for `setup.height`: must be a positive number, got -1``."""


class ParseError(StitchError, ValueError):
    """A scenario, record or table that cannot be read (file, line and cause)."""


class StepFailedError(StitchError, RuntimeError):
    """A time step failed (a non-finite or runaway state, a non-positive pivot).

    Raised by :func:`stitch.run` after the outputs so far were written;
    :attr:`result` holds the run up to the failure.
    """

    result: Optional["RunResult"] = None


class StudyError(StitchError, RuntimeError):
    """A part of a study (a convergence case, a phase of line AB) failed."""


class FileError(StitchError, OSError):
    """A file could not be read or written (the message names its path)."""


class Interrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C (``SIGINT``) between two time steps.

    Its outputs so far, and a checkpoint of the state reached, were written before
    this was raised; :attr:`result` holds the run up to the interruption. It is a
    :class:`KeyboardInterrupt`, so a script still stops.
    """

    def __init__(self, message: str, result: "RunResult") -> None:
        super().__init__(message)
        self.result = result
