//! The linear-Gaussian case against filterpy's KalmanFilter with the exact discretisation
//! (benches/peers/kalman_filterpy.py: filterpy 2.0.0, SciPy 1.17.1), and bad input.

mod common;

use bondgraph_core::{Scalar, System};
use common::Oscillator;
use ekf::{ContinuousDiscreteEkf, DynamicNoise, EkfError, Propagation};
use nalgebra::DMatrix;

const Y: [f64; 10] = [
    0.9523008882567074,
    0.8273439791130044,
    0.789217757441836,
    0.7602643085618654,
    0.5885702234206882,
    0.39294358077431385,
    0.09476642788812856,
    0.14915381795813346,
    -0.28697273267943,
    -0.17269106983072077,
];

/// filterpy's posterior x and P (P₁₁, P₁₂, P₂₂) after each step.
const FILTERPY: [([f64; 2], [f64; 3]); 10] = [
    (
        [0.9481247433817768, 0.19314274807979698],
        [
            0.009898992504674941,
            -0.002002635089327051,
            1.8891367519230744,
        ],
    ),
    (
        [0.8599774960225799, -0.7352405014046528],
        [
            0.0073016289785390875,
            0.045293480499642144,
            0.9215848855647499,
        ],
    ),
    (
        [0.7840607275520491, -0.9641787561445815],
        [
            0.007094611055527753,
            0.03544834549028737,
            0.35683833609727655,
        ],
    ),
    (
        [0.7285759207996269, -1.0178232332185584],
        [
            0.006294300320261653,
            0.022829911150660215,
            0.15540253081603536,
        ],
    ),
    (
        [0.6007016569456263, -1.2810987841796047],
        [
            0.005433222441642901,
            0.014742382290328771,
            0.07908140752892703,
        ],
    ),
    (
        [0.4308097023563996, -1.5098637438951459],
        [
            0.004681426545208457,
            0.00981680568431723,
            0.0467177298572206,
        ],
    ),
    (
        [0.20202893134552735, -1.7116393616346803],
        [
            0.004059034320366433,
            0.006784097493091527,
            0.031907755724019236,
        ],
    ),
    (
        [0.07324623038614952, -1.632184953582163],
        [
            0.003554504502204952,
            0.004908573685100151,
            0.024921522297058216,
        ],
    ),
    (
        [-0.15014404528210284, -1.640400990163103],
        [
            0.0031532746948172707,
            0.003771202926216034,
            0.021690120882834788,
        ],
    ),
    (
        [-0.26876249956422454, -1.4438867694133917],
        [
            0.0028428995502019884,
            0.0031194456627851026,
            0.0203172356608832,
        ],
    ),
];

fn filter() -> ContinuousDiscreteEkf<'static, Oscillator> {
    ContinuousDiscreteEkf::new(
        &Oscillator,
        &[],
        0.0,
        &[0.5, 0.5],
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 2.0])),
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.0, 0.05])),
        DMatrix::from_element(1, 1, 0.01),
    )
    .unwrap()
}

#[test]
fn matches_the_exact_discrete_kalman_filter_of_filterpy() {
    // RK4 with 200 substeps per 0.1 s integrates P' = AP + PAᵀ + Q and x' = Ax to ~1e-13.
    let mut f = filter()
        .with_propagation(Propagation::Rk4 { substeps: 200 })
        .unwrap();
    let mut worst = 0.0f64;
    for (k, y) in Y.iter().enumerate() {
        f.step(0.1 * (k + 1) as f64, &[Some(*y)]).unwrap();
        let (x, p) = FILTERPY[k];
        let ours = [f.state()[0], f.state()[1]];
        let cov = f.covariance();
        let got_p = [cov[(0, 0)], cov[(0, 1)], cov[(1, 1)]];
        for (a, b) in ours.iter().zip(x).chain(got_p.iter().zip(p)) {
            let e = (a - b).abs() / b.abs().max(1e-3);
            worst = worst.max(e);
        }
    }
    assert!(worst <= 1e-9, "largest relative difference {worst:e}");
}

