//! The analysis on the Table 8 induction motor: the empirical matrix agrees on the rank,
//! θ is unobservable without a position sensor (it enters neither f nor h), bad input.

use bondgraph_core::System;
use induction_motor::{InductionMotor, LumpedRotor};
use observability::{
    empirical_observability_matrix, lie_derivatives, observability_matrix, sweep, Analysis,
    AnalysisSettings, Differentiation, ObservabilityError, ObservabilityProblem, Scaling,
    Trajectory,
};

fn magnitudes(motor: &InductionMotor) -> Vec<f64> {
    motor.state_magnitudes().unwrap().to_vec()
}

#[test]
fn empirical_and_lie_derivative_ranks_agree_along_the_start_up() {
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let trajectory = Trajectory::simulate(&motor, &p, &motor.initial_state(), 1.2, 0.1).unwrap();
    let mags = magnitudes(&motor);
    for (sensors, expected) in [
        (&[0usize, 1, 2][..], 5),
        (&[0, 4][..], 6),
        (&[0, 1, 2, 4, 3][..], 6),
    ] {
        let problem = ObservabilityProblem::new(&motor, sensors, &[]);
        for (t, x) in trajectory.times.iter().zip(&trajectory.states).skip(1) {
            let o = observability_matrix(&motor, *t, x, &p, &problem, Differentiation::ComplexStep)
                .unwrap();
            let lie = Analysis::new(
                &o,
                sensors.len(),
                1e-9,
                &Scaling {
                    characteristic_frequency: Some(377.0),
                    column_magnitudes: Some(mags.clone()),
                },
            )
            .unwrap();
            // 20 samples over 5 ms (0.3 supply periods) after t.
            let e = empirical_observability_matrix(&motor, &p, *t, x, &problem, 0.005, 20, 1e-6)
                .unwrap();
            let mut scaled = e.clone();
            for (c, m) in mags.iter().enumerate() {
                scaled.column_mut(c).scale_mut(*m);
            }
            let emp = Analysis::new(&scaled, 1, 1e-6, &Scaling::default()).unwrap();
            assert_eq!(lie.rank, expected, "t = {t}, sensors {sensors:?}: Lie rank");
            assert_eq!(
                emp.rank, expected,
                "t = {t}, sensors {sensors:?}: empirical rank {:?}",
                emp.singular_values
            );
        }
    }
}

#[test]
fn theta_is_unobservable_without_a_position_sensor() {
    // With equal bars θ enters neither f nor h, so its column of O is exactly zero.
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let x = [0.004, -0.002, 0.003, -0.001, 3.0, 1.0];
    let problem = ObservabilityProblem::new(&motor, &[0, 1, 2, 3], &[]);
    let o =
        observability_matrix(&motor, 0.3, &x, &p, &problem, Differentiation::ComplexStep).unwrap();
    assert!(o.column(5).iter().all(|v| *v == 0.0));
    // With a broken bar the angle enters f and becomes observable from the currents.
    let mut q = p.clone();
    q[motor.layout().bar_resistance(0)] *= 50.0;
    let o =
        observability_matrix(&motor, 0.3, &x, &q, &problem, Differentiation::ComplexStep).unwrap();
    assert!(o.column(5).amax() > 0.0);
}

#[test]
fn a_sweep_reports_every_case_in_parallel() {
    let motor = InductionMotor::table_8();
    let model = LumpedRotor::new(&motor);
    let p = model.default_params();
    let trajectory = Trajectory::simulate(&model, &p, &model.initial_state(), 0.2, 0.05).unwrap();
    let cases: Vec<(String, ObservabilityProblem)> = [vec![0usize, 4], vec![0, 1, 2]]
        .iter()
        .map(|s| (format!("{s:?}"), ObservabilityProblem::new(&model, s, &[9])))
        .collect();
    let r = sweep(
        &model,
        &p,
        &trajectory,
        &cases,
        &AnalysisSettings::default(),
    )
    .unwrap();
    assert_eq!(r.cases.len(), 2);
    assert_eq!(r.cases[0].sensors, vec!["i1", "theta"]);
    assert_eq!(r.cases[0].params, vec!["R_r"]);
    assert_eq!(r.cases[0].rank.len(), r.times_s.len());
    assert!(r.table(&[0.2]).contains("i1,theta | R_r"));
}

