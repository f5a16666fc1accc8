//! The vectorised right-hand side (`BearingModel::rhs_f64`, balls in SIMD lanes) against the
//! generic model it re-expresses (`System::rhs`), on random states of bearings with every
//! kind of fault, ball counts that fill the lanes or leave some spare, and a traction law
//! without a lane form of its own.

use bondgraph_core::System;
use proptest::prelude::*;
use rebearing::{
    BearingGeometry, BearingModel, BearingModelConfig, Fault, FaultLocation, FaultShape,
    RegularizedCoulomb, Roughness, TractionLaw,
};

/// Table 1's bearing with `balls` balls and, if `faulty`, a dent on each race and one on
/// ball 0 and roughness (0.1 µm RMS, small enough to keep the test states loaded) on both races and the last ball; all at the bottom of the load zone, where the test's states put loaded balls.
fn model_with<T: TractionLaw>(balls: usize, faulty: bool, traction: T) -> BearingModel<T> {
    let g = BearingGeometry::mb_er16k().with_balls(balls).unwrap();
    let mut config = BearingModelConfig::table_1(&g);
    let (d_o, d_i, d_b) = (
        g.outer_raceway_diameter_m(),
        g.inner_raceway_diameter_m(),
        g.ball_diameter_m(),
    );
    let bottom = -std::f64::consts::FRAC_PI_2;
    if faulty {
        let fault = |location, width, depth, angle, surface| {
            Fault::new(
                location,
                width,
                depth,
                FaultShape::Rectangular,
                angle,
                surface,
                d_b,
            )
            .unwrap()
        };
        config.faults = vec![
            fault(FaultLocation::OuterRace, 4.0e-3, 0.5e-3, bottom, d_o),
            fault(FaultLocation::InnerRace, 3.0e-3, 0.3e-3, bottom + 0.2, d_i),
            fault(FaultLocation::Ball(0), 2.0e-3, 0.2e-3, 0.4, d_b),
        ];
        // And rough surfaces: both races and the last ball (ball 0 itself when alone).
        config.roughness = [
            FaultLocation::OuterRace,
            FaultLocation::InnerRace,
            FaultLocation::Ball(balls - 1),
        ]
        .iter()
        .zip(1u64..)
        .map(|(&location, seed)| Roughness {
            location,
            rms_m: 0.1e-6,
            correlation_length_m: 0.3e-3,
            seed,
        })
        .collect();
    }
    BearingModel::with_traction(g, config, traction).unwrap()
}

/// The rolling start with every ball turned along its orbit by `shift` (so balls sit in the
/// faults for some draws), pressed in or lifted by `squeeze`, and given extra velocities
/// `slip` (m/s, m/s, rad/s ×100) and spin angles; the rings displaced and moving.
fn perturbed_state<T: TractionLaw>(
    m: &BearingModel<T>,
    shift: f64,
    squeeze: &[f64],
    slip: &[f64],
    ring: &[f64; 8],
) -> Vec<f64> {
    let mut x = m.rolling_start().unwrap();
    let (c, s) = (shift.cos(), shift.sin());
    for k in 0..m.balls() {
        let b = BearingModel::<T>::ball_index(k);
        let (px, py) = (x[b], x[b + 1]);
        let r = (px * px + py * py).sqrt();
        let grow = (r + squeeze[k % squeeze.len()]) / r;
        x[b] = (px * c - py * s) * grow;
        x[b + 1] = (px * s + py * c) * grow;
        x[b + 2] = 3.0 * slip[(k + 1) % slip.len()];
        let (vx, vy) = (x[b + 3], x[b + 4]);
        x[b + 3] = vx * c - vy * s + slip[k % slip.len()];
        x[b + 4] = vx * s + vy * c + slip[(k + 2) % slip.len()];
        x[b + 5] += 100.0 * slip[(k + 3) % slip.len()];
    }
    x[0] += ring[0];
    x[1] += ring[1];
    x[2] += ring[2];
    x[3] += ring[3];
    x[4] = 40.0 * ring[4] / 4e-6;
    let o = m.outer_index();
    x[o] += 1e-3 * ring[5];
    x[o + 1] += 1e-3 * ring[6];
    x[o + 2] += ring[7];
    x
}

/// Every entry of the vectorised derivative against the generic one: positions' rates
/// exactly, accelerations as forces (m a, I α / r_b) against the largest contact force.
///
/// The tolerance is the problem's conditioning, not the arithmetic's: a deflection is the
/// difference δ = R − ρ of two lengths 10⁴ times larger, so one rounding of ρ (the fused
/// multiply–adds of the lane form round differently) moves δ by ≈ ε R = 3.5·10⁻¹⁸ m and a
/// contact force by the contact stiffness times that, ≈ 10⁻⁹ N: 10⁻¹⁰ of the loads.
const RELATIVE: f64 = 1e-10;

