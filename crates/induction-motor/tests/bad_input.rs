//! Bad input gives typed errors with the offending value.

use induction_motor::{InductionMotor, LoadTorque, MotorError, MotorParams, Supply};

fn build(p: MotorParams) -> Result<InductionMotor, MotorError> {
    InductionMotor::new(p, Supply::table_8(), LoadTorque::None)
}

#[test]
fn inductances_that_are_not_positive_definite() {
    let mut p = MotorParams::table_8();
    p.mutual_inductance_h = 1.2; // L_m² > L_s L_r
    match build(p).unwrap_err() {
        MotorError::InductanceNotPositiveDefinite { determinant, .. } => assert!(determinant < 0.0),
        e => panic!("{e:?}"),
    }
}

#[test]
fn zero_turns_negative_resistances_and_too_few_bars() {
    let mut p = MotorParams::table_8();
    p.stator_turns[1] = 0.0;
    assert!(matches!(
        build(p).unwrap_err(),
        MotorError::InvalidParameter { name: "stator turns", value, .. } if value == 0.0
    ));
    let mut p = MotorParams::table_8();
    p.stator_resistance_ohm[2] = -1.0;
    assert!(matches!(
        build(p).unwrap_err(),
        MotorError::InvalidParameter { value, .. } if value == -1.0
    ));
    let mut p = MotorParams::table_8();
    p.bar_resistance_ohm = vec![0.8; 2];
    assert!(build(p).is_err());
}

#[test]
fn nan_supply_and_bad_ramps() {
    let bad = InductionMotor::new(
        MotorParams::table_8(),
        Supply::Balanced {
            peak_v: f64::NAN,
            frequency_hz: 60.0,
        },
        LoadTorque::None,
    );
    assert!(matches!(
        bad.unwrap_err(),
        MotorError::InvalidParameter { .. }
    ));
    let ramp = Supply::Ramp {
        from_peak_v: 0.0,
        from_hz: 0.0,
        to_peak_v: 167.0,
        to_hz: 60.0,
        start_s: 1.0,
        end_s: 0.5,
    };
    assert!(ramp.validate().is_err());
}

#[test]
fn parameter_vectors_and_symmetry_are_checked() {
    let m = InductionMotor::table_8();
    assert!(matches!(
        m.check_params(&[1.0; 3]).unwrap_err(),
        MotorError::ParameterLength {
            expected: 45,
            found: 3
        }
    ));
    let mut p = m.params().to_vector();
    p[m.layout().bar_resistance(3)] = -0.1;
    assert!(m.check_params(&p).is_err());
    let mut p = m.params().to_vector();
    p[m.layout().stator_resistance(0)] = 3.0;
    assert!(matches!(
        m.analytic_jacobians(&[0.0; 6], &p).unwrap_err(),
        MotorError::NotSymmetric { .. }
    ));
    let p = m.params().to_vector();
    assert!(matches!(
        m.steady_state(&p, 100.0).unwrap_err(),
        MotorError::NoSteadyState { .. }
    ));
}

#[test]
fn public_functions_refuse_wrong_lengths_instead_of_panicking() {
    let m = InductionMotor::table_8();
    let p = m.params().to_vector();
    let x = [0.0; 6];
    let short_p = MotorError::ParameterLength {
        expected: 45,
        found: 3,
    };
    assert_eq!(m.phasor_solution(150.0, &p[..3]).unwrap_err(), short_p);
    assert_eq!(m.steady_state(&p[..3], 0.0).unwrap_err(), short_p);
    assert_eq!(m.powers(0.0, &x, &p[..3]).unwrap_err(), short_p);
    let short_x = MotorError::StateLength {
        expected: 6,
        found: 4,
    };
    assert_eq!(m.stored_energy(&x[..4]).unwrap_err(), short_x);
    assert_eq!(m.powers(0.0, &x[..4], &p).unwrap_err(), short_x);
    assert!(matches!(
        m.phasor_solution(f64::NAN, &p).unwrap_err(),
        MotorError::InvalidParameter { .. }
    ));
    assert!(matches!(
        m.steady_state(&p, f64::INFINITY).unwrap_err(),
        MotorError::InvalidParameter { .. }
    ));
    // The right lengths still work: zero state, zero energy.
    assert_eq!(m.stored_energy(&x).unwrap(), 0.0);
    assert!(m.powers(0.0, &x, &p).unwrap().input_w.is_finite());
}
