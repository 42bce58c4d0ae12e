"""``stitch.analyze`` and ``stitch.kinematic``: the pattern analysis of contact
records and the paper's kinematic model."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _stitch
from ._record import Record, _column

__all__ = ["analyze", "kinematic", "presets", "Analysis"]


@dataclass
class Analysis:
    """The sliding-window analysis of a record (what ``stitch analyze`` writes to
    ``analysis.json`` and ``spectra.csv``).

    Attributes:
        label: the overall pattern label (the most frequent window label).
        label_fraction: the fraction of windows carrying it.
        label_counts: windows per label.
        labels: the label of each window.
        windows: each window as in ``analysis.json``: ``t_start``, ``t_end``,
            ``h``, ``v``, ``omega_c``, ``label``, ``score``, ``std_x``, ``std_y``,
            ``phase_reference``, ``peaks_x``, ``peaks_y`` (peaks are dicts with
            ``omega``, ``amplitude``, ``phase`` and ``omega_over_omega_c``).
        omega: the frequencies of the spectra's bins, ``k * d_omega``.
        amp_x, amp_y: amplitude spectra of x and y, ``(windows, bins)``.
        d_omega: the bin width.
        data: the whole ``analysis.json`` content (parameters, ``dt``, ...).
    """

    label: str
    label_fraction: float
    label_counts: Dict[str, int]
    labels: List[str]
    windows: List[Dict[str, Any]]
    omega: np.ndarray
    amp_x: np.ndarray
    amp_y: np.ndarray
    d_omega: float
    data: Dict[str, Any] = field(repr=False)

    @property
    def peaks_x(self) -> List[List[Dict[str, Any]]]:
        """The peaks of x of each window, by decreasing amplitude."""
        return [w["peaks_x"] for w in self.windows]

    @property
    def peaks_y(self) -> List[List[Dict[str, Any]]]:
        """The peaks of y of each window, by decreasing amplitude."""
        return [w["peaks_y"] for w in self.windows]

    def peak_frequencies(self, axis: str = "x", window: int = -1) -> np.ndarray:
        """The frequencies of the peaks of ``axis`` (``"x"`` or ``"y"``) in one window
        (default: the last), by decreasing amplitude."""
        if axis not in ("x", "y"):
            raise ValueError("axis must be 'x' or 'y'")
        return np.array([p["omega"] for p in self.windows[window][f"peaks_{axis}"]])


def analyze(
    t: Any,
    x: Any = None,
    y: Any = None,
    omega_c: Optional[float] = None,
    *,
    h: Any = None,
    v: Any = None,
    coiling: Optional[Union[str, "os.PathLike[str]"]] = None,
    window: int = 2000,
    hop: int = 500,
    peak_threshold: float = 0.04,
    max_peaks: int = 8,
    noise_floor_factor: float = 8.0,
    rest_amplitude: Optional[float] = None,
    planar_rest_amplitude: Optional[float] = None,
) -> Analysis:
    """Spectra, peaks and pattern labels of a contact record, as ``stitch analyze``.

    Windows of ``window`` samples start every ``hop`` samples; each gets Hann-windowed
    spectra of x and y, their peaks and the label of the closest spectral signature of
    the paper's table (see ``docs/guide/analysis.md``).

    Args:
        t, x, y: the record (1-D arrays, ``t`` uniformly sampled), or a
            :class:`Record` / :class:`RunResult` as ``t`` alone.
        omega_c: the steady-coiling frequency the signatures are expressed in;
            without it (and without ``coiling``) the labels that need it are not
            given.
        h, v: fall height and belt speed per sample (default: zeros, or the record's).
        coiling: a coiling curve (``coiling.csv``, columns ``h,omega``) interpolated
            at each window's mean ``h`` instead of a constant ``omega_c``.
        window, hop, peak_threshold, max_peaks, noise_floor_factor: the analysis
            parameters (the command line's defaults).
        rest_amplitude, planar_rest_amplitude: the catenary thresholds (default: the
            classifier's).

    Returns:
        The :class:`Analysis`.

    Raises:
        InvalidInputError: a bad parameter, a record shorter than one window, or one
            not uniformly sampled (the command line's messages).
        ParseError, FileError: an unreadable ``coiling`` file.
    """
    if x is None and y is None:
        rec = getattr(t, "record", t)
        if not isinstance(rec, Record):
            raise TypeError("give t, x, y arrays or a Record / RunResult")
        t, x, y = rec.t, rec.x, rec.y
        h = rec.h if h is None else h
        v = rec.v if v is None else v
    elif x is None or y is None:
        raise TypeError("give t, x and y")
    tc = _column(t, "t")
    zeros = np.zeros_like(tc)
    raw = _stitch.analyze(
        tc,
        _column(x, "x"),
        _column(y, "y"),
        zeros if h is None else _column(h, "h"),
        zeros if v is None else _column(v, "v"),
        omega_c=omega_c,
        coiling=None if coiling is None else os.fspath(coiling),
        window=window,
        hop=hop,
        peak_threshold=peak_threshold,
        max_peaks=max_peaks,
        noise_floor_factor=noise_floor_factor,
        rest_amplitude=rest_amplitude,
        planar_rest_amplitude=planar_rest_amplitude,
    )
    a = raw["analysis"]
    amp_x = raw["amp_x"]
    return Analysis(
        label=a["label"],
        label_fraction=a["label_fraction"],
        label_counts=a["label_counts"],
        labels=[w["label"] for w in a["windows"]],
        windows=a["windows"],
        omega=np.arange(amp_x.shape[1]) * raw["d_omega"],
        amp_x=amp_x,
        amp_y=raw["amp_y"],
        d_omega=raw["d_omega"],
        data=a,
    )


def kinematic(
    pattern: str,
    omega_c: float = 1.0,
    belt_speed: Optional[float] = None,
    *,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    height: float = 1.0,
    noise: float = 0.0,
    seed: int = 1,
) -> Record:
    """A synthetic contact record from the paper's kinematic model, as
    ``stitch kinematic``.

    Args:
        pattern: a preset (see :func:`presets`): ``translated_coiling``,
            ``meanders``, ``alternating_loops``, ``double_coiling``,
            ``double_meanders``, ``stretched_coiling``, ``w_pattern``, ``side_kicks``,
            ``catenary``.
        omega_c: the steady-coiling frequency (the presets' frequencies are multiples
            of it).
        belt_speed: the belt speed (default: the paper's table value, rescaled to
            ``omega_c``).
        duration: the record's length (default: 6000 sampling steps).
        dt: the sampling step (default ``0.141 / omega_c``: a 2000-sample window
            spans 15 periods of ``omega_c / 3``).
        height: the value of the ``h`` column.
        noise: standard deviation of Gaussian noise added to x and y.
        seed: the noise's seed.

    Returns:
        A :class:`Record` whose ``info`` holds ``pattern``, ``belt_speed``, ``dt``.

    Raises:
        InvalidInputError: an unknown pattern or a bad value (the message names the
            command line's option, e.g. ``--omega-c``).
    """
    raw = _stitch.kinematic(
        pattern,
        omega_c=omega_c,
        belt_speed=belt_speed,
        duration=duration,
        dt=dt,
        height=height,
        noise=noise,
        seed=seed,
    )
    return Record.from_columns(
        raw["record"], pattern=raw["pattern"], belt_speed=raw["belt_speed"], dt=raw["dt"]
    )


def presets() -> List[str]:
    """The names of the kinematic presets (also pattern labels)."""
    return list(_stitch.presets())
