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
