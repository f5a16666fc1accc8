//! The cage (`rebearing::cage`): a pocket wall pushes its ball back by Hooke's law, the
//! vectorised right-hand side agrees with the generic one, and over a run the cage keeps
//! the balls' spacing within its pockets' play, where the cage-less model's balls meet
//! (and `simulate` says so instead of letting them pass through each other).

use bondgraph_core::integrate::{Control, Observer, Stats};
use bondgraph_core::System;
use rebearing::{
    simulate, BearingError, BearingGeometry, BearingModel, BearingModelConfig, BoundaryLubrication,
    Cage, SimulationOptions,
};

type Model = BearingModel<BoundaryLubrication>;

fn model(g: BearingGeometry, cage: Option<Cage>, shaft_hz: f64) -> Model {
    let mut c = BearingModelConfig::table_1(&g);
    c.shaft_hz = shaft_hz;
    c.cage = cage;
    BearingModel::new(g, c).unwrap()
}

#[test]
fn a_pocket_wall_pushes_its_ball_back_by_hookes_law() {
    let g = BearingGeometry::mb_er16k();
    // With play, so that only the pushed ball touches its wall.
    let cage = Cage {
        clearance_m: 1e-4,
        ..Cage::ideal(&g).unwrap()
    };
    let with = model(g, Some(cage), 35.0);
    let without = model(g, None, 35.0);
    let p = with.default_params();
    let mut x = with.rolling_start().unwrap();
    // Ball 3 (in the unloaded zone) pushed ahead of its pocket's mid-plane by the play plus
    // 10 µm, along the pocket's normal u⊥.
    let k = 3;
    let c = with.cage_index().unwrap();
    let a = x[c] + std::f64::consts::TAU * k as f64 / g.balls() as f64;
    let normal = (-a.sin(), a.cos());
    let b = Model::ball_index(k);
    // The rolling start centres the balls on the outer ring, which sags by nanometres.
    let offset = normal.0 * x[b] + normal.1 * x[b + 1];
    let shift = cage.clearance_m + 1e-5;
    x[b] += shift * normal.0;
    x[b + 1] += shift * normal.1;
    let penetration = offset + shift - cage.clearance_m;
    // Moving with the cage (v = ω_c × r), the ball keeps its penetration: ṗ = 0.
    x[b + 3] = -x[c + 1] * x[b + 1];
    x[b + 4] = x[c + 1] * x[b];
    let mut dx_with = vec![0.0; with.n_states()];
    with.rhs(0.0, &x, &p, &mut dx_with);
    let mut dx_without = vec![0.0; without.n_states()];
    without.rhs(0.0, &x[..without.n_states()], &p, &mut dx_without);
    let (m, _) = with.ball_mass_and_inertia();
    let push = cage.stiffness_n_m * penetration; // N
    for (q, n) in [(3, normal.0), (4, normal.1)] {
        let got = dx_with[b + q] - dx_without[b + q];
        let want = -push * n / m;
        // Rounding of the difference of two ~10⁵ m/s² accelerations.
        assert!(
            (got - want).abs() <= 1e-12 * push / m,
            "ball {k} state {q}: {got} vs {want}"
        );
    }
    // Every other ball sits mid-pocket and feels nothing.
    for j in (0..g.balls()).filter(|&j| j != k) {
        let bj = Model::ball_index(j);
        assert_eq!(dx_with[bj + 3], dx_without[bj + 3]);
    }
    // The ball pushes the cage ahead with the torque F (u·r).
    let lever = a.cos() * x[b] + a.sin() * x[b + 1];
    let torque = dx_with[c + 1] * cage.inertia_kg_m2;
    assert!(
        (torque - push * lever).abs() <= 1e-12 * push * lever,
        "{torque} vs {}",
        push * lever
    );
    assert_eq!(dx_with[c], x[c + 1]);
    // The vectorised form (what the integrators evaluate) agrees, to the rounding of the
    // contact deflections it computes in another order (tests/vectorized_rhs.rs).
    let mut dx_lanes = vec![0.0; with.n_states()];
    with.rhs_f64(&x, &p, &mut dx_lanes);
    for (i, (u, v)) in dx_lanes.iter().zip(&dx_with).enumerate() {
        assert!(
            (u - v).abs() <= 1e-9 * v.abs().max(1.0),
            "state {i}: {u} vs {v}"
        );
    }
}

