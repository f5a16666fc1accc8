"""Imported by the timed peers before NumPy: pins OpenBLAS/OpenMP/MKL to one thread (the
Rust side of each comparison states its own thread count), unless the variables are set
already or the script is run with --default-threads (then the libraries' default applies;
docs/PERFORMANCE.md reports both where users would see either)."""
import os
import sys

DEFAULT_THREADS = "--default-threads" in sys.argv
if DEFAULT_THREADS:
    sys.argv.remove("--default-threads")
else:
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def describe():
    """The thread setting, for the peer's printout."""
    if DEFAULT_THREADS:
        return "BLAS default threads"
    return f"BLAS threads {os.environ.get('OPENBLAS_NUM_THREADS')}"
