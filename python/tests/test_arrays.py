"""How arrays reach the Rust code: dtypes, layouts, zero copy."""
import numpy as np
import pytest

import machdiag

FS = 12_000.0


def signal(n=24_000, seed=4):
    return np.random.default_rng(seed).standard_normal(n)


def test_layouts():
    x = signal()
    assert machdiag.input_layout(x) == "borrowed"          # C-contiguous float64: in place
    assert machdiag.input_layout(x[100:5000]) == "borrowed"  # a contiguous slice too
    assert machdiag.input_layout(x[::2]) == "copied"        # strided
    assert machdiag.input_layout(x[::-1]) == "copied"       # negative stride
    assert machdiag.input_layout(x.astype(np.float32)) == "copied"
    assert machdiag.input_layout(list(x[:10])) == "copied"
    assert machdiag.input_layout(np.arange(10)) == "copied"  # integers
    ro = x.copy()
    ro.flags.writeable = False
    assert machdiag.input_layout(ro) == "borrowed"          # read-only arrays are fine


def test_borrowing_does_not_modify_or_keep_the_array():
    x = signal()
    before = x.copy()
    machdiag.feature_plot(np.abs(x), FS, n_max=300)
    np.testing.assert_array_equal(x, before)
    x[0] = 1.0  # still writable: the read borrow ended with the call


def test_float32_equals_float64_of_the_same_values():
    x32 = signal().astype(np.float32)
    x64 = x32.astype(np.float64)
    a = machdiag.feature_plot(np.abs(x32), FS, feature="all", n_max=400)
    b = machdiag.feature_plot(np.abs(x64), FS, feature="all", n_max=400)
    for k in b:
        np.testing.assert_array_equal(a[k], b[k])
    fa, pa = machdiag.welch(x32, FS)
    fb, pb = machdiag.welch(x64, FS)
    np.testing.assert_array_equal(pa, pb)


@pytest.mark.parametrize("view", [lambda x: x[::3], lambda x: x[::-1], lambda x: np.asfortranarray(np.stack([x, x], 1))[:, 1]])
def test_strided_equals_contiguous_copy(view):
    x = signal()
    v = view(x)
    c = np.ascontiguousarray(v)
    a = machdiag.feature_plot(np.abs(v), FS, n_max=200)
    b = machdiag.feature_plot(np.abs(c), FS, n_max=200)
    np.testing.assert_array_equal(a["shape_factor"], b["shape_factor"])
    f1, s1 = machdiag.envelope_spectrum(v, FS)
    f2, s2 = machdiag.envelope_spectrum(c, FS)
    np.testing.assert_array_equal(s1, s2)


def test_lists_and_integers_are_converted():
    x = [0, 3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8, 9, 7, 9]
    a = machdiag.feature_plot(x, 1.0, n_max=8)
    b = machdiag.feature_plot(np.asarray(x, float), 1.0, n_max=8)
    np.testing.assert_array_equal(a["shape_factor"], b["shape_factor"])
    c = machdiag.feature_plot(np.asarray(x, np.int16), 1.0, n_max=8)
    np.testing.assert_array_equal(c["shape_factor"], b["shape_factor"])


@pytest.mark.parametrize("bad, error, message", [
    (np.zeros((10, 10)), ValueError, r"one-dimensional, got shape \[10, 10\]"),
    (np.zeros(10, complex), TypeError, "complex samples"),
    (np.array(["a", "b"]), TypeError, "real numbers"),
    (np.array([object(), object()]), TypeError, "real numbers"),
    ("not an array", TypeError, "real numbers"),
    (np.float64(3.0), ValueError, "one-dimensional"),
])
def test_bad_arrays(bad, error, message):
    with pytest.raises(error, match=message):
        machdiag.welch(bad, FS)


def test_read_recording_as_the_command_line(tmp_path):
    x = np.random.default_rng(6).standard_normal(50)
    # a semicolon-separated CSV with decimal commas and a header (docs/CLI.md's dialects)
    rows = ["t;accel"] + [f"{k / 1000:.3f};{v:.6f}".replace(".", ",") for k, v in enumerate(x)]
    (tmp_path / "rec.csv").write_text("\n".join(rows) + "\n")
    y, fs = machdiag.read_recording(tmp_path / "rec.csv", column="accel")
    assert fs is None
    np.testing.assert_allclose(y, np.round(x, 6), rtol=0, atol=1e-12)
    x.astype("<f4").tofile(tmp_path / "rec.f32")
    z, _ = machdiag.read_recording(str(tmp_path / "rec.f32"))
    np.testing.assert_array_equal(z, x.astype(np.float32).astype(np.float64))
    raw = tmp_path / "rec.bin"
    x.astype("<f8").tofile(raw)
    w, _ = machdiag.read_recording(raw, format="f64")
    np.testing.assert_array_equal(w, x)
    with pytest.raises(ValueError, match="rec.bin"):
        machdiag.read_recording(raw)
    with pytest.raises(ValueError, match="unknown format 'xls'"):
        machdiag.read_recording(raw, format="xls")
    with pytest.raises(ValueError, match="missing.csv"):
        machdiag.read_recording(tmp_path / "missing.csv")


def test_read_recording_of_a_struct_mat_file(tmp_path):
    # The MFPT data set's layout: a struct `bearing` with the samples `gs`, the sampling rate
    # `sr` and the shaft `rate` (Hz), written by SciPy.
    from scipy.io import savemat
    x = np.random.default_rng(7).standard_normal(600)
    savemat(tmp_path / "mfpt.mat", {"bearing": {"gs": x.reshape(-1, 1), "sr": 48_828.0,
                                                "rate": 25.0, "load": 270.0}})
    y, fs, rpm = machdiag.read_recording(tmp_path / "mfpt.mat", return_rpm=True)
    np.testing.assert_array_equal(y, x)
    assert fs == 48_828.0 and rpm == 1500.0
    z, _ = machdiag.read_recording(tmp_path / "mfpt.mat", variable="bearing.gs")
    np.testing.assert_array_equal(z, x)
    with pytest.raises(ValueError, match="no numeric variable 'gs'.*bearing.gs"):
        machdiag.read_recording(tmp_path / "mfpt.mat", variable="gs")