#[test]
fn the_ideal_cage_from_the_geometry() {
    // SKF 6205: 9 balls of 7.94 mm on a 39.04 mm pitch circle. A ball of 2.03 g on its
    // pocket's wall rings at 2 kHz with 0.7 of critical damping; the inertia is a steel
    // band 0.6 d × 0.1 d round the pitch circle, its mass at the pitch radius.
    let g = BearingGeometry::skf_6205();
    let c = Cage::ideal(&g).unwrap();
    let (d, pitch) = (7.94e-3, 39.04e-3);
    let rho = g.material().density_kg_m3;
    let ball = rho * std::f64::consts::PI / 6.0 * d * d * d;
    let mass = rho * std::f64::consts::PI * pitch * 0.6 * d * 0.1 * d;
    assert!((c.inertia_kg_m2 / (mass * pitch * pitch / 4.0) - 1.0).abs() < 1e-3);
    let f = (c.stiffness_n_m / ball).sqrt() / std::f64::consts::TAU;
    assert!((f - 2000.0).abs() < 2.0, "{f} Hz");
    let zeta = c.damping_n_s_m / (2.0 * (c.stiffness_n_m * ball).sqrt());
    assert!((zeta - 0.7).abs() < 1e-3, "{zeta}");
    assert_eq!(c.clearance_m, 0.0);
    // Bad parameters are typed errors.
    let bad = Cage {
        clearance_m: -1e-4,
        ..c
    };
    let mut config = BearingModelConfig::table_1(&g);
    config.cage = Some(bad);
    assert!(matches!(
        BearingModel::new(g, config),
        Err(BearingError::InvalidOperatingPoint { value, .. }) if value == -1e-4
    ));
}

/// The smallest distance between neighbouring balls' centres over the run (m).
struct Spacing<'a> {
    model: &'a Model,
    closest: f64,
    widest: f64,
}

impl Observer for Spacing<'_> {
    fn on_step(&mut self, _t: f64, x: &[f64], _s: &Stats) -> Control {
        let z = self.model.balls();
        for k in 0..z {
            let (a, b) = (Model::ball_index(k), Model::ball_index((k + 1) % z));
            let d = ((x[a] - x[b]).powi(2) + (x[a + 1] - x[b + 1]).powi(2)).sqrt();
            self.closest = self.closest.min(d);
            self.widest = self.widest.max(d);
        }
        Control::Continue
    }
}

#[test]
fn the_cage_keeps_the_spacing_where_cage_less_balls_meet() {
    // The SKF 6203 at 29.95 Hz: without a cage two balls meet well within a second.
    let g = BearingGeometry::skf_6203();
    let options = SimulationOptions {
        duration_s: 0.6,
        settle_s: 0.0,
        fs: 2_000.0,
        ..SimulationOptions::default()
    };
    let bare = model(g, None, 29.95);
    match simulate(&bare, &options, &mut ()) {
        Err(BearingError::BallsMeet {
            time_s,
            distance_mm,
            diameter_mm,
            ..
        }) => {
            assert!(time_s > 0.05 && time_s < 0.6, "met at {time_s} s");
            assert!(distance_mm < diameter_mm);
        }
        other => panic!(
            "expected the balls to meet, got {:?}",
            other.map(|s| s.stats)
        ),
    }
    let cage = Cage::ideal(&g).unwrap();
    let caged = model(g, Some(cage), 29.95);
    let mut spacing = Spacing {
        model: &caged,
        closest: f64::INFINITY,
        widest: 0.0,
    };
    simulate(&caged, &options, &mut spacing).unwrap();
    // Neighbours' centres are a chord 2ρ sin(π/Z) apart when each sits at its place; the
    // pockets have no play, and their walls give under the small forces that hold the
    // balls (achieved 2026-12-20: −0.01…+1.2 µm, the balls' radial motion between the
    // races included; asserted within 5 µm, where the cage-less balls come 6.7 mm closer).
    let rho = 0.25 * (g.inner_raceway_diameter_m() + g.outer_raceway_diameter_m());
    let chord = 2.0 * rho * (std::f64::consts::PI / g.balls() as f64).sin();
    let play = 5e-6;
    assert!(
        spacing.closest > chord - play && spacing.widest < chord + play,
        "neighbours {:+.2}…{:+.2} µm from their even spacing, allowed ± {:.2} µm",
        (spacing.closest - chord) * 1e6,
        (spacing.widest - chord) * 1e6,
        play * 1e6
    );
}
