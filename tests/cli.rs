//! The `machdiag` binary end to end: the default job, every input format, and bad input
//! (one-line error, exit code 2).

mod common;
use common::{assert_fails, json, machdiag, outer_race_like};

use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("machdiag-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Writes `x` as raw little-endian f32 and returns the path as a string.
fn write_f32(name: &str, x: &[f64]) -> String {
    let path = temp(name);
    std::fs::write(
        &path,
        x.iter()
            .flat_map(|v| (*v as f32).to_le_bytes())
            .collect::<Vec<u8>>(),
    )
    .unwrap();
    path.display().to_string()
}

#[test]
fn default_job_diagnoses_the_built_in_inner_race_fault() {
    let (code, out, err) = machdiag(&["diagnose", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["verdict"], "inner_race");
    assert_eq!(v["faults"][0], "inner_race");
    assert_eq!(v["schema"], "machdiag.diagnosis/2");
    assert!(v["margin"].as_f64().unwrap() > 1.0);
    // The evidence: every method's score per fault with its threshold.
    for m in v["methods"].as_array().unwrap() {
        for f in m["faults"].as_array().unwrap() {
            assert!(f["score"].is_number() && f["threshold"].as_f64().unwrap() > 0.0);
        }
    }
    // Table 1 at 35 Hz.
    assert!((v["fault_frequencies_hz"]["bpfi"].as_f64().unwrap() - 189.3).abs() < 0.05);
    let (code, table, _) = machdiag(&["diagnose"]);
    assert_eq!(code, 0);
    assert!(table.contains("verdict:  inner_race"), "{table}");
}

#[test]
fn raw_f32_f64_csv_and_wav_inputs_agree() {
    let x = outer_race_like();
    let f32_path = write_f32("signal.f32", &x);
    let f64_path = temp("signal.bin");
    std::fs::write(
        &f64_path,
        x.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>(),
    )
    .unwrap();
    let csv_path = temp("signal.csv");
    let mut csv = String::from("time,accel_v,accel_h\n");
    for (i, v) in x.iter().enumerate() {
        csv.push_str(&format!("{},{v},0\n", i as f64 / 12_000.0));
    }
    std::fs::write(&csv_path, csv).unwrap();
    let wav_path = temp("signal.wav");
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 12_000,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&wav_path, spec).unwrap();
    for v in &x {
        w.write_sample(*v as f32).unwrap();
    }
    w.finalize().unwrap();

    let common = ["--rpm", "1800", "--bearing", "skf-6205", "--json"];
    let runs: Vec<Vec<String>> = vec![
        vec![f32_path.clone(), "--fs".into(), "12000".into()],
        vec![
            f64_path.display().to_string(),
            "--format".into(),
            "f64".into(),
            "--fs".into(),
            "12000".into(),
        ],
        vec![
            csv_path.display().to_string(),
            "--fs".into(),
            "12000".into(),
            "--column".into(),
            "accel_v".into(),
        ],
        vec![
            csv_path.display().to_string(),
            "--fs".into(),
            "12000".into(),
            "--column".into(),
            "1".into(),
        ],
        vec![wav_path.display().to_string()],
    ];
    let mut values = Vec::new();
    for run in runs {
        let mut args = vec!["diagnose"];
        args.extend(run.iter().map(String::as_str));
        args.extend(common);
        let (code, out, err) = machdiag(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        let v = json(&out);
        assert_eq!(v["verdict"], "outer_race", "{args:?}: {v}");
        values.push(v["margin"].as_f64().unwrap());
    }
    // f32, CSV (f64 text) and WAV (f32) carry the same samples up to f32 rounding.
    for v in &values {
        assert!((v / values[0] - 1.0).abs() < 1e-3, "{values:?}");
    }
}

#[test]
fn mat_files_by_variable_name() {
    // The same variables saved without and with compression (tests/fixtures/make_fixtures.py)
    // give the same plot; the *_DE_time variable is chosen by default, by name works too.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let mut plots = Vec::new();
    for (file, extra) in [
        ("two_vars.mat", vec![]),
        ("two_vars.mat", vec!["--variable", "X105_DE_time"]),
        ("compressed.mat", vec![]),
    ] {
        let m = dir.join(file).display().to_string();
        let mut args = vec![
            "featureplot",
            m.as_str(),
            "--fs",
            "3000",
            "--json",
            "--band-hz",
            "30",
            "60",
        ];
        args.extend(extra);
        let (code, out, err) = machdiag(&args);
        assert_eq!(code, 0, "{err}");
        // Nothing but the JSON on standard output, nothing on standard error.
        assert!(err.trim().is_empty(), "{file}: {err}");
        let v = json(&out);
        assert_eq!(v["samples"], 1500);
        plots.push(v["shape_factor"].clone());
        // The impulses repeat every 1/40 s: the plot peaks at n = 75 (40 Hz).
        let n: Vec<u64> = v["n"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .collect();
        let sf: Vec<f64> = v["shape_factor"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let peak = n[sf
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0];
        assert_eq!(peak, 75);
        assert_eq!(v["frequency_hz"].as_array().unwrap().len(), n.len());
    }
    assert!(plots.iter().all(|p| *p == plots[0]));
    let m = dir.join("two_vars.mat").display().to_string();
    assert_fails(
        &[
            "featureplot",
            &m,
            "--fs",
            "3000",
            "--variable",
            "X999_FE_time",
        ],
        "no numeric variable 'X999_FE_time'",
    );
}

#[test]
fn featureplot_writes_csv_and_json_files() {
    let x = outer_race_like();
    let path = write_f32("plot_input.f32", &x);
    let p = path;
    let csv_out = temp("plot.csv");
    let (code, _, err) = machdiag(&[
        "featureplot",
        &p,
        "--fs",
        "12000",
        "--n-min",
        "50",
        "--n-max",
        "200",
        "--feature",
        "shape_factor",
        "--feature",
        "kurtosis",
        "--out",
        &csv_out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv_out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "n,frequency_hz,time_s,kurtosis,shape_factor"
    );
    assert_eq!(lines.count(), 151);
    let json_out = temp("plot.json");
    let (code, _, _) = machdiag(&[
        "featureplot",
        &p,
        "--fs",
        "12000",
        "--out",
        &json_out.display().to_string(),
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_out).unwrap()).unwrap();
    assert_eq!(v["n"].as_array().unwrap().len(), 24_000 / 2 - 1);
}

#[test]
fn bad_input_gives_one_line_and_exit_code_2() {
    // A simulated record too long to hold in memory is refused before it is allocated.
    let out = temp("huge.csv").display().to_string();
    for (flag, value) in [("--duration-s", "1e9"), ("--fs", "1e12")] {
        assert_fails(
            &["simulate", flag, value, "--out", &out, "--quiet"],
            "output samples (duration × rate)",
        );
    }
    let missing = temp("does_not_exist.f32").display().to_string();
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &missing,
            "--fs",
            "12000",
            "--rpm",
            "1800",
        ],
        "cannot read",
    );
    let odd = temp("odd.f32");
    std::fs::write(&odd, [0u8; 7]).unwrap();
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &odd.display().to_string(),
            "--fs",
            "12000",
            "--rpm",
            "1800",
        ],
        "not a multiple of 4-byte samples",
    );
    let unknown = temp("signal.xyz");
    std::fs::write(&unknown, "1\n2\n").unwrap();
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &unknown.display().to_string(),
            "--fs",
            "1",
            "--rpm",
            "60",
        ],
        "cannot tell the format",
    );

    let csv = temp("bad.csv");
    std::fs::write(&csv, "a,b\n1,2\n3,x\n").unwrap();
    let c = csv.display().to_string();
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &c,
            "--fs",
            "1000",
            "--rpm",
            "600",
            "--column",
            "z",
        ],
        "has no column z",
    );
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &c,
            "--fs",
            "1000",
            "--rpm",
            "600",
            "--column",
            "b",
        ],
        "line 3, column b: 'x' is not a finite number",
    );

    let nan = temp("nan.csv");
    let mut text = String::new();
    for i in 0..5000 {
        text.push_str(if i == 1234 { "nan\n" } else { "0.5\n" });
    }
    std::fs::write(&nan, text).unwrap();
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &nan.display().to_string(),
            "--fs",
            "12000",
            "--rpm",
            "1800",
        ],
        "line 1235, column 0: 'nan' is not a finite number",
    );

    let x = outer_race_like();
    let ok = write_f32("ok.f32", &x);
    let o = ok;
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &o,
            "--fs",
            "0",
            "--rpm",
            "1800",
        ],
        "sampling rate must be positive",
    );
    assert_fails(
        &["diagnose", "--bearing", "skf-6205", &o, "--fs", "12000"],
        "--shaft-hz or --rpm",
    );
    // A recording without its bearing: the catalog is listed.
    assert_fails(
        &["diagnose", &o, "--fs", "12000", "--rpm", "1800"],
        "which bearing? give --bearing NAME (mb-er16k, skf-6205, skf-6203)",
    );
    assert_fails(
        &["diagnose", "--bearing", "skf-6205", &o, "--rpm", "1800"],
        "pass --fs",
    );
    // 500 Hz sampling cannot see BPFI = 162 Hz of a 6205 at 30 Hz... but it can; 200 Hz cannot.
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &o,
            "--fs",
            "200",
            "--rpm",
            "1800",
        ],
        "Nyquist",
    );
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &o,
            "--fs",
            "12000",
            "--rpm",
            "1800",
            "--seconds",
            "0.005",
        ],
        "at least 256 are needed",
    );
    assert_fails(
        &[
            "diagnose",
            &o,
            "--fs",
            "12000",
            "--rpm",
            "1800",
            "--bearing",
            "skf-9999",
        ],
        "unknown bearing",
    );
    assert_fails(
        &[
            "diagnose",
            &o,
            "--fs",
            "12000",
            "--rpm",
            "1800",
            "--balls",
            "2",
            "--ball-diameter-mm",
            "8",
            "--pitch-diameter-mm",
            "40",
        ],
        "impossible bearing geometry",
    );
    assert_fails(
        &[
            "featureplot",
            &o,
            "--fs",
            "12000",
            "--n-min",
            "1",
            "--n-max",
            "10",
        ],
        "outside the admissible range",
    );
    let square = temp("square.f32");
    let sq: Vec<u8> = (0..1000)
        .flat_map(|i| if i % 2 == 0 { 1.0f32 } else { -1.0 }.to_le_bytes())
        .collect();
    std::fs::write(&square, sq).unwrap();
    assert_fails(
        &[
            "featureplot",
            &square.display().to_string(),
            "--fs",
            "1000",
            "--no-rectify",
            "--n-min",
            "2",
            "--n-max",
            "10",
        ],
        "zero mean",
    );
    assert_fails(
        &[
            "diagnose",
            "--bearing",
            "skf-6205",
            &o,
            "--fs",
            "12000",
            "--rpm",
            "1800",
            "--feature",
            "loudness",
        ],
        "unknown feature",
    );
}

