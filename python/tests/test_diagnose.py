"""diagnose(): verdicts on independent synthetic signals and real records, equality with the
command line's --json and with the NumPy/SciPy peer, the result object, errors."""
import importlib.util
import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

import machdiag
from conftest import REPO, cli_binary, cwru_record, impacts

FS = 12_000.0
RPM = 1797.0
FR = RPM / 60.0
F = machdiag.fault_frequencies("skf-6205", FR)


def synthetic(kind, speed_factor=1.0, seed=1):
    """Textbook fault signals (conftest.impacts) at `speed_factor` x the nominal speed."""
    s = speed_factor
    if kind == "inner_race":
        return impacts(F["bpfi"] * s, fs=FS, shaft_hz=FR * s, noise=0.5, seed=seed)
    if kind == "outer_race":
        return impacts(F["bpfo"] * s, fs=FS, noise=0.5, seed=seed)
    if kind == "ball":
        # a faulty ball strikes hardest while the cage carries it through the load zone
        return impacts(F["ball_fault"] * s, fs=FS, shaft_hz=F["ftf"] * s, noise=0.5, seed=seed)
    return impacts(0, fs=FS, seed=seed)


@pytest.mark.parametrize("kind", ["inner_race", "outer_race", "ball", "healthy"])
def test_synthetic_faults(kind):
    d = machdiag.diagnose(synthetic(kind), FS, rpm=RPM, bearing="skf-6205")
    assert d.verdict == kind
    if kind == "healthy":
        assert d.margin < 1
    else:
        assert d.margin >= 1
        assert d.faults == [kind]
        assert d.indicators[kind] == d.margin


@pytest.mark.parametrize("kind, factor", [("inner_race", 1.02), ("outer_race", 0.98)])
def test_speed_off_by_two_percent(kind, factor):
    d = machdiag.diagnose(synthetic(kind, factor), FS, rpm=RPM, bearing="skf-6205")
    assert d.verdict == kind
    got = d.to_dict()["speed"]["from_fault_lines_hz"]
    assert got == pytest.approx(FR * factor, rel=0.004)


def test_rpm_range_and_shaft_hz():
    x = synthetic("outer_race")
    a = machdiag.diagnose(x, FS, shaft_hz=FR, bearing="skf-6205")
    b = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205")
    assert a.to_dict() == b.to_dict()
    c = machdiag.diagnose(x, FS, rpm_range=(1700.0, 1850.0), bearing="skf-6205")
    assert c.verdict == "outer_race"


