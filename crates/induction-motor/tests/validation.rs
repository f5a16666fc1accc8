//! The motor model against independent references: its phasor (equivalent-circuit)
//! steady state, its own energy balance, the symmetry of the cage, the broken-bar
//! sidebands and the hand-derived Jacobians.

use bondgraph_core::integrate::{
    Dopri5, Dopri5Options, FnOde, OutputRecorder, SampleGrid, StateRecorder, SystemOde,
};
use bondgraph_core::{JacobianEvaluator, JacobianMethod, System};
use induction_motor::{InductionMotor, LoadTorque, MotorParams, Supply};
use nalgebra::DMatrix;

fn solver(rtol: f64) -> Dopri5 {
    Dopri5::new(
        Dopri5Options::default()
            .with_rtol(rtol)
            .unwrap()
            .with_atol(rtol * 1e-3)
            .unwrap()
            .with_max_steps(10_000_000)
            .unwrap(),
    )
}

#[test]
fn time_domain_stays_on_the_phasor_steady_state() {
    let motor = InductionMotor::table_8();
    for load in [0.0, 0.5, 1.0, 2.0] {
        let mut p = motor.default_params();
        p[motor.layout().load_torque()] = load;
        let ss = motor.steady_state(&p, 0.0).unwrap();
        let mut x = ss.state(motor.params().inertia_kg_m2).to_vec();
        // f at the phasor state: the fluxes rotate at ω_s, the momentum does not change.
        let ws = std::f64::consts::TAU * 60.0;
        let dx = motor.rhs_vec(0.0, &x, &p).unwrap();
        let rot = [-ws * x[1], ws * x[0], -ws * x[3], ws * x[2]];
        for k in 0..4 {
            assert!(
                (dx[k] - rot[k]).abs() <= 1e-9 * rot[k].abs().max(ws * x[k].abs()),
                "load {load}: state {k}: {} vs {}",
                dx[k],
                rot[k]
            );
        }
        assert!(
            dx[4].abs() <= 1e-9 * ss.torque_nm.abs().max(1.0),
            "dp/dt = {}",
            dx[4]
        );
        // Three supply periods in the time domain: torque, current amplitude and speed
        // stay at the phasor values to 1e-6.
        let mut ode = SystemOde::new(&motor, &p).unwrap();
        let grid = SampleGrid::uniform(0.0, 60.0 * 200.0, 601).unwrap();
        let mut rec = OutputRecorder::new(&motor, &p, 601).unwrap();
        solver(1e-11)
            .integrate(&mut ode, 0.0, &mut x, 0.05, &grid, &mut rec)
            .unwrap();
        for i in 0..rec.times().len() {
            let y = rec.output(i);
            // The phase-current amplitude from the instantaneous α–β magnitude (the
            // samples need not hit a crest): |i_αβ| √(2/3) with the power-invariant T.
            let alpha = (2.0f64 / 3.0).sqrt() * (y[0] - 0.5 * (y[1] + y[2]));
            let beta = (y[1] - y[2]) / 2.0f64.sqrt();
            let amplitude = alpha.hypot(beta) * (2.0f64 / 3.0).sqrt();
            assert!(
                (amplitude - ss.phase_current_peak_a).abs() <= 1e-6 * ss.phase_current_peak_a,
                "load {load}: current amplitude {amplitude} vs {}",
                ss.phase_current_peak_a
            );
            assert!(
                (y[5] - ss.torque_nm).abs() <= 1e-6 * ss.torque_nm.abs().max(0.1),
                "load {load}: torque {} vs {}",
                y[5],
                ss.torque_nm
            );
            assert!((y[3] - ss.speed_rad_s).abs() <= 1e-6 * ss.speed_rad_s);
        }
    }
}

/// (ΔE, ∫ storage rate dt, ∫ input dt) over a start-up of `t_end` seconds.
fn energy_balance(motor: &InductionMotor, p: &[f64], t_end: f64) -> (f64, f64, f64) {
    let mut ode = FnOde::new(8, |t, x: &[f64], dx: &mut [f64]| {
        motor.rhs(t, &x[..6], p, &mut dx[..6]);
        let w = motor.powers(t, &x[..6], p).unwrap();
        dx[6] = w.storage_rate_w();
        dx[7] = w.input_w;
    });
    let mut x = vec![0.0; 8];
    solver(1e-11)
        .integrate(&mut ode, 0.0, &mut x, t_end, &SampleGrid::None, &mut ())
        .unwrap();
    (motor.stored_energy(&x[..6]).unwrap(), x[6], x[7])
}

