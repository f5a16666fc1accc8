//! `machdiag observability` end to end.

mod common;
use common::machdiag;

#[test]
fn json_report_of_a_sensor_set_with_a_parameter() {
    let (code, out, err) = machdiag(&[
        "observability",
        "--sensors",
        "i1,theta",
        "--params",
        "R_r",
        "--step-s",
        "0.1",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["schema"], "machdiag.observability/1");
    assert_eq!(v["unknowns"].as_array().unwrap().len(), 7);
    assert_eq!(v["times_s"].as_array().unwrap().len(), 13);
    // θ measured, R_r identifiable: full rank along the start-up after t = 0.
    assert!(v["rank"].as_array().unwrap()[1..].iter().all(|r| r == 7));
    assert!(v["add_sensor"].as_array().unwrap().len() == 4);
}

#[test]
fn without_a_position_sensor_theta_is_reported_unobservable() {
    let (code, out, _) = machdiag(&["observability", "--sensors", "i1,i2,i3", "--step-s", "0.2"]);
    assert_eq!(code, 0);
    assert!(out.contains("full rank (6) at 0 of"), "{out}");
    assert!(out.contains("best sensor to add: theta"), "{out}");
}

#[test]
fn bad_names_and_steps_give_one_line_and_exit_code_2() {
    for (args, needle) in [
        (
            vec!["observability", "--sensors", "flux"],
            "unknown sensor 'flux'",
        ),
        (
            vec!["observability", "--params", "R_x"],
            "unknown parameter 'R_x'",
        ),
        (vec!["observability", "--step-s", "5"], "--step-s"),
        (vec!["observability", "--tolerance", "0"], "rank tolerance"),
        // Runaway requests end at once (1e-9 s steps ran without end).
        (
            vec!["observability", "--step-s", "1e-9"],
            "asks for 1.200e9 analysis times; at most 2e4",
        ),
        (
            vec!["observability", "--duration-s", "1e9", "--step-s", "1e6"],
            "at most 1000 s",
        ),
        // Repeated names and nothing left to analyse.
        (
            vec!["observability", "--params", "R_r,R_r"],
            "parameter 'R_r' is listed twice",
        ),
        (
            vec!["observability", "--sensors", "i1,i1"],
            "sensor 'i1' is listed twice",
        ),
        (
            vec![
                "observability",
                "--exclude",
                "phi_s_alpha,phi_s_beta,phi_r_alpha,phi_r_beta,p,theta",
            ],
            "nothing to analyse",
        ),
        (
            vec!["observability", "--sensors", ","],
            "at least one sensor",
        ),
    ] {
        let (code, _, err) = machdiag(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{args:?}: {err}");
        assert!(lines[0].contains(needle), "{args:?}: {err}");
    }
}