def test_a_wrong_speed_is_warned_of():
    # An outer-race fault on a shaft with harmonics 1-8 (residual unbalance and
    # misalignment), the speed given 10 % low: the shaft harmonics name the true speed in a
    # warning, in the document's warnings too; with the true speed, none.
    t = np.arange(int(4 * FS)) / FS
    shaft = sum(0.05 * np.sin(2 * np.pi * k * FR * t + k) for k in range(1, 9))
    x = synthetic("outer_race") + np.resize(shaft, len(synthetic("outer_race")))
    with pytest.warns(UserWarning, match="the shaft harmonics show 179[0-9].[0-9] rpm"):
        d = machdiag.diagnose(x, FS, rpm=0.9 * RPM, bearing="skf-6205")
    assert any("shaft harmonics" in w for w in d.to_dict()["warnings"])
    assert d.to_dict()["speed"]["shaft_harmonics_outside_given_hz"] == pytest.approx(FR, rel=2e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205")
    assert d.to_dict()["speed"]["shaft_harmonics_outside_given_hz"] is None


def test_result_object():
    x = synthetic("inner_race")
    d = machdiag.diagnose(x, FS, rpm=RPM, bearing=machdiag.Bearing(9, 7.94004, 39.03998), source="rec.f32")
    doc = d.to_dict()
    assert doc["schema"] == "machdiag.diagnosis/2"
    assert doc["verdict"] == d.verdict and doc["margin"] == d.margin
    assert doc["source"] == "rec.f32" and doc["samples"] == len(x) and doc["sampling_hz"] == FS
    assert doc["faults"] == d.faults
    assert d.evidence == doc["decision"]
    assert {f["kind"]: f["margin"] for f in doc["decision"]} == d.indicators
    assert json.loads(d.to_json()) == doc
    assert doc["warnings"] == d.warnings == []
    assert repr(d).startswith("<Diagnosis ")
    methods = {m["method"] for m in doc["methods"]}
    assert {"envelope_whitened", "envelope_bands"} <= methods


def test_pickling_keeps_the_result():
    import pickle
    d = machdiag.diagnose(synthetic("ball"), FS, rpm=RPM, bearing="skf-6205", source="b.f32")
    e = pickle.loads(pickle.dumps(d))
    assert (e.verdict, e.margin, e.indicators, e.faults, e.warnings) == (d.verdict, d.margin, d.indicators, d.faults, d.warnings)
    assert e.to_dict() == d.to_dict() and e.evidence == d.evidence
    with pytest.raises(ValueError, match="unpickled"):
        e.plot("x.svg")
    n = pickle.loads(pickle.dumps(machdiag.diagnose(np.zeros(1000), FS, rpm=RPM, bearing="skf-6205")))
    assert n.verdict == "no_signal" and n.margin is None


def test_plot(tmp_path):
    d = machdiag.diagnose(synthetic("outer_race"), FS, rpm=RPM, bearing="skf-6205", source="x.f32")
    out = tmp_path / "fig.svg"
    d.plot(str(out), unit="g")
    text = out.read_text()
    assert text.startswith("<svg") and "x.f32" in text and "outer" in text
    with pytest.raises(ValueError, match="ending in .svg"):
        d.plot(str(tmp_path / "fig.png"))


def test_equals_command_line_json(tmp_path):
    cli = cli_binary()
    if cli is None:
        pytest.skip("no machdiag command line built (set MACHDIAG_CLI)")
    x = synthetic("ball").astype("<f4")
    path = tmp_path / "ball.f32"
    x.tofile(path)
    out = subprocess.run([cli, "diagnose", str(path), "--format", "f32", "--fs", str(FS),
                          "--rpm", str(RPM), "--bearing", "skf-6205", "--json"],
                         check=True, capture_output=True, text=True).stdout
    d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205", source=str(path))
    assert d.to_dict() == json.loads(out)


def test_healthy_calibration_equals_command_line(tmp_path):
    """diagnose(healthy=...) is `diagnose --calibrate-on` (featureplot::pipeline::calibration):
    the same thresholds, calibration record and verdict; a record 0.25 s long is scored
    against 32 healthy pieces of its length, log2(6 / (0.01 * 33)) bits above their maxima."""
    cli = cli_binary()
    if cli is None:
        pytest.skip("no machdiag command line built (set MACHDIAG_CLI)")
    healthy = impacts(0, seconds=8.0, seed=5).astype("<f4")
    x = impacts(F["bpfo"], seconds=0.25, noise=0.5, seed=3).astype("<f4")
    hpath, xpath = tmp_path / "healthy.f32", tmp_path / "x.f32"
    healthy.tofile(hpath)
    x.tofile(xpath)
    out = subprocess.run([cli, "diagnose", str(xpath), "--fs", str(FS), "--rpm", str(RPM),
                          "--bearing", "skf-6205", "--calibrate-on", str(hpath), "--json"],
                         check=True, capture_output=True, text=True).stdout
    d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205", source=str(xpath),
                          healthy=healthy).to_dict()
    c = json.loads(out)
    assert d["calibration"].pop("source") == "healthy"
    assert c["calibration"].pop("source") == str(hpath)
    assert d == c
    assert d["calibration"]["pieces"] == 32
    assert d["calibration"]["extra_bits"] == pytest.approx(np.log2(6 / (0.01 * 33)), rel=1e-12)
    thresholds = [f["threshold"] for m in d["methods"] if m["method"].startswith("envelope")
                  for f in m["faults"]]
    assert max(thresholds) <= 20.0 and min(thresholds) < 20.0
    with pytest.raises(ValueError, match="false-alarm"):
        machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205", healthy=healthy, false_alarm=0.0)
    with pytest.warns(UserWarning, match="shorter than x"):
        machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205", healthy=healthy[:2000])
    with pytest.raises(ValueError, match="healthy_rpm"):
        machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205", healthy=healthy, healthy_rpm=-1.0)


