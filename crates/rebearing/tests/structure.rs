//! The machine structure (rebearing::structure) against independent computations: the
//! natural frequencies and damping ratios against the eigenvalues of the state matrix
//! (nalgebra), the exact first-order-hold stepper against SciPy's `lsim` and against an
//! adaptive integration of the `System`, the bond graph against the hand-written `System`,
//! and the accelerance against the steady state of a sine.

use bondgraph_core::integrate::{Dopri5, Dopri5Options, Ode, SampleGrid};
use bondgraph_core::System;
use nalgebra::Matrix2;
use rebearing::structure::{
    housing_chain_bond_graph, housing_response, ChainStepper, HousingChain, MachineStructure,
    StructureSystem, RIG_NATURAL_FREQUENCIES_HZ,
};
use rebearing::BearingError;

fn rig() -> HousingChain {
    MachineStructure::rig().vertical
}

#[test]
fn natural_frequencies_match_the_eigenvalues_and_the_hammer_test() {
    let c = rig();
    // The dissertation's 480 and 2100 Hz, through the closed-form inversion and back
    // (round-off only).
    let f = c.natural_frequencies_hz();
    for (got, want) in f.iter().zip(RIG_NATURAL_FREQUENCIES_HZ) {
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
    }
    // Independently: the generalised eigenproblem K φ = ω² M φ by nalgebra's symmetric
    // eigen-solver on M^{-1/2} K M^{-1/2}.
    let (m1, m2) = (c.housing_mass_kg, c.frame_mass_kg);
    let (k1, k2) = (c.housing_stiffness_n_m, c.frame_stiffness_n_m);
    let s = Matrix2::new(m1.sqrt().recip(), 0.0, 0.0, m2.sqrt().recip());
    let k = Matrix2::new(k1, -k1, -k1, k1 + k2);
    let mut w2: Vec<f64> = (s * k * s)
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .collect();
    w2.sort_by(f64::total_cmp);
    for (got, w2) in f.iter().zip(w2) {
        let want = w2.sqrt() / std::f64::consts::TAU;
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
    }
    // The higher mode is the housing's own: k₁ ≈ m₁ ω₂² within the frame's share.
    let w_high = std::f64::consts::TAU * f[1];
    assert!(k1 > 0.5 * m1 * w_high * w_high && k1 < m1 * w_high * w_high);
}

#[test]
fn damping_ratios_match_the_state_matrix_eigenvalues() {
    let c = HousingChain::from_modes(1.5, 10.0, 480.0, 2100.0, 0.02, 0.05).unwrap();
    let zeta = c.damping_ratios();
    assert!((zeta[0] - 0.02).abs() < 1e-12 && (zeta[1] - 0.05).abs() < 1e-12);
    let (a, _) = c.state_matrices();
    let mut eig: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| (l.norm() / std::f64::consts::TAU, -l.re / l.norm()))
        .collect();
    eig.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(eig.len(), 2);
    for ((f, z), (want_f, want_z)) in eig.iter().zip([(480.0, 0.02), (2100.0, 0.05)]) {
        // The general eigen-solver on this badly scaled matrix (entries 1 to 1e8) is good to
        // a few 1e-9: that bounds the agreement.
        assert!((f / want_f - 1.0).abs() < 1e-8, "{f} vs {want_f}");
        assert!((z / want_z - 1.0).abs() < 1e-8, "{z} vs {want_z}");
    }
}

/// The peer's force: 50 N at 700 Hz and 20 N at 2300 Hz, from rest.
fn peer_force(fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            50.0 * (std::f64::consts::TAU * 700.0 * t).sin()
                + 20.0 * (std::f64::consts::TAU * 2300.0 * t).sin()
        })
        .collect()
}

#[test]
fn stepper_matches_scipy_lsim() {
    // `python3 benches/peers/structure_lsim.py` (SciPy 1.x `signal.lsim`, linear input
    // interpolation, its own chain built from the definition).
    let peer = [
        (100, 4.860149509900835e+01),
        (500, 7.855859225188331e+00),
        (1000, 7.971598730365912e-01),
        (1999, -2.840317128450607e+01),
    ];
    let fs = 76_800.0;
    let y = housing_response(&rig(), fs, &peer_force(fs, 2000)).unwrap();
    for (i, want) in peer {
        // Both exact for the interpolated force: round-off of the exponentials, relative
        // to the signal's scale (≈ 50 m/s²).
        assert!(
            (y[i] - want).abs() < 1e-9 * 50.0,
            "sample {i}: {} vs {want}",
            y[i]
        );
    }
}

