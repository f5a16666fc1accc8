"""machdiag from Python against the NumPy/SciPy peers of benches/peers, in one run.

  RAYON_NUM_THREADS=1 python python/benches/bench_python.py [--repeat K]

The inputs are those of the Rust benches (benches/featureplot.rs): the |x| LCG signal of
N = 76,800 samples for the feature plot, 10 s of LCG noise (sum of four uniforms, seed 7)
at 12 and 48 kHz with the SKF 6205 at 29.95 Hz for the diagnosis. Prints the best of K
wall times; `cargo bench --bench featureplot` in the same sitting gives the Rust side, and
docs/PERFORMANCE.md compares the three.
"""
import os
import pathlib
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "benches" / "peers"))
import pin_blas  # noqa: E402,F401  (one BLAS thread, before NumPy)
import numpy as np  # noqa: E402

import featureplot_numpy as fp_peer  # noqa: E402
import diagnose_peer  # noqa: E402
import machdiag  # noqa: E402

MASK = (1 << 64) - 1


def noise(fs, seconds):
    """benches/featureplot.rs' noise(): the LCG from state 7, four uniforms per sample."""
    n = int(fs * seconds)
    out = np.empty(n)
    state = 7
    for i in range(n):
        s = 0.0
        for _ in range(4):
            state = (6364136223846793005 * state + 1442695040888963407) & MASK
            s += (state >> 11) * 2.0**-53 - 0.5
        out[i] = s
    return out


def best(f, repeat):
    t_best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        t_best = min(t_best, time.perf_counter() - t)
    return t_best


def main():
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 3
    print(f"machdiag {machdiag.__version__}, numpy {np.__version__}, "
          f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}, {pin_blas.describe()}, best of {repeat}")
    x = fp_peer.signal()
    fs = 76_800.0
    nine = ["mean", "rms", "skewness", "kurtosis", "peak_value", "crest_factor", "shape_factor",
            "impulse_factor", "mean_absolute_deviation"]
    rows = [
        ("feature plot, shape factor, n = 2..38400",
         lambda: machdiag.feature_plot(x, fs),
         lambda: fp_peer.shape_factor_plot(x, 2, len(x) // 2)),
        ("feature plot, shape factor, 100-200 Hz",
         lambda: machdiag.feature_plot(x, fs, band_hz=(100.0, 200.0)),
         lambda: fp_peer.shape_factor_plot(x, 384, 768)),
        ("feature plot, nine features, n = 2..38400",
         lambda: machdiag.feature_plot(x, fs, feature=nine),
         lambda: fp_peer.nine_features_plot(x, 2, len(x) // 2)),
    ]
    for rate in (12_000.0, 48_000.0):
        y = noise(rate, 10.0)
        rows.append((f"diagnose, 10 s at {rate / 1e3:.0f} kHz",
                     lambda y=y, rate=rate: machdiag.diagnose(y, rate, shaft_hz=29.95, bearing="skf-6205", kurtogram=False),
                     lambda y=y, rate=rate: diagnose_peer.diagnose(y, rate, 29.95, diagnose_peer.SKF6205)))
        rows.append((f"diagnose with the kurtogram, 10 s at {rate / 1e3:.0f} kHz",
                     lambda y=y, rate=rate: machdiag.diagnose(y, rate, shaft_hz=29.95, bearing="skf-6205"),
                     None))
    print(f"{'task':48s} {'machdiag (Python)':>18s} {'NumPy/SciPy peer':>17s} {'ratio':>8s}")
    for name, ours, peer in rows:
        t_ours = best(ours, repeat)
        if peer is None:
            print(f"{name:48s} {t_ours * 1e3:15.2f} ms {'':>17s}")
            continue
        t_peer = best(peer, 1 if "nine" in name else repeat)
        print(f"{name:48s} {t_ours * 1e3:15.2f} ms {t_peer * 1e3:14.1f} ms {t_peer / t_ours:7.1f}x")
    # The binding's own cost: diagnose() from Python against the Rust pipeline alone, timed
    # inside the same extension (the same build), interleaved call by call so that the
    # machine's drift falls on both; medians and minima of 3 x `repeat` pairs.
    from machdiag import _core
    print(f"{'binding overhead (median / min)':40s} {'diagnose()':>20s} {'Rust pipeline':>20s} {'overhead':>16s}")
    for rate in (12_000.0, 48_000.0):
        y = noise(rate, 10.0)
        for kurt in (False, True):
            t_py, t_rs = [], []
            for _ in range(3 * repeat):
                t = time.perf_counter()
                machdiag.diagnose(y, rate, shaft_hz=29.95, bearing="skf-6205", kurtogram=kurt)
                t_py.append(time.perf_counter() - t)
                t_rs.append(_core._time_pipeline(y, rate, 29.95, "skf-6205", kurtogram=kurt, repeat=1))
            mp, mr = np.median(t_py), np.median(t_rs)
            lp, lr = min(t_py), min(t_rs)
            label = f"10 s at {rate / 1e3:.0f} kHz" + (", with the kurtogram" if kurt else "")
            print(f"{label:40s} {mp * 1e3:8.2f} / {lp * 1e3:6.2f} ms {mr * 1e3:8.2f} / {lr * 1e3:6.2f} ms"
                  f" {100 * (mp - mr) / mr:6.2f} / {100 * (lp - lr) / lr:5.2f} %")
    t_call = best(lambda: [machdiag.input_layout(y) for _ in range(1000)], repeat) / 1000
    print(f"a call reading a 10 s, 48 kHz array in place (input_layout): {t_call * 1e6:.2f} us")


if __name__ == "__main__":
    main()
