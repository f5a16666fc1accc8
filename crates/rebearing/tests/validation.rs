//! The dynamic model against independent references: the quasi-static load distribution
//! (a separate equilibrium solution), rolling kinematics (FTF) and its own energy balance.

use bondgraph_core::integrate::{
    Dopri5, Dopri5Options, FnOde, SampleGrid, StateRecorder, SystemOde,
};
use bondgraph_core::System;
use rebearing::{
    solve_with_centrifugal, BearingGeometry, BearingModel, BearingModelConfig, Fault,
    FaultFrequencies, FaultLocation, FaultShape,
};

fn healthy(gravity: bool) -> BearingModel {
    let g = BearingGeometry::mb_er16k();
    let mut c = BearingModelConfig::table_1(&g);
    c.gravity = gravity;
    BearingModel::new(g, c).unwrap()
}

/// Angle of a ball from the load line (−y), measured about the outer-ring centre.
fn load_angle(x: &[f64], b: usize, o: usize) -> f64 {
    (x[b] - x[o]).atan2(-(x[b + 1] - x[o + 1]))
}

#[test]
fn steady_ball_loads_match_the_quasi_static_distribution_and_balls_roll_at_ftf() {
    let m = healthy(false);
    let p = m.default_params();
    let g = *m.geometry();
    let (inner, outer) = m.contacts();
    let (mb, _) = m.ball_mass_and_inertia();
    let ftf = FaultFrequencies::of(&g, 35.0).unwrap().ftf_hz;
    let orbit = 0.25 * (g.inner_raceway_diameter_m() + g.outer_raceway_diameter_m());
    let centrifugal = mb * (std::f64::consts::TAU * ftf).powi(2) * orbit;
    let mut ode = SystemOde::new(&m, &p).unwrap();
    let mut x = m.rolling_start().unwrap();
    let options = Dopri5Options::default()
        .with_rtol(1e-8)
        .unwrap()
        .with_atol_per_component(m.absolute_tolerances(1.0))
        .unwrap();
    let mut solver = Dopri5::new(options);
    // 30 ms to settle, then 20 ms (a quarter of a cage turn) at 5 kHz.
    solver
        .integrate(&mut ode, 0.0, &mut x, 0.03, &SampleGrid::None, &mut ())
        .unwrap();
    let grid = SampleGrid::uniform(0.03, 5_000.0, 101).unwrap();
    let mut rec = StateRecorder::new(m.n_states());
    solver
        .integrate(&mut ode, 0.03, &mut x, 0.05, &grid, &mut rec)
        .unwrap();
    let o = m.outer_index();
    let mut worst = 0.0f64;
    let mut q_max = 0.0f64;
    let mut orbit_speeds = Vec::new();
    for i in 0..rec.times().len() {
        let s = rec.state(i);
        let y = m.output_vec(0.0, s, &p).unwrap();
        let b0 = BearingModel::<rebearing::BoundaryLubrication>::ball_index(0);
        let reference = solve_with_centrifugal(
            g.balls(),
            inner.stiffness,
            outer.stiffness,
            g.diametral_clearance_m(),
            p[0],
            load_angle(s, b0, o),
            centrifugal,
        )
        .unwrap();
        q_max = q_max.max(reference.max_load_n());
        for k in 0..g.balls() {
            let b = BearingModel::<rebearing::BoundaryLubrication>::ball_index(k);
            let q = y[4 + 4 * k];
            worst = worst.max((q - reference.ball_loads_n[k]).abs());
            if reference.ball_loads_n[k] > 0.3 * reference.max_load_n() {
                let (rx, ry) = (s[b] - s[o], s[b + 1] - s[o + 1]);
                let (vx, vy) = (s[b + 3] - s[o + 2], s[b + 4] - s[o + 3]);
                orbit_speeds.push((rx * vy - ry * vx) / (rx * rx + ry * ry));
            }
        }
    }
    // Achieved (2026-12-18): 1.29 % of Q_max, the balls' residual vibration 30 ms after the
    // rolling start, which the quasi-static solution has not; asserted to 3 % (2.3×).
    assert!(
        worst <= 0.03 * q_max,
        "largest deviation {worst:.3} N from the quasi-static loads (Q_max {q_max:.2} N)"
    );
    let mean = orbit_speeds.iter().sum::<f64>() / orbit_speeds.len() as f64;
    let cage_hz = mean / std::f64::consts::TAU;
    assert!(
        (cage_hz - ftf).abs() <= 0.01 * ftf,
        "loaded balls orbit at {cage_hz:.4} Hz, FTF {ftf:.4} Hz"
    );
}

/// Integrates the model with the net power as an extra state and returns
/// (E(t) − E(0), ∫ net power dt, ∫ drive power dt).
fn energy_balance(m: &BearingModel, t_end: f64) -> (f64, f64, f64) {
    energy_balance_from(m, m.rolling_start().unwrap(), t_end)
}