/// The chain driven by a force linear between samples, for the adaptive integrator.
struct Interpolated<'a> {
    system: StructureSystem,
    force: &'a [f64],
    fs: f64,
}

impl Ode for Interpolated<'_> {
    fn dimension(&self) -> usize {
        4
    }
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let s = (t * self.fs).max(0.0);
        let i = (s.floor() as usize).min(self.force.len() - 2);
        let theta = s - i as f64;
        let f = self.force[i] + theta * (self.force[i + 1] - self.force[i]);
        self.system.rhs(t, x, &[f], dx);
    }
}

#[test]
fn stepper_matches_an_adaptive_integration_of_the_system() {
    let chain = rig();
    let fs = 20_000.0;
    let force = peer_force(fs, 400);
    let mut stepper = ChainStepper::new(&chain, fs, force[0]).unwrap();
    let mut ode = Interpolated {
        system: StructureSystem(chain),
        force: &force,
        fs,
    };
    let mut x = vec![0.0; 4];
    let mut dopri = Dopri5::new(
        Dopri5Options::default()
            .with_rtol(1e-12)
            .unwrap()
            .with_atol(1e-16)
            .unwrap()
            .with_max_step(0.25 / fs)
            .unwrap(),
    );
    let mut worst = 0.0f64;
    for k in 0..force.len() - 1 {
        let (t0, t1) = (k as f64 / fs, (k + 1) as f64 / fs);
        dopri
            .integrate(&mut ode, t0, &mut x, t1, &SampleGrid::None, &mut ())
            .unwrap();
        stepper.step(force[k + 1]);
        let s = stepper.state();
        worst = worst.max((s[0] - x[0]).abs() / 1e-7);
    }
    // Housing displacement ~1e-7 m; the integrator's tolerance sets the agreement.
    assert!(worst < 1e-8, "worst relative difference {worst:e}");
}

#[test]
fn bond_graph_is_the_hand_written_chain() {
    let chain = rig();
    let graph = housing_chain_bond_graph(&chain).unwrap();
    assert_eq!(
        graph.state_names(),
        ["p_I_m1", "p_I_m2", "q_C_k1", "q_C_k2"]
    );
    let system = StructureSystem(chain);
    let (m1, m2) = (chain.housing_mass_kg, chain.frame_mass_kg);
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for _ in 0..50 {
        let x = [1e-6 * rnd(), 1e-6 * rnd(), 1e-2 * rnd(), 1e-2 * rnd()];
        let f = 100.0 * rnd();
        let mut dx = [0.0; 4];
        system.rhs(0.0, &x, &[f], &mut dx);
        // Bond-graph states: momenta and spring deflections.
        let z = [m1 * x[2], m2 * x[3], x[0] - x[1], x[1]];
        let mut p = graph.default_params();
        p[0] = f;
        let mut dz = [0.0; 4];
        graph.rhs(0.0, &z, &p, &mut dz);
        let mapped = [dx[0] - dx[1], dx[1], m1 * dx[2], m2 * dx[3]];
        let want = [dz[2], dz[3], dz[0], dz[1]];
        for (a, b) in mapped.iter().zip(want) {
            assert!(
                (a - b).abs() <= 1e-12 * (a.abs() + b.abs()) + 1e-300,
                "{a} vs {b}"
            );
        }
    }
}

