//! Geometry, kinematics and the quasi-static load distribution against closed forms and
//! published values.

use rebearing::load_distribution::solve;
use rebearing::{
    radial_load_distribution, BearingError, BearingGeometry, FaultFrequencies, Material,
};

#[test]
fn table_1_fault_frequencies() {
    // Dissertation Table 5 at 35 Hz (its rounding): 189.28 / 125.72 / 166.32 / 13.96 Hz.
    let f = FaultFrequencies::of(&BearingGeometry::mb_er16k(), 35.0).unwrap();
    assert!((f.bpfi_hz - 189.3).abs() < 0.05);
    assert!((f.bpfo_hz - 125.7).abs() < 0.05);
    assert!((f.ball_fault_hz - 166.3).abs() < 0.05);
    assert!((f.ftf_hz - 13.97).abs() < 0.01);
    assert_eq!(f.bpfi_sideband(1, 1), f.bpfi_hz + 35.0);
}

#[test]
fn cwru_multipliers() {
    // CWRU's published multiples of the shaft frequency for the 6205 and 6203.
    let de = FaultFrequencies::of(&BearingGeometry::skf_6205(), 1.0).unwrap();
    for (ours, published) in [
        (de.bpfi_hz, 5.4152),
        (de.bpfo_hz, 3.5848),
        (de.ftf_hz, 0.39828),
        (de.ball_fault_hz, 4.7135),
    ] {
        assert!((ours - published).abs() < 5e-4, "{ours} vs {published}");
    }
    let fe = FaultFrequencies::of(&BearingGeometry::skf_6203(), 1.0).unwrap();
    for (ours, published) in [
        (fe.bpfi_hz, 4.9469),
        (fe.bpfo_hz, 3.0530),
        (fe.ftf_hz, 0.3817),
        (fe.ball_fault_hz, 3.9874),
    ] {
        assert!((ours - published).abs() < 5e-4, "{ours} vs {published}");
    }
}

#[test]
fn table_1_geometry_has_zero_clearance() {
    let g = BearingGeometry::mb_er16k();
    // 47.26 − 31.38 − 2 × 7.94 = 0.
    assert!(g.diametral_clearance_m().abs() < 1e-15);
    // Ball mass ρ π d³/6 = 7750 · π · 7.94e-3³ / 6.
    let m = 7750.0 * std::f64::consts::PI * 7.94e-3_f64.powi(3) / 6.0;
    assert!((g.ball_mass_kg() - m).abs() < 1e-15);
}

