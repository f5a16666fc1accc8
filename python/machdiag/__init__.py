"""machdiag: bearing diagnosis from vibration, feature plots and bearing simulation.

A Rust core (the machdiag crates) for NumPy arrays. Units: seconds, Hz, mm as on the
``machdiag`` command line; signals in any unit (the diagnosis is scale-free), one
dimension, float64 (read in place when C-contiguous) or float32 (converted once).

>>> import numpy as np, machdiag
>>> fs, fr = 12_000.0, 29.95
>>> f = machdiag.fault_frequencies("skf-6205", fr)
>>> round(f["bpfi"] / fr, 4)
5.4152

Every function releases the GIL while it computes, so threads (``concurrent.futures``)
and Dask workers run in parallel; every library error is a ``ValueError`` with the
message the command line prints.
"""

from ._core import (
    Bearing,
    Diagnosis,
    __version__,
    catalog,
    diagnose,
    ekf_track,
    envelope_spectrum,
    fault_frequencies,
    feature_plot,
    input_layout,
    kurtogram,
    motor_parameters,
    motor_startup,
    observability,
    preprocess,
    read_recording,
    simulate_bearing,
    spectral_kurtosis,
    welch,
)

__all__ = [
    "Bearing",
    "Diagnosis",
    "__version__",
    "catalog",
    "diagnose",
    "ekf_track",
    "envelope_spectrum",
    "fault_frequencies",
    "feature_plot",
    "input_layout",
    "kurtogram",
    "motor_parameters",
    "motor_startup",
    "observability",
    "preprocess",
    "read_recording",
    "simulate_bearing",
    "spectral_kurtosis",
    "welch",
]