#[test]
fn steady_sine_amplitude_is_the_accelerance() {
    // A 2 kHz force of 1 N after the transients have decayed (ζω₁ = 90 /s: 0.3 s is 27
    // time constants). The held force is the sine interpolated linearly: its component at
    // f₀ is sinc²(f₀T) of the sine's (the triangle kernel's transform), 0.22 % low at
    // 2 kHz; the rest of it lies near fs ± f₀, meets the mass line (1/m₁) and aliases onto
    // f₀ in the samples, which is small where the accelerance is large (near a mode).
    let chain = rig();
    let fs = 76_800.0;
    let f0 = 2000.0;
    let n = (0.4 * fs) as usize;
    let force: Vec<f64> = (0..n)
        .map(|i| (std::f64::consts::TAU * f0 * i as f64 / fs).sin())
        .collect();
    let y = housing_response(&chain, fs, &force).unwrap();
    let tail = &y[n - 7680..];
    // Amplitude by projection on the sine and cosine over an integer number of periods.
    let (mut s, mut c) = (0.0, 0.0);
    for (j, v) in tail.iter().enumerate() {
        let ph = std::f64::consts::TAU * f0 * (n - 7680 + j) as f64 / fs;
        s += v * ph.sin();
        c += v * ph.cos();
    }
    let amplitude = 2.0 * (s * s + c * c).sqrt() / tail.len() as f64;
    let x = std::f64::consts::PI * f0 / fs;
    let want = chain.accelerance(f0).norm() * (x.sin() / x).powi(2);
    // Achieved 2.7e-4 (the aliased remainder).
    assert!(
        (amplitude / want - 1.0).abs() < 1e-3,
        "{amplitude} vs {want}"
    );
}

#[test]
fn static_load_does_not_ring() {
    let y = housing_response(&rig(), 76_800.0, &[-110.0; 500]).unwrap();
    assert!(y.iter().all(|a| a.abs() < 1e-9), "{:?}", &y[..4]);
}

#[test]
fn bad_structures_are_typed_errors() {
    let bad = [
        HousingChain::from_modes(0.0, 10.0, 480.0, 2100.0, 0.03, 0.03),
        HousingChain::from_modes(1.5, 10.0, 2100.0, 480.0, 0.03, 0.03),
        HousingChain::from_modes(1.5, 10.0, 480.0, 2100.0, 1.5, 0.03),
        HousingChain::from_modes(1.5, 10.0, 480.0, f64::NAN, 0.03, 0.03),
        // Masses no chain with these frequencies has: m₁/m₂ above (1 + r)²/(4r) − 1.
        HousingChain::from_modes(100.0, 1.0, 480.0, 2100.0, 0.03, 0.03),
    ];
    for r in bad {
        assert!(
            matches!(r, Err(BearingError::InvalidOperatingPoint { .. })),
            "{r:?}"
        );
    }
    // Damping rising too slowly with frequency needs a negative β.
    assert!(matches!(
        HousingChain::from_modes(1.5, 10.0, 480.0, 2100.0, 0.1, 0.01),
        Err(BearingError::InvalidGeometry { .. })
    ));
    assert!(housing_response(&rig(), 0.0, &[1.0, 2.0]).is_err());
    assert!(housing_response(&rig(), 1e4, &[1.0, f64::INFINITY]).is_err());
    let mut c = rig();
    c.rayleigh_beta = -1.0;
    assert!(c.validate().is_err());
    assert!(housing_response(&rig(), 1e4, &[]).unwrap().is_empty());
}

#[test]
fn simulated_housing_carries_the_load_and_the_weights() {
    // A healthy bearing on the rig's structure for 20 ms: the mean force on the housing is
    // the radial load plus the weights of the rings and balls (a static balance, with
    // the dynamic part a few per cent at most), and the records gain their channels.
    use rebearing::SimulationOptions;
    use rebearing::{simulate, BearingGeometry, BearingModel, BearingModelConfig};
    let g = BearingGeometry::mb_er16k();
    let c = BearingModelConfig::table_1(&g);
    let weights = 9.81 * (c.inner_mass_kg + c.outer_mass_kg + 9.0 * g.ball_mass_kg());
    let model = BearingModel::new(g, c).unwrap();
    let options = SimulationOptions {
        duration_s: 0.02,
        settle_s: 0.02,
        structure: Some(MachineStructure {
            rotor: rebearing::RotorExcitation::NONE,
            ..MachineStructure::rig()
        }),
        ..SimulationOptions::default()
    };
    let sim = simulate(&model, &options, &mut ()).unwrap();
    let f = sim.channel("housing_force_v").unwrap();
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    let want = -(110.0 + weights);
    assert!((mean / want - 1.0).abs() < 0.01, "{mean} vs {want}");
    assert!(sim.channel("ring_accel_v").is_some() && sim.channel("accel_v").is_some());
    // Without the structure the channels are the model's own.
    let plain = simulate(
        &model,
        &SimulationOptions {
            structure: None,
            ..options
        },
        &mut (),
    )
    .unwrap();
    assert!(plain.channel("housing_force_v").is_none());
    assert_eq!(plain.channel("accel_v"), sim.channel("ring_accel_v"));
}