#[test]
fn missing_channels_skip_the_update() {
    let mut f = filter();
    f.predict(0.1).unwrap();
    let before = f.covariance().clone();
    let r = f.update(&[None]).unwrap();
    assert!(r.channels.is_empty());
    assert_eq!(f.covariance(), &before);
}

#[test]
fn bad_input_is_a_typed_error() {
    let eye = |n| DMatrix::<f64>::identity(n, n);
    let make = |p0: DMatrix<f64>, q: DMatrix<f64>, r: DMatrix<f64>, x0: &[f64]| {
        ContinuousDiscreteEkf::new(&Oscillator, &[], 0.0, x0, p0, q, r)
    };
    assert!(matches!(
        make(eye(2), eye(2), eye(1), &[0.0]).unwrap_err(),
        EkfError::DimensionMismatch { what: "x0", .. }
    ));
    let mut asym = eye(2);
    asym[(0, 1)] = 0.5;
    assert!(matches!(
        make(asym, eye(2), eye(1), &[0.0, 0.0]).unwrap_err(),
        EkfError::NotSymmetric { which: "P0", .. }
    ));
    let mut indefinite = eye(2);
    indefinite[(1, 1)] = -1.0;
    assert!(matches!(
        make(eye(2), indefinite, eye(1), &[0.0, 0.0]).unwrap_err(),
        EkfError::NotPositiveDefinite { which: "Q", .. }
    ));
    assert!(matches!(
        make(eye(2), eye(2), DMatrix::zeros(1, 1), &[0.0, 0.0]).unwrap_err(),
        EkfError::NotPositiveDefinite { which: "R", .. }
    ));
    assert!(matches!(
        make(eye(2), eye(2), eye(2), &[0.0, 0.0]).unwrap_err(),
        EkfError::DimensionMismatch { what: "R", .. }
    ));
    let mut f = filter();
    assert!(matches!(
        f.step(0.1, &[Some(f64::NAN)]).unwrap_err(),
        EkfError::NonFiniteMeasurement { index: 0, .. }
    ));
    assert!(matches!(
        f.predict(0.05).unwrap_err(),
        EkfError::TimeReversal { .. }
    ));
    assert!(filter()
        .with_propagation(Propagation::Rk4 { substeps: 0 })
        .is_err());
    assert!(filter()
        .with_dynamic_noise(DynamicNoise {
            gamma: vec![1.0],
            smoothing: 1.0,
            bounds: (0.1, 10.0)
        })
        .is_err());
}

/// x' = 50 x: an unstable model whose covariance grows without bound.
#[derive(Debug)]
struct Unstable;

impl System for Unstable {
    fn n_states(&self) -> usize {
        1
    }
    fn n_params(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn rhs<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], dx: &mut [S]) {
        dx[0] = x[0] * 50.0;
    }
    fn output<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], y: &mut [S]) {
        y[0] = x[0];
    }
    fn default_params(&self) -> Vec<f64> {
        vec![]
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![1.0]
    }
}

#[test]
fn divergence_is_detected_with_the_time() {
    let mut f = ContinuousDiscreteEkf::new(
        &Unstable,
        &[],
        0.0,
        &[1.0],
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
    )
    .unwrap()
    .with_propagation(Propagation::Rk4 { substeps: 100 })
    .unwrap();
    match f.predict(2.0).unwrap_err() {
        EkfError::Divergence { time, .. } => assert!(time > 0.0 && time < 2.0),
        e => panic!("{e:?}"),
    }
}

