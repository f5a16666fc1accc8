"""Signal methods against NumPy/SciPy references and closed forms."""
import importlib.util

import numpy as np
import pytest
import scipy.signal

import machdiag
from conftest import REPO


def reference_features(avg):
    """The ten features of one averaged segment, from their definitions (featureplot's
    documentation, the dissertation's eqs. 11-18 with the uncentred RMS)."""
    m = avg.mean()
    c = avg - m
    c2 = c * c
    var = c2.mean()
    sd = np.sqrt(var)
    rms = np.sqrt((avg * avg).mean())
    peak = 0.5 * (avg.max() - avg.min())
    return {
        "mean": m,
        "rms": rms,
        "std": sd,
        "skewness": (c2 * c).mean() / (var * sd),
        "kurtosis": (c2 * c2).mean() / (var * var),
        "peak_value": peak,
        "crest_factor": peak / rms,
        "shape_factor": rms / m,
        "impulse_factor": peak / m,
        "mean_absolute_deviation": np.abs(c).mean(),
    }


def test_feature_plot_equals_reshape_mean():
    rng = np.random.default_rng(3)
    fs = 10_000.0
    x = np.abs(rng.standard_normal(6001)) + 0.2 * np.abs(np.sin(2 * np.pi * 73.0 * np.arange(6001) / fs))
    plot = machdiag.feature_plot(x, fs, feature="all", n_min=2, n_max=3000)
    assert plot["n"][0] == 2 and plot["n"][-1] == 3000
    np.testing.assert_array_equal(plot["frequency_hz"], fs / plot["n"])
    np.testing.assert_array_equal(plot["time_s"], plot["n"] / fs)
    for n in (2, 3, 17, 136, 137, 999, 2000, 3000):
        k = len(x) // n
        avg = x[: k * n].reshape(k, n).mean(axis=0)
        want = reference_features(avg)
        i = n - 2
        for name, v in want.items():
            # abs: the skewness of two points is 0 up to rounding (1.6e-12 seen)
            assert plot[name][i] == pytest.approx(v, rel=1e-12, abs=1e-11), (n, name)


def test_feature_plot_sine_example():
    # The dissertation's section 4.2.2: |sin| with a 10 Hz period; the shape factor at the
    # period (n = 314 samples at 3141 Hz) is pi / (2 sqrt 2) within the half-sample
    # mismatch of the period (314.1 samples).
    fs = 3141.0
    x = np.abs(np.sin(10 * np.pi * np.arange(3141) / 3141))
    plot = machdiag.feature_plot(x, fs)
    assert list(plot) == ["n", "frequency_hz", "time_s", "shape_factor"]
    sf = plot["shape_factor"][plot["n"] == 314][0]
    assert sf == pytest.approx(np.pi / (2 * np.sqrt(2)), abs=0.005)


def test_feature_plot_band_and_errors():
    fs = 12_000.0
    x = np.abs(np.random.default_rng(0).standard_normal(12_000))
    plot = machdiag.feature_plot(x, fs, feature=["kurtosis", "shape-factor"], band_hz=(100.0, 200.0))
    assert plot["n"][0] == 60 and plot["n"][-1] == 120
    assert set(plot) == {"n", "frequency_hz", "time_s", "kurtosis", "shape_factor"}
    with pytest.raises(ValueError, match="unknown feature 'flatness'"):
        machdiag.feature_plot(x, fs, feature="flatness")
    with pytest.raises(ValueError, match="segment"):
        machdiag.feature_plot(x, fs, n_min=1)
    with pytest.raises(ValueError, match="segment"):
        machdiag.feature_plot(x, fs, n_max=7000)
    with pytest.raises(ValueError, match="sampling rate"):
        machdiag.feature_plot(x, 0.0)
    with pytest.raises(ValueError, match="not finite|NaN"):
        machdiag.feature_plot(np.r_[x[:100], np.nan], fs)


def test_preprocess_defaults_and_derivative():
    rng = np.random.default_rng(5)
    x = rng.standard_normal(4000) + 3.0
    y, fs = machdiag.preprocess(x, 1000.0)
    assert fs == 1000.0
    np.testing.assert_allclose(y, np.abs(x - x.mean()), rtol=0, atol=1e-13)
    d, _ = machdiag.preprocess(x, 1000.0, derivative=1, remove_mean=False, rectify=False)
    np.testing.assert_allclose(d, np.diff(x) * 1000.0, rtol=1e-13)
    z, fs4 = machdiag.preprocess(x, 1000.0, decimate=4, rectify=False)
    assert fs4 == 250.0 and len(z) == 1000
    with pytest.raises(ValueError, match="decimation"):
        machdiag.preprocess(x, 1000.0, decimate=0)
    with pytest.raises(ValueError, match="derivative"):
        machdiag.preprocess(x, 1000.0, derivative=3)