#[test]
fn rotor_modes_transmit_the_imbalance_as_den_hartog_says() {
    use rebearing::structure::{RotorStepper, RIG_CRITICAL_SPEEDS_HZ};
    let rotor = MachineStructure::rig().rotor;
    // The transmissibility's closed form at resonance: |T(r = 1)| = √(1 + 4ζ²)/(2ζ).
    for m in rotor.modes {
        let t = m.transmissibility(m.critical_speed_hz).norm();
        let z = m.damping_ratio;
        assert!((t - (1.0 + 4.0 * z * z).sqrt() / (2.0 * z)).abs() < 1e-12);
        // And ≈ 1 far below, → 0 far above.
        assert!((m.transmissibility(0.01).norm() - 1.0).abs() < 1e-6);
        assert!(m.transmissibility(100.0 * m.critical_speed_hz).norm() < 0.02);
    }
    assert_eq!(
        rotor.modes.map(|m| m.critical_speed_hz),
        RIG_CRITICAL_SPEEDS_HZ
    );
    // The time-domain stepper at a constant speed, after its start transient has decayed
    // (ζω_c ≥ 22 /s: 1.5 s is 33 time constants), equals the steady-state forces of
    // `RotorExcitation::force`, whose phase is measured from the same angle.
    let fs = 20_000.0;
    for shaft in [30.0, 70.0, 85.0, 120.0] {
        let mut stepper = RotorStepper::new(&rotor, fs).unwrap();
        let n = (1.5 * fs) as usize;
        let mut worst = 0.0f64;
        let scale = rotor.imbalance_kg_m * (std::f64::consts::TAU * shaft).powi(2) * 12.0;
        for i in 1..=n {
            let (v, h) = stepper.step(shaft);
            if i > n - 2000 {
                // The stepper's angle at sample i starts from the first step's half speed:
                // φ = Ω (i − ½)/fs.
                let t = (i as f64 - 0.5) / fs;
                let (v0, h0) = rotor.force(shaft, t);
                worst = worst.max((v - v0).abs().max((h - h0).abs()) / scale);
            }
        }
        // The FOH's sinc² at Ω/fs ≤ 0.006 and the decayed transient: achieved 7e-7 (30 Hz)
        // to 2.7e-5 (85 Hz, the sharpest resonance).
        assert!(worst < 1e-4, "{shaft} Hz: worst {worst:e}");
    }
}

#[test]
fn sensor_noise_has_its_rms_and_channels_are_independent() {
    use rebearing::SimulationOptions;
    use rebearing::{simulate, BearingGeometry, BearingModel, BearingModelConfig};
    let g = BearingGeometry::mb_er16k();
    let model = BearingModel::new(g, BearingModelConfig::table_1(&g)).unwrap();
    let clean = SimulationOptions {
        duration_s: 0.05,
        settle_s: 0.0,
        ..SimulationOptions::default()
    };
    let noisy = SimulationOptions {
        sensor_noise_rms_m_s2: 0.1,
        ..clean.clone()
    };
    let a = simulate(&model, &clean, &mut ()).unwrap();
    let b = simulate(&model, &noisy, &mut ()).unwrap();
    let diff = |name: &str| -> Vec<f64> {
        let (x, y) = (a.channel(name).unwrap(), b.channel(name).unwrap());
        x.iter().zip(&y).map(|(p, q)| q - p).collect()
    };
    let (v, h) = (diff("accel_v"), diff("accel_h"));
    let n = v.len() as f64; // 3840 samples: the RMS estimate's spread is 1/√(2n) = 1.1 %.
    let rms = |x: &[f64]| (x.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    for x in [&v, &h] {
        assert!((rms(x) / 0.1 - 1.0).abs() < 0.05, "{}", rms(x));
    }
    // Correlation between the channels: its spread is 1/√n = 1.6 %.
    let c = v.iter().zip(&h).map(|(p, q)| p * q).sum::<f64>() / n / (rms(&v) * rms(&h));
    assert!(c.abs() < 0.08, "{c}");
    // The displacement channels are untouched.
    assert_eq!(a.channel("disp_v"), b.channel("disp_v"));
    let bad = SimulationOptions {
        sensor_noise_rms_m_s2: -1.0,
        ..clean
    };
    assert!(simulate(&model, &bad, &mut ()).is_err());
}
