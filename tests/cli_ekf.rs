//! `machdiag ekf` end to end on a simulated recording of the Table 8 motor.

mod common;
use common::machdiag;

use machdiag::core::System;
use machdiag::ekf::{Experiment, ParameterChange};
use machdiag::motor::{InductionMotor, LumpedRotor};

#[test]
fn tracks_a_stator_resistance_step_from_a_csv() {
    // Truth: R_s1 2.1 → 3.0 Ω at 0.8 s; currents and speed at 2 kHz for 3 s.
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let p0 = lumped.default_params();
    let changes = [ParameterChange::Step {
        param: 0,
        at_s: 0.8,
        value: 3.0,
    }];
    let e = Experiment::simulate(
        &lumped,
        &p0,
        &changes,
        &lumped.initial_state(),
        2000.0,
        6000,
        &[0.05, 0.05, 0.05, 0.5, 0.0, 0.0],
        1,
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("machdiag-ekf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("motor.csv");
    let mut text = String::from("t,i1,i2,i3,omega\n");
    for (t, y) in e.times.iter().zip(&e.measurements) {
        text.push_str(&format!("{t},{},{},{},{}\n", y[0], y[1], y[2], y[3]));
    }
    std::fs::write(&path, text).unwrap();
    let out_csv = dir.join("estimates.csv");
    let (code, out, err) = machdiag(&[
        "ekf",
        path.to_str().unwrap(),
        "--params",
        "R_s1",
        "--initial",
        "R_s1=1.0",
        "--param-walk",
        "0.2",
        "--out",
        out_csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["schema"], "machdiag.ekf/1");
    let rs = v["parameters"][0]["estimate"].as_f64().unwrap();
    assert!((rs - 3.0).abs() < 0.06, "R_s1 = {rs}");
    let estimates = std::fs::read_to_string(&out_csv).unwrap();
    assert!(estimates.starts_with("t,phi_s_alpha"));
    assert_eq!(estimates.lines().count(), 6001);
    // Bad input: one line, exit code 2.
    let (code, _, err) = machdiag(&["ekf", path.to_str().unwrap(), "--params", "R_q"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown parameter 'R_q'"), "{err}");

    // The same record sampled every 4 ms, and with 5 ms of rows missing: the prediction
    // takes substeps of at most 0.1 ms, so both track the step (one substep per interval
    // diverged: "S is not positive definite").
    let write = |name: &str, keep: &dyn Fn(usize, f64) -> bool| {
        let p = dir.join(name);
        let mut text = String::from("t,i1,i2,i3,omega\n");
        for (k, (t, y)) in e.times.iter().zip(&e.measurements).enumerate() {
            if keep(k, *t) {
                text.push_str(&format!("{t},{},{},{},{}\n", y[0], y[1], y[2], y[3]));
            }
        }
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let coarse = write("coarse.csv", &|k, _| k % 8 == 0);
    let gap = write("gap.csv", &|_, t| !(1.0..1.005).contains(&t));
    for (file, tolerance) in [(&coarse, 0.15), (&gap, 0.06)] {
        let (code, out, err) = machdiag(&[
            "ekf",
            file,
            "--params",
            "R_s1",
            "--initial",
            "R_s1=1.0",
            "--param-walk",
            "0.2",
        ]);
        assert_eq!(code, 0, "{file}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let rs = v["parameters"][0]["estimate"].as_f64().unwrap();
        assert!((rs - 3.0).abs() < tolerance, "{file}: R_s1 = {rs}");
        let nis = v["mean_nis"].as_f64().unwrap();
        assert!(nis < 20.0, "{file}: mean NIS {nis}");
    }

    // Inputs that used to give priors or 1e16 estimates with exit 0.
    let header_only = dir.join("header_only.csv");
    std::fs::write(&header_only, "t,i1\n").unwrap();
    let ho = header_only.display().to_string();
    let p = path.display().to_string();
    for (args, needle) in [
        (vec!["ekf", ho.as_str()], "no measurement rows"),
        (
            vec!["ekf", p.as_str(), "--initial", "R_r=1"],
            "R_r is not estimated; add it to --params",
        ),
        (
            vec!["ekf", p.as_str(), "--noise", "i1=-1"],
            "a standard deviation must be positive",
        ),
        (vec!["ekf", p.as_str(), "--param-walk=-1"], "must be ≥ 0"),
        (
            vec!["ekf", p.as_str(), "--params", "R_s1,R_s1"],
            "listed twice",
        ),
        // Noise levels a thousand times below the data's: the filter cannot be consistent.
        (
            vec![
                "ekf",
                p.as_str(),
                "--noise",
                "i1=5e-5",
                "--noise",
                "i2=5e-5",
                "--noise",
                "i3=5e-5",
                "--noise",
                "omega=5e-4",
            ],
            "the filter diverged: mean NIS",
        ),
    ] {
        let (code, _, err) = machdiag(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let reversed = dir.join("reversed.csv");
    std::fs::write(&reversed, "t,i1\n0.0,1.0\n0.002,1.1\n0.001,1.2\n").unwrap();
    let (code, _, err) = machdiag(&["ekf", reversed.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 4: time 0.001 s is before"), "{err}");
}