#[test]
fn nees_and_parameters_at_refuse_inconsistent_sizes() {
    use ekf::simulation::{nees, parameters_at, ParameterChange};
    use ekf::EkfError;
    let p = nalgebra::DMatrix::<f64>::identity(2, 2);
    assert!(matches!(
        nees(&[1.0, 2.0], &[1.0], &p),
        Err(EkfError::DimensionMismatch { found: 1, .. })
    ));
    assert!(matches!(
        nees(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0], &p),
        Err(EkfError::DimensionMismatch { .. })
    ));
    // e = (1, 2) with P = I: 1 + 4.
    assert_eq!(nees(&[1.0, 2.0], &[0.0, 0.0], &p).unwrap(), 5.0);
    let change = [ParameterChange::Step {
        param: 3,
        at_s: 0.0,
        value: 1.0,
    }];
    assert!(matches!(
        parameters_at(&[0.0, 0.0], &change, 1.0),
        Err(EkfError::DimensionMismatch { .. })
    ));
    let ramp = [ParameterChange::Ramp {
        param: 1,
        start_s: 0.0,
        end_s: 2.0,
        to: 4.0,
    }];
    assert_eq!(
        parameters_at(&[0.0, 0.0], &ramp, 1.0).unwrap(),
        vec![0.0, 2.0]
    );
}

/// Monte Carlo NEES of the oscillator with an exact truth: x(t) = Φ(t) x₀ in closed form
/// (x'' + 0.4 x' + 4 x = 0: α = −0.2, ω = √3.96), x₀ drawn from the filter's prior, no
/// process noise, measurement noise σ² = 0.01; the filter is told `r_filter`.
fn oscillator_nees(runs: u64, steps: usize, r_filter: f64) -> Vec<Vec<f64>> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let (alpha, omega, dt) = (-0.2f64, 3.96f64.sqrt(), 0.1);
    let phi = |t: f64| {
        let (s, c, e) = ((omega * t).sin(), (omega * t).cos(), (alpha * t).exp());
        [
            [e * (c - alpha / omega * s), e * s / omega],
            [-4.0 * e * s / omega, e * (c + alpha / omega * s)],
        ]
    };
    (0..runs)
        .map(|seed| {
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            let mut n = || -> f64 { StandardNormal.sample(&mut rng) };
            let x0 = [0.5 + n(), 0.5 + 2f64.sqrt() * n()];
            let mut f = ContinuousDiscreteEkf::new(
                &Oscillator,
                &[],
                0.0,
                &[0.5, 0.5],
                DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 2.0])),
                DMatrix::zeros(2, 2),
                DMatrix::from_element(1, 1, r_filter),
            )
            .unwrap()
            .with_propagation(Propagation::Rk4 { substeps: 10 })
            .unwrap();
            (1..=steps)
                .map(|k| {
                    let t = k as f64 * dt;
                    let m = phi(t);
                    let x = [
                        m[0][0] * x0[0] + m[0][1] * x0[1],
                        m[1][0] * x0[0] + m[1][1] * x0[1],
                    ];
                    f.step(t, &[Some(x[0] + 0.1 * n())]).unwrap();
                    ekf::nees(&x, f.state(), f.covariance()).unwrap()
                })
                .collect()
        })
        .collect()
}

#[test]
fn monte_carlo_nees_of_the_exact_linear_case_is_consistent() {
    // Linear and Gaussian with the true model and noise: NEES is exactly χ²(2) at every
    // step (up to RK4's 1e-7 per step), so both tests pass (99.3 % each by construction).
    let c = ekf::monte_carlo_consistency(&oscillator_nees(40, 100, 0.01), 2).unwrap();
    assert!(c.is_consistent(), "{c:?}");
    // Each step's average of 40 runs lies in its 95 % interval at about 95 % of the steps.
    assert!(c.fraction_inside >= 0.85, "{}", c.fraction_inside);
    // Told a measurement noise 4 times too small, the filter trusts its estimate too much.
    let wrong = ekf::monte_carlo_consistency(&oscillator_nees(40, 100, 0.0025), 2).unwrap();
    assert!(!wrong.is_consistent(), "{wrong:?}");
    assert!(wrong.mean > 2.5, "{}", wrong.mean);
}
