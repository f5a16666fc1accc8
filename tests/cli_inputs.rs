//! The reader and signal checks end to end (issue #15's table): CSV dialects (separators,
//! decimal commas, BOM, ragged rows, non-finite cells), .mat files that are not a
//! recording, negative numbers reaching the range checks, dead and clipped sensors, and
//! further watched frequencies that must not change the built-in indicators.

mod common;
use common::{assert_fails, json, machdiag};

use std::path::PathBuf;

fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("machdiag-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
        .display()
        .to_string()
}

/// The common outer-race signal rounded to 4 decimals (what a CSV holds).
fn outer_race_like() -> Vec<f64> {
    common::outer_race_like()
        .iter()
        .map(|v| (v * 1e4).round() / 1e4)
        .collect()
}

const DIAG: [&str; 6] = ["--fs", "12000", "--rpm", "1800", "--bearing", "skf-6205"];

fn diagnose_json(path: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["diagnose", path];
    args.extend(DIAG);
    args.extend(extra);
    args.push("--json");
    let (code, out, err) = machdiag(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    json(&out)
}

fn write_rows(name: &str, header: &str, rows: impl Iterator<Item = String>) -> String {
    let path = temp(name);
    let mut text = String::from(header);
    for r in rows {
        text.push_str(&r);
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn csv_dialects_give_the_same_diagnosis() {
    let x = outer_race_like();
    let dot = write_rows(
        "dot.csv",
        "t,a\n",
        x.iter()
            .enumerate()
            .map(|(i, v)| format!("{},{v}", i as f64 / 12_000.0)),
    );
    let reference = diagnose_json(&dot, &[]);
    assert_eq!(reference["verdict"], "outer_race");
    let comma = |v: f64| format!("{v}").replace('.', ",");
    let variants = [
        // A European spreadsheet: ';' between columns, decimal commas.
        write_rows(
            "semicolon.csv",
            "t;a\n",
            x.iter()
                .enumerate()
                .map(|(i, v)| format!("{};{}", comma(i as f64 / 12_000.0), comma(*v))),
        ),
        write_rows(
            "tab.tsv",
            "t\ta\n",
            x.iter()
                .enumerate()
                .map(|(i, v)| format!("{}\t{v}", i as f64 / 12_000.0)),
        ),
        // Columns aligned by spaces, no header.
        write_rows(
            "spaces.txt",
            "",
            x.iter()
                .enumerate()
                .map(|(i, v)| format!("  {:.6}   {v}", i as f64 / 12_000.0)),
        ),
        // A byte-order mark before the header.
        write_rows(
            "bom.csv",
            "\u{feff}t,a\n",
            x.iter()
                .enumerate()
                .map(|(i, v)| format!("{},{v}", i as f64 / 12_000.0)),
        ),
    ];
    for path in &variants {
        let v = diagnose_json(path, &["--format", "csv"]);
        assert_eq!(v["samples"], reference["samples"], "{path}");
        assert_eq!(v["verdict"], reference["verdict"], "{path}");
        assert_eq!(v["margin"], reference["margin"], "{path}");
    }
}

#[test]
fn malformed_csv_is_refused_with_the_line() {
    let x = outer_race_like();
    // Decimal commas in a comma-separated file: every row splits into two fields.
    let bad = write_rows(
        "decimal_commas.csv",
        "a\n",
        x.iter().map(|v| format!("{v}").replace('.', ",")),
    );
    let mut args = vec!["diagnose", bad.as_str()];
    args.extend(DIAG);
    assert_fails(&args, "decimal commas in a comma-separated file");
    // One short row.
    let short = write_rows(
        "short_row.csv",
        "t,a\n",
        x.iter().enumerate().map(|(i, v)| {
            if i == 499 {
                "0.04".to_string()
            } else {
                format!("{},{v}", i as f64 / 12_000.0)
            }
        }),
    );
    let mut args = vec!["diagnose", short.as_str()];
    args.extend(DIAG);
    assert_fails(&args, "line 501: 1 field(s) where the first row has 2");
    // A NaN cell is not a sample.
    let nan = write_rows(
        "nan.csv",
        "a\n",
        x.iter().enumerate().map(|(i, v)| {
            if i == 7 {
                "NaN".to_string()
            } else {
                format!("{v}")
            }
        }),
    );
    let mut args = vec!["diagnose", nan.as_str()];
    args.extend(DIAG);
    assert_fails(&args, "line 9, column a: 'NaN' is not a finite number");
    // A header and nothing else.
    let header_only = write_rows("header_only.csv", "t,a\n", std::iter::empty());
    let mut args = vec!["diagnose", header_only.as_str()];
    args.extend(DIAG);
    assert_fails(&args, "holds no samples");
}

#[test]
fn mat_files_that_are_not_a_recording() {
    let cases = [
        (fixture("matrix.mat"), "variable 'X' is a 20 × 20 array"),
        (fixture("complex.mat"), "variable 'X' is complex"),
        (fixture("text_only.mat"), "holds no numeric array"),
    ];
    for (path, needle) in &cases {
        let mut args = vec!["diagnose", path.as_str()];
        args.extend(DIAG);
        assert_fails(&args, needle);
    }
    // Truncated after the header, cut in the middle, and not a .mat file at all.
    let whole = std::fs::read(fixture("two_vars.mat")).unwrap();
    let header = temp("header.mat");
    std::fs::write(&header, &whole[..128]).unwrap();
    let half = temp("half.mat");
    std::fs::write(&half, &whole[..whole.len() / 2]).unwrap();
    let junk = temp("junk.mat");
    std::fs::write(
        &junk,
        (0..300u32)
            .map(|i| (i * 37 % 251) as u8)
            .collect::<Vec<u8>>(),
    )
    .unwrap();
    for (path, needle) in [
        (&header, "holds no numeric array (truncated"),
        (&half, "truncated"),
        (&junk, "not a MATLAB v5/v7 .mat file"),
    ] {
        let mut args = vec!["diagnose", path.as_str()];
        args.extend(DIAG);
        assert_fails(&args, needle);
    }
}

/// `diagnose --json` on fixture `file` at 3 kHz with the speed options `extra`.
fn diagnose_fixture(file: &str, extra: &[&str]) -> serde_json::Value {
    let path = fixture(file);
    let mut args = vec![
        "diagnose",
        path.as_str(),
        "--fs",
        "3000",
        "--bearing",
        "skf-6205",
    ];
    args.extend(extra);
    args.push("--json");
    let (code, out, err) = machdiag(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    json(&out)
}

#[test]
fn the_speed_a_mat_file_stores_is_used_when_none_is_given() {
    // tests/fixtures/make_fixtures.py stores X105RPM = 1797 beside X105_DE_time.
    let v = diagnose_fixture("two_vars.mat", &[]);
    assert_eq!(v["source"], fixture("two_vars.mat").as_str());
    assert_eq!(v["speed"]["stored_in_file"]["variable"], "X105RPM");
    assert_eq!(v["speed"]["stored_in_file"]["rpm"], 1797.0);
    assert_eq!(v["speed"]["given"]["nominal"]["hz"], 1797.0 / 60.0);
    // A speed on the command line wins, and the file's is then not reported.
    let v = diagnose_fixture("two_vars.mat", &["--rpm", "1700"]);
    assert_eq!(v["speed"]["given"]["nominal"]["hz"], 1700.0 / 60.0);
    assert!(v["speed"]["stored_in_file"].is_null());
    let v = diagnose_fixture("two_vars.mat", &["--rpm-range", "1600:1700"]);
    assert!(v["speed"]["given"]["range"].is_object(), "{}", v["speed"]);
    // Two drive-end records in one file: the one whose speed is stored (X099, 1500
    // samples; X098 has 1000), by name the other; without any stored speed, ambiguous.
    let v = diagnose_fixture("two_records.mat", &[]);
    assert_eq!(v["samples"], 1500);
    assert_eq!(v["speed"]["stored_in_file"]["variable"], "X099RPM");
    let v = diagnose_fixture(
        "two_records.mat",
        &["--variable", "X098_DE_time", "--rpm", "1796"],
    );
    assert_eq!(v["samples"], 1000);
    let path = fixture("two_records_no_rpm.mat");
    let fails = |extra: [&str; 2], needle: &str| {
        let mut args = vec!["diagnose", &path, "--fs", "3000", "--bearing", "skf-6205"];
        args.extend(extra);
        assert_fails(&args, needle);
    };
    fails(
        ["--rpm", "1796"],
        "holds several variables (X098_DE_time, X099_DE_time); choose one with --variable",
    );
    // The record of X098 stores no speed: the error says so and asks for one.
    fails(
        ["--variable", "X098_DE_time"],
        "two_records_no_rpm.mat stores no shaft speed; give it with --shaft-hz or --rpm",
    );
}

/// The figure's waveform axis of `machdiag diagnose FILE ... --plot` (after `args`).
fn waveform_axis(file: &str, args: &[&str]) -> String {
    let svg = temp(&format!(
        "unit_{}.svg",
        args.join("_").replace(['/', '-'], "")
    ));
    let mut all = vec!["diagnose", file, "--bearing", "skf-6205", "--plot", &svg];
    all.extend(args);
    let (code, _, err) = machdiag(&all);
    assert_eq!(code, 0, "{all:?}: {err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let at = text
        .find("acceleration (")
        .unwrap_or_else(|| panic!("no acceleration axis in {svg}"));
    let rest = &text[at..];
    rest[..rest.find(')').unwrap() + 1].to_string()
}

#[test]
fn the_figures_unit_comes_from_the_input_unless_given() {
    // CWRU's variables and MFPT's `gs` hold g (tests/fixtures/make_fixtures.py).
    let cwru = fixture("two_vars.mat");
    assert_eq!(waveform_axis(&cwru, &["--fs", "3000"]), "acceleration (g)");
    let mfpt = fixture("mfpt_like.mat");
    assert_eq!(waveform_axis(&mfpt, &[]), "acceleration (g)");
    // The dissertation's feature plot alone draws the same axis.
    assert_eq!(
        waveform_axis(&cwru, &["--fs", "3000", "--method", "feature-plot"]),
        "acceleration (g)"
    );
    // --unit wins.
    assert_eq!(
        waveform_axis(&cwru, &["--fs", "3000", "--unit", "m/s2"]),
        "acceleration (m/s²)"
    );
    // A raw file tells nothing; nor does a variable of another name (top_level_fs.mat's
    // `x`).
    let raw = temp("unit.f32");
    let bytes: Vec<u8> = outer_race_like()
        .iter()
        .flat_map(|&v| (v as f32).to_le_bytes())
        .collect();
    std::fs::write(&raw, bytes).unwrap();
    let raw_args = ["--fs", "12000", "--shaft-hz", "29.95"];
    assert_eq!(waveform_axis(&raw, &raw_args), "acceleration (input units)");
    let other = fixture("top_level_fs.mat");
    assert_eq!(
        waveform_axis(&other, &["--rpm", "1797"]),
        "acceleration (input units)"
    );
    // A recording `machdiag simulate` wrote (its machdiag.simulation/1 description beside
    // it) is in m/s²; the same samples without the description tell nothing.
    let sim = temp("unit_sim.wav");
    let (code, _, err) = machdiag(&[
        "simulate",
        "--bearing",
        "skf-6205",
        "--speed-hz",
        "29.95",
        "--balls",
        "quasi-static",
        "--duration-s",
        "0.2",
        "--fs",
        "12000",
        "--out",
        &sim,
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let sim_args = ["--shaft-hz", "29.95"];
    assert_eq!(waveform_axis(&sim, &sim_args), "acceleration (m/s²)");
    std::fs::remove_file(std::path::Path::new(&sim).with_extension("json")).unwrap();
    assert_eq!(waveform_axis(&sim, &sim_args), "acceleration (input units)");
}

#[cfg(unix)]
#[test]
fn a_fifo_beside_the_recording_is_not_read() {
    // The simulation's description is looked for beside a recording (FILE.json) without
    // the user naming it: a FIFO of that name, which no one writes, must not block the
    // read (before: `diagnose` waited for a writer for ever).
    let csv = temp("beside_fifo.csv");
    let rows: String = outer_race_like().iter().map(|v| format!("{v}\n")).collect();
    std::fs::write(&csv, rows).unwrap();
    let fifo = std::path::Path::new(&csv).with_extension("json");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo unavailable: skipped");
        return;
    }
    let path = PathBuf::from(&csv);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let r = machdiag::input::read(
            &path,
            machdiag::input::Format::Csv,
            &machdiag::input::Selection::default(),
        );
        let _ = tx.send(r.map(|rec| (rec.samples.len(), rec.unit)));
    });
    let got = rx.recv_timeout(std::time::Duration::from_secs(20));
    std::fs::remove_file(&fifo).unwrap();
    let (n, unit) = got.expect("read returns").expect("the CSV is read");
    assert_eq!(n, outer_race_like().len());
    assert_eq!(unit, None);
}

#[test]
fn struct_fields_are_read_by_their_path() {
    // tests/fixtures/make_fixtures.py: the MFPT data set's layout, a struct `bearing` with the
    // samples `gs` (two_vars.mat's), the sampling rate `sr` = 3000 Hz, the shaft `rate` =
    // 29.95 Hz and the `load`: read without --variable, --fs or a speed.
    let path = fixture("mfpt_like.mat");
    let (code, out, err) = machdiag(&["diagnose", &path, "--bearing", "skf-6205", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["samples"], 1500);
    assert_eq!(v["sampling_hz"], 3000.0);
    assert_eq!(v["speed"]["stored_in_file"]["variable"], "bearing.rate");
    let rpm = v["speed"]["stored_in_file"]["rpm"].as_f64().unwrap();
    assert!((rpm - 1797.0).abs() < 1e-9, "{rpm}");
    // The same samples and speed as two_vars.mat's X105_DE_time and X105RPM: the same
    // diagnosis.
    let w = diagnose_fixture("two_vars.mat", &[]);
    assert_eq!(v["verdict"], w["verdict"]);
    assert_eq!(v["margin"], w["margin"]);
    // struct_only.mat: bearing.gs with its bearing.sr, no speed stored; read (its 200
    // samples are then too few for a diagnosis, and the rate came from the file: no --fs).
    let path = fixture("struct_only.mat");
    assert_fails(
        &["diagnose", &path, "--bearing", "skf-6205", "--rpm", "1797"],
        "signal has 200 samples, at least 256 are needed",
    );
    // A compressed struct whose field Y is a 1 × 2 struct array: its elements by MATLAB's
    // 1-based index; two vectors are ambiguous and the error names them by path, each with
    // its element's Name text (the text fields are not variables, and a column nested
    // deeper than MAX_STRUCT_DEPTH is left out).
    let v = diagnose_fixture(
        "struct_array.mat",
        &["--variable", "rec.Y(2).Data", "--rpm", "1797"],
    );
    assert_eq!(v["samples"], 1500);
    let v = diagnose_fixture(
        "struct_array.mat",
        &["--variable", "rec.Y(1).Data", "--rpm", "1797"],
    );
    assert_eq!(v["samples"], 500);
    let path = fixture("struct_array.mat");
    assert_fails(
        &[
            "diagnose",
            &path,
            "--fs",
            "3000",
            "--rpm",
            "1797",
            "--bearing",
            "skf-6205",
        ],
        "holds several variables (rec.Y(1).Data (short), rec.Y(2).Data (vibration)); choose one \
         with --variable",
    );
    // A vector with `fs` beside it at the top level, as MATLAB users save a recording.
    let path = fixture("top_level_fs.mat");
    let (code, out, err) = machdiag(&[
        "diagnose",
        &path,
        "--bearing",
        "skf-6205",
        "--rpm",
        "1797",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(
        (v["samples"].as_u64(), v["sampling_hz"].as_f64()),
        (Some(1500), Some(3000.0))
    );
    assert_eq!(v["margin"], w["margin"]);
}

#[test]
fn a_record_longer_than_ten_seconds_is_diagnosed_in_pieces() {
    // The outer-race-like signal for 12 s (two pieces of 6 s) and 10 s (one).
    for (seconds, pieces) in [(12.0, Some(2)), (10.0, None)] {
        let path = temp(&format!("long_{seconds}.f32"));
        let bytes: Vec<u8> = common::outer_race_like_for(seconds)
            .iter()
            .flat_map(|&v| (v as f32).to_le_bytes())
            .collect();
        std::fs::write(&path, bytes).unwrap();
        let v = diagnose_json(&path, &[]);
        assert_eq!(v["verdict"], "outer_race", "{seconds} s: {}", v["decision"]);
        match pieces {
            Some(count) => {
                assert_eq!(v["pieces"]["count"], count);
                assert_eq!(v["pieces"]["seconds"], 6.0);
                let shown = v["pieces"]["shown"].as_u64().unwrap();
                assert!((1..=2).contains(&shown), "{}", v["pieces"]);
            }
            None => assert!(v["pieces"].is_null(), "{}", v["pieces"]),
        }
        // The table says so.
        let mut args = vec!["diagnose", path.as_str()];
        args.extend(DIAG);
        let (code, out, err) = machdiag(&args);
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            out.contains("in 2 pieces of 6.000 s, their evidence combined"),
            pieces.is_some(),
            "{out}"
        );
    }
}

#[test]
fn pasted_copies_of_a_record_are_diagnosed_as_one() {
    // Five copies of the 2 s outer-race-like record pasted together: periodic at 2 s, its
    // envelope spectrum is lines 0.5 Hz apart, which every fault comb found (it read
    // `multiple`, margin 13.8). One copy is diagnosed, with a warning.
    let x = outer_race_like();
    let one = temp("one_copy.f32");
    let five = temp("five_copies.f32");
    let bytes = |copies: usize| -> Vec<u8> {
        (0..copies)
            .flat_map(|_| x.iter().flat_map(|&v| (v as f32).to_le_bytes()))
            .collect()
    };
    std::fs::write(&one, bytes(1)).unwrap();
    std::fs::write(&five, bytes(5)).unwrap();
    let (a, b) = (diagnose_json(&one, &[]), diagnose_json(&five, &[]));
    assert_eq!((&b["verdict"], &b["margin"]), (&a["verdict"], &a["margin"]));
    let warnings = b["warnings"].to_string();
    assert!(
        warnings.contains("the record is 5.00 exact copies of its first 24000 samples"),
        "{warnings}"
    );
    assert!(!a["warnings"].to_string().contains("exact copies"));
}

#[test]
fn negative_numbers_reach_the_range_checks() {
    let x = outer_race_like();
    let path = write_rows("neg.csv", "a\n", x.iter().map(|v| format!("{v}")));
    assert_fails(
        &[
            "diagnose",
            &path,
            "--fs",
            "-12000",
            "--rpm",
            "1800",
            "--bearing",
            "skf-6205",
        ],
        "sampling rate must be positive and finite, got -12000 Hz",
    );
    assert_fails(
        &[
            "diagnose",
            &path,
            "--fs",
            "12000",
            "--rpm",
            "-1800",
            "--bearing",
            "skf-6205",
        ],
        "the shaft speed must be positive, got -1800 rpm",
    );
    assert_fails(
        &["simulate", "--speed-hz", "-30", "--quiet"],
        "shaft speed (Hz) = -30",
    );
}

#[test]
fn dead_and_clipped_sensors() {
    let constant = write_rows(
        "constant.csv",
        "a\n",
        (0..24_000).map(|_| "1.0".to_string()),
    );
    let zeros = write_rows("zeros.csv", "a\n", (0..24_000).map(|_| "0".to_string()));
    // Whatever the method or feature: no verdict for a constant signal.
    for (path, extra) in [
        (&constant, vec![]),
        (&constant, vec!["--method", "feature-plot"]),
        (&zeros, vec!["--method", "feature-plot", "--feature", "rms"]),
    ] {
        let v = diagnose_json(path, &extra);
        assert_eq!(v["verdict"], "no_signal", "{path} {extra:?}");
    }
    assert_fails(
        &["featureplot", &constant, "--fs", "12000", "--no-rectify"],
        "no vibration: the signal is constant",
    );
    // Clipped at ±0.6: a warning on stderr, the diagnosis still runs.
    let x = outer_race_like();
    let clipped = write_rows(
        "clipped.csv",
        "a\n",
        x.iter().map(|v| format!("{}", v.clamp(-0.6, 0.6))),
    );
    let mut args = vec!["diagnose", clipped.as_str()];
    args.extend(DIAG);
    let (code, out, err) = machdiag(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("verdict:"), "{out}");
    assert!(
        err.contains("warning:") && err.contains("extreme value ±0.6"),
        "{err}"
    );
    // A sensor delivering five levels.
    let levels = write_rows(
        "levels.csv",
        "a\n",
        (0..24_000).map(|k| format!("{}", (k * 7 % 5) as f64 - 2.0)),
    );
    let v = {
        let mut args = vec!["diagnose", levels.as_str()];
        args.extend(DIAG);
        args.push("--json");
        let (code, out, err) = machdiag(&args);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("only 5 distinct values"), "{err}");
        json(&out)
    };
    assert!(v["warnings"][0]
        .as_str()
        .unwrap()
        .contains("only 5 distinct values"));
}

#[test]
fn watched_frequencies_leave_the_built_in_indicators_alone() {
    let x = outer_race_like();
    let path = write_rows("watched.csv", "a\n", x.iter().map(|v| format!("{v}")));
    let plain = diagnose_json(&path, &["--method", "feature-plot"]);
    for extra in [["--frequency", "shaft=30"], ["--frequency", "mesh=420"]] {
        let mut args = vec!["--method", "feature-plot"];
        args.extend(extra);
        let v = diagnose_json(&path, &args);
        assert_eq!(v["verdict"], plain["verdict"], "{extra:?}");
        assert_eq!(v["severity"], plain["severity"], "{extra:?}");
        for fault in ["inner_race", "outer_race", "ball"] {
            assert_eq!(
                v["indicators"][fault], plain["indicators"][fault],
                "{extra:?} {fault}"
            );
        }
        let name = extra[1].split('=').next().unwrap();
        assert!(v["indicators"][name]["value"].is_f64(), "{v}");
    }
    let mut args = vec!["diagnose", path.as_str()];
    args.extend(DIAG);
    args.extend(["--method", "feature-plot", "--frequency", "inner_race=300"]);
    assert_fails(
        &args,
        "a watched frequency named 'inner_race' exists already",
    );
    let mut args = vec!["diagnose", path.as_str()];
    args.extend(DIAG);
    args.extend([
        "--method",
        "feature-plot",
        "--frequency",
        "a=100",
        "--frequency",
        "a=200",
    ]);
    assert_fails(&args, "named 'a' exists already");
}

#[test]
fn impossible_operating_points_and_geometry_in_the_users_units() {
    let out = temp("sim.csv");
    // Refused before integrating (a 1e12 N load ran without end).
    assert_fails(
        &["simulate", "--load-n", "1e12", "--quiet", "--out", &out],
        "radial load 1000000000000 N presses the most loaded ball at",
    );
    assert_fails(
        &["simulate", "--speed-hz", "1e6", "--quiet", "--out", &out],
        "gives a speed factor n·d_m",
    );
    // Fault lines above the output's Nyquist frequency: a warning, the run goes on.
    let (code, _, err) = machdiag(&[
        "simulate",
        "--fault",
        "inner",
        "--speed-hz",
        "300",
        "--fs",
        "4000",
        "--duration-s",
        "0.01",
        "--quiet",
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: BPFI 1622.6 Hz"), "{err}");
    // Geometry errors in mm and degrees, as typed.
    let x = outer_race_like();
    let path = write_rows("geometry.csv", "a\n", x.iter().map(|v| format!("{v}")));
    let base = [
        "diagnose",
        path.as_str(),
        "--fs",
        "12000",
        "--rpm",
        "1800",
        "--balls",
    ];
    let mut args = base.to_vec();
    args.extend(["9", "--ball-diameter-mm", "40", "--pitch-diameter-mm", "39"]);
    assert_fails(
        &args,
        "pitch diameter 39 mm is not larger than the ball diameter 40 mm",
    );
    let mut args = base.to_vec();
    args.extend([
        "9",
        "--ball-diameter-mm",
        "7.94",
        "--pitch-diameter-mm",
        "39",
        "--contact-angle-deg",
        "95",
    ]);
    assert_fails(&args, "contact angle 95°");
    let mut args = base.to_vec();
    args.extend([
        "30",
        "--ball-diameter-mm",
        "7.94",
        "--pitch-diameter-mm",
        "39",
    ]);
    assert_fails(
        &args,
        "30 balls of 7.94 mm do not fit on a 39 mm pitch circle",
    );
    assert_fails(
        &["simulate", "--clearance-mm", "5", "--quiet", "--out", &out],
        "diametral clearance 5 mm",
    );
}

#[test]
fn feature_plot_options_on_the_fused_diagnosis_are_warned_about() {
    // --derivative (and the other feature-plot shaping options) do nothing to the fused
    // diagnosis: say so, once, and give the same verdict and scores.
    let path = write_rows(
        "fused_options.csv",
        "accel\n",
        outer_race_like().iter().map(|v| format!("{v}")),
    );
    let mut args = vec!["diagnose", path.as_str()];
    args.extend(DIAG);
    args.extend(["--json", "--derivative", "1", "--decimate", "2"]);
    let (code, out, err) = machdiag(&args);
    assert_eq!(code, 0, "{err}");
    let warned: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("--method feature-plot only"))
        .collect();
    assert_eq!(warned.len(), 1, "{err}");
    assert!(warned[0].contains("--derivative") && warned[0].contains("--decimate"));
    let plain = diagnose_json(&path, &[]);
    assert_eq!(json(&out)["verdict"], plain["verdict"]);
    // With --method feature-plot there is nothing to warn about.
    let mut args = vec!["diagnose", path.as_str()];
    args.extend(DIAG);
    args.extend(["--method", "feature-plot", "--derivative", "1"]);
    let (code, _, err) = machdiag(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("feature-plot only"), "{err}");
}

/// `--calibrate-on`: a healthy recording at twice the rate is decimated, cut into pieces as
/// long as the record, and the extra bits are log₂(6 / (α (n + 1))) (the rule of
/// `featureplot::pipeline::calibration`); the neighbours of a good call are one-line errors.
#[test]
fn calibrating_on_a_healthy_recording() {
    // Healthy: 8 s of a deterministic broadband background at 24 kHz (f32).
    let healthy: Vec<f32> = (0..192_000)
        .map(|i| {
            let t = i as f64;
            (0.05 * ((t * 0.809).sin() + (t * 0.3655).cos() + (t * 0.0917).sin())) as f32
        })
        .collect();
    let healthy_path = temp("healthy_24k.f32");
    std::fs::write(
        &healthy_path,
        healthy
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    )
    .unwrap();
    let record = write_rows(
        "calibrated_record.csv",
        "accel\n",
        outer_race_like().iter().map(|v| format!("{v}")),
    );
    let v = diagnose_json(
        &record,
        &["--calibrate-on", &healthy_path, "--calibrate-fs", "24000"],
    );
    let c = &v["calibration"];
    // 8 s at 24 kHz decimated to 12 kHz: 96,000 samples, four pieces of the 2 s record.
    assert_eq!(c["pieces"], 4, "{c}");
    assert_eq!(c["piece_samples"], 24_000, "{c}");
    let extra = c["extra_bits"].as_f64().unwrap();
    assert!(
        (extra - (6.0f64 / (0.01 * 5.0)).log2()).abs() < 1e-12,
        "{extra}"
    );
    assert_eq!(v["verdict"], "outer_race", "{v}");
    // A healthy recording shorter than the record: one piece, and a warning.
    let short_path = temp("healthy_short.f32");
    std::fs::write(
        &short_path,
        healthy[..24_000]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    )
    .unwrap();
    let mut args = vec!["diagnose", record.as_str()];
    args.extend(DIAG);
    args.extend([
        "--calibrate-on",
        &short_path,
        "--calibrate-fs",
        "24000",
        "--json",
    ]);
    let (code, out, err) = machdiag(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["calibration"]["pieces"], 1);
    assert!(err.contains("shorter than the record"), "{err}");
    // Neighbours: a rate that is no integer multiple, a false alarm outside (0, 1), the
    // feature plot (it takes --baseline), and --calibrate-fs without --calibrate-on.
    let base = [
        "diagnose",
        record.as_str(),
        "--fs",
        "12000",
        "--rpm",
        "1800",
    ];
    let with = |extra: &[&'static str]| -> Vec<String> {
        base.iter()
            .map(|s| s.to_string())
            .chain(["--bearing", "skf-6205", "--calibrate-on", &healthy_path].map(String::from))
            .chain(extra.iter().map(|s| s.to_string()))
            .collect()
    };
    let run = |args: Vec<String>, needle: &str| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_fails(&args, needle);
    };
    run(with(&["--calibrate-fs", "30000"]), "integer multiple");
    run(
        with(&["--calibrate-fs", "24000", "--false-alarm", "0"]),
        "--false-alarm",
    );
    run(
        with(&["--calibrate-fs", "24000", "--method", "feature-plot"]),
        "--baseline",
    );
    let (code, _, err) = machdiag(&[
        "diagnose",
        &record,
        "--fs",
        "12000",
        "--rpm",
        "1800",
        "--bearing",
        "skf-6205",
        "--calibrate-fs",
        "24000",
    ]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn a_machine_that_knocks_once_a_turn_is_said_to() {
    // A healthy SKF 6205 at 1800 rpm on a machine that knocks once a turn (the synthetic
    // knocks of `SyntheticBearing`, 1 against a noise of 0.1): healthy, with the shaft's
    // own comb in the JSON and a warning; the same bearing without knocks has neither.
    let bearing = machdiag::featureplot::BearingKinematics::skf_6205();
    let record = |knocks: Option<(f64, f64)>, name: &str| {
        let mut s = machdiag::featureplot::SyntheticBearing::new(bearing, 30.0, 12_000.0, 4.0);
        s.knocks = knocks;
        let x = s.generate().unwrap();
        let path = temp(name);
        let bytes: Vec<u8> = x.iter().flat_map(|&v| (v as f32).to_le_bytes()).collect();
        std::fs::write(&path, bytes).unwrap();
        diagnose_json(&path, &[])
    };
    let knocking = record(Some((1.0, 0.002)), "knocking.f32");
    assert_eq!(knocking["verdict"], "healthy", "{}", knocking["decision"]);
    let shaft = knocking["shaft_lines"]["shaft_hz"].as_f64().unwrap();
    assert!((shaft / 30.0 - 1.0).abs() < 2e-3, "{shaft}");
    assert!(knocking["shaft_lines"]["bits"].as_f64().unwrap() >= 20.0);
    let warnings = knocking["warnings"].to_string();
    assert!(
        warnings.contains("something strikes once a turn"),
        "{warnings}"
    );
    let quiet = record(None, "quiet.f32");
    assert_eq!(quiet["verdict"], "healthy");
    assert!(quiet["shaft_lines"].is_null(), "{}", quiet["shaft_lines"]);
    assert!(!quiet["warnings"].to_string().contains("once a turn"));
}
