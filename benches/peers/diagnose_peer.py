"""Independent NumPy/SciPy peer of machdiag's fused bearing diagnosis (its envelope methods),
written from the method's description in crates/featureplot/src/methods/{envelope,combs,bands}.rs
and pipeline/decision.rs, not from the Rust code:

  cepstrum prewhitening X/|X|; squared envelope spectra (SES) of the whole band and of every
  band of the 1/3-binary tree (levels 0..4, at least 4.5 x the highest fault frequency wide);
  each line's power against the median within +-25 resolutions, p = e^-z (1 + L sqrt(pi z/3))
  for a window L resolutions wide (Rice); the comb's lines combined by Fisher's method
  (scipy.special.gammaincc); every comb of a fault (inner race: with +-f_r sidebands, the
  harmonics alone, and with +-f_r and +-2 f_r, a load zone's; outer race: the harmonics alone and with +-f_r sidebands, a rotating
  load; ball: with +-FTF sidebands and BSF, the harmonics alone, the cage comb)
  scored and the best kept, less log2(combs); a sideband's amplitude at most
  (h f / f_sb)^2 times its harmonic's (1 above it); no line window uses the bins within one
  resolution of 1x and 2x the candidate's shaft frequency (the machine's own lines);
  -log2 p less log2(independent fundamentals) less log2(bands); each fault scored beside
  the shaft's own lines: where a spectrum holds the comb of shaft harmonics 3.. (at the speed
  the raw spectrum's harmonics show +-0.2 % when they carry >= 40 bits, else over the speed
  range with each line capped at 10 bits) of >= 20 bits, also without the windows of every
  line the fault explains, the fault is scored without the windows of the shaft's harmonics;
  threshold 20 bits; the primary fault the one keeping its support without the other
  detected faults' lines (each line's interval widened to its skirt, w sqrt(R - 1)) (when none does, the largest margin among the faults each of whose
  comb harmonics alone reaches the threshold, else the largest margin); a second fault
  reported with own margin >= 1 and >= 1/4 of the first, or with a band of its own (a band
  where, without the first's lines, it reaches the threshold less log2(bands) and scores at
  least as high as the first does there).

The feature plot (the Rust pipeline's third voice) is not part of the peer.

Also the comparator, the textbook squared-envelope method (featureplot::methods::textbook,
written here from its module documentation): the raw signal band-passed to 2-8 kHz by FFT
(raised-cosine edges 5 % of the band), |analytic|^2 less its mean, |FFT|/N up to 3 x the
highest fault frequency; per fault the largest line within the first harmonic +-(2 % + 2 %
slip) over the median of the spectrum's bins 1.. ; thresholds the largest indicator of the
healthy record of the same channel in pieces as long as the records; verdict the largest
indicator / threshold above 1.

Run:
  python3 benches/peers/diagnose_peer.py --cwru DIR     # verdict per record of the subset
  python3 benches/peers/diagnose_peer.py --cwru DIR --band-power [--records NAME ...]
      # each fault's whole-band envelope power in its lines' windows (faultBandMetrics)
  python3 benches/peers/diagnose_peer.py --textbook DIR [--seconds S]  # the comparator
  python3 benches/peers/diagnose_peer.py --bench        # timing on 10 s of noise at 12 and 48 kHz
  python3 benches/peers/diagnose_peer.py --pairs [--binary target/release/machdiag]
      # two faults together (python/tests/conftest.py's impact trains, 4 s at 12 kHz): each
      # pair in resonances of their own (2.5 / 4.5 kHz) and in one shared one (3 kHz), five
      # seeds; with --binary also the command line's verdict
"""
import argparse
import csv
import os
import sys
import time

import pin_blas  # noqa: F401  (one BLAS thread unless --default-threads; before NumPy)
import numpy as np
from scipy.ndimage import maximum_filter1d, median_filter
from scipy.special import gammaincc, gammaln

SLIP = 0.02
SPEED_UNCERTAINTY = 0.02
MIN_BAND_FACTOR = 4.5
MAX_LEVEL = 4
FLOOR_HALF_WIDTH = 25
LINE_TOL = 0.002
THRESHOLD = 20.0
DOMINANCE = 0.25
END_TAPER = 0.01
SHAFT_LINES = (1, 2)  # shaft harmonics no comb line may use
LN2 = np.log(2.0)


def geometry(balls, d, pitch, contact_deg=0.0):
    r = d / pitch * np.cos(np.radians(contact_deg))
    return dict(bpfi=balls / 2 * (1 + r), bpfo=balls / 2 * (1 - r),
                ball=pitch / d * (1 - r * r), ftf=0.5 * (1 - r))


SKF6205 = geometry(9, 0.3126, 1.537)
SKF6203 = geometry(8, 0.2656, 1.122)


