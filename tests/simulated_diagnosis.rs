//! The fused diagnosis on the multibody model's records (figs. 15–17: Table 1's bearing at
//! 35 Hz and 110 N, 1 s): each fault alone is named alone. The truth is the simulation's
//! construction. The outer-race record is the case that needs the outer race's cage
//! sidebands among the lines it explains: the unloaded balls lag the cage by 2–5 %, the
//! impact train repeats once per cage turn, and its line BPFO + 3 FTF = 12 FTF lies 0.8 %
//! from the ball-fault frequency 11.9 FTF of this bearing.

use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::{BearingKinematics, Verdict};
use machdiag::simulation::{BearingScenario, FaultSite};
use rayon::prelude::*;

#[test]
fn each_simulated_fault_is_named_alone() {
    let results: Vec<(FaultSite, Verdict, f64)> =
        [FaultSite::Inner, FaultSite::Ball, FaultSite::Outer]
            .into_par_iter()
            .map(|site| {
                let (w, d) = site.default_size_mm();
                let mut scenario = BearingScenario::with_fault(site, w, d, 0.0);
                scenario.options.duration_s = 1.0;
                let run = scenario.run(&mut ()).expect("simulation");
                let (signal, _) = run.accelerations();
                let r = BearingDiagnosis::new(
                    BearingKinematics::mb_er16k(),
                    ShaftSpeed::nominal(scenario.speed_hz),
                )
                .run(&signal, scenario.options.fs)
                .expect("diagnosis");
                (site, r.verdict(), r.decision.margin)
            })
            .collect();
    for (site, verdict, margin) in results {
        let want = match site {
            FaultSite::Inner => Verdict::InnerRace,
            FaultSite::Outer => Verdict::OuterRace,
            FaultSite::Ball => Verdict::Ball,
        };
        assert_eq!(verdict, want, "{site:?} (margin {margin})");
        assert!(margin > 1.0);
    }
}
