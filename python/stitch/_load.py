"""``stitch.load``: the outputs of a finished run, sweep or sweep job."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _stitch
from ._errors import FileError, ParseError
from ._record import Record, Thread
from ._run import RunResult

__all__ = ["load", "Sweep", "Job"]

PathLike = Union[str, "os.PathLike[str]"]


def _json(path: Path) -> Any:
    try:
        text = path.read_text()
    except OSError as e:
        raise FileError(f"{path}: {e.strerror or e}") from e
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ParseError(f"{path}: {e}") from e


def _maybe_json(path: Path) -> Optional[Any]:
    return _json(path) if path.exists() else None


def _record(d: Path) -> Optional[Record]:
    npy = d / "contact.npy"
    if npy.exists():
        a = np.load(npy)
        if a.ndim != 2 or a.shape[1] != 5:
            raise ParseError(f"{npy}: expected an (n, 5) array of columns t, x, y, h, v")
        t, x, y, h, v = (np.ascontiguousarray(a[:, k]) for k in range(5))
        return Record(t=t, x=x, y=y, h=h, v=v)
    csv = d / "contact.csv"
    if csv.exists():
        return Record.from_columns(_stitch.read_record(os.fspath(csv)))
    return None


def _thread(d: Path) -> Optional[Thread]:
    cp = d / "checkpoint.json"
    return Thread.from_dict(_stitch.read_checkpoint(os.fspath(cp))) if cp.exists() else None


def _patterns(path: Path) -> Any:
    cols = _stitch.read_patterns(os.fspath(path))
    try:
        import pandas as pd  # type: ignore[import-untyped]
    except ImportError:
        cols["label"] = np.array(cols["label"], dtype=object)
        cols["kind"] = np.array(cols["kind"], dtype=object)
        return cols
    return pd.DataFrame(cols)


@dataclass
class Job:
    """One job of a sweep (a directory ``jobs/job-NNN-*``).

    Attributes:
        dir: the job's directory.
        job: the job (``job.json``: index, kind, start and end of its ramp, ...).
        result: ``result.json`` (status, failure, counters, label counts), or
            ``None`` while the job is unfinished.
        record: the ramp phase's contact record (``ramp/contact.csv``), or ``None``.
        thread: the thread at the ramp's last checkpoint, or ``None``.
        patterns: the job's analysis windows (``patterns.csv``) as a DataFrame (a
            dict of arrays without pandas), or ``None`` while unfinished.
    """

    dir: Path
    job: Dict[str, Any]
    result: Optional[Dict[str, Any]]
    record: Optional[Record]
    thread: Optional[Thread] = field(repr=False)
    patterns: Any = field(repr=False)


@dataclass
class Sweep:
    """A sweep, shard or merge directory (``stitch sweep`` / ``stitch merge``).

    Attributes:
        dir: the directory.
        summary: ``summary.json``: provenance, the sweep file, the jobs with their
            status and timings, label counts.
        config: the sweep file as run.
        patterns: ``patterns.csv``, one row per analysis window of every finished job
            (columns ``h, v, label, omega_x1, omega_y1, omega_c, job, t_start,
            score, kind``; missing values NaN, ``kind`` "" for a labelled window),
            as a pandas DataFrame when pandas is
            installed, else a dict of arrays.
        jobs: the summary's job entries (their ``dir`` relative to :attr:`dir`).
    """

    dir: Path
    summary: Dict[str, Any]
    config: Dict[str, Any]
    patterns: Any = field(repr=False)
    jobs: List[Dict[str, Any]] = field(repr=False)

    def job(self, index: int) -> Job:
        """Load job number ``index`` (its directory as the summary records it)."""
        for e in self.jobs:
            if e["job"]["index"] == index:
                p = Path(e["dir"])
                return _load_job(p if p.is_absolute() else self.dir / p)
        raise KeyError(f"job {index} is not in {self.dir} (missing or in another shard)")


def _load_job(d: Path) -> Job:
    patterns = d / "patterns.csv"
    return Job(
        dir=d,
        job=_json(d / "job.json"),
        result=_maybe_json(d / "result.json"),
        record=_record(d / "ramp"),
        thread=_thread(d / "ramp"),
        patterns=_patterns(patterns) if patterns.exists() else None,
    )


def load(path: PathLike) -> Union[RunResult, Sweep, Job]:
    """Load the outputs of a finished run, sweep or sweep job.

    * a run (``stitch run``, ``stitch.run(out=...)``, ``stitch demo``'s
      ``coiling/``, or any directory with ``contact.csv``): a :class:`RunResult`
      with the record (``contact.npy``, else ``contact.csv``), ``summary.json``,
      the scenario, the thread of ``checkpoint.json`` and ``analysis.json`` when
      present;
    * a sweep, shard or merge (``patterns.csv`` and a sweep's ``summary.json``): a
      :class:`Sweep` with the patterns table;
    * one job of a sweep (``job.json``): a :class:`Job`.

    Raises:
        FileError: no such directory, or none of the above.
        ParseError: a file that cannot be read.
    """
    d = Path(path)
    if not d.is_dir():
        raise FileError(f"{d}: not a directory")
    if (d / "job.json").exists():
        return _load_job(d)
    if (d / "patterns.csv").exists() and (d / "summary.json").exists():
        summary = _stitch.read_sweep_summary(os.fspath(d))
        return Sweep(
            dir=d,
            summary=summary,
            config=summary["config"],
            patterns=_patterns(d / "patterns.csv"),
            jobs=summary["jobs"],
        )
    rec = _record(d)
    if rec is None:
        raise FileError(
            f"{d}: neither a run (contact.csv), a sweep (patterns.csv and summary.json) "
            f"nor a sweep job (job.json)"
        )
    summary = _maybe_json(d / "summary.json") or {}
    stats = summary.get("stats") or {}
    failure = stats.get("failure")
    return RunResult(
        record=rec,
        summary=summary,
        config=summary.get("config", {}),
        thread=_thread(d),
        out=d,
        failure=failure,
        interrupted=bool(failure) and str(failure).startswith("interrupted"),
        analysis=_maybe_json(d / "analysis.json"),
    )

