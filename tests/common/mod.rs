//! What the end-to-end tests of the `machdiag` binary share: running it, and the one-line
//! error contract (exit code 2, one `error: ...` line after any `warning: ...` lines).
#![allow(dead_code)] // each test binary uses its own part

use std::process::Command;

/// Runs the binary: (exit code, standard output, standard error).
pub fn machdiag(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_machdiag"))
        .args(args)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// One-line error on standard error (after any warnings about the signal), exit code 2.
pub fn assert_fails(args: &[&str], needle: &str) {
    let (code, _, err) = machdiag(args);
    assert_eq!(code, 2, "{args:?}: stderr {err}");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with("warning: "))
        .collect();
    assert_eq!(lines.len(), 1, "{args:?}: {err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains(needle),
        "{args:?}: {err}"
    );
}

/// Parses the JSON a command printed.
pub fn json(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout).expect("valid JSON on stdout")
}

/// 2 s at 12 kHz: impulses every 1/BPFO of a 6205 at 30 Hz (107.55 Hz) ringing at
/// 2.5 kHz, in a deterministic broadband background.
pub fn outer_race_like() -> Vec<f64> {
    outer_race_like_for(2.0)
}

/// [`outer_race_like`] for `seconds` (one impact train throughout).
#[allow(dead_code)]
pub fn outer_race_like_for(seconds: f64) -> Vec<f64> {
    let fs: f64 = 12_000.0;
    let bpfo = 3.5848 * 30.0;
    let mut x: Vec<f64> = (0..(seconds * fs).round() as usize)
        .map(|i| 0.05 * ((i as f64 * 1.618).sin() + (i as f64 * 0.731).cos()))
        .collect();
    let mut t0: f64 = 0.001;
    while t0 < seconds {
        let first = (t0 * fs).ceil() as usize;
        for i in first..(first + 60).min(x.len()) {
            let tau = i as f64 / fs - t0;
            x[i] += (-tau * 1500.0).exp() * (2.0 * std::f64::consts::PI * 2500.0 * tau).sin();
        }
        t0 += 1.0 / bpfo;
    }
    x
}