def test_envelope_margins_equal_numpy_peer():
    sys.path.insert(0, str(REPO / "benches" / "peers"))
    spec = importlib.util.spec_from_file_location("diagnose_peer", REPO / "benches" / "peers" / "diagnose_peer.py")
    peer = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(peer)
    for kind in ("inner_race", "outer_race", "ball", "healthy"):
        x = synthetic(kind, seed=7)
        d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205").to_dict()
        verdict, margins = peer.diagnose(x, FS, FR, peer.SKF6205)
        ours, power = {}, {}
        for m in d["methods"]:
            if m["method"].startswith("envelope"):
                for f in m["faults"]:
                    ours[f["kind"]] = max(ours.get(f["kind"], -np.inf), f["margin"])
                    assert len(f["band_metrics"]) == len(f["lines"])
            if m["method"] == "envelope_whitened":
                power = {f["kind"]: f["total_band_power"] for f in m["faults"]}
        for name, key in (("inner_race", "inner"), ("outer_race", "outer"), ("ball", "ball")):
            # the peer's documented agreement on the CWRU records: 0.0097
            assert ours[name] == pytest.approx(margins[key]["margin"], abs=0.01), (kind, name)
            # faultBandMetrics' total band power of the whole-band envelope's line windows:
            # equal to 1.7e-4 (the peer forms the envelope at a power-of-two rate, the
            # pipeline at 2^a 3^b 5^c, and the end taper's square, subtracted with the mean,
            # is sampled at that rate: the peer at the pipeline's rate agrees to 1e-15)
            assert power[name] == pytest.approx(margins[key]["whole_band_power"], rel=5e-4, abs=0.0), (kind, name)


def test_two_faults_in_resonances_of_their_own_are_multiple_like_the_peer():
    # An outer-race defect strikes the housing directly, an inner-race or ball defect
    # through the rolling elements: impacts of two faults can ring resonances of their own.
    # Equal impact trains at 2.5 and 4.5 kHz are `multiple` in the package and in the
    # NumPy peer (its rule written from decision.rs: a second fault with a band where,
    # without the first's lines, it outscores the first); the peer's --pairs run gives
    # 15/15 of these records `multiple`.
    spec = importlib.util.spec_from_file_location("diagnose_peer", REPO / "benches" / "peers" / "diagnose_peer.py")
    peer = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(peer)
    trains = {
        "inner_race": lambda res, seed: impacts(F["bpfi"], fs=FS, seconds=4.0, shaft_hz=FR,
                                                resonance_hz=res, noise=0.0, seed=seed),
        "outer_race": lambda res, seed: impacts(F["bpfo"], fs=FS, seconds=4.0,
                                                resonance_hz=res, noise=0.0, seed=seed),
        "ball": lambda res, seed: impacts(F["ball_fault"], fs=FS, seconds=4.0, shaft_hz=F["ftf"],
                                          resonance_hz=res, noise=0.0, seed=seed),
    }
    for a, b in (("inner_race", "outer_race"), ("outer_race", "ball"), ("inner_race", "ball")):
        x = trains[a](2_500.0, 3) + trains[b](4_500.0, 103)
        x = x + 0.5 * np.random.default_rng(1003).standard_normal(len(x))
        r = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205")
        reported = {f["kind"] for f in r.evidence if f["reported"]}
        assert r.verdict == "multiple" and reported == {a, b}, (a, b, r.evidence)
        assert peer.diagnose(x, FS, FR, peer.SKF6205)[0] == "multiple", (a, b)