def end_taper(t, n):
    """Weight of the sample at position t of an n-sample record: half-Hann ramps over the
    first and last 1 % (at least 4 samples) of the record, 1 between."""
    m = min(max(round(END_TAPER * n), 4), n // 2)
    k = np.maximum(np.minimum(t, n - 1 - t), 0)
    return np.where(k < m, 0.5 * (1 - np.cos(np.pi * (k + 0.5) / m)), 1.0)


def tree_bands(fs, min_width):
    nyq = fs / 2
    out = [(0.0, nyq)]
    for level in range(1, MAX_LEVEL + 1):
        for parts, lev in ((3 * 2 ** (level - 1), level - 1 + np.log2(3)), (2 ** level, level)):
            if lev > MAX_LEVEL:
                continue
            w = nyq / parts
            if w >= min_width:
                out += [(i * w, (i + 1) * w) for i in range(parts)]
    return out


def raised_cosine_gain(f, lo, hi):
    edge = 0.05 * (hi - lo)
    g = np.zeros_like(f)
    g[(f >= lo) & (f <= hi)] = 1.0
    below = (f < lo) & (lo - f < edge)
    above = (f > hi) & (f - hi < edge)
    g[below] = 0.5 * (1 + np.cos(np.pi * (lo - f[below]) / edge))
    g[above] = 0.5 * (1 + np.cos(np.pi * (f[above] - hi) / edge))
    return g


def ses(W, n, fs, lo, hi, max_hz):
    """SES of the band [lo, hi] of the whitened spectrum W (rfft bins): baseband complex
    envelope, |a|^2, FFT zero-padded to <= 0.25 Hz bins (at most 8x). Returns (step, E, res, pad)."""
    res = fs / n
    f = np.arange(len(W)) * res
    g = 2.0 * raised_cosine_gain(f, lo, hi)
    g[0] = 0.0
    if n % 2 == 0:
        g[-1] *= 0.5
    idx = np.nonzero(g)[0]
    m = 1 << int(np.ceil(np.log2(max(2 * len(idx), 16))))
    base = np.zeros(m, complex)
    base[: len(idx)] = W[idx] * g[idx] / n
    a = np.fft.ifft(base) * m
    e = a.real * a.real + a.imag * a.imag
    # less its expected value: the mean level times the end taper's square
    w = end_taper(np.arange(m) * n / m, n)
    shape = w * w
    e -= shape * (e.sum() / shape.sum())
    pad = 1
    while pad < 8 and res / pad > 0.25:
        pad *= 2
    E = np.abs(np.fft.rfft(e, m * pad)) / m
    step = res / pad
    keep = int(np.ceil(min(max_hz, fs / 2) / step)) + 1
    w = int(np.ceil(FLOOR_HALF_WIDTH * res / step))
    reach = min(keep + w, len(E))
    E = E[:reach]
    floor = running_median(E, w, keep, pad)
    E = E[:keep]
    r = E / np.maximum(floor, 1e-300)
    z = LN2 * r * r
    return step, z[:keep], res, E


def running_median(v, w, count, first):
    """The median of v[k-w .. k+w] (clipped to the data, bins below `first` left out; the
    upper median of an even count), taken every max(1, w // 5) bins and interpolated
    linearly between, for k < count: the floor's discretisation as documented in
    envelope.rs (`running_median`)."""
    first = min(max(first, 1), len(v) - 1)
    stride = max(w // 5, 1)
    knots = list(range(0, max(count - 1, 1), stride)) + [max(count - 1, 1)]
    knots = np.array(sorted(set(knots)))
    full = median_filter(v, size=2 * w + 1, mode="nearest")  # exact where the window fits
    med = np.empty(len(knots))
    for i, k in enumerate(knots):
        kk = min(k, len(v) - 1)
        a, b = max(kk - w, first), min(max(kk, first) + w, len(v) - 1)
        if a == kk - w and b == kk + w:
            med[i] = full[kk]
        else:
            seg = v[a: b + 1] if a <= b else v[kk: kk + 1]
            med[i] = np.partition(seg, len(seg) // 2)[len(seg) // 2]
    return np.interp(np.arange(count), knots, med)


def combs(kind, count=0):
    if kind == "shaft":
        # the shaft's own comb: its harmonics 3.. (1x, 2x no comb uses)
        return [[(h, "h") for h in range(3, count + 1)]]
    harmonics = [(h, "h") for h in (1, 2, 3)]
    shaft_sidebands = [(h, o) for h in (1, 2, 3) for o in ("h", "-fr", "+fr")]
    if kind == "outer":
        # a static load: the harmonics; a load turning with the shaft (unbalance): +- f_r
        return [harmonics, shaft_sidebands]
    if kind == "inner":
        # a load zone's strikes: +- f_r and +- 2 f_r (the zone's second harmonic)
        load_zone = [(h, o) for h in (1, 2, 3) for o in ("h", "-fr", "+fr", "-2fr", "+2fr")]
        return [shaft_sidebands, harmonics, load_zone]
    return [[(h, o) for h in (1, 2, 3) for o in ("h", "-c", "+c")] + [(1, "half")],
            harmonics, [(h, "cage") for h in (1, 2, 3)]]


def line_freq(h, o, f, sr, cr):
    return {"h": h * f, "-fr": h * f - sr * f, "+fr": h * f + sr * f,
            "-2fr": h * f - 2 * sr * f, "+2fr": h * f + 2 * sr * f, "-c": h * f - cr * f,
            "+c": h * f + cr * f, "half": 0.5 * f, "cage": h * cr * f}[o]


def line_rate(h, o, sr, cr):
    return abs({"h": h, "-fr": h - sr, "+fr": h + sr, "-2fr": h - 2 * sr, "+2fr": h + 2 * sr,
                "-c": h - cr, "+c": h + cr,
                "half": 0.5, "cage": h * cr}[o])


def fisher_bits(n, x):
    x = np.asarray(x, float)
    q = gammaincc(n, x)
    with np.errstate(divide="ignore"):
        bits = -np.log2(q)
    # Far tail: ln Q(n, x) ~ -x + (n-1) ln x - ln (n-1)!
    tail = (x - (n - 1) * np.log(np.maximum(x, 1e-300)) + gammaln(n)) / LN2
    return np.where(np.isfinite(bits) & (q > 1e-280), bits, tail)


def score(step, z, res, E, search, excluded=(), cap=np.inf):
    """(score in bits, best fundamental, [(offset, bits)], [(line Hz, measured)])."""
    kind, (lo, hi), sr, cr = search
    best = None
    cs = combs(kind, int(np.floor((len(z) - 1) * step / lo)))
    if not cs[0]:
        return None
    for comb in cs:
        comb = [l for l in comb if not (l[1] in ("-fr", "+fr", "-2fr", "+2fr") and sr * lo < 2 * res)
                and not (l[1] in ("-c", "+c") and cr * lo < 2 * res)
                and not (l[1] == "cage" and cr * lo < 4 * res)]
        top = max(line_rate(h, o, sr, cr) for h, o in comb)
        df = 0.5 * max(LINE_TOL * lo, res / top)
        cand = np.minimum(lo + np.arange(int(np.ceil((hi - lo) / df)) + 1) * df, hi)
        per_line = []
        zmask = z.copy()
        freqs = np.arange(len(z)) * step
        for a, b in list(excluded) + [(0.0, 2 * res)]:
            zmask[(freqs >= a) & (freqs <= b)] = -np.inf
        # a line is a local maximum of the spectrum (its amplitudes E)
        ismax = np.zeros(len(z), bool)
        ismax[1:-1] = (E[1:-1] >= E[:-2]) & (E[1:-1] >= E[2:])
        ismax[-1] = E[-1] >= E[-2]
        for h, o in comb:
            fl = line_freq(h, o, cand, sr, cr)
            hw = np.maximum(LINE_TOL * fl, res)
            L = 2 * hw / res
            # the window max, per candidate (windows differ slightly: use each one's own)
            k0 = np.maximum(np.ceil((fl - hw) / step), 1).astype(int)
            k1 = np.minimum(np.floor((fl + hw) / step), len(z) - 1).astype(int)
            ok = (fl > 0) & (fl < (len(z) - 1) * step)
            zz = np.full(len(cand), -np.inf)
            kb = np.zeros(len(cand), int)  # the bin measured
            kfree = np.full(len(cand), -1)  # a harmonic's bin measured without exclusions
            for i in np.nonzero(ok)[0]:
                # 1x and 2x of this candidate's shaft frequency (+- one resolution) are
                # the machine's lines, not the fault's.
                fr = sr * cand[i]
                if k1[i] >= k0[i]:
                    first = k0[i]
                    seg = zmask[k0[i]: k1[i] + 1].copy()
                    fs_ = freqs[k0[i]: k1[i] + 1]
                    mx = ismax[k0[i]: k1[i] + 1]
                else:
                    first = int(round(fl[i] / step))
                    seg, fs_ = zmask[first: first + 1].copy(), freqs[first: first + 1]
                    mx = np.ones(1, bool)
                for n in SHAFT_LINES:
                    seg[(fs_ >= n * fr - res) & (fs_ <= n * fr + res)] = -np.inf
                # the largest local maximum of the spectrum (its amplitude, not its ratio to
                # the floor) among the usable bins, scored against the floor there
                amp = E[first: first + len(seg)]
                if o == "h":
                    # where the harmonic would be, whatever is excluded there: the largest
                    # local maximum of the window (else its highest bin), which bounds a
                    # harmonic hidden under an excluded line
                    j = int(np.argmax(np.where(mx, amp, -np.inf))) if mx.any() else int(np.argmax(amp))
                    kfree[i] = first + j
                usable = np.isfinite(seg)
                peaks = np.where(mx & usable, amp, -np.inf)
                if np.isfinite(peaks.max()):
                    j = int(np.argmax(peaks))
                    zz[i], kb[i] = seg[j], first + j
                elif usable.any():
                    # no maximum in the window: a line without evidence, measured at the
                    # window's highest usable bin
                    j = int(np.argmax(np.where(usable, amp, -np.inf)))
                    zz[i], kb[i] = 0.0, first + j
            valid = ok & np.isfinite(zz)
            zpos = np.where(valid, np.maximum(zz, 0), 0.0)
            per_line.append([h, o, zpos, fl, valid, kb, L, kfree])
        # A sideband's amplitude is at most (h f / f_sb)^2 times its harmonic's (a
        # non-negative modulation's sidebands are below its carrier; the envelope pulse's
        # spectrum and a slip-broadened line's peak fall at most as 1/f each).
        # A harmonic excluded from its window (the shaft's 1x/2x lines, another fault's
        # lines) is bounded by the line measured there without the exclusions.
        carriers = {h: e for e in per_line for (h, o) in [e[:2]] if o == "h"}
        for e in per_line:
            h, o, zpos, fl, valid, kb, L, _ = e
            if o not in ("-fr", "+fr", "-2fr", "+2fr", "-c", "+c") or h not in carriers:
                continue
            _, _, _, fc, vc, kc, _, kcf = carriers[h]
            both = valid & (kcf >= 0)  # the carrier in range (vc implies it)
            allowance = np.maximum(fc / fl, 1.0) ** 2
            most = allowance * E[np.where(vc, kc, np.maximum(kcf, 0))]
            over = both & (E[kb] > most) & (zpos > 0)
            floor_sb = E[kb] / np.sqrt(np.maximum(zpos, 1e-300) / LN2)
            capped = LN2 * (most / floor_sb) ** 2
            e[2] = np.where(over, capped, zpos)
        total = np.zeros_like(cand)
        used = np.zeros_like(cand)
        out_lines = []
        for h, o, zpos, fl, valid, kb, L, _ in per_line:
            bits = np.where(zpos > 0, (zpos - np.log1p(L * np.sqrt(np.pi * zpos / 3))) / LN2, 0.0)
            total += np.where(valid, np.minimum(np.maximum(bits, 0), cap) * LN2, 0.0)
            used += valid
            out_lines.append((o, np.where(valid, np.maximum(bits, 0), 0.0), fl, valid))
        per_line = out_lines
        s = np.array([fisher_bits(int(u), t) if u > 0 else 0.0 for u, t in zip(used, total)])
        j = int(np.argmax(s))
        val = s[j] - np.log2(max((hi - lo) * top / res, 1.0))
        if best is None or val > best[0]:
            best = (val, cand[j], [(o, b[j]) for o, b, _, _ in per_line],
                    [(fl[j], v[j]) for _, _, fl, v in per_line])
    return best[0] - np.log2(len(cs)), best[1], best[2], best[3]


def shaft_estimate(x, fs, lo, hi, harmonics=8, cap=10.0, confident_bits=40.0):
    """The shaft speed the raw spectrum's harmonics show (speed.rs as documented): the
    Hann-windowed amplitude spectrum against its local median; per candidate the bits of
    its harmonics 1..8 (window +- one resolution, the largest local maximum), each capped
    at 10; the candidates ordered by (first harmonic at the cap, capped sum, first
    harmonic's bits), the middle of the first run of the best; evidence the capped sum less
    log2 of the candidates' independent count. The range's speed when the evidence is below
    40 bits: ((range), cap), else ((f +- 0.2 %), inf): where the shaft's comb is looked for."""
    n = len(x)
    w = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)
    res = fs / n
    harmonics = max(min(harmonics, int(np.floor(fs / 2 / hi))), 1)
    keep = min(int(np.ceil((harmonics + 1) * hi / res)) + 1, n // 2 + 1)
    reach = min(keep + FLOOR_HALF_WIDTH, n // 2 + 1)
    E = np.abs(np.fft.rfft((x - x.mean()) * w))[:reach]
    floor = running_median(E, FLOOR_HALF_WIDTH, keep, 1)
    E = E[:keep]
    z = LN2 * (E / np.maximum(floor, 1e-300)) ** 2
    ismax = np.zeros(len(z), bool)
    ismax[1:-1] = (E[1:-1] >= E[:-2]) & (E[1:-1] >= E[2:])
    ismax[-1] = E[-1] >= E[-2]

    def bits_at(f):
        k0, k1 = max(int(np.ceil((f - res) / res)), 1), min(int(np.floor((f + res) / res)), len(z) - 1)
        if k1 < k0:
            return 0.0
        seg = np.where(ismax[k0: k1 + 1], z[k0: k1 + 1], -np.inf)
        zz = seg.max()
        if not np.isfinite(zz) or zz <= 0:
            return 0.0
        return max((zz - np.log1p(2 * np.sqrt(np.pi * zz / 3))) / LN2, 0.0)

    def key(f):
        b = [bits_at(k * f) for k in range(1, harmonics + 1)]
        c = [min(v, cap) for v in b]
        return (c[0] >= cap, sum(c), b[0])

    lowest = max(lo, 2 * res)
    if lowest > hi:
        return (lo, hi), cap
    step = 0.5 * res / harmonics
    cand = [min(lowest + i * step, hi) for i in range(int(np.ceil((hi - lowest) / step)) + 1)]
    keys = [key(f) for f in cand]
    top = max(keys)
    first = keys.index(top)
    run = 1
    while first + run < len(keys) and keys[first + run] == top:
        run += 1
    f = min(cand[first] + 0.5 * (run - 1) * step, hi)
    evidence = max(key(f)[1] - np.log2(max((hi - lowest) / (res / harmonics), 1.0)), 0.0)
    # Where the shaft's comb is looked for: at a clear speed +- the line tolerance, every
    # line in full; else over the range, each line capped at 10 bits (regularity).
    if evidence >= confident_bits:
        return (f * (1 - LINE_TOL), f * (1 + LINE_TOL)), np.inf
    return (lo, hi), cap


def beside_shaft(sp, search, shaft_search, excluded=()):
    """score(), except where the spectrum holds the shaft's own comb (harmonics 3.., over
    the speeds and with the line cap of shaft_search) of at least 20 bits, also without the
    windows of every line the fault explains: then the fault scored without the windows of
    the shaft's harmonics 1.. (shaft_lines.rs as documented)."""
    plain = score(*sp, search, excluded)
    if shaft_search is None or plain[0] <= 0:  # nothing to lose
        return plain
    step, z, res, _ = sp
    top = (len(z) - 1) * step
    (lo, hi), cap = shaft_search
    shaft = ("shaft", (lo, hi), 1.0, 0.0)
    whole = score(*sp, shaft, excluded, cap)
    if whole is None or whole[0] < THRESHOLD:
        return plain
    locked = np.isinf(cap)  # the raw spectrum's harmonics fix the speed
    if locked and apart_from_shaft(search, whole[1], sp):
        # the fault's slip-free frequency resolved from every shaft harmonic: a line on a
        # shaft harmonic is the shaft's
        f0 = whole[1]
    else:
        # without every line the fault explains (its harmonics 1-5 with their sidebands);
        # with the speed fixed, an outer race's or a ball's harmonics only (the shaft
        # reaches them through unbalance alone)
        ex = (harmonic_windows(plain[1], sp) if locked and search[0] != "inner"
              else explained(search, plain[1], sp))
        own = score(*sp, shaft, list(excluded) + ex, cap)
        if own is None or own[0] < THRESHOLD:
            return plain
        f0 = own[1]
    lines = [n * f0 for n in range(1, int(np.ceil(top / f0)) + 1) if n * f0 < top]
    return score(*sp, search, list(excluded) + [(f - max(LINE_TOL * f, res), f + max(LINE_TOL * f, res))
                                                for f in lines])


def apart_from_shaft(search, f_shaft, sp):
    """Whether the fault's frequency at the shaft speed f_shaft (f_shaft / (f_r/f)) and
    the nearest shaft harmonic lie apart by more than their two line windows and two
    resolutions (shaft_lines.rs, SHAFT_APART_RESOLUTIONS, as documented)."""
    res = sp[2]
    f = f_shaft / search[2]
    h = max(round(f / f_shaft), 1) * f_shaft
    return abs(f - h) > max(LINE_TOL * f, res) + max(LINE_TOL * h, res) + 2 * res


def harmonic_windows(f, sp):
    """The windows of the harmonics 1-5 of f, each widened by its order times the
    fundamental's window and to the footprint of the line found in it."""
    return [line_interval(sp, h * f, 0.0, f) for h in range(1, 6)]


def weakest_harmonic(lines):
    """The smallest bits among a comb's periodic lines (h*f, or h*FTF for the cage comb)."""
    return min((b for o, b in lines if o in ("h", "cage")), default=0.0)


def footprint(sp, lo, hi):
    """(lo, hi) widened to the skirt of the strongest line in it: its power R times the
    floor, half of it at a distance w (at least half a resolution) from the peak, falling
    as 1/df^2, stays above the floor out to w sqrt(R - 1) (envelope.rs, footprint)."""
    step, z, res, E = sp
    k0 = max(int(np.ceil(lo / step)), 1)
    k1 = min(int(np.floor(hi / step)), len(E) - 1)
    if k1 < k0:
        return lo, hi
    k = k0 + int(np.argmax(E[k0: k1 + 1]))
    ratio = z[k] / LN2
    if ratio <= 1:
        return lo, hi
    below = E * E < 0.5 * E[k] * E[k]
    right = next((j - k for j in range(k + 1, len(E)) if below[j]), len(E) - k)
    left = next((k - j for j in range(k - 1, -1, -1) if below[j]), k)
    w = max(max(right, left) * step, 0.5 * res)
    reach = w * np.sqrt(ratio - 1)
    return min(lo, k * step - reach), max(hi, k * step + reach)


def explained(search, f, sp):
    kind, _, sr, cr = search
    fr, ftf = sr * f, cr * f
    orders = 4 if kind == "inner" else 2
    out = []
    for h in range(0 if kind == "inner" else 1, 6):
        for m in range(-orders, orders + 1):
            if h == 0 and m <= 0:
                continue
            out.append((h * f + m * fr, abs(m) * SLIP * fr))
        if kind == "ball" and h > 0:
            out += [(h * f + m * ftf, abs(m) * SLIP * ftf) for m in (-2, -1, 1, 2)]
        if kind == "outer" and h > 0:
            # BPFO = Z FTF; unequal balls repeat once per cage turn: every multiple of FTF
            # up to +-Z/2 around each harmonic.
            half = int(round(1 / cr)) // 2
            out += [(h * f + m * ftf, abs(m) * SLIP * ftf) for m in range(-half, half + 1) if m != 0]
    if kind == "ball":
        out.append((0.5 * f, 0.0))
        out += [(h * ftf, h * SLIP * ftf) for h in range(1, 6)]
    return [line_interval(sp, c, x, f) for c, x in out if c > 0]


def line_interval(sp, c, x, f):
    """The interval a line at c of a comb with fundamental f occupies: its own window, its
    shaft/cage slip x, and the fundamental's window carried to the line's order, widened to
    the footprint of the line found there (combs.rs, explained_interval)."""
    res = sp[2]
    u = max(LINE_TOL * f, res)
    w = max(LINE_TOL * c, res) + x + c / f * u
    return footprint(sp, c - w, c + w)


def total_band_power(sp, lines):
    """The power in the union of the measured lines' search windows (fl +- max(0.2 % fl, one
    resolution)): each bin once, sum of 2 E_k^2 step/res (DC once), the rectangle rule over
    the one-sided PSD (MATLAB faultBandMetrics' band power, as envelope.rs documents it)."""
    step, _, res, E = sp
    k = np.arange(len(E))
    inside = np.zeros(len(E), bool)
    for fl, valid in lines:
        if valid:
            hw = max(LINE_TOL * fl, res)
            inside |= (k * step >= fl - hw) & (k * step <= fl + hw)
    weight = np.where(k == 0, 1.0, 2.0) * step / res
    return float(np.sum(np.where(inside, weight * E * E, 0.0)))


def diagnose(x, fs, shaft_hz, g):
    x = np.asarray(x, float)
    n = len(x)
    X = np.fft.rfft((x - x.mean()) * end_taper(np.arange(n), n))
    mag = np.abs(X)
    W = np.where(mag > 1e-12 * mag.max(), X / np.maximum(mag, 1e-300), 0)
    lo_s, hi_s = shaft_hz * (1 - SPEED_UNCERTAINTY), shaft_hz * (1 + SPEED_UNCERTAINTY)
    searches = []
    for kind, key in (("inner", "bpfi"), ("outer", "bpfo"), ("ball", "ball")):
        order = g[key]
        searches.append((kind, (order * lo_s * (1 - SLIP), order * hi_s * (1 + SLIP)),
                         1 / order, g["ftf"] / order))
    f_max = max(s[1][1] for s in searches)
    max_hz = (3 * f_max + hi_s) * 1.05
    bands = tree_bands(fs, min(MIN_BAND_FACTOR * f_max, fs / 2))
    spectra = [ses(W, n, fs, lo, hi, max_hz) for lo, hi in bands]
    cost = np.log2(len(bands))
    shaft_hz = shaft_estimate(x, fs, lo_s, hi_s)  # where the shaft's comb is looked for
    margins = {}
    for s in searches:
        w = beside_shaft(spectra[0], s, shaft_hz)
        whole = w[0] / THRESHOLD
        scored = [beside_shaft(sp, s, shaft_hz) for sp in spectra]
        b = int(np.argmax([v[0] for v in scored]))
        # How complete the comb is: its weakest harmonic against the threshold, the better of
        # the two methods.
        complete = max(weakest_harmonic(w[2]), weakest_harmonic(scored[b][2])) / THRESHOLD
        margins[s[0]] = dict(margin=max(whole, (scored[b][0] - cost) / THRESHOLD), band=b,
                             whole=whole, bands=(scored[b][0] - cost) / THRESHOLD,
                             complete=complete,
                             whole_band_power=total_band_power(spectra[0], w[3]))
    order = sorted(margins, key=lambda k: -margins[k]["margin"])
    if margins[order[0]]["margin"] < 1:
        return "healthy", margins
    by_kind = {s[0]: s for s in searches}

    def without(sp, weak, strong):
        """(the weaker fault's score in sp without the lines the stronger one explains at the
        fundamental it shows there, the stronger one's score there)."""
        s_score, f_strong = beside_shaft(sp, by_kind[strong], shaft_hz)[:2]
        ex = explained(by_kind[strong], f_strong, sp)
        return beside_shaft(sp, by_kind[weak], shaft_hz, ex)[0], s_score

    def own(weak, strong):
        best = -np.inf
        for which, sp_i, c in (("whole", 0, 0.0), ("bands", margins[weak]["band"], cost)):
            best = max(best, (without(spectra[sp_i], weak, strong)[0] - c) / THRESHOLD)
        return best

    def own_band(weak, strong):
        """The weaker fault's best margin, its lines beside the stronger's taken away, over the
        bands where it then scores at least as high as the stronger fault (decision.rs)."""
        best = 0.0
        for sp in spectra:
            w_score, s_score = without(sp, weak, strong)
            if w_score >= s_score:
                best = max(best, (w_score - cost) / THRESHOLD)
        return best

    detected = [k for k in order if margins[k]["margin"] >= 1]
    primary = detected[0]
    if len(detected) > 1:
        supported = next((k for k in detected
                          if min(own(k, o) for o in detected if o != k) >= 1), None)
        # None keeps its support: their lines explain one another; the largest margin among
        # the faults each of whose harmonics alone reaches the threshold.
        complete = next((k for k in detected if margins[k]["complete"] >= 1), None)
        primary = supported or complete or detected[0]
    reported = [primary]
    for k in detected:
        if k == primary:
            continue
        o = min(own(k, r) for r in reported)
        # Or a band of its own: a strong fault's modulation products fill another comb only
        # where the strong fault itself is stronger.
        if (o >= 1 and o >= DOMINANCE * margins[primary]["margin"]) or \
                min(own_band(k, r) for r in reported) >= 1:
            reported.append(k)
    return ("multiple" if len(reported) > 1 else primary + ("_race" if primary != "ball" else "")), margins


def decimate4(x, factor=4):
    """The documented decimation of preprocess.rs: a Kaiser-windowed sinc (80 dB, pass band to
    0.8 of the new Nyquist frequency, stop band from it; Kaiser's length and beta formulas),
    centred, on the even extension of the record, every `factor`-th sample from the first."""
    from scipy.signal import firwin, lfilter
    nyq = 0.5 / factor
    transition = nyq - 0.8 * nyq
    taps = int(np.ceil((80.0 - 7.95) / (14.36 * transition))) + 1
    taps += 1 - taps % 2
    h = firwin(taps, 0.5 * (0.8 * nyq + nyq), window=("kaiser", 0.1102 * (80.0 - 8.7)), fs=1.0)
    half = taps // 2
    y = np.convolve(np.pad(x, half, mode="reflect"), h, mode="valid")
    return y[::factor]


def load_record(folder, r):
    """A manifest row's samples, the 48 kHz baseline decimated to 12 kHz: (x, fs)."""
    x = np.fromfile(os.path.join(folder, r["name"] + ".f32"), dtype="<f4").astype(float)
    fs = float(r["sampling_hz"])
    if fs == 48000:
        x, fs = decimate4(x), 12000.0
    return x, fs


def cwru(folder, band_power=False, only=None):
    rows = list(csv.DictReader(open(os.path.join(folder, "manifest.csv"))))
    if only:
        rows = [r for r in rows if r["name"] in only]
    right = 0
    for r in rows:
        x, fs = load_record(folder, r)
        verdict, m = diagnose(x, fs, float(r["rpm"]) / 60, SKF6205)
        label = {"normal": "healthy", "inner": "inner_race", "outer": "outer_race", "ball": "ball"}[r["fault"]]
        right += verdict == label
        if band_power:
            # the whole-band envelope's power in each fault's line windows
            print(f"{r['name']:34s} " +
                  " ".join(f"{k}:{v['whole_band_power']:.9e}" for k, v in m.items()), flush=True)
            continue
        print(f"{r['name']:34s} {label:11s} {verdict:11s} " +
              " ".join(f"{k}:{v['margin']:6.2f}" for k, v in m.items()), flush=True)
    if not band_power:
        print(f"peer: {right}/{len(rows)} verdicts match the label")


TEXTBOOK_BAND = (2000.0, 8000.0)


def textbook_indicators(x, fs, shaft_hz, g):
    n = len(x)
    nyq = fs / 2
    lo, hi = TEXTBOOK_BAND[0], min(TEXTBOOK_BAND[1], nyq)
    X = np.fft.fft(x)
    f = np.fft.fftfreq(n, 1.0 / fs)
    gain = np.zeros(n)
    pos = (np.arange(n) > 0) & (np.arange(n) < (n + 1) // 2)
    gain[pos] = 2.0 * raised_cosine_gain(f[pos], lo, hi)
    if n % 2 == 0:
        gain[n // 2] = raised_cosine_gain(np.array([nyq]), lo, hi)[0]
    a = np.fft.ifft(X * gain)
    e = a.real * a.real + a.imag * a.imag
    e -= e.mean()
    expected = np.array([g["bpfi"], g["bpfo"], g["ball"]]) * shaft_hz
    bins = min(int(np.floor(3 * expected.max() * n / fs)) + 1, n // 2 + 1)
    E = np.abs(np.fft.fft(e))[:bins] / n
    floor = np.median(E[1:])
    df = fs / n
    w = SPEED_UNCERTAINTY + SLIP
    out = []
    for fk in expected:
        a_ = max(int(np.floor(fk * (1 - w) / df)), 1)
        b_ = min(int(np.ceil(fk * (1 + w) / df)), bins - 1)
        out.append(E[a_: max(b_, a_) + 1].max() / floor)
    return np.array(out)


def textbook(folder, seconds):
    rows = list(csv.DictReader(open(os.path.join(folder, "manifest.csv"))))

    thresholds = {}
    for r in rows:
        if r["fault"] == "normal":
            x, fs = load_record(folder, r)
            piece = len(x) if seconds is None else max(int(seconds * fs), 256)
            pieces = [x[i:i + piece] for i in range(0, len(x) - piece + 1, piece)]
            thresholds[r["name"].endswith("_fe")] = np.max(
                [textbook_indicators(p, fs, float(r["rpm"]) / 60, SKF6205) for p in pieces], axis=0)
    right = 0
    names = ["inner_race", "outer_race", "ball"]
    for r in rows:
        x, fs = load_record(folder, r)
        if seconds is not None:
            x = x[: max(int(seconds * fs), 256)]
        m = textbook_indicators(x, fs, float(r["rpm"]) / 60, SKF6205) / thresholds[r["name"].endswith("_fe")]
        verdict = names[int(np.argmax(m))] if m.max() > 1.0 else "healthy"
        label = {"normal": "healthy", "inner": "inner_race", "outer": "outer_race", "ball": "ball"}[r["fault"]]
        right += verdict == label
        print(f"{r['name']:34s} {label:11s} {verdict:11s} " +
              " ".join(f"{k}:{v:.9f}" for k, v in zip(names, m)), flush=True)
    print(f"textbook peer: {right}/{len(rows)} verdicts match the label")


def pairs(binary=None):
    """The verdicts on two faults together: equal impact trains of each pair of faults
    (python/tests/conftest.py's textbook model), in resonances of their own and in a shared
    one, 4 s at 12 kHz, noise 0.5 RMS."""
    import json
    import subprocess
    import tempfile
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python", "tests"))
    from conftest import impacts
    fs, fr = 12_000.0, 29.95
    g = SKF6205
    train = {"inner": lambda res, seed: impacts(g["bpfi"] * fr, fs=fs, seconds=4.0, shaft_hz=fr,
                                                resonance_hz=res, noise=0.0, seed=seed),
             "outer": lambda res, seed: impacts(g["bpfo"] * fr, fs=fs, seconds=4.0,
                                                resonance_hz=res, noise=0.0, seed=seed),
             "ball": lambda res, seed: impacts(g["ball"] * fr, fs=fs, seconds=4.0,
                                               shaft_hz=g["ftf"] * fr, resonance_hz=res,
                                               noise=0.0, seed=seed)}
    counts = {}
    for a, b in (("inner", "outer"), ("outer", "ball"), ("inner", "ball")):
        for own, (ra, rb) in (("own", (2_500.0, 4_500.0)), ("shared", (3_000.0, 3_000.0))):
            for seed in range(1, 6):
                x = train[a](ra, seed) + train[b](rb, seed + 100)
                x = (x + 0.5 * np.random.default_rng(seed + 1000).standard_normal(len(x)))
                x = x.astype("<f4").astype(float)
                verdict, _ = diagnose(x, fs, fr, g)
                line = f"{a} + {b}, resonances {own:6s} seed {seed}: peer {verdict}"
                if binary:
                    with tempfile.NamedTemporaryFile(suffix=".f32") as f:
                        x.astype("<f4").tofile(f.name)
                        out = subprocess.run([binary, "diagnose", f.name, "--fs", str(fs),
                                              "--shaft-hz", str(fr), "--bearing", "skf-6205",
                                              "--json"], capture_output=True, text=True)
                    line += f", machdiag {json.loads(out.stdout)['verdict']}"
                print(line, flush=True)
                counts[own] = counts.get(own, 0) + (verdict == "multiple")
    for own, c in counts.items():
        print(f"resonances {own}: {c}/15 multiple (peer)")


def bench(repeat):
    for fs in (12_000.0, 48_000.0):
        n = int(10 * fs)
        state = 1
        rng = np.random.default_rng(7)
        x = rng.standard_normal(n)
        best = np.inf
        for _ in range(repeat):
            t = time.perf_counter()
            diagnose(x, fs, 29.95, SKF6205)
            best = min(best, time.perf_counter() - t)
        print(f"peer diagnose, 10 s at {fs:.0f} Hz: {best * 1e3:.1f} ms (best of {repeat})")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--cwru")
    p.add_argument("--band-power", action="store_true",
                   help="with --cwru: each fault's whole-band line-window power instead")
    p.add_argument("--records", nargs="*", help="with --cwru: only these records")
    p.add_argument("--bench", action="store_true")
    p.add_argument("--textbook")
    p.add_argument("--seconds", type=float)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--pairs", action="store_true")
    p.add_argument("--binary", help="with --pairs: the machdiag command line to run too")
    a = p.parse_args()
    if a.cwru:
        cwru(a.cwru, a.band_power, a.records)
    if a.textbook:
        textbook(a.textbook, a.seconds)
    if a.bench:
        bench(a.repeat)
    if a.pairs:
        pairs(a.binary)
    if not (a.cwru or a.bench or a.textbook or a.pairs):
        p.print_help()
        sys.exit(2)
