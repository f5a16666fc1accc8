//! Rough surfaces (rebearing::roughness) against their definition: the RMS height, the
//! Gaussian autocorrelation σ² exp(−s²/ℓ²), the interpolant through the table with a
//! continuous slope, reproducibility by seed, and typed errors; and in the model, a rough
//! race shifts the contact deflection by the profile's height.

use bondgraph_core::System;
use num_complex::Complex64;
use rebearing::{
    BearingError, BearingGeometry, BearingModel, BearingModelConfig, FaultLocation, Roughness,
    SurfaceProfile,
};

fn rough(rms: f64, ell: f64, seed: u64) -> Roughness {
    Roughness {
        location: FaultLocation::OuterRace,
        rms_m: rms,
        correlation_length_m: ell,
        seed,
    }
}

#[test]
fn rms_height_is_sigma() {
    // Over the whole turn the cosines are orthogonal on the table: the RMS is σ exactly.
    let p = SurfaceProfile::generate(&rough(1e-6, 0.2e-3, 7), 23.63e-3).unwrap();
    assert!((p.rms() / 1e-6 - 1.0).abs() < 1e-9, "{}", p.rms());
}

#[test]
fn autocorrelation_is_gaussian() {
    // The circular autocorrelation of the table at lag s (arc length). The amplitudes are
    // deterministic (only the phases are random), so a single surface has it exactly:
    // Σₙ Aₙ²/2 cos(n s/R) over n ≥ 1. With all n ∈ ℤ that sum is, by Poisson's summation,
    // G σ² e^{−s²/ℓ²} (G = 2√π R/ℓ, up to images a circumference away); the profile has no
    // mean (n = 0), which removes one term: C(s) = σ² (G e^{−s²/ℓ²} − 1)/(G − 1), within
    // 1/G of the Gaussian.
    let (sigma, ell, r) = (1e-6, 0.2e-3, 23.63e-3);
    let p = SurfaceProfile::generate(&rough(sigma, ell, 3), r).unwrap();
    let h = p.heights();
    let n = h.len();
    let ds = std::f64::consts::TAU * r / n as f64;
    for lag_ell in [0.25, 0.5, 1.0, 1.5, 2.0] {
        let lag = (lag_ell * ell / ds).round() as usize;
        let s = lag as f64 * ds;
        let c: f64 = (0..n).map(|i| h[i] * h[(i + lag) % n]).sum::<f64>() / n as f64;
        let g = 2.0 * std::f64::consts::PI.sqrt() * r / ell;
        let want = sigma * sigma * (g * (-(s / ell) * (s / ell)).exp() - 1.0) / (g - 1.0);
        assert!(
            (c - want).abs() < 1e-8 * sigma * sigma,
            "lag {lag_ell} ℓ: {c:e} vs {want:e}"
        );
    }
}

#[test]
fn interpolant_passes_the_table_with_a_continuous_slope() {
    let p = SurfaceProfile::generate(&rough(1e-6, 0.3e-3, 11), 15.69e-3).unwrap();
    let h = p.heights();
    let n = h.len();
    let step = std::f64::consts::TAU / n as f64;
    for i in [0, 1, n / 3, n - 1] {
        let at = p.height(i as f64 * step);
        assert!((at - h[i]).abs() < 1e-18 + 1e-12 * h[i].abs(), "point {i}");
        // Periodic: a turn later, the same.
        let wrapped = p.height(i as f64 * step + std::f64::consts::TAU);
        assert!((wrapped - h[i]).abs() < 1e-15, "point {i} wrapped");
    }
    // The slope (complex step) just left and right of a table point agrees: C¹.
    let slope = |a: f64| p.height(Complex64::new(a, 1e-30)).im / 1e-30;
    for i in [5, n / 2] {
        let a = i as f64 * step;
        let (l, r) = (slope(a - 1e-9 * step), slope(a + 1e-9 * step));
        let scale = 1e-6 / (0.3e-3 / 15.69e-3);
        assert!((l - r).abs() < 1e-6 * scale, "{l} vs {r}");
    }
}

#[test]
fn the_seed_fixes_the_surface() {
    let r = 23.63e-3;
    let a = SurfaceProfile::generate(&rough(1e-6, 0.2e-3, 1), r).unwrap();
    let b = SurfaceProfile::generate(&rough(1e-6, 0.2e-3, 1), r).unwrap();
    let c = SurfaceProfile::generate(&rough(1e-6, 0.2e-3, 2), r).unwrap();
    assert_eq!(a, b);
    assert!(a
        .heights()
        .iter()
        .zip(c.heights())
        .any(|(x, y)| (x - y).abs() > 1e-7));
}

#[test]
fn bad_roughness_is_a_typed_error() {
    for r in [
        rough(0.0, 0.2e-3, 1),
        rough(f64::NAN, 0.2e-3, 1),
        rough(2e-3, 0.2e-3, 1),
        rough(1e-6, -1.0, 1),
        rough(1e-6, 1e-12, 1),
    ] {
        assert!(
            matches!(
                SurfaceProfile::generate(&r, 23.63e-3),
                Err(BearingError::InvalidGeometry { .. })
            ),
            "{r:?}"
        );
    }
    let g = BearingGeometry::mb_er16k();
    let mut c = BearingModelConfig::table_1(&g);
    c.roughness = vec![Roughness {
        location: FaultLocation::Ball(9),
        ..rough(1e-6, 0.2e-3, 1)
    }];
    assert!(BearingModel::new(g, c.clone()).is_err());
    c.roughness = vec![rough(1e-6, 0.2e-3, 1), rough(1e-6, 0.2e-3, 2)];
    assert!(BearingModel::new(g, c).is_err());
}

#[test]
fn a_rough_outer_race_shifts_the_outer_deflection_by_its_height() {
    // The same state (the rolling start, balls just touching) in a smooth and a rough
    // bearing: each ball's outer-contact deflection (an output, signed) differs by the
    // profile's height at the ball's direction seen from the outer ring's centre (the
    // outer race does not turn).
    let g = BearingGeometry::mb_er16k();
    let smooth = BearingModel::new(g, BearingModelConfig::table_1(&g)).unwrap();
    let mut c = BearingModelConfig::table_1(&g);
    let spec = rough(0.1e-6, 0.2e-3, 5);
    c.roughness = vec![spec];
    let rough_model = BearingModel::new(g, c).unwrap();
    let profile = SurfaceProfile::generate(&spec, g.outer_raceway_diameter_m() / 2.0).unwrap();
    let x = smooth.rolling_start().unwrap();
    let p = smooth.default_params();
    let a = smooth.output_vec(0.0, &x, &p).unwrap();
    let b = rough_model.output_vec(0.0, &x, &p).unwrap();
    let o = smooth.outer_index();
    let mut checked = 0;
    for k in 0..smooth.balls() {
        let i = BearingModel::<rebearing::BoundaryLubrication>::ball_index(k);
        let angle = (x[i + 1] - x[o + 1]).atan2(x[i] - x[o]);
        let (da, db) = (a[4 + 4 * k + 3], b[4 + 4 * k + 3]);
        let want = profile.height(angle);
        // Deflections of a few µm in f64: round-off near 1e-21 m.
        assert!(
            (db - da - want).abs() < 1e-18,
            "ball {k}: {} vs {want}",
            db - da
        );
        checked += 1;
    }
    assert_eq!(checked, smooth.balls());
}
