"""stitch: the fluid-mechanical sewing machine, from Python.

A Discrete Viscous Threads simulator of a viscous thread falling from a nozzle onto
a moving belt, with the analysis that names the patterns it lays down. This package
drives the Rust library directly (not the command line): runs release the GIL, and
their results are those of ``stitch run``, bit for bit.

>>> import stitch
>>> res = stitch.run({"setup": {"height": 0.86, "duration": 600}})  # doctest: +SKIP
>>> res.omega_c                                                     # doctest: +SKIP
1.00...
>>> rec = stitch.kinematic("meanders", omega_c=1.0)
>>> stitch.analyze(rec, omega_c=1.0).label
'meanders'

Functions: :func:`run`, :func:`load`, :func:`analyze`, :func:`kinematic`,
:func:`scenario`, :func:`scenario_toml`, :func:`measure_coil`, :func:`presets`.
Errors derive from :class:`StitchError` and carry the command line's messages.
See ``docs/guide/python.md``.
"""

from ._analysis import Analysis, analyze, kinematic, presets
from ._errors import (
    FileError,
    Interrupted,
    InvalidInputError,
    ParseError,
    StepFailedError,
    StitchError,
    StudyError,
)
from ._load import Job, Sweep, load
from ._record import CoilMeasure, Record, Thread, measure_coil
from ._run import ProgressCallback, RunResult, run, scenario, scenario_toml
from ._stitch import __version__

__all__ = [
    "__version__",
    "run",
    "load",
    "analyze",
    "kinematic",
    "presets",
    "scenario",
    "scenario_toml",
    "measure_coil",
    "RunResult",
    "Record",
    "Thread",
    "CoilMeasure",
    "Analysis",
    "Sweep",
    "Job",
    "ProgressCallback",
    "StitchError",
    "InvalidInputError",
    "ParseError",
    "StepFailedError",
    "StudyError",
    "FileError",
    "Interrupted",
]
