"""``stitch.run``: a scenario run, its result and its progress report."""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np

from . import _stitch
from ._errors import Interrupted, StepFailedError
from ._record import CoilMeasure, Record, Thread

__all__ = ["run", "RunResult", "scenario", "scenario_toml", "ProgressCallback"]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
#: ``callback(done, total, message)``: steps done, steps in the run, what it is doing
#: (``"t = 12.3"``). Called every 200 steps from the thread running the scenario.
ProgressCallback = Callable[[int, int, str], None]


@dataclass
class RunResult:
    """The outcome of :func:`stitch.run` (or of :func:`stitch.load` on a run's
    directory).

    Attributes:
        record: the contact record (also as :attr:`t`, :attr:`x`, :attr:`y`,
            :attr:`h`, :attr:`v`).
        summary: the run's summary, the contents of ``summary.json`` (provenance,
            fluid groups, final state, counters, ``coil`` over the last third).
        config: the scenario as run, every default filled in.
        thread: the thread at the end (``None`` when loaded from a directory without
            ``checkpoint.json``).
        out: the output directory, if any.
        failure: why the run stopped early (a failed step, an interruption), or
            ``None``.
        interrupted: whether it was stopped by Ctrl-C or its ``cancel`` event.
        analysis: the contents of ``analysis.json`` when loaded from a directory that
            has one (``stitch analyze`` writes it).
    """

    record: Record
    summary: Dict[str, Any]
    config: Dict[str, Any]
    thread: Optional[Thread]
    out: Optional[Path] = None
    failure: Optional[str] = None
    interrupted: bool = False
    analysis: Optional[Dict[str, Any]] = field(default=None, repr=False)

    @property
    def t(self) -> np.ndarray:
        """Sample times."""
        return self.record.t

    @property
    def x(self) -> np.ndarray:
        """Contact point along the belt's motion, nozzle frame."""
        return self.record.x

    @property
    def y(self) -> np.ndarray:
        """Contact point across the belt, nozzle frame."""
        return self.record.y

    @property
    def h(self) -> np.ndarray:
        """Fall height at each sample."""
        return self.record.h

    @property
    def v(self) -> np.ndarray:
        """Belt speed at each sample."""
        return self.record.v

    @property
    def coil(self) -> Optional[CoilMeasure]:
        """The steady coil over the last third of the record, as in ``summary.json``
        (``None`` when the contact point does not circle)."""
        return CoilMeasure.from_dict(self.summary.get("coil"))

    @property
    def omega_c(self) -> Optional[float]:
        """The coiling frequency over the last third of the record, or ``None``."""
        c = self.coil
        return None if c is None else c.omega

    def __repr__(self) -> str:
        state = "interrupted" if self.interrupted else ("failed" if self.failure else "done")
        return (
            f"RunResult({state}, t = {self.summary.get('final_time', float('nan')):.1f}, "
            f"{len(self.record)} samples, out={str(self.out) if self.out else None!r})"
        )


class _Bar:
    """A progress bar: tqdm's (``tqdm.auto``, so a widget in notebooks) when tqdm is
    installed, else one line on standard error rewritten at most twice a second."""

    def __init__(self) -> None:
        self._last = 0.0
        self._total = 0
        self._tqdm: Any = None
        self._make: Optional[Callable[[int], Any]] = None
        try:
            from tqdm.auto import tqdm  # type: ignore[import-untyped]

            self._make = lambda total: tqdm(total=total, unit="step", dynamic_ncols=True)
        except ImportError:
            pass

    def __call__(self, done: int, total: int, message: str) -> None:
        self._total = total
        if self._make is not None:
            if self._tqdm is None:
                self._tqdm = self._make(total)
            self._tqdm.set_postfix_str(message, refresh=False)
            self._tqdm.update(done - self._tqdm.n)
            return
        now = time.monotonic()
        if now - self._last < 0.5 and done < total:
            return
        self._last = now
        frac = done / total if total else 0.0
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] {done}/{total} steps  {message}   ")
        sys.stderr.flush()

    def close(self, done: Optional[int] = None, message: str = "") -> None:
        """End the bar, at ``done`` steps (the run's count) when given."""
        if done is not None and (self._tqdm is not None or self._make is None):
            self._last = 0.0
            self(done, self._total, message)
        if self._tqdm is not None:
            self._tqdm.close()
        elif self._make is None:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _source(sc: ScenarioLike) -> Dict[str, Any]:
    if isinstance(sc, Mapping):
        return {"table": dict(sc)}
    if isinstance(sc, (str, os.PathLike)):
        return {"path": os.fspath(sc)}
    raise TypeError(
        f"scenario must be a path or a dict with the scenario file's tables, "
        f"not {type(sc).__name__}"
    )


