//! The Monte Carlo consistency tests on statistics whose distribution is known in closed
//! form: NEES values e·e of a stationary Gaussian AR(1) error e_k = a e_{k−1} + √(1−a²) w_k
//! (marginally χ²(2) at every step, strongly correlated from step to step), the case where
//! an interval for independent values is wrong.

use ekf::{chi_square_mean_interval, monte_carlo_consistency};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// `runs` runs of `steps` NEES values of a 2-state error with lag-one correlation `a`,
/// covariance underestimated by the factor `scale` (1: consistent).
fn correlated_nees(seed: u64, runs: usize, steps: usize, a: f64, scale: f64) -> Vec<Vec<f64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let b = (1.0 - a * a).sqrt();
    (0..runs)
        .map(|_| {
            let mut e = [0.0f64; 2];
            for v in &mut e {
                *v = StandardNormal.sample(&mut rng);
            }
            (0..steps)
                .map(|_| {
                    for v in &mut e {
                        let w: f64 = StandardNormal.sample(&mut rng);
                        *v = a * *v + b * w;
                    }
                    scale * (e[0] * e[0] + e[1] * e[1])
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_consistent_correlated_statistic_passes_where_the_independent_interval_fails() {
    let (mut passed, mut independent_passed, mut fraction) = (0, 0, 0.0);
    let seeds = 40u64;
    for seed in 0..seeds {
        let v = correlated_nees(seed, 20, 500, 0.98, 1.0);
        let c = monte_carlo_consistency(&v, 2).unwrap();
        passed += usize::from(c.is_consistent());
        fraction += c.fraction_inside / seeds as f64;
        // The interval that treats all 10,000 values as independent (3 σ, 99.7 %).
        let (lo, hi) = chi_square_mean_interval(2, 20 * 500, 3.0);
        independent_passed += usize::from((lo..=hi).contains(&c.mean));
    }
    // MEAN_Z = 3 with 20 runs: Student's t(19) gives 99.3 % coverage, so 40 seeds fail
    // at most once or twice (P(≥ 3 failures) ≈ 0.3 %).
    assert!(passed >= 38, "{passed} of {seeds}");
    // Each step's average of 20 runs is exactly χ²(40)/20: 95 % of steps inside on average
    // (40 × 500 correlated indicators: within ±1.5 %).
    assert!(
        (fraction - 0.95).abs() < 0.015,
        "mean fraction inside {fraction}"
    );
    // corr(ε_k, ε_{k+j}) = a^{2j}: a run's mean has (1 + a²)/(1 − a²) = 49.5 times the
    // variance of a mean of independent values, so the grand mean's standard deviation is
    // 0.141 where the independent interval assumes 0.02: it holds the mean with probability
    // P(|Z| < 0.06/0.141) = 33 % (13 of 40 expected, ±3).
    assert!(independent_passed <= 20, "{independent_passed}");
}

#[test]
fn an_underestimated_covariance_fails() {
    // P 25 % too small: NEES 1.25 × χ²(2), grand mean 2.5.
    let failed = (0..20)
        .filter(|&seed| {
            let v = correlated_nees(100 + seed, 100, 500, 0.98, 1.25);
            !monte_carlo_consistency(&v, 2).unwrap().is_consistent()
        })
        .count();
    // The grand mean's standard error over 100 runs is 1.25 × 0.063 = 0.079 here, so the
    // bias of 0.5 is 6.3 standard errors.
    assert_eq!(failed, 20);
}

#[test]
fn bad_input_is_refused() {
    let ok = vec![vec![1.0, 2.0], vec![0.5, 1.5]];
    assert!(monte_carlo_consistency(&ok[..1], 2).is_err());
    assert!(monte_carlo_consistency(&ok, 0).is_err());
    assert!(monte_carlo_consistency(&[vec![], vec![]], 2).is_err());
    assert!(monte_carlo_consistency(&[vec![1.0, 2.0], vec![1.0]], 2).is_err());
    assert!(monte_carlo_consistency(&[vec![1.0, f64::NAN], vec![1.0, 1.0]], 2).is_err());
    assert!(monte_carlo_consistency(&[vec![1.0, -1.0], vec![1.0, 1.0]], 2).is_err());
}
