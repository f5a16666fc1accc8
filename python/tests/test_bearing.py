"""Bearings and fault frequencies against the closed form and CWRU's published multipliers."""
import math

import pytest

import machdiag


def closed_form(z, d, pitch, angle_deg, fr):
    """Kinematic fault frequencies, stationary outer race (Randall & Antoni 2011, eq. 1-4)."""
    r = d / pitch * math.cos(math.radians(angle_deg))
    bsf = pitch / (2 * d) * fr * (1 - r * r)
    return {
        "shaft": fr,
        "bpfi": z / 2 * fr * (1 + r),
        "bpfo": z / 2 * fr * (1 - r),
        "ftf": fr / 2 * (1 - r),
        "bsf": bsf,
        "ball_fault": 2 * bsf,
    }


@pytest.mark.parametrize("angle", [0.0, 15.0, 40.0])
def test_explicit_geometry_matches_closed_form(angle):
    b = machdiag.Bearing(balls=12, ball_diameter_mm=9.5, pitch_diameter_mm=52.0,
                         contact_angle_deg=angle)
    got = machdiag.fault_frequencies(b, 24.7)
    want = closed_form(12, 9.5, 52.0, angle, 24.7)
    assert got.keys() == want.keys()
    for k in want:
        assert got[k] == pytest.approx(want[k], rel=1e-14), k


def test_cwru_published_multipliers():
    # CWRU Bearing Data Center, bearing page: SKF 6205-2RS JEM drive end, SKF 6203-2RS fan
    # end, multiples of the shaft speed ("BSF" there is the ball fault frequency, 2 x spin).
    # The published figures agree with the closed form to 7e-5 relative, not to their last
    # digit (the 6205's FTF 0.39828 is 3e-5 below its own BPFO / 4.5; the 6203's 0.3817 is
    # 0.38164 rounded up), hence rel=2e-4.
    published = {
        "skf-6205": {"bpfi": 5.4152, "bpfo": 3.5848, "ftf": 0.39828, "ball_fault": 4.7135},
        "skf-6203": {"bpfi": 4.9469, "bpfo": 3.0530, "ftf": 0.3817, "ball_fault": 3.9874},
    }
    for name, table in published.items():
        f = machdiag.fault_frequencies(name, 1.0)
        for k, v in table.items():
            assert f[k] == pytest.approx(v, rel=2e-4), (name, k)


def test_catalog_names_and_geometry():
    assert machdiag.catalog() == ["mb-er16k", "skf-6205", "skf-6203"]
    b = machdiag.Bearing.named("MB_ER16K")
    assert b.name == "mb-er16k"
    # Table 1 of the dissertation: 9 balls of 7.94 mm on 39.32 mm.
    assert (b.balls, b.ball_diameter_mm, b.pitch_diameter_mm, b.contact_angle_deg) == (9, 7.94, 39.32, 0.0)
    assert repr(b) == 'Bearing.named("mb-er16k")'
    assert machdiag.fault_frequencies("6205", 30.0) == machdiag.fault_frequencies(machdiag.Bearing.named("skf-6205"), 30.0)


@pytest.mark.parametrize("args, message", [
    ((2, 7.0, 39.0), r"2 balls \(at least 3 are needed\)"),
    ((9, 0.0, 39.0), "ball diameter"),
    ((9, 7.0, 6.0), "is not larger than the ball diameter"),
    ((20, 7.94, 39.32), "do not fit on a"),
    ((9, 7.94, 39.32, 90.0), "contact angle 90°"),
])
def test_impossible_geometry_is_a_value_error(args, message):
    with pytest.raises(ValueError, match=message):
        machdiag.Bearing(*args)


def test_bad_bearing_arguments():
    with pytest.raises(ValueError, match=r"unknown bearing 'skf-9999' \(mb-er16k, skf-6205, skf-6203\)"):
        machdiag.fault_frequencies("skf-9999", 30.0)
    with pytest.raises(TypeError, match="catalog name"):
        machdiag.fault_frequencies(6205, 30.0)
    for bad in (0.0, -3.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="shaft frequency"):
            machdiag.fault_frequencies("skf-6205", bad)
