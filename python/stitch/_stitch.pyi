"""Type stub of the native module ``stitch._stitch`` (use the ``stitch`` package)."""

from typing import Any, Dict, List, Optional

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]

def run(
    path: Optional[str] = None,
    table: Optional[Dict[str, Any]] = None,
    out: Optional[str] = None,
    progress: Optional[Any] = None,
    cancel: Optional[Any] = None,
    plots: bool = True,
) -> Dict[str, Any]: ...
def scenario_text(path: Optional[str] = None, table: Optional[Dict[str, Any]] = None) -> str: ...
def scenario_dict(
    path: Optional[str] = None, table: Optional[Dict[str, Any]] = None
) -> Dict[str, Any]: ...
def analyze(
    t: Array,
    x: Array,
    y: Array,
    h: Array,
    v: Array,
    omega_c: Optional[float] = None,
    coiling: Optional[str] = None,
    window: Optional[int] = None,
    hop: Optional[int] = None,
    peak_threshold: Optional[float] = None,
    max_peaks: Optional[int] = None,
    noise_floor_factor: Optional[float] = None,
    rest_amplitude: Optional[float] = None,
    planar_rest_amplitude: Optional[float] = None,
    source: str = "python",
) -> Dict[str, Any]: ...
def kinematic(
    pattern: str,
    omega_c: float = 1.0,
    belt_speed: Optional[float] = None,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    height: float = 1.0,
    noise: float = 0.0,
    seed: int = 1,
) -> Dict[str, Any]: ...
def presets() -> List[str]: ...
def measure_coil(t: Array, x: Array, y: Array) -> Optional[Dict[str, Any]]: ...
def read_record(path: str) -> Dict[str, Array]: ...
def read_checkpoint(path: str) -> Dict[str, Any]: ...
def read_patterns(path: str) -> Dict[str, Any]: ...
def read_sweep_summary(dir: str) -> Dict[str, Any]: ...