@pytest.mark.parametrize("nperseg", [64, 256, 1000])
def test_welch_equals_scipy(nperseg):
    rng = np.random.default_rng(11)
    fs = 12_000.0
    x = rng.standard_normal(12_345) + np.sin(2 * np.pi * 1234.5 * np.arange(12_345) / fs)
    f, p = machdiag.welch(x, fs, nperseg=nperseg)
    fr, pr = scipy.signal.welch(x, fs, window="hann", nperseg=nperseg)
    np.testing.assert_allclose(f, fr, rtol=1e-14)
    # 1e-15 achieved (the same discretisation, summed in another order)
    np.testing.assert_allclose(p, pr, rtol=1e-13)


def test_welch_errors():
    x = np.random.default_rng(1).standard_normal(100)
    with pytest.raises(ValueError, match=r"Welch segment length \(samples\) = 0"):
        machdiag.welch(x, 100.0, nperseg=0)
    with pytest.raises(ValueError, match="signal has 100 samples, at least 256"):
        machdiag.welch(x, 100.0)


def test_envelope_spectrum_of_am_carrier_closed_form():
    # x = (1 + m cos 2 pi fm t) cos 2 pi fc t: |a|^2 = 1 + m^2/2 + 2 m cos(wm t) + m^2/2 cos(2 wm t),
    # so |FFT|/N of |a|^2 - mean is m at fm and m^2/4 at 2 fm.
    fs, n, fc, fm, m = 12_000.0, 12_000, 3_000.0, 100.0, 0.4
    t = np.arange(n) / fs
    x = (1 + m * np.cos(2 * np.pi * fm * t)) * np.cos(2 * np.pi * fc * t)
    f, s = machdiag.envelope_spectrum(x, fs, band_hz=(2_000.0, 4_000.0), max_hz=500.0)
    assert f[1] - f[0] == pytest.approx(1.0)
    assert f[-1] == pytest.approx(500.0)
    # achieved: 2e-16 and 1.5e-14 relative, 2e-15 elsewhere
    assert s[100] == pytest.approx(m, rel=1e-13)
    assert s[200] == pytest.approx(m * m / 4, rel=1e-12)
    rest = np.delete(s, [100, 200])
    assert rest.max() < 1e-13
    # The whole band: the same lines.
    f2, s2 = machdiag.envelope_spectrum(x, fs)
    assert f2[-1] == pytest.approx(6_000.0)
    assert s2[100] == pytest.approx(m, rel=1e-13)
    with pytest.raises(ValueError, match="band"):
        machdiag.envelope_spectrum(x, fs, band_hz=(4_000.0, 2_000.0))
    with pytest.raises(ValueError, match="Nyquist"):
        machdiag.envelope_spectrum(x, fs, band_hz=(7_000.0, 8_000.0))
    for bad in (-1.0, 0.0, float("nan")):  # gave a one-bin spectrum
        with pytest.raises(ValueError, match="highest envelope frequency"):
            machdiag.envelope_spectrum(x, fs, max_hz=bad)


def load_peer(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "benches" / "peers" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_kurtogram_equals_independent_peer():
    peer = load_peer("kurtogram")
    x = peer.test_signal()
    got = machdiag.kurtogram(x, 1.0, levels=4)
    rows = peer.kurtogram(x, 4)
    assert len(rows) == len(got["level"])
    for i, (level, kurt) in enumerate(rows):
        assert got["level"][i] == pytest.approx(level, abs=1e-12)
        k = np.asarray(kurt)
        np.testing.assert_allclose(got["kurtosis"][i, : len(k)], k, rtol=0, atol=1e-10)
        assert np.isnan(got["kurtosis"][i, len(k):]).all()
        np.testing.assert_allclose(got["bandwidth_hz"][i], 0.5 / len(k), rtol=1e-12)
    best = got["best"]
    i, j = np.unravel_index(np.nanargmax(got["kurtosis"]), got["kurtosis"].shape)
    assert best["kurtosis"] == got["kurtosis"][i, j]
    assert best["center_hz"] == pytest.approx(got["center_hz"][i, j])


def test_kurtogram_finds_the_impulsive_band():
    fs = 12_000.0
    from conftest import impacts
    x = impacts(105.0, fs=fs, seconds=1.0, resonance_hz=4_200.0, noise=0.2)
    best = machdiag.kurtogram(x, fs)["best"]
    lo, hi = best["center_hz"] - best["bandwidth_hz"] / 2, best["center_hz"] + best["bandwidth_hz"] / 2
    assert lo <= 4_200.0 <= hi


def test_spectral_kurtosis_equals_numpy_stft():
    rng = np.random.default_rng(2)
    x = rng.standard_normal(8192)
    x[::300] += 8.0
    w = 128
    f, sk = machdiag.spectral_kurtosis(x, 1000.0, nperseg=w)
    win = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(w) / w)
    starts = range(0, len(x) - w + 1, w // 4)
    X = np.array([np.fft.rfft(win * x[s:s + w]) for s in starts])
    p = np.abs(X) ** 2
    want = (p * p).mean(axis=0) / p.mean(axis=0) ** 2 - 2.0
    np.testing.assert_allclose(f, np.arange(w // 2 + 1) * 1000.0 / w, rtol=1e-14)
    # 2.7e-15 achieved
    np.testing.assert_allclose(sk, want, rtol=0, atol=1e-13)
