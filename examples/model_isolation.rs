//! Does the fused diagnosis name the right fault on records of the dynamic bearing model
//! (rebearing, with `machdiag simulate`'s defaults: the ideal cage, the rig's machine
//! structure, 1.5·10⁻³ m/s² accelerometer noise)? A complement to `synthetic_isolation`,
//! whose records are impact trains built to a recipe: here the vibration comes from the
//! contacts of balls rolling over a dent, through the housing and the rig's modes.
//!
//! The three catalog bearings (MB ER-16K, SKF 6205, SKF 6203) at 20 and 30 Hz and 300 and
//! 1000 N, each healthy and with the default dent on the inner race, the outer race (at the
//! bottom, in the load zone) and ball 0; 1 s at 25.6 kHz after 0.05 s of settling, diagnosed
//! with the bearing's catalog geometry and the true speed (searched ± 2 %). A missed fault
//! (`healthy`) is the weak case's answer; a misnamed one, or a healthy record called faulty,
//! is the error to find: the program lists every record, counts them, and exits with
//! status 1 on a misnamed or falsely flagged record.
//!
//! Writes `model_isolation.svg` (each record's margin, by bearing and fault) and `.json`.
//!
//! `cargo run --release --example model_isolation [-- --out DIR --quick]` (`--quick`: the
//! SKF 6203 at 30 Hz and 300 N, 0.5 s: four records).

use machdiag::bearing::MachineStructure;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::{BearingKinematics, Verdict};
use machdiag::plot::{BarPlot, Panel};
use machdiag::simulation::{BearingScenario, FaultSite, DEFAULT_SENSOR_NOISE_M_S2};
use rayon::prelude::*;
use serde_json::json;

/// A record's verdict and margin, or why it could not be simulated or diagnosed.
type Outcome = Result<(Verdict, f64), String>;

/// One simulated record.
#[derive(Debug, Clone, Copy)]
struct Case {
    bearing: &'static str,
    shaft_hz: f64,
    load_n: f64,
    fault: Option<FaultSite>,
}

impl Case {
    fn expected(&self) -> Verdict {
        match self.fault {
            None => Verdict::Healthy,
            Some(FaultSite::Inner) => Verdict::InnerRace,
            Some(FaultSite::Outer) => Verdict::OuterRace,
            Some(FaultSite::Ball) => Verdict::Ball,
        }
    }

    fn fault_name(&self) -> &'static str {
        self.fault.map_or("healthy", |f| f.name())
    }

    /// Simulates and diagnoses the record: (verdict, margin), or the error.
    fn run(&self, duration_s: f64) -> Outcome {
        let mut scenario = match self.fault {
            Some(site) => {
                let (width_mm, depth_mm) = site.default_size_mm();
                BearingScenario::with_fault(site, width_mm, depth_mm, 0.0)
            }
            None => BearingScenario::default(),
        };
        scenario.bearing = self.bearing.to_string();
        scenario.speed_hz = self.shaft_hz;
        scenario.load_n = self.load_n;
        scenario.options.duration_s = duration_s;
        scenario.options.fs = 25_600.0;
        // What `machdiag simulate` records by default: the rig's structure, the noise.
        scenario.options.structure = Some(MachineStructure::rig());
        scenario.options.sensor_noise_rms_m_s2 = DEFAULT_SENSOR_NOISE_M_S2;
        let run = scenario.run(&mut ()).map_err(|e| e.to_string())?;
        let (vertical, _) = run.accelerations();
        let kinematics = BearingKinematics::by_name(self.bearing).ok_or("unknown bearing")?;
        let report = BearingDiagnosis::new(kinematics, ShaftSpeed::nominal(self.shaft_hz))
            .run(&vertical, scenario.options.fs)
            .map_err(|e| e.to_string())?;
        Ok((report.decision.verdict, report.decision.margin))
    }
}

