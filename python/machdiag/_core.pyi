"""Type stubs of machdiag's Rust extension module (docstrings with units are on the
functions themselves: help(machdiag.diagnose))."""
from os import PathLike
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[npt.NDArray[np.float64], npt.NDArray[np.float32], Sequence[float]]
FloatArray = npt.NDArray[np.float64]

class Bearing:
    """Rolling-element bearing geometry (mm, degrees)."""
    def __init__(self, balls: int, ball_diameter_mm: float, pitch_diameter_mm: float,
                 contact_angle_deg: float = 0.0) -> None: ...
    @staticmethod
    def named(name: str) -> "Bearing": ...
    @property
    def balls(self) -> int: ...
    @property
    def ball_diameter_mm(self) -> float: ...
    @property
    def pitch_diameter_mm(self) -> float: ...
    @property
    def contact_angle_deg(self) -> float: ...
    @property
    def name(self) -> Optional[str]: ...

BearingLike = Union[str, Bearing]

def catalog() -> List[str]: ...
def fault_frequencies(bearing: BearingLike, shaft_hz: float) -> Dict[str, float]:
    """Keys shaft, bpfi, bpfo, ftf, bsf, ball_fault (Hz)."""

class Diagnosis:
    @property
    def verdict(self) -> str:
        """healthy, inner_race, outer_race, ball, multiple or no_signal."""
    @property
    def margin(self) -> Optional[float]: ...
    @property
    def indicators(self) -> Dict[str, float]: ...
    @property
    def faults(self) -> List[str]: ...
    @property
    def evidence(self) -> List[Dict[str, Any]]: ...
    @property
    def warnings(self) -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    def plot(self, path: Union[str, PathLike], unit: Optional[str] = None) -> None: ...

def diagnose(x: ArrayLike, fs: float, *, bearing: Optional[BearingLike] = None,
             rpm: Optional[float] = None, shaft_hz: Optional[float] = None,
             rpm_range: Optional[Tuple[float, float]] = None,
             speed_uncertainty: float = 0.02, source: Optional[str] = None,
             kurtogram: bool = True, healthy: Optional[ArrayLike] = None,
             healthy_rpm: Optional[float] = None,
             false_alarm: float = 0.01) -> Diagnosis: ...

def feature_plot(x: ArrayLike, fs: float, feature: Union[str, Sequence[str], None] = None,
                 n_min: int = 2, n_max: Optional[int] = None,
                 band_hz: Optional[Tuple[float, float]] = None) -> Dict[str, np.ndarray]: ...
def preprocess(x: ArrayLike, fs: float, *, decimate: int = 1, whiten: bool = False,
               band_hz: Optional[Tuple[float, float]] = None, derivative: int = 0,
               remove_mean: bool = True, rectify: bool = True) -> Tuple[FloatArray, float]: ...
def welch(x: ArrayLike, fs: float, nperseg: int = 256) -> Tuple[FloatArray, FloatArray]: ...
def envelope_spectrum(x: ArrayLike, fs: float, band_hz: Optional[Tuple[float, float]] = None,
                      max_hz: Optional[float] = None) -> Tuple[FloatArray, FloatArray]: ...
def kurtogram(x: ArrayLike, fs: float, levels: Optional[int] = None) -> Dict[str, Any]: ...
def spectral_kurtosis(x: ArrayLike, fs: float, nperseg: int = 256) -> Tuple[FloatArray, FloatArray]: ...

@overload
def read_recording(path: Union[str, PathLike], *, format: Optional[str] = None,
                   column: Optional[str] = None, variable: Optional[str] = None,
                   channel: int = 0,
                   return_rpm: Literal[False] = False) -> Tuple[FloatArray, Optional[float]]: ...
@overload
def read_recording(path: Union[str, PathLike], *, format: Optional[str] = None,
                   column: Optional[str] = None, variable: Optional[str] = None,
                   channel: int = 0, return_rpm: Literal[True]
                   ) -> Tuple[FloatArray, Optional[float], Optional[float]]: ...

def simulate_bearing(bearing: str = "mb-er16k", fault: Union[str, Sequence[str], None] = None, *,
                     width_mm: Optional[float] = None, depth_mm: Optional[float] = None,
                     location_deg: float = 0.0, speed_hz: float = 35.0, load_n: float = 110.0,
                     duration_s: float = 1.0, fs: float = 76800.0, settle_s: float = 0.05,
                     structure: str = "rig", noise_m_s2: float = 1.5e-3, noise_seed: int = 1,
                     rough: Union[str, Sequence[str], None] = None, rough_rms_um: float = 1.0,
                     rough_correlation_mm: float = 0.3, rough_seed: int = 1,
                     clearance_mm: float = 0.0, shaft_mass_kg: float = 0.0,
                     cage: str = "ideal",
                     solver: str = "lawson-ssprk43", rtol: float = 1e-6,
                     atol_scale: float = 1.0) -> Dict[str, Any]: ...

def motor_startup(duration_s: float = 1.5, fs: float = 10000.0,
                  params: Optional[Dict[str, float]] = None) -> Dict[str, Any]: ...
def motor_parameters() -> Dict[str, float]: ...
def observability(sensors: Optional[Sequence[str]] = None, params: Optional[Sequence[str]] = None, *,
                  exclude: Optional[Sequence[str]] = None, duration_s: float = 1.2,
                  step_s: float = 0.01, tolerance: float = 1e-9,
                  scaled: bool = True) -> Dict[str, Any]: ...

def ekf_track(t: ArrayLike, measurements: Dict[str, ArrayLike], params: Optional[Sequence[str]] = None, *,
              initial: Optional[Dict[str, float]] = None, noise: Optional[Dict[str, float]] = None,
              param_walk: float = 0.05, speed_rad_s: float = 365.0) -> Dict[str, Any]: ...

def input_layout(x: ArrayLike) -> str:
    """'borrowed' (read in place) or 'copied'."""