#[test]
fn energy_balance_along_a_start_up_symmetric_and_faulted() {
    let motor = InductionMotor::new(
        MotorParams::table_8(),
        Supply::table_8(),
        LoadTorque::Step {
            at_s: 0.8,
            before: 0.0,
            after: 1.0,
        },
    )
    .unwrap();
    let l = motor.layout();
    let symmetric = motor.default_params();
    let mut faulted = symmetric.clone();
    faulted[l.stator_resistance(0)] *= 1.5;
    faulted[l.stator_turns(1)] = 100.0;
    faulted[l.magnetic_resistance(2)] *= 2.0;
    faulted[l.bar_resistance(5)] *= 20.0;
    faulted[l.friction()] *= 2.0;
    for (name, p) in [("symmetric", &symmetric), ("faulted", &faulted)] {
        let (stored, net, input) = energy_balance(&motor, p, 1.2);
        assert!(input > 0.0);
        println!(
            "{name}: ΔE = {stored:.9} J, ∫ storage rate = {net:.9} J, input {input:.6} J, residual {:.2e} of the input",
            (stored - net).abs() / input
        );
        assert!(
            (stored - net).abs() <= 1e-6 * input,
            "{name}: E(t) − E(0) = {stored} J, ∫(P_in − losses − load) = {net} J, ∫P_in = {input} J"
        );
    }
}

#[test]
fn equal_bars_leave_the_rotor_angle_out_and_a_broken_bar_brings_it_in() {
    let motor = InductionMotor::table_8();
    let mut p = motor.default_params();
    let x = [0.3, -0.2, 0.25, -0.15, 4.0, 0.0];
    let f = |p: &[f64], theta: f64| {
        let mut s = x;
        s[5] = theta;
        motor.rhs_vec(0.01, &s, p).unwrap()
    };
    assert_eq!(f(&p, 0.3), f(&p, 2.1), "θ enters f with equal bars");
    p[motor.layout().bar_resistance(0)] *= 50.0;
    let (a, b) = (f(&p, 0.3), f(&p, 2.1));
    assert!((a[2] - b[2]).abs() > 1e-3 * a[2].abs(), "{a:?} vs {b:?}");
}

#[test]
fn complex_step_jacobians_match_the_analytic_ones_along_a_start_up() {
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let mut ode = SystemOde::new(&motor, &p).unwrap();
    let grid = SampleGrid::uniform(0.0, 20.0, 25).unwrap();
    let mut rec = StateRecorder::new(6);
    let mut x = motor.initial_state();
    solver(1e-8)
        .integrate(&mut ode, 0.0, &mut x, 1.2, &grid, &mut rec)
        .unwrap();
    let mut ev = JacobianEvaluator::new(&motor, JacobianMethod::default()).unwrap();
    let (mut fx, mut hx) = (DMatrix::zeros(6, 6), DMatrix::zeros(6, 6));
    for (i, &t) in rec.times().iter().enumerate() {
        let s = rec.state(i);
        ev.rhs_state_jacobian(&motor, t, s, &p, &mut fx).unwrap();
        ev.output_state_jacobian(&motor, t, s, &p, &mut hx).unwrap();
        let analytic = motor.analytic_jacobians(s, &p).unwrap();
        for (cs, an, what) in [
            (&fx, &analytic.state, "∂f/∂x"),
            (&hx, &analytic.output, "∂h/∂x"),
        ] {
            let scale = an.amax().max(1e-300);
            let worst = (cs - an).amax();
            assert!(
                worst <= 1e-12 * scale,
                "t = {t}: {what} differs by {worst:e} (scale {scale:e})"
            );
        }
    }
}