fn main() {
    let opts = ExampleOptions::from_args();
    let (bearings, speeds, loads, duration): (&[&str], &[f64], &[f64], f64) = if opts.quick {
        (&["skf-6203"], &[30.0], &[300.0], 0.5)
    } else {
        (
            &["mb-er16k", "skf-6205", "skf-6203"],
            &[20.0, 30.0],
            &[300.0, 1000.0],
            1.0,
        )
    };
    let mut cases = Vec::new();
    for &bearing in bearings {
        for &shaft_hz in speeds {
            for &load_n in loads {
                for fault in [
                    None,
                    Some(FaultSite::Inner),
                    Some(FaultSite::Outer),
                    Some(FaultSite::Ball),
                ] {
                    cases.push(Case {
                        bearing,
                        shaft_hz,
                        load_n,
                        fault,
                    });
                }
            }
        }
    }
    let results: Vec<(Case, Outcome)> = cases.par_iter().map(|c| (*c, c.run(duration))).collect();
    let (mut right, mut missed, mut wrong) = (0, 0, 0);
    let mut rows = Vec::new();
    for (c, r) in &results {
        let (cell, class) = match r {
            Ok((v, m)) if *v == c.expected() => (format!("{} ({m:.2})", v.name()), "right"),
            Ok((Verdict::Healthy, m)) => (format!("healthy ({m:.2})"), "missed"),
            Ok((v, m)) => (format!("{} ({m:.2})", v.name()), "WRONG"),
            Err(e) => (format!("error: {e}"), "WRONG"),
        };
        match class {
            "right" => right += 1,
            "missed" => missed += 1,
            _ => wrong += 1,
        }
        rows.push(vec![
            c.bearing.to_string(),
            format!("{} Hz", c.shaft_hz),
            format!("{} N", c.load_n),
            c.fault_name().to_string(),
            cell,
            class.to_string(),
        ]);
    }
    print_table(
        &["bearing", "speed", "load", "fault", "verdict (margin)", ""],
        &rows,
    );
    println!(
        "{} records of {duration} s: {right} right, {missed} faults missed, {wrong} misnamed or falsely flagged",
        results.len()
    );
    // The margin of the expected verdict per record (negative: missed or misnamed), one
    // cluster per bearing, operating point and fault.
    let categories: Vec<String> = results
        .iter()
        .map(|(c, _)| {
            format!(
                "{} {} Hz {} N {}",
                c.bearing,
                c.shaft_hz,
                c.load_n,
                c.fault_name()
            )
        })
        .collect();
    let margins: Vec<f64> = results
        .iter()
        .map(|(c, r)| match r {
            Ok((v, m)) if *v == c.expected() => *m,
            Ok((_, m)) => -m,
            Err(_) => 0.0,
        })
        .collect();
    let svg = opts.write_figure(
        "model_isolation.svg",
        &[Panel::Bars(BarPlot {
            title: format!(
                "fused verdicts on the dynamic model's records ({} of {duration} s): right {right}, missed {missed}, wrong {wrong}",
                results.len()
            ),
            y_label: "margin of the right verdict".into(),
            categories,
            groups: vec![("margin".into(), margins)],
        })],
        1,
        (1800, 500),
    );
    let path = opts.write_json(
        "model_isolation.json",
        &json!({"duration_s": duration, "fs_hz": 25_600.0, "records": results.len(),
            "right": right, "missed": missed, "wrong": wrong,
            "cases": results.iter().map(|(c, r)| json!({"bearing": c.bearing,
                "shaft_hz": c.shaft_hz, "load_n": c.load_n, "fault": c.fault_name(),
                "verdict": r.as_ref().ok().map(|(v, _)| v.name()),
                "margin": r.as_ref().ok().map(|(_, m)| *m),
                "error": r.as_ref().err()})).collect::<Vec<_>>()}),
    );
    println!("wrote {} and {}", svg.display(), path.display());
    if wrong > 0 {
        std::process::exit(1);
    }
}
