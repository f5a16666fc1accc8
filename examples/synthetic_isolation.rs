//! Does the fused diagnosis name the right fault on bearings, rates and speeds it was not
//! developed on? Synthetic records whose truth is known by construction
//! (`featureplot::SyntheticBearing`: impacts at the fault frequency with 1 % jitter, the
//! load-zone weight, one structural resonance, white noise) on the three catalog bearings —
//! the SKF 6203, whose fault frequencies all lie near shaft harmonics (BPFI 4.95 f_r, BPFO
//! 3.05 f_r, 2·BSF 3.99 f_r), the SKF 6205 and the MB ER-16K — and on two of other public
//! rigs given by their geometry (the MFPT data set's, and the IMS rig's Rexnord ZA-2115 with
//! a 15° contact angle), at 12 and 48 kHz, three shaft
//! speeds, a resonance at 8 % and at 25 % of the sampling rate, each fault (the outer race
//! at 0°, 45° and 70° from the load direction, where the load zone's weight cos^1.5 leaves
//! 1, 0.59 and 0.2 of the impact), three impact amplitudes, on a quiet machine and on one with shaft
//! harmonics 1–6 and aperiodic shocks; the nominal speed given 1 % off the true one.
//!
//! A miss (`healthy`) is the weak case's honest answer; a *misnamed* fault (another fault
//! or `multiple`) is the error this program exists to find. It prints the verdicts per
//! bearing and fault, lists every misnamed record, and exits with status 1 when a record is
//! misnamed.
//!
//! Writes `synthetic_isolation.svg` (right, missed and misnamed per bearing and fault) and
//! `.json`.
//!
//! `cargo run --release --example synthetic_isolation [-- --out DIR --quick --seconds S]`
//! (default: 4 s records, 3 seeds, 5,400 records; `--quick`: 2 s, one speed, one amplitude,
//! one seed, 200 records).

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::{
    BearingKinematics, FaultKind, SyntheticBearing, SyntheticFault, Verdict,
};
use machdiag::plot::{BarPlot, Panel};
use rayon::prelude::*;
use serde_json::json;

/// A record's verdict and margin, or why it could not be diagnosed.
type Outcome = Result<(Verdict, f64), String>;

/// The nominal speed handed to the diagnosis, relative to the true one.
const SPEED_ERROR: f64 = 1.01;

#[derive(Debug, Clone, Copy)]
struct Case {
    bearing: &'static str,
    kinematics: BearingKinematics,
    fs: f64,
    shaft_hz: f64,
    resonance: f64,
    kind: FaultKind,
    position_deg: f64,
    amplitude: f64,
    busy: bool,
    seed: u64,
}

impl Case {
    fn group(&self) -> String {
        match self.kind {
            FaultKind::OuterRace => format!("{} outer {}°", self.bearing, self.position_deg),
            k => format!("{} {}", self.bearing, k.name()),
        }
    }

    fn expected(&self) -> Verdict {
        self.kind.into()
    }

    fn diagnose(&self, duration_s: f64) -> Outcome {
        let mut s = SyntheticBearing::new(self.kinematics, self.shaft_hz, self.fs, duration_s)
            .with_seed(self.seed);
        s.faults.push(SyntheticFault {
            kind: self.kind,
            amplitude: self.amplitude,
            position_rad: self.position_deg.to_radians(),
        });
        s.resonance_hz = self.resonance * self.fs;
        if self.busy {
            s.shaft_harmonics = vec![1.0, 0.8, 0.6, 0.5, 0.4, 0.3];
            s.random_impacts = Some((20.0, 0.5));
        }
        let x = s.generate().map_err(|e| e.to_string())?;
        let d = BearingDiagnosis::new(
            self.kinematics,
            ShaftSpeed::nominal(self.shaft_hz * SPEED_ERROR),
        )
        .run(&x, self.fs)
        .map_err(|e| e.to_string())?;
        Ok((d.decision.verdict, d.decision.margin))
    }
}

