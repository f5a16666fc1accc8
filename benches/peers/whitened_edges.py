"""How much of a whitened record sits at its wrap (docs/REPRODUCTION.md, "the whitened
record's wrap impulse").

For every record of the CWRU subset: the cepstrum-prewhitened signal (X/|X|, bins below
1e-12 of the largest left at zero), the share of its energy in the first and last 50
samples, and the largest |value| there against the largest elsewhere. Without `--taper` the
record is whitened as it is (as featureplot::preprocess::whiten did before 2026-12-20);
with `--taper` its mean is removed and its first and last round(1 % of N) samples (at least
4) weighted by half-Hann ramps 0.5 (1 - cos(pi (k + 0.5) / m)), k the distance from the
end, as featureplot::preprocess::taper_ends documents. Written with NumPy from that
description, not from the Rust code.

Run: python3 benches/peers/whitened_edges.py ../shared/data/cwru [--taper]
"""
import csv
import os
import sys

import numpy as np

from diagnose_peer import end_taper  # the same half-Hann ramps as the peer's

EDGE = 50


def whiten(x):
    X = np.fft.rfft(x)
    mag = np.abs(X)
    W = np.where(mag > 1e-12 * mag.max(), X / np.maximum(mag, 1e-300), 0)
    return np.fft.irfft(W, len(x))


def taper_ends(x):
    return (x - x.mean()) * end_taper(np.arange(len(x)), len(x))


def main(folder, taper):
    with open(os.path.join(folder, "manifest.csv")) as f:
        names = [row["name"] for row in csv.DictReader(f)]
    shares, ratios = [], []
    print(f"{'record':34} {'edge energy share':>18} {'edge max / max elsewhere':>25}")
    for name in names:
        x = np.fromfile(os.path.join(folder, name + ".f32"), dtype="<f4").astype(float)
        w = whiten(taper_ends(x) if taper else x)
        e = w * w
        share = (e[:EDGE].sum() + e[-EDGE:].sum()) / e.sum()
        a = np.abs(w)
        ratio = max(a[:EDGE].max(), a[-EDGE:].max()) / a[EDGE:-EDGE].max()
        shares.append(share)
        ratios.append(ratio)
        print(f"{name:34} {100 * share:17.2f}% {ratio:25.2f}")
    shares, ratios = np.array(shares), np.array(ratios)
    print(f"edge energy share {100 * shares.min():.1f}-{100 * shares.max():.1f} % "
          f"(median {100 * np.median(shares):.1f} %); edge max / max elsewhere "
          f"{ratios.min():.2f}-{ratios.max():.2f}, above 1 on {int((ratios > 1).sum())} "
          f"of {len(ratios)} records")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--taper"]
    main(args[0] if args else "../shared/data/cwru", "--taper" in sys.argv[1:])