/// As [`energy_balance`] from the state `x`.
fn energy_balance_from(m: &BearingModel, mut x: Vec<f64>, t_end: f64) -> (f64, f64, f64) {
    let p = m.default_params();
    let n = m.n_states();
    let mut ode = FnOde::new(n + 2, |t, x: &[f64], dx: &mut [f64]| {
        m.rhs(t, &x[..n], &p, &mut dx[..n]);
        let flows = m.power_flows(&x[..n], &p).unwrap();
        dx[n] = flows.net_w();
        dx[n + 1] = flows.drive_w;
    });
    let e0 = m.stored_energy(&x, &p).unwrap().total_j();
    x.extend_from_slice(&[0.0, 0.0]);
    let mut atol = m.absolute_tolerances(1e-2);
    atol.extend_from_slice(&[1e-14, 1e-14]);
    let options = Dopri5Options::default()
        .with_rtol(1e-10)
        .unwrap()
        .with_atol_per_component(atol)
        .unwrap();
    Dopri5::new(options)
        .integrate(&mut ode, 0.0, &mut x, t_end, &SampleGrid::None, &mut ())
        .unwrap();
    let e1 = m.stored_energy(&x[..n], &p).unwrap().total_j();
    (e1 - e0, x[n], x[n + 1])
}

#[test]
fn energy_balance_of_the_healthy_bearing() {
    let m = healthy(true);
    let (stored, net, drive) = energy_balance(&m, 0.004);
    assert!(
        (stored - net).abs() <= 1e-6 * drive.abs().max(stored.abs()),
        "ΔE = {stored:e} J, ∫(P_in − P_loss) = {net:e} J, drive {drive:e} J"
    );
}

#[test]
fn energy_balance_with_an_outer_race_fault_counts_the_fault_geometry_work() {
    let g = BearingGeometry::mb_er16k();
    let mut c = BearingModelConfig::table_1(&g);
    c.faults.push(
        Fault::new(
            FaultLocation::OuterRace,
            2.7e-3,
            1.0e-3,
            FaultShape::Rectangular,
            // Just ahead of the bottom ball, so it enters the dent within the run.
            -std::f64::consts::FRAC_PI_2 + 0.02,
            g.outer_raceway_diameter_m(),
            g.ball_diameter_m(),
        )
        .unwrap(),
    );
    let m = BearingModel::new(g, c).unwrap();
    let (stored, net, drive) = energy_balance(&m, 0.004);
    assert!(
        (stored - net).abs() <= 1e-6 * drive.abs().max(stored.abs()),
        "ΔE = {stored:e} J, ∫(P_in − P_loss) = {net:e} J, drive {drive:e} J"
    );
}

#[test]
fn energy_balance_with_a_cage_counts_its_rotation_pockets_and_their_damping() {
    // Pockets without play and the cage turned ahead of the balls by 10⁻⁴ rad (2 µm at
    // the pitch circle), so every pocket pushes from the start and keeps pushing.
    let g = BearingGeometry::mb_er16k();
    let mut c = BearingModelConfig::table_1(&g);
    c.cage = Some(rebearing::Cage {
        clearance_m: 0.0,
        ..rebearing::Cage::ideal(&g).unwrap()
    });
    let m = BearingModel::new(g, c).unwrap();
    let mut x = m.rolling_start().unwrap();
    let i = m.cage_index().unwrap();
    x[i] += 1e-4;
    let p = m.default_params();
    let before = m.stored_energy(&x, &p).unwrap();
    let (stored, net, drive) = energy_balance_from(&m, x, 0.004);
    assert!(before.elastic_j > 0.0);
    assert!(
        (stored - net).abs() <= 1e-6 * drive.abs().max(stored.abs()),
        "ΔE = {stored:e} J, ∫(P_in − P_loss) = {net:e} J, drive {drive:e} J"
    );
}

#[test]
fn energy_and_outputs_refuse_vectors_of_the_wrong_length() {
    use rebearing::{BearingError, BearingGeometry, BearingModel, BearingModelConfig};
    let g = BearingGeometry::mb_er16k();
    let m = BearingModel::new(g, BearingModelConfig::table_1(&g)).unwrap();
    let x = m.rolling_start().unwrap();
    let p = [110.0, 35.0];
    let short = &x[..x.len() - 1];
    let wrong = |r: Result<(), BearingError>| {
        assert!(matches!(r, Err(BearingError::StateLength { .. })), "{r:?}")
    };
    wrong(m.stored_energy(short, &p).map(|_| ()));
    wrong(m.power_flows(short, &p).map(|_| ()));
    wrong(m.stored_energy(&x, &p[..1]).map(|_| ()));
    let mut y = vec![0.0; 3];
    wrong(m.output_f64(&x, &p, &mut y));
    let mut y = vec![0.0; 4 + 4 * 9];
    assert!(m.output_f64(&x, &p, &mut y).is_ok());
    // The seat force, of both models.
    wrong(m.housing_force(short).map(|_| ()));
    wrong(m.housing_force(&[]).map(|_| ()));
    assert!(m.housing_force(&x).is_ok());
    let q = rebearing::quasi_static::QuasiStaticBearing::of(&m);
    let xq = q.rolling_start().unwrap();
    wrong(q.housing_force(&xq[..7]).map(|_| ()));
    wrong(q.housing_force(&x).map(|_| ()));
    assert!(q.housing_force(&xq).is_ok());
}