def scenario(source: Optional[ScenarioLike] = None) -> Dict[str, Any]:
    """The scenario with every default filled in, as a dict with the structure of a
    scenario file (tables ``fluid``, ``setup``, ``numerics``, ``output``, ``ramp``).

    Args:
        source: a scenario file, a (partial) dict, or ``None`` for the defaults.

    Raises:
        InvalidInputError, ParseError, FileError: as :func:`run` would.
    """
    if source is None:
        return _stitch.scenario_dict()
    return _stitch.scenario_dict(**_source(source))


def scenario_toml(source: Optional[ScenarioLike] = None) -> str:
    """The text of the scenario file for ``source`` (see :func:`scenario`), every
    default filled in: what ``stitch run`` needs to run the same scenario."""
    if source is None:
        return _stitch.scenario_text()
    return _stitch.scenario_text(**_source(source))


def run(
    scenario: ScenarioLike,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    progress: Union[bool, ProgressCallback, None] = None,
    cancel: Any = None,
    plots: bool = True,
) -> RunResult:
    """Run a scenario, as ``stitch run CONFIG.toml --out DIR`` does.

    The computation runs in the library with the GIL released: threads can run
    several scenarios at once. The results are those of the command line, bit for
    bit.

    Args:
        scenario: a scenario file (TOML), or a dict with its structure, e.g.
            ``{"setup": {"height": 0.86, "duration": 600}}`` (missing fields take
            their defaults; see :func:`scenario`).
        out: a directory for the outputs of ``stitch run`` (``config.toml``,
            ``contact.csv``, ``contact.npy``, ``summary.json``, the VTK series, the
            checkpoint and, with ``plots``, ``thread.png``, ``contact.png``,
            ``trace.png``); ``None`` writes nothing.
        progress: ``True`` for a progress bar (tqdm's when installed), or a
            callable ``callback(done, total, message)`` called every 200 steps.
        cancel: an object with ``is_set()`` (a :class:`threading.Event`): once set,
            the run stops between two steps and returns what it has (with
            ``interrupted`` true); its outputs and a checkpoint of the state reached
            are written.
        plots: draw the PNG pictures into ``out``.

    Returns:
        The :class:`RunResult`: the contact record, the summary, the final thread.

    Raises:
        InvalidInputError, ParseError, FileError: a bad scenario (the message is the
            command line's: it names the field, or the file and line).
        StepFailedError: a time step failed; the outputs so far are written and the
            exception's ``result`` holds the run up to the failure.
        Interrupted: Ctrl-C; the outputs so far and a checkpoint of the state reached
            are written, and the exception's ``result`` holds the run.
    """
    src = _source(scenario)
    bar: Optional[_Bar] = None
    callback: Optional[ProgressCallback] = None
    if progress is True:
        bar = _Bar()
        callback = bar
    elif callable(progress):
        callback = progress
    elif progress not in (None, False):
        raise TypeError("progress must be True, False, None or a callable")
    try:
        raw = _stitch.run(
            out=None if out is None else os.fspath(out),
            progress=callback,
            cancel=cancel,
            plots=plots,
            **src,
        )
    except BaseException:
        if bar is not None:
            bar.close()
        raise
    if bar is not None:
        s = raw["summary"]
        bar.close(s["stats"]["steps"], f"t = {s['final_time']:.1f}")
    error = raw["error"]
    result = RunResult(
        record=Record.from_columns(raw["record"]),
        summary=raw["summary"],
        config=raw["config"],
        thread=Thread.from_dict(raw["thread"]),
        out=None if out is None else Path(out),
        failure=raw["failure"],
        interrupted=bool(raw["cancelled"]) or isinstance(error, KeyboardInterrupt),
    )

    def where(what: str) -> str:
        return "" if out is None else f" (outputs so far and {what} are in {os.fspath(out)})"

    if isinstance(error, KeyboardInterrupt):
        raise Interrupted(f"{result.failure}{where('a checkpoint of the state reached')}", result)
    if error is not None:
        # Raised by the progress callback or the cancel event: the run stopped, its
        # outputs are written; the exception goes on.
        raise error
    if result.failure is not None and not result.interrupted:
        e = StepFailedError(f"{result.failure}{where('the last good checkpoint')}")
        e.result = result
        raise e
    return result