#[test]
fn one_broken_bar_gives_sidebands_at_one_plus_minus_two_slip() {
    // A loaded machine (1 N·m) with bar 0 at 40× its resistance, 2 s to settle, then 4 s of
    // phase current at 2 kHz: the spectrum's largest lines beside f are at (1 ± 2s) f with
    // the slip s of the measured mean speed.
    let motor = InductionMotor::table_8();
    let l = motor.layout();
    let mut p = motor.default_params();
    p[l.load_torque()] = 1.0;
    p[l.bar_resistance(0)] *= 40.0;
    let mut ode = SystemOde::new(&motor, &p).unwrap();
    let mut x = motor.initial_state();
    let mut s = solver(1e-8);
    s.integrate(&mut ode, 0.0, &mut x, 2.0, &SampleGrid::None, &mut ())
        .unwrap();
    let fs = 2000.0;
    let n = 8000;
    let grid = SampleGrid::uniform(2.0, fs, n).unwrap();
    let mut rec = OutputRecorder::new(&motor, &p, n).unwrap();
    let end = grid.time(n - 1);
    s.integrate(&mut ode, 2.0, &mut x, end, &grid, &mut rec)
        .unwrap();
    let current: Vec<f64> = (0..n).map(|i| rec.output(i)[0]).collect();
    let mean_speed = (0..n).map(|i| rec.output(i)[3]).sum::<f64>() / n as f64;
    let ws = std::f64::consts::TAU * 60.0;
    let slip = (ws - mean_speed) / ws;
    // A Hann-windowed DFT on a 0.05 Hz grid around each expected line.
    let amplitude = |f: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, v) in current.iter().enumerate() {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos();
            let a = std::f64::consts::TAU * f * i as f64 / fs;
            re += w * v * a.cos();
            im -= w * v * a.sin();
        }
        (re * re + im * im).sqrt()
    };
    for (label, expected) in [
        ("lower", (1.0 - 2.0 * slip) * 60.0),
        ("upper", (1.0 + 2.0 * slip) * 60.0),
    ] {
        let (best_f, best) = (-40..=40)
            .map(|k| expected + 0.05 * k as f64)
            .map(|f| (f, amplitude(f)))
            .fold((0.0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
        assert!(
            (best_f - expected).abs() <= 0.1,
            "{label} sideband at {best_f} Hz, expected {expected} Hz (slip {slip})"
        );
        // A real line: well above the spectrum half-way between it and f.
        let between = amplitude(0.5 * (expected + 60.0));
        assert!(
            best > 5.0 * between,
            "{label}: {best} vs background {between}"
        );
    }
}

#[test]
fn shorted_turns_unbalance_the_currents_but_the_machine_runs_up() {
    // 10 % of phase 2's turns shorted: the zero sequence has no air-gap field (the phases
    // link only the projected air-gap flux), so the machine still runs up; the unequal
    // winding draws unequal phase currents.
    let motor = InductionMotor::table_8();
    let l = motor.layout();
    let mut p = motor.default_params();
    p[l.stator_turns(1)] = 0.9 * 111.0;
    let steady = motor.steady_state(&motor.default_params(), 0.0).unwrap();
    let mut ode = SystemOde::new(&motor, &p).unwrap();
    let mut x = motor.initial_state();
    let mut s = solver(1e-8);
    s.integrate(&mut ode, 0.0, &mut x, 2.0, &SampleGrid::None, &mut ())
        .unwrap();
    let grid = SampleGrid::uniform(2.0, 6000.0, 600).unwrap();
    let mut rec = OutputRecorder::new(&motor, &p, 600).unwrap();
    let end = grid.time(599);
    s.integrate(&mut ode, 2.0, &mut x, end, &grid, &mut rec)
        .unwrap();
    let speed = x[4] / motor.params().inertia_kg_m2;
    assert!(
        (speed - steady.speed_rad_s).abs() < 0.01 * steady.speed_rad_s,
        "{speed}"
    );
    let peak = |k: usize| (0..600).map(|i| rec.output(i)[k].abs()).fold(0.0, f64::max);
    let (a, b) = (peak(0), peak(1));
    assert!((a - b).abs() > 0.02 * a, "phase peaks {a} and {b}");
}

#[test]
fn the_lumped_rotor_applies_one_resistance_to_every_bar() {
    use induction_motor::LumpedRotor;
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let x = [0.004, -0.002, 0.003, -0.001, 3.0, 0.7];
    let mut q = lumped.default_params();
    q[9] = 1.3;
    let mut full = motor.default_params();
    for k in 0..34 {
        full[motor.layout().bar_resistance(k)] = 1.3;
    }
    assert_eq!(
        lumped.rhs_vec(0.1, &x, &q).unwrap(),
        motor.rhs_vec(0.1, &x, &full).unwrap()
    );
    assert_eq!(lumped.param_names()[9], "R_r");
}
