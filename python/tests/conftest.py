"""Shared helpers of the Python package's tests (pytest python/tests)."""
import os
import shutil
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def cwru_dir():
    """The CWRU recordings (`$MACHDIAG_CWRU_DIR`, else ../shared/data/cwru beside the
    repository), or None: they are not part of the repository."""
    env = os.environ.get("MACHDIAG_CWRU_DIR")
    for p in ([pathlib.Path(env)] if env else []) + [REPO.parent / "shared" / "data" / "cwru"]:
        if (p / "manifest.csv").is_file():
            return p
    return None


def cwru_record(name):
    d = cwru_dir()
    if d is None:
        pytest.skip("the CWRU recordings are not here (set MACHDIAG_CWRU_DIR)")
    return np.fromfile(d / f"{name}.f32", dtype="<f4")


def cli_binary():
    """The machdiag command line (`$MACHDIAG_CLI`, else a built one in target/), or None."""
    env = os.environ.get("MACHDIAG_CLI")
    if env:
        return env
    for p in (REPO / "target" / "release" / "machdiag", REPO / "target" / "debug" / "machdiag"):
        if p.is_file():
            return str(p)
    return shutil.which("machdiag")


def impacts(fault_hz, fs=12_000.0, seconds=2.0, shaft_hz=None, resonance_hz=3_000.0,
            noise=0.3, jitter=0.01, seed=1):
    """A bearing-fault signal written here from the textbook model (McFadden & Smith;
    Randall & Antoni 2011): impacts every 1/fault_hz s with a random 1 % spacing jitter,
    each ringing a resonance (damping ratio 5 %), amplitude-modulated at the shaft
    frequency when `shaft_hz` is given (an inner race through the load zone), in Gaussian
    noise of `noise` RMS. Unit impact amplitude."""
    rng = np.random.default_rng(seed)
    n = int(seconds * fs)
    t = np.arange(n) / fs
    x = np.zeros(n)
    if fault_hz:
        period = 1.0 / fault_hz
        times = np.cumsum(period * (1.0 + jitter * rng.standard_normal(int(seconds * fault_hz) + 2)))
        wn = 2 * np.pi * resonance_hz
        zeta = 0.05
        tail = np.arange(int(0.01 * fs)) / fs
        ring = np.exp(-zeta * wn * tail) * np.sin(wn * np.sqrt(1 - zeta * zeta) * tail)
        for t0 in times:
            i = int(round(t0 * fs))
            if i >= n:
                break
            a = 1.0 if shaft_hz is None else 0.5 * (1.0 + np.cos(2 * np.pi * shaft_hz * t0))
            m = min(len(ring), n - i)
            x[i:i + m] += a * ring[:m]
    return x + noise * rng.standard_normal(n)