@pytest.mark.parametrize("record, fs, rpm, want", [
    ("cwru_de12k_ir007_0hp_105", 12_000.0, 1797.0, "inner_race"),
    ("cwru_de12k_ir021_1hp_210_fe", 12_000.0, 1772.0, "inner_race"),
    ("cwru_de12k_or007at6_1hp_131", 12_000.0, 1772.0, "outer_race"),
    ("cwru_de12k_b014_1hp_186", 12_000.0, 1772.0, "ball"),
    ("cwru_normal48k_0hp_097", 48_000.0, 1796.0, "healthy"),
])
def test_real_records(record, fs, rpm, want):
    # CWRU: the faulty bearing is the drive-end SKF 6205 in every test (both channels).
    x = cwru_record(record)
    assert machdiag.diagnose(x, fs, rpm=rpm, bearing="skf-6205").verdict == want


def test_no_signal():
    d = machdiag.diagnose(np.full(5000, 0.25), FS, rpm=RPM, bearing="skf-6205")
    assert d.verdict == "no_signal" and d.margin is None and d.indicators == {}
    assert d.faults == [] and d.evidence == [] and d.warnings == []
    assert "constant" in d.to_dict()["reason"]
    with pytest.raises(ValueError, match="no_signal"):
        d.plot("x.svg")


def test_clipping_warns():
    x = np.clip(synthetic("outer_race"), -1.0, 1.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205")
    assert any("clip" in str(w.message) for w in caught)
    assert any("clip" in w for w in d.warnings)


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(rpm=RPM), ValueError, r"which bearing\? give bearing=NAME \(mb-er16k, skf-6205, skf-6203\)"),
    (dict(bearing="skf-6205"), ValueError, "give the shaft speed"),
    (dict(bearing="skf-6205", rpm=RPM, shaft_hz=FR), ValueError, "not several"),
    (dict(bearing="skf-6205", rpm=-1797.0), ValueError, "the shaft speed must be positive, got -1797 rpm"),
    (dict(bearing="skf-6205", rpm=RPM, speed_uncertainty=0.7), ValueError, r"speed_uncertainty must be in \[0, 0.5\), got 0.7"),
    (dict(bearing="skf-6205", rpm_range=(1800.0, 1700.0)), ValueError, "0 < MIN < MAX"),
    (dict(bearing="6209", rpm=RPM), ValueError, "unknown bearing '6209'"),
    (dict(bearing=9, rpm=RPM), TypeError, "catalog name"),
])
def test_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        machdiag.diagnose(synthetic("healthy"), FS, **kwargs)


def test_bad_signals():
    ok = dict(rpm=RPM, bearing="skf-6205")
    with pytest.raises(ValueError, match="sampling rate must be positive and finite, got -12000 Hz"):
        machdiag.diagnose(synthetic("healthy"), -12_000.0, **ok)
    x = synthetic("healthy")
    x[100] = np.nan
    with pytest.raises(ValueError, match="sample 100"):
        machdiag.diagnose(x, FS, **ok)
    with pytest.raises(ValueError, match="one-dimensional"):
        machdiag.diagnose(np.zeros((100, 2)), FS, **ok)
    with pytest.raises(TypeError, match="complex"):
        machdiag.diagnose(np.ones(100, complex), FS, **ok)
    with pytest.raises(ValueError, match="short|samples"):
        machdiag.diagnose(np.random.default_rng(0).standard_normal(10), FS, **ok)


def test_a_record_longer_than_ten_seconds_is_diagnosed_in_pieces():
    # The textbook signal's spacing jitter accumulates (a random walk of the impacts'
    # phase), as a slowly drifting speed does: 12 s are diagnosed as two pieces of 6 s.
    x = impacts(F["bpfo"], fs=FS, seconds=12.0, noise=0.5, seed=3)
    d = machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205")
    assert d.verdict == "outer_race"
    pieces = d.to_dict()["pieces"]
    assert (pieces["count"], pieces["seconds"]) == (2, 6.0) and pieces["shown"] in (1, 2)
    short = machdiag.diagnose(x[: int(10 * FS)], FS, rpm=RPM, bearing="skf-6205")
    assert short.verdict == "outer_race" and short.to_dict()["pieces"] is None