#[test]
fn bad_input_is_a_typed_error() {
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let x = motor.initial_state();
    assert!(matches!(
        lie_derivatives(&motor, 0.0, &x, &p, 40).unwrap_err(),
        ObservabilityError::TaylorOrderTooHigh { requested: 40, .. }
    ));
    let empty = ObservabilityProblem::new(&motor, &[], &[]);
    assert!(matches!(
        observability_matrix(&motor, 0.0, &x, &p, &empty, Differentiation::ComplexStep)
            .unwrap_err(),
        ObservabilityError::EmptySensorSet
    ));
    let mut bad = x.clone();
    bad[2] = f64::NAN;
    let problem = ObservabilityProblem::new(&motor, &[0], &[]);
    assert!(matches!(
        observability_matrix(
            &motor,
            0.0,
            &bad,
            &p,
            &problem,
            Differentiation::ComplexStep
        )
        .unwrap_err(),
        ObservabilityError::NonFinite { index: 2, .. }
    ));
    let o =
        observability_matrix(&motor, 0.0, &x, &p, &problem, Differentiation::ComplexStep).unwrap();
    for tol in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            Analysis::new(&o, 1, tol, &Scaling::default()).unwrap_err(),
            ObservabilityError::InvalidTolerance { .. }
        ));
    }
    let wrong = ObservabilityProblem::new(&motor, &[9], &[]);
    assert!(matches!(
        observability_matrix(&motor, 0.0, &x, &p, &wrong, Differentiation::ComplexStep)
            .unwrap_err(),
        ObservabilityError::IndexOutOfRange { .. }
    ));
    assert!(matches!(
        Analysis::new(
            &o,
            1,
            1e-9,
            &Scaling {
                characteristic_frequency: None,
                column_magnitudes: Some(vec![1.0])
            }
        )
        .unwrap_err(),
        ObservabilityError::InvalidScaling { .. }
    ));
}

#[test]
fn measured_and_augmented_adaptors_give_the_same_matrix_as_selections() {
    use bondgraph_core::{Augmented, Measured};
    let motor = InductionMotor::table_8();
    let model = LumpedRotor::new(&motor);
    let p = model.default_params();
    let x = [0.004, -0.002, 0.003, -0.001, 3.0, 0.7];
    // Selecting outputs {i1, θ} and identifying R_r …
    let problem = ObservabilityProblem::new(&model, &[0, 4], &[9]);
    let o =
        observability_matrix(&model, 0.2, &x, &p, &problem, Differentiation::ComplexStep).unwrap();
    // … is the observability of the Measured/Augmented system's seven states.
    let aug = Augmented::new(Measured::new(model, &[0, 4]).unwrap(), &[9]).unwrap();
    let xa: Vec<f64> = x.iter().copied().chain([p[9]]).collect();
    let pa: Vec<f64> = p
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != 9)
        .map(|(_, v)| *v)
        .collect();
    let q = ObservabilityProblem::new(&aug, &[0, 1], &[]);
    let oa = observability_matrix(&aug, 0.2, &xa, &pa, &q, Differentiation::ComplexStep).unwrap();
    assert_eq!(o.shape(), oa.shape());
    assert!(
        (&o - &oa).amax() <= 1e-12 * o.amax(),
        "{:e}",
        (&o - &oa).amax()
    );
}

#[test]
fn names_and_tables_of_degenerate_inputs_do_not_panic() {
    use observability::{SweepCase, SweepReport};
    // A report without analysis times: the cells say "-".
    let report = SweepReport {
        times_s: Vec::new(),
        cases: vec![SweepCase {
            name: "empty".into(),
            sensors: vec!["i1".into()],
            params: Vec::new(),
            rank: Vec::new(),
            index: Vec::new(),
        }],
        elapsed_s: 0.0,
    };
    let table = report.table(&[0.1, 0.5]);
    assert_eq!(
        table.lines().nth(1).unwrap().matches(" -").count(),
        2,
        "{table}"
    );
    // A parameter index beyond the model's: named, and refused by the analysis.
    let motor = InductionMotor::table_8();
    let model = LumpedRotor::new(&motor);
    let problem = ObservabilityProblem::new(&model, &[0], &[99]);
    let names = problem.unknown_names(&model);
    assert_eq!(names.last().unwrap(), "parameter #99 (out of range)");
}
