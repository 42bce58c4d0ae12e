"""Contact records and threads as NumPy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Dict, Mapping, Optional, Tuple

import numpy as np

from . import _stitch

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

    from ._analysis import Analysis

__all__ = ["Record", "Thread", "CoilMeasure", "measure_coil"]

COLUMNS = ("t", "x", "y", "h", "v")


@dataclass(frozen=True)
class CoilMeasure:
    """The steady coil of a record (``analysis::coil::measure``).

    Attributes:
        omega: angular frequency of the contact point about the coil's centre.
        sense: +1 counter-clockwise, -1 clockwise.
        radius: mean distance of the contact point from the centre.
        radius_scatter: relative scatter of that distance (0 for a perfect circle).
        center: the centre ``(x, y)`` in the nozzle frame.
        periods: turns in the record.
    """

    omega: float
    sense: float
    radius: float
    radius_scatter: float
    center: Tuple[float, float]
    periods: float

    @classmethod
    def from_dict(cls, d: Optional[Mapping[str, Any]]) -> Optional["CoilMeasure"]:
        if d is None:
            return None
        return cls(
            omega=d["omega"],
            sense=d["sense"],
            radius=d["radius"],
            radius_scatter=d["radius_scatter"],
            center=(d["center"][0], d["center"][1]),
            periods=d["periods"],
        )


def _column(a: Any, name: str) -> np.ndarray:
    from ._errors import InvalidInputError

    arr = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    if arr.ndim != 1:
        raise InvalidInputError(
            f"invalid value for `{name}`: must be a 1-D array, got shape {arr.shape}"
        )
    return arr


def measure_coil(t: Any, x: Any, y: Any) -> Optional[CoilMeasure]:
    """Frequency, radius and centre of the coil a contact point describes.

    Args:
        t, x, y: the samples (1-D arrays of equal length).

    Returns:
        The coil, or ``None`` when the contact point does not circle.
    """
    return CoilMeasure.from_dict(
        _stitch.measure_coil(_column(t, "t"), _column(x, "x"), _column(y, "y"))
    )


@dataclass
class Record:
    """A contact-point record: columns ``t, x, y, h, v`` as float64 arrays.

    ``x, y`` are the contact point in the nozzle frame (``x`` along the belt's
    motion), ``h`` the fall height and ``v`` the belt speed at each sample, as in
    ``contact.csv`` and ``contact.npy``.

    Attributes:
        t, x, y, h, v: the columns.
        info: what made the record (for :func:`stitch.kinematic`: ``pattern``,
            ``belt_speed``, ``dt``).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    h: np.ndarray
    v: np.ndarray
    info: Dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_columns(cls, d: Mapping[str, np.ndarray], **info: Any) -> "Record":
        return cls(t=d["t"], x=d["x"], y=d["y"], h=d["h"], v=d["v"], info=dict(info))

    def __len__(self) -> int:
        return len(self.t)

    @property
    def columns(self) -> np.ndarray:
        """The record as an ``(n, 5)`` array, the layout of ``contact.npy``."""
        return np.column_stack([self.t, self.x, self.y, self.h, self.v])

    def to_frame(self) -> "pandas.DataFrame":
        """The record as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({c: getattr(self, c) for c in COLUMNS})

    def coil(self, last: float = 1.0 / 3.0) -> Optional[CoilMeasure]:
        """The steady coil over the last fraction ``last`` of the record (the default
        third is what ``summary.json`` reports), or ``None``."""
        n = len(self)
        k = n - int(round(n * last))
        return measure_coil(self.t[k:], self.x[k:], self.y[k:])

    def analyze(self, omega_c: Optional[float] = None, **kwargs: Any) -> "Analysis":
        """:func:`stitch.analyze` on this record (``h`` and ``v`` included)."""
        from ._analysis import analyze

        return analyze(self.t, self.x, self.y, omega_c=omega_c, h=self.h, v=self.v, **kwargs)

    def belt_trace(self) -> "tuple[np.ndarray, np.ndarray]":
        """The trace laid on the belt by the time of the last sample: the point
        laid at ``t_i`` has moved by ``V (t_last - t_i)`` along ``x`` since (the belt
        speed taken as ``v`` integrated between samples)."""
        dt = np.diff(self.t)
        travelled = np.concatenate([[0.0], np.cumsum(0.5 * (self.v[1:] + self.v[:-1]) * dt)])
        return self.x + (travelled[-1] - travelled), self.y.copy()


@dataclass
class Thread:
    """The thread at one instant (the end of a run, or a checkpoint).

    Attributes:
        time, height, belt_speed: the instant, the fall height and the belt speed.
        positions: vertex positions, ``(n, 3)`` (``z`` up; the belt at ``z = 0``).
        velocities: vertex velocities, ``(n, 3)``.
        radii: thread radius at each vertex, ``(n,)`` (the mean of the adjacent
            edges' radii, as in the VTK snapshots).
        volumes: edge volumes, ``(n - 1,)``.
        spins: edge spin rates, ``(n - 1,)``.
        lagrangian: Lagrangian coordinate of each vertex (emitted volume).
        landed: whether each vertex lies on the belt.
        dissipation_stretch, dissipation_bend, dissipation_twist: dissipation
            densities per vertex.
    """

    time: float
    height: float
    belt_speed: float
    positions: np.ndarray
    velocities: np.ndarray
    radii: np.ndarray
    volumes: np.ndarray
    spins: np.ndarray
    lagrangian: np.ndarray
    landed: np.ndarray
    dissipation_stretch: np.ndarray
    dissipation_bend: np.ndarray
    dissipation_twist: np.ndarray

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Thread":
        return cls(**d)

    def __len__(self) -> int:
        return len(self.positions)