#[test]
fn stribeck_constant_for_many_balls_and_zero_clearance() {
    // Stribeck/Sjövall: Q_max = F_r / (Z J_r(0.5)) = 4.37 F_r / Z for ε = 0.5 (zero
    // clearance, point contact; J_r(0.5) = 0.2288).
    let d = solve(90, 1e10, 0.0, 1000.0, 0.0).unwrap();
    let c = d.max_load_n() * 90.0 / 1000.0;
    assert!(
        (c - 1.0 / 0.2288).abs() < 0.01 * 4.37,
        "Q_max Z / F_r = {c}"
    );
    assert!((d.load_zone_half_angle_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // Balls beyond ±90° carry nothing.
    for (q, psi) in d.ball_loads_n.iter().zip(&d.ball_angles_rad) {
        if psi.cos() < -1e-12 {
            assert_eq!(*q, 0.0);
        }
    }
}

#[test]
fn equilibrium_holds_and_clearance_narrows_preload_spreads_the_zone() {
    // Fig. 14's cases: 0.08 mm clearance, zero, 0.02 mm preload at 100 N and 60 N.
    let base = BearingGeometry::mb_er16k();
    for load in [100.0, 60.0] {
        let mut zones = Vec::new();
        for clearance in [0.08e-3, 0.0, -0.02e-3] {
            let g = base.with_clearance_m(clearance).unwrap();
            let d = radial_load_distribution(&g, load, 0.0).unwrap();
            let f: f64 = d
                .ball_loads_n
                .iter()
                .zip(&d.ball_angles_rad)
                .map(|(q, p)| q * p.cos())
                .sum();
            assert!((f - load).abs() < 1e-9 * load, "equilibrium {f} vs {load}");
            zones.push((d.load_zone_half_angle_rad, d.loaded_balls(), d.max_load_n()));
        }
        let (clear, zero, pre) = (zones[0], zones[1], zones[2]);
        assert!(clear.0 < zero.0 && zero.0 < pre.0, "{zones:?}");
        // Clearance: fewer balls carry the load, so the heaviest carries more.
        assert!(clear.1 < zero.1 && clear.2 > zero.2, "{zones:?}");
        // Preload: every ball is loaded, and the preload adds to the external load.
        assert_eq!(pre.1, 9, "preload loads every ball: {zones:?}");
        assert!(pre.2 > zero.2, "{zones:?}");
    }
}

#[test]
fn bad_geometry_and_loads_are_typed_errors() {
    let steel = Material::TABLE_1_STEEL;
    assert!(matches!(
        BearingGeometry::from_mm(2, 7.94, 39.32, 31.38, 47.26, 4.1, 4.1, steel).unwrap_err(),
        BearingError::InvalidGeometry { .. }
    ));
    assert!(
        BearingGeometry::from_mm(20, 7.94, 39.32, 31.38, 47.26, 4.1, 4.1, steel).is_err(),
        "20 balls do not fit"
    );
    assert!(
        BearingGeometry::from_mm(9, 7.94, 39.32, 31.38, 47.26, 3.9, 4.1, steel).is_err(),
        "groove tighter than ball"
    );
    assert!(
        BearingGeometry::from_mm(9, 7.94, 39.32, 40.0, 47.26, 4.1, 4.1, steel).is_err(),
        "inner raceway outside pitch"
    );
    assert!(
        BearingGeometry::mb_er16k().with_clearance_m(5e-3).is_err(),
        "clearance larger than half a ball"
    );
    assert!(FaultFrequencies::of(&BearingGeometry::mb_er16k(), 0.0).is_err());
    assert!(matches!(
        radial_load_distribution(&BearingGeometry::mb_er16k(), -5.0, 0.0).unwrap_err(),
        BearingError::InvalidOperatingPoint { .. }
    ));
    assert!(radial_load_distribution(&BearingGeometry::mb_er16k(), f64::NAN, 0.0).is_err());
}

#[test]
fn loads_and_speeds_beyond_a_bearing_are_refused() {
    use rebearing::{BearingError, BearingModel, BearingModelConfig};
    let g = BearingGeometry::skf_6205();
    let model = |load_n: f64, shaft_hz: f64| {
        let mut c = BearingModelConfig::table_1(&g);
        c.radial_load_n = load_n;
        c.shaft_hz = shaft_hz;
        BearingModel::new(g, c)
    };
    // The load at which the most loaded contact reaches 4200 MPa (ISO 76's definition of
    // the static load rating C0, which assumes the most loaded ball carries 5 F / Z).
    let (mut lo, mut hi) = (1_000.0, 50_000.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        match model(mid, 30.0) {
            Ok(_) => lo = mid,
            Err(BearingError::Overload { .. }) => hi = mid,
            Err(e) => panic!("{e}"),
        }
    }
    let ball_load = radial_load_distribution(&g, lo, 0.0).unwrap().max_load_n();
    // SKF's catalogue gives C0 = 7.8 kN for the 6205: 5 × 7800 / 9 = 4333 N on that ball.
    let iso = 5.0 * 7_800.0 / 9.0;
    assert!(
        (ball_load / iso - 1.0).abs() < 0.05,
        "yield at {lo:.0} N radial, {ball_load:.0} N on the ball vs {iso:.0} N"
    );
    assert!(matches!(
        model(1e12, 30.0),
        Err(BearingError::Overload { pressure_mpa, .. }) if pressure_mpa > 1e6
    ));
    // n·d_m: 30 Hz on a 39 mm pitch circle is 7e4 mm/min; 1e6 Hz is 2.4e9.
    assert!(model(110.0, 1_500.0).is_ok());
    assert!(matches!(
        model(110.0, 1e6),
        Err(BearingError::Overspeed { ndm, .. }) if (ndm / 2.3424e9 - 1.0).abs() < 1e-3
    ));
}
