"""NumPy peer of benches/featureplot.rs: the straightforward feature plot, reshape and mean
per segment size n, on the same |x| signal (same LCG) of N = 76,800 samples.

Run: python3 benches/peers/featureplot_numpy.py [--repeat K]
(BLAS pinned to one thread by pin_blas, as in the other peers; these reductions do not
call BLAS).
"""
import sys
import time

import pin_blas  # noqa: F401  (one BLAS thread unless --default-threads; before NumPy)
import numpy as np

N = 76_800
MASK = (1 << 64) - 1


def signal():
    state = 1
    out = np.empty(N)
    for i in range(N):
        state = (6364136223846793005 * state + 1442695040888963407) & MASK
        out[i] = abs((state >> 11) * 2.0**-53 - 0.5)
    return out


def shape_factor_plot(x, n_min, n_max):
    out = np.empty(n_max - n_min + 1)
    for k, n in enumerate(range(n_min, n_max + 1)):
        ns = len(x) // n
        d = x[: ns * n].reshape(ns, n).mean(axis=0)
        out[k] = np.sqrt(np.mean(d * d)) / np.mean(d)
    return out


def nine_features_plot(x, n_min, n_max):
    out = np.empty((n_max - n_min + 1, 9))
    for k, n in enumerate(range(n_min, n_max + 1)):
        ns = len(x) // n
        d = x[: ns * n].reshape(ns, n).mean(axis=0)
        m = d.mean()
        c = d - m
        c2 = c * c
        var = np.mean(c2)
        s = np.sqrt(var)
        rms = np.sqrt(np.mean(d * d))
        peak = (d.max() - d.min()) / 2
        # Small integer powers by multiplication: NumPy sends c**3 and c**4 to libm's pow,
        # about 25 times slower (the same values to 2e-11).
        out[k] = [m, rms, np.mean(c2 * c) / (var * s), np.mean(c2 * c2) / (var * var), peak, peak / rms, rms / m, peak / m, np.mean(np.abs(c))]
    return out


def timed(f, *args, repeat=1):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f(*args)
        best = min(best, time.perf_counter() - t)
    return best


if __name__ == "__main__":
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 3
    x = signal()
    print(f"numpy {np.__version__}, N = {N}, best of {repeat}")
    print(f"shape factor, n = 2..38400:      {timed(shape_factor_plot, x, 2, N // 2, repeat=repeat) * 1e3:10.1f} ms")
    print(f"shape factor, 100-200 Hz band:    {timed(shape_factor_plot, x, 384, 768, repeat=repeat) * 1e3:10.2f} ms")
    print(f"nine features, n = 2..38400:     {timed(nine_features_plot, x, 2, N // 2, repeat=1) * 1e3:10.1f} ms")