fn compare<T: TractionLaw>(m: &BearingModel<T>, x: &[f64]) -> Result<(), TestCaseError> {
    let p = m.default_params();
    let reference = m.rhs_vec(0.0, x, &p).unwrap();
    let mut fast = vec![f64::NAN; m.n_states()];
    m.rhs_f64(x, &p, &mut fast);
    let (mb, jb) = m.ball_mass_and_inertia();
    let rb = m.geometry().ball_diameter_m() / 2.0;
    let (mi, mo) = (m.config().inner_mass_kg, m.config().outer_mass_kg);
    let o = m.outer_index();
    // Force-like value and its unit mass for each state's derivative.
    let weight = |i: usize| -> Option<f64> {
        match i {
            2 | 3 => Some(mi),
            _ if i == o + 2 || i == o + 3 => Some(mo),
            _ if i >= 5 && i < o => match (i - 5) % 6 {
                3 | 4 => Some(mb),
                5 => Some(jb / rb),
                _ => None,
            },
            _ => None,
        }
    };
    let scale = (0..m.n_states())
        .filter_map(|i| weight(i).map(|w| (reference[i] * w).abs()))
        .fold(1e-9_f64, f64::max);
    // The outputs: accelerations as forces, displacements exactly, loads against the
    // largest contact force and deflections against the largest deflection.
    let y_ref = m.output_vec(0.0, x, &p).unwrap();
    let mut y = vec![f64::NAN; m.n_outputs()];
    m.output_f64(x, &p, &mut y).unwrap();
    let reach = m.geometry().outer_raceway_diameter_m();
    for j in 0..m.n_outputs() {
        let tolerance = match j {
            0 | 1 => RELATIVE * scale / mo,
            2 | 3 => 0.0,
            _ if (j - 4) % 4 < 2 => RELATIVE * scale,
            _ => 8.0 * f64::EPSILON * reach,
        };
        prop_assert!(
            (y[j] - y_ref[j]).abs() <= tolerance,
            "output {}: {} vs {}",
            j,
            y[j],
            y_ref[j]
        );
    }
    for i in 0..m.n_states() {
        match weight(i) {
            None => prop_assert_eq!(fast[i], reference[i], "rate of state {}", i),
            Some(w) => prop_assert!(
                ((fast[i] - reference[i]) * w).abs() <= RELATIVE * scale,
                "state {}: {} vs {} (force scale {:e} N)",
                i,
                fast[i],
                reference[i],
                scale
            ),
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    #[test]
    fn vectorized_rhs_equals_the_generic_model(
        balls in prop::sample::select(vec![1usize, 2, 3, 4, 5, 8, 9, 13]),
        faulty in any::<bool>(),
        shift in -0.3..0.3_f64,
        squeeze in prop::collection::vec(-3e-6..6e-6_f64, 1..5),
        slip in prop::collection::vec(-0.05..0.05_f64, 1..5),
        ring in prop::array::uniform8(-4e-6..4e-6_f64),
    ) {
        let m = model_with(balls, faulty, rebearing::BoundaryLubrication::default());
        compare(&m, &perturbed_state(&m, shift, &squeeze, &slip, &ring))?;
    }

    #[test]
    fn a_law_without_lanes_uses_its_scalar_coefficient(
        shift in -0.3..0.3_f64,
        squeeze in prop::collection::vec(-3e-6..6e-6_f64, 1..5),
        slip in prop::collection::vec(-0.05..0.05_f64, 1..5),
        ring in prop::array::uniform8(-4e-6..4e-6_f64),
    ) {
        let law = RegularizedCoulomb { mu: 0.1, slip_scale: 0.01 };
        let m = model_with(9, true, law);
        compare(&m, &perturbed_state(&m, shift, &squeeze, &slip, &ring))?;
    }
}

/// The sign conventions cannot hide in the comparison: the test's states do load the
/// contacts and pass the faults.
#[test]
fn the_test_states_load_contacts_and_reach_faults() {
    let m = model_with(9, true, rebearing::BoundaryLubrication::default());
    let healthy = model_with(9, false, rebearing::BoundaryLubrication::default());
    let x = perturbed_state(&m, 0.0, &[2e-6], &[0.01], &[0.0; 8]);
    let p = m.default_params();
    let y = m.output_vec(0.0, &x, &p).unwrap();
    let loaded = (0..9).filter(|k| y[4 + 4 * k] > 1.0).count();
    assert!(loaded >= 3, "{loaded} loaded balls");
    // Ball 0 sits at the bottom, in the outer-race dent: the faulty bearing's forces differ.
    let (mut a, mut b) = (vec![0.0; m.n_states()], vec![0.0; m.n_states()]);
    m.rhs_f64(&x, &p, &mut a);
    healthy.rhs_f64(&x, &p, &mut b);
    let k = BearingModel::<rebearing::BoundaryLubrication>::ball_index(0);
    assert!(
        (a[k + 4] - b[k + 4]).abs() > 1.0,
        "{} vs {}",
        a[k + 4],
        b[k + 4]
    );
}
