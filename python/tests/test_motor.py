"""The induction motor's start-up and observability from Python."""
import numpy as np
import pytest

import machdiag


def tail_mean(r, key, from_s=1.4):
    return r[key][r["t"] >= from_s].mean()


def test_startup_physics():
    r = machdiag.motor_startup(1.5, 10_000.0)
    assert len(r["t"]) == 15_001 and r["t"][-1] == pytest.approx(1.5)
    # Kirchhoff's current law at the star point: the phase currents sum to zero
    # (4e-14 A achieved against a 39 A peak).
    assert np.abs(r["i1"] + r["i2"] + r["i3"]).max() < 1e-10 * np.abs(r["i1"]).max()
    # The no-load speed: the dissertation measured 3501 rpm (fig. 52); the model gives
    # 3493.3 (-0.22 %).
    rpm = tail_mean(r, "omega") * 60 / (2 * np.pi)
    assert rpm == pytest.approx(3501.0, rel=0.005)
    # In steady state the air-gap torque balances the load and the viscous friction
    # R_br * omega (the bond graph's mechanical resistance).
    p = r["params"]
    for load in (0.0, 1.0):
        q = r if load == 0.0 else machdiag.motor_startup(1.5, 10_000.0, params={"T_L": load})
        want = load + p["R_br"] * tail_mean(q, "omega")
        assert tail_mean(q, "torque") == pytest.approx(want, rel=2e-3), load


def test_parameters_and_errors():
    p = machdiag.motor_parameters()
    assert list(p)[:3] == ["R_s1", "R_s2", "R_s3"] and p["T_L"] == 0.0
    r = machdiag.motor_startup(0.05, 5_000.0, params={"R_s1": 2.5})
    assert r["params"]["R_s1"] == 2.5 and r["params"]["R_s2"] == p["R_s2"]
    with pytest.raises(ValueError, match="unknown parameter 'R_x'"):
        machdiag.motor_startup(0.05, params={"R_x": 1.0})
    with pytest.raises(ValueError, match="duration"):
        machdiag.motor_startup(2000.0)
    with pytest.raises(ValueError, match="sampling rate"):
        machdiag.motor_startup(0.1, 0.0)
    # 1e9 samples asked 48 GB and aborted the interpreter
    with pytest.raises(ValueError, match=r"1.000e9 samples; at most 1e7"):
        machdiag.motor_startup(1.0, 1e9)


def test_observability_of_the_rotor_angle():
    # The dissertation's fig. 54: without the rotor angle among the observations (its case
    # 1) the observability matrix keeps rank 5 of 6 along the start-up; with it, full rank.
    o = machdiag.observability(step_s=0.2)
    assert o["schema"] == "machdiag.observability/1"
    assert o["unknowns"] == ["phi_s_alpha", "phi_s_beta", "phi_r_alpha", "phi_r_beta", "p", "theta"]
    assert set(o["rank"]) == {5}
    assert o["add_sensor"][0]["sensor"] == "theta"
    full = machdiag.observability(["i1", "i2", "i3", "theta"], step_s=0.2)
    assert set(full["rank"]) == {6}
    with pytest.raises(ValueError, match="unknown sensor 'flux'"):
        machdiag.observability(["flux"])
    with pytest.raises(ValueError, match="asks for 1.200e9 analysis times"):
        machdiag.observability(step_s=1e-9)


def test_ekf_tracks_a_stator_resistance():
    # Truth: the full 34-bar model with R_s1 = 3.0 ohm (Table 8: 2.1), currents and speed at
    # 2 kHz for 3 s with the filter's default noise levels; the filter (lumped rotor) starts
    # from R_s1 = 1.0 and ends at 2.972 +- 0.142 ohm.
    r = machdiag.motor_startup(3.0, 2000.0, params={"R_s1": 3.0})
    rng = np.random.default_rng(1)
    m = {k: r[k] + s * rng.standard_normal(len(r["t"]))
         for k, s in (("i1", 0.05), ("i2", 0.05), ("i3", 0.05), ("omega", 0.5))}
    tr = machdiag.ekf_track(r["t"], m, ["R_s1"], initial={"R_s1": 1.0}, param_walk=0.2)
    (p,) = tr["parameters"]
    assert p["name"] == "R_s1"
    assert p["estimate"] == pytest.approx(3.0, abs=0.1)
    assert abs(p["estimate"] - 3.0) < 2 * p["standard_deviation"]
    assert tr["R_s1"].shape == r["t"].shape and tr["R_s1"][0] < 1.5
    assert tr["summary"]["schema"] == "machdiag.ekf/1" and tr["summary"]["samples"] == len(r["t"])
    # missing values (NaN) over 5 ms: the filter predicts across them
    gap = {k: v.copy() for k, v in m.items()}
    hole = (r["t"] >= 1.0) & (r["t"] < 1.005)
    for v in gap.values():
        v[hole] = np.nan
    g = machdiag.ekf_track(r["t"], gap, ["R_s1"], initial={"R_s1": 1.0}, param_walk=0.2)
    assert g["parameters"][0]["estimate"] == pytest.approx(3.0, abs=0.1)


def test_ekf_errors():
    t = np.arange(10) * 1e-3
    ok = {"i1": np.zeros(10)}
    with pytest.raises(ValueError, match="unknown parameter 'R_q'"):
        machdiag.ekf_track(t, ok, ["R_q"])
    with pytest.raises(ValueError, match="no measured channels"):
        machdiag.ekf_track(t, {"flux": np.zeros(10)})
    with pytest.raises(ValueError, match="channel i1 has 9 samples where there are 10 times"):
        machdiag.ekf_track(t, {"i1": np.zeros(9)})
    with pytest.raises(ValueError, match=r"row 3: time 0.001 s is before"):
        machdiag.ekf_track(np.array([0, 1, 2, 1, 4]) * 1e-3, {"i1": np.zeros(5)})
    with pytest.raises(ValueError, match="row 2: a measurement is not finite"):
        machdiag.ekf_track(t, {"i1": np.r_[0.0, 0.0, np.inf, np.zeros(7)]})
    with pytest.raises(ValueError, match="R_r is not estimated"):
        machdiag.ekf_track(t, ok, initial={"R_r": 1.0})
    with pytest.raises(ValueError, match="a standard deviation must be positive"):
        machdiag.ekf_track(t, ok, noise={"i1": -1.0})