fn cases(quick: bool) -> Vec<Case> {
    let explicit = |z, d_in: f64, pitch_in: f64, angle_deg| {
        BearingKinematics::from_mm(z, d_in * 25.4, pitch_in * 25.4, angle_deg)
            .expect("published geometry")
    };
    let bearings = [
        ("SKF 6203", BearingKinematics::skf_6203()),
        ("SKF 6205", BearingKinematics::skf_6205()),
        ("MB ER-16K", BearingKinematics::mb_er16k()),
        // The MFPT data set's test bearing (8 rollers of 0.235 in on 1.245 in).
        ("MFPT", explicit(8, 0.235, 1.245, 0.0)),
        // The IMS run-to-failure rig's Rexnord ZA-2115 (16 rollers of 0.331 in on 2.815 in,
        // 15.17° contact angle).
        ("ZA-2115", explicit(16, 0.331, 2.815, 15.17)),
    ];
    let speeds: &[f64] = if quick {
        &[29.95]
    } else {
        &[24.0, 28.8, 29.95]
    };
    let amplitudes: &[f64] = if quick { &[3.0] } else { &[1.0, 3.0, 10.0] };
    let seeds = if quick { 1 } else { 3 };
    let faults = [
        (FaultKind::InnerRace, 0.0),
        (FaultKind::OuterRace, 0.0),
        (FaultKind::OuterRace, 45.0),
        (FaultKind::OuterRace, 70.0),
        (FaultKind::Ball, 0.0),
    ];
    let mut out = Vec::new();
    for (bearing, kinematics) in bearings {
        for fs in [12_000.0, 48_000.0] {
            for &shaft_hz in speeds {
                for resonance in [0.08, 0.25] {
                    for (kind, position_deg) in faults {
                        for &amplitude in amplitudes {
                            for busy in [false, true] {
                                for seed in 0..seeds {
                                    out.push(Case {
                                        bearing,
                                        kinematics,
                                        fs,
                                        shaft_hz,
                                        resonance,
                                        kind,
                                        position_deg,
                                        amplitude,
                                        busy,
                                        seed,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

fn main() {
    let opts = ExampleOptions::from_args();
    let duration = opts.seconds.unwrap_or(if opts.quick { 2.0 } else { 4.0 });
    let cases = cases(opts.quick);
    let results: Vec<(Case, Outcome)> = cases
        .par_iter()
        .map(|c| (*c, c.diagnose(duration)))
        .collect();

    let mut groups: Vec<String> = Vec::new();
    let mut counts: Vec<[usize; 3]> = Vec::new(); // right, healthy, misnamed
    let mut misnamed: Vec<(&Case, Verdict, f64)> = Vec::new();
    for (c, r) in &results {
        let (verdict, margin) = match r {
            Ok(v) => *v,
            Err(e) => {
                eprintln!("error: {c:?}: {e}");
                std::process::exit(2);
            }
        };
        let g = c.group();
        let i = groups.iter().position(|x| *x == g).unwrap_or_else(|| {
            groups.push(g.clone());
            counts.push([0; 3]);
            groups.len() - 1
        });
        let slot = if verdict == c.expected() {
            0
        } else if verdict == Verdict::Healthy {
            1
        } else {
            2
        };
        counts[i][slot] += 1;
        if slot == 2 {
            misnamed.push((c, verdict, margin));
        }
    }
    println!(
        "{} synthetic records of {duration} s, nominal speed {} % off:\n",
        results.len(),
        ((SPEED_ERROR - 1.0) * 100.0).round()
    );
    let rows: Vec<Vec<String>> = groups
        .iter()
        .zip(&counts)
        .map(|(g, c)| {
            let n = c.iter().sum::<usize>();
            vec![
                g.clone(),
                format!("{}/{n}", c[0]),
                format!("{}/{n}", c[1]),
                format!("{}/{n}", c[2]),
            ]
        })
        .collect();
    print_table(&["bearing, fault", "right", "missed", "misnamed"], &rows);
    let total: [usize; 3] = counts
        .iter()
        .fold([0; 3], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2]]);
    println!(
        "\nright {} · missed {} · misnamed {} of {}",
        total[0],
        total[1],
        total[2],
        results.len()
    );
    if !misnamed.is_empty() {
        println!("\nmisnamed records:");
        print_table(
            &[
                "bearing, fault",
                "rate",
                "shaft",
                "resonance",
                "amplitude",
                "machine",
                "seed",
                "verdict (margin)",
            ],
            &misnamed
                .iter()
                .map(|(c, verdict, margin)| {
                    vec![
                        c.group(),
                        format!("{} kHz", c.fs / 1000.0),
                        format!("{} Hz", c.shaft_hz),
                        format!("{} % fs", c.resonance * 100.0),
                        format!("{}", c.amplitude),
                        if c.busy { "harmonics, shocks" } else { "quiet" }.into(),
                        c.seed.to_string(),
                        format!("{} ({margin:.1})", verdict.name()),
                    ]
                })
                .collect::<Vec<_>>(),
        );
    }
    let fraction = |slot: usize| -> Vec<f64> {
        counts
            .iter()
            .map(|c| c[slot] as f64 / c.iter().sum::<usize>().max(1) as f64)
            .collect()
    };
    let svg = opts.write_figure(
        "synthetic_isolation.svg",
        &[Panel::Bars(BarPlot {
            title: format!(
                "fused verdicts on synthetic records of {duration} s ({} records): right {}, missed {}, misnamed {}",
                results.len(),
                total[0],
                total[1],
                total[2]
            ),
            y_label: "fraction of the group's records".into(),
            categories: groups.clone(),
            groups: vec![
                ("right".into(), fraction(0)),
                ("missed".into(), fraction(1)),
                ("misnamed".into(), fraction(2)),
            ],
        })],
        1,
        (1800, 500),
    );
    let path = opts.write_json(
        "synthetic_isolation.json",
        &json!({"duration_s": duration, "speed_error": SPEED_ERROR, "records": results.len(),
            "groups": groups.iter().zip(&counts).map(|(g, c)| json!({"group": g,
                "right": c[0], "missed": c[1], "misnamed": c[2]})).collect::<Vec<_>>(),
            "misnamed": misnamed.iter().map(|(c, verdict, margin)| json!({"group": c.group(),
                "fs_hz": c.fs, "shaft_hz": c.shaft_hz, "resonance_fraction": c.resonance,
                "amplitude": c.amplitude, "busy": c.busy, "seed": c.seed,
                "verdict": verdict.name(), "margin": margin})).collect::<Vec<_>>()}),
    );
    println!("wrote {} and {}", svg.display(), path.display());
    if total[2] > 0 {
        eprintln!("{} records misnamed", total[2]);
        std::process::exit(1);
    }
}