#[test]
fn baseline_recording_switches_to_the_residual_plot() {
    // CWRU file 105 (inner race, 12 kHz) against the 48 kHz normal baseline; without the
    // data folder (a clone of the repository alone) the test notes it and passes, unless
    // MACHDIAG_CWRU_DIR asks for the data.
    let dir = machdiag::input::cwru_dir();
    if !dir.join("manifest.csv").exists() && std::env::var_os("MACHDIAG_CWRU_DIR").is_none() {
        eprintln!(
            "skipped: the CWRU data folder {} is absent; set MACHDIAG_CWRU_DIR to run this test",
            dir.display()
        );
        return;
    }
    let faulty = dir
        .join("cwru_de12k_ir007_0hp_105.f32")
        .display()
        .to_string();
    let normal = dir.join("cwru_normal48k_0hp_097.f32").display().to_string();
    let (code, out, err) = machdiag(&[
        "diagnose",
        "--bearing",
        "skf-6205",
        &faulty,
        "--fs",
        "12000",
        "--rpm",
        "1797",
        "--baseline",
        &normal,
        "--baseline-fs",
        "48000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["residual"], true);
    assert_eq!(v["verdict"], "inner_race");
    assert_eq!(v["threshold"], 5.0);
}

#[test]
fn diagnose_plot_writes_the_engineers_figure() {
    let x = outer_race_like();
    let input = write_f32("plot_diag.f32", &x);
    let svg = temp("diagnose_figure.svg");
    let svg_s = svg.to_str().unwrap();
    let (code, _, err) = machdiag(&[
        "diagnose",
        &input,
        "--fs",
        "12000",
        "--shaft-hz",
        "29.95",
        "--bearing",
        "skf-6205",
        "--unit",
        "g",
        "--plot",
        svg_s,
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") || text.contains("<svg"),
        "not an SVG"
    );
    for needle in [
        "squared envelope spectrum",
        "kurtogram",
        "margins (score / threshold)",
        "threshold",
        "first 0.100 s of",
        "acceleration (g)",
        "plot_diag.f32",
    ] {
        assert!(text.contains(needle), "the figure lacks {needle:?}");
    }
    // The figure is SVG: another extension is refused before any work.
    assert_fails(
        &[
            "diagnose",
            &input,
            "--fs",
            "12000",
            "--shaft-hz",
            "29.95",
            "--bearing",
            "skf-6205",
            "--plot",
            "figure.png",
        ],
        "ending in .svg",
    );
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::Read;
    // The feature plot's CSV of 2 s at 12 kHz is far larger than a pipe's buffer: reading a
    // few bytes and closing the pipe makes the next write fail with a broken pipe.
    let input = write_f32("pipe_input.f32", &outer_race_like());
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_machdiag"))
        .args(["featureplot", &input, "--fs", "12000"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}
