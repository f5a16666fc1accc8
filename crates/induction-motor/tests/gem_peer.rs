//! A free acceleration of gym-electric-motor's default squirrel-cage machine, against that
//! package's own equations (benches/peers/motor_gem_startup.py: gym-electric-motor 3.0.3,
//! SciPy 1.17.1 DOP853 at rtol = atol = 1e-11). Printed there:
//!
//! ```text
//! t = 0.005 s: i_a = 50.44535179823818 A, omega = 18.77042742370868 rad/s
//! t = 0.010 s: i_a = 39.00271680621191 A, omega = 152.0053542504912 rad/s
//! t = 0.020 s: i_a = -19.8289629748373 A, omega = 142.98720020247956 rad/s
//! t = 0.050 s: i_a = 7.0003913064351435 A, omega = 156.82590374843957 rad/s
//! t = 0.100 s: i_a = -6.892714177711349 A, omega = 157.07790620650687 rad/s
//! t = 0.200 s: i_a = -6.8931020796616265 A, omega = 157.07963288949657 rad/s
//! t = 0.500 s: i_a = -6.8931024048731775 A, omega = 157.07963267949512 rad/s
//! ```
//!
//! Measured agreement (2026-12-12): 3.8e-12 of the current scale, 7.2e-12 of the speed.
//! Asserted to 1e-10: both integrations run at a relative tolerance of 1e-11 per step, and
//! over the start-up's transient their global errors may grow to a few times that (the
//! achieved differences are 26× and 14× below the bound); a model difference — a wrong
//! parameter, a missing term — shows at 1e-3 or more.

use bondgraph_core::integrate::{Dopri5, Dopri5Options, OutputRecorder, SampleGrid, SystemOde};
use bondgraph_core::System;
use induction_motor::{InductionMotor, LoadTorque, MotorParams, Supply};

const GEM: [(f64, f64, f64); 7] = [
    (0.005, 50.44535179823818, 18.77042742370868),
    (0.010, 39.00271680621191, 152.0053542504912),
    (0.020, -19.8289629748373, 142.98720020247956),
    (0.050, 7.0003913064351435, 156.82590374843957),
    (0.100, -6.892714177711349, 157.07790620650687),
    (0.200, -6.8931020796616265, 157.07963288949657),
    (0.500, -6.8931024048731775, 157.07963267949512),
];

/// See the module's documentation.
const TOLERANCE: f64 = 1e-10;

#[test]
fn free_acceleration_matches_gym_electric_motor() {
    // gym-electric-motor's defaults: r_s 2.9338 Ω, r_r 1.355 Ω, l_m 0.14375 H, stray
    // 0.00587 H each side, 2 pole pairs, j_rotor 0.0011 kg·m²; its model has no iron
    // losses and no friction. Fluxes per turn are flux linkages with N_s = N_r = 1.
    let params = MotorParams {
        stator_resistance_ohm: [2.9338; 3],
        magnetic_resistance: [0.0; 3],
        stator_turns: [1.0; 3],
        nominal_stator_turns: 1.0,
        rotor_turns: 1.0,
        bar_resistance_ohm: vec![1.355; 34],
        stator_inductance_h: 0.14375 + 0.00587,
        rotor_inductance_h: 0.14375 + 0.00587,
        mutual_inductance_h: 0.14375,
        pole_pairs: 2,
        inertia_kg_m2: 0.0011,
        friction_n_m_s: 0.0,
        load_torque_nm: 0.0,
    };
    let supply = Supply::Balanced {
        peak_v: 230.0 * 2f64.sqrt(),
        frequency_hz: 50.0,
    };
    let motor = InductionMotor::new(params, supply, LoadTorque::None).unwrap();
    let p = motor.default_params();
    let mut ode = SystemOde::new(&motor, &p).unwrap();
    let grid = SampleGrid::times(GEM.iter().map(|g| g.0).collect()).unwrap();
    let mut rec = OutputRecorder::new(&motor, &p, GEM.len()).unwrap();
    let mut x = motor.initial_state();
    let options = Dopri5Options::default()
        .with_rtol(1e-11)
        .unwrap()
        .with_atol(1e-12)
        .unwrap();
    Dopri5::new(options)
        .integrate(&mut ode, 0.0, &mut x, 0.5, &grid, &mut rec)
        .unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for (i, (t, i_a, omega)) in GEM.iter().enumerate() {
        let y = rec.output(i);
        worst.0 = worst.0.max((y[0] - i_a).abs() / i_a.abs().max(6.89));
        worst.1 = worst.1.max((y[3] - omega).abs() / omega.abs());
        // Relative to the value, or to the steady current amplitude (6.89 A) near zero
        // crossings.
        assert!(
            (y[0] - i_a).abs() <= TOLERANCE * i_a.abs().max(6.89),
            "t = {t}: i_a {} vs {i_a}",
            y[0]
        );
        assert!(
            (y[3] - omega).abs() <= TOLERANCE * omega.abs(),
            "t = {t}: ω {} vs {omega}",
            y[3]
        );
    }
    println!(
        "largest relative differences: current {:.2e}, speed {:.2e}",
        worst.0, worst.1
    );
}
