//! The machine structure the bearing sits in: the housing on the machine frame on its
//! foundation, and the rotor's imbalance and misalignment forces (dissertation §3.3: the
//! hammer test's natural frequencies of about 480 and 2100 Hz, "missing from the bearing
//! model", which "can be easily appended").
//!
//! # Model
//!
//! In each direction (vertical, horizontal) a two-mass chain: the bearing housing (mass
//! m₁) on the frame (m₂) by a stiffness k₁, the frame on the foundation by k₂, with
//! Rayleigh damping C = αM + βK (modal damping ratios ζᵢ = α/(2ωᵢ) + βωᵢ/2). The force
//! the bearing's outer ring exerts on its seat — the bearing model's housing spring and
//! damper, k_h x_o + c_h ẋ_o — and the rotor's forces act on the housing:
//!
//! ```text
//!   F(t) → m₁ ─┬─ k₁ ─┬─ m₂ ─┬─ k₂ ─┬─ ground        M q̈ + C q̇ + K q = [F(t), 0]ᵀ
//!              └─ βk₁ ┘      └─ βk₂ ┘                 M = diag(m₁, m₂)
//!       αm₁ to ground   αm₂ to ground                K = [[k₁, −k₁], [−k₁, k₁ + k₂]]
//! ```
//!
//! The natural frequencies are the closed form
//! ω² = (s ∓ √(s² − 4 k₁k₂/(m₁m₂)))/2 with s = k₁/m₁ + (k₁ + k₂)/m₂, and
//! [`HousingChain::from_modes`] inverts it: given the masses and the two frequencies it
//! solves for k₁ and k₂ (two roots; it takes the one where the higher mode is the
//! housing's own, k₁ ≈ m₁ω₂², as the hammer test's dominant 2100 Hz at the housing
//! says).
//!
//! The coupling is one-way: the structure moves under the bearing's force, the bearing
//! does not feel the structure's motion. That is exact to the ratio of the housing's
//! vibratory displacement to the contacts' deflection — at 10 m/s² and 2100 Hz the housing
//! moves a/ω² = 0.06 µm against micrometre contact deflections (docs/BEARING_MODEL.md).
//!
//! # Discretisation
//!
//! Between output samples the force is taken as linear in time (first-order hold), and the
//! chain is advanced exactly by the exponential of the augmented matrix
//! [[AT, BT, 0], [0, 0, 1], [0, 0, 0]] (Franklin, Powell & Workman, *Digital Control of
//! Dynamic Systems*, §6.3.2, the ramp-invariant equivalent): no step-size or stability
//! limit, exact for a force that is linear between samples. [`StructureSystem`] is the
//! same chain as a [`System`] for the integrators, and [`housing_chain_bond_graph`] as a
//! bond graph; the tests check all three against each other.

use bondgraph_core::bond_graph::{BondGraph, BondGraphModel, Entry, NoLaw, Quantity};
use bondgraph_core::{Scalar, System};
use nalgebra::{DMatrix, Matrix4, SMatrix, Vector4};
use num_complex::Complex64;

use crate::error::BearingError;

/// One direction of the structure: the housing (m₁) on the frame (m₂) on the foundation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HousingChain {
    /// Housing mass m₁ (kg): the bearing seat and what moves with it.
    pub housing_mass_kg: f64,
    /// Frame mass m₂ (kg): the share of the machine frame the housing sits on.
    pub frame_mass_kg: f64,
    /// Housing-to-frame stiffness k₁ (N/m).
    pub housing_stiffness_n_m: f64,
    /// Frame-to-foundation stiffness k₂ (N/m).
    pub frame_stiffness_n_m: f64,
    /// Rayleigh mass coefficient α (1/s): C = αM + βK.
    pub rayleigh_alpha: f64,
    /// Rayleigh stiffness coefficient β (s).
    pub rayleigh_beta: f64,
}

fn positive(name: &'static str, value: f64) -> Result<(), BearingError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BearingError::InvalidOperatingPoint {
            name,
            value,
            range: "(0, ∞)",
        })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), BearingError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(BearingError::InvalidOperatingPoint {
            name,
            value,
            range: "[0, ∞)",
        })
    }
}

/// A force on the housing must be finite.
fn finite_force(value: f64) -> Result<(), BearingError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(BearingError::InvalidOperatingPoint {
            name: "force on the housing (N)",
            value,
            range: "finite",
        })
    }
}

/// The exact step of ẋ = A x + B u over an interval T with u linear in between (first-order
/// hold, the ramp-invariant equivalent: Franklin, Powell & Workman §6.3.2):
/// x₁ = Φ x₀ + Γ₀ u₀ + Γ₁ (u₁ − u₀), read off the exponential of the augmented matrix
/// [[AT, BT, 0], [0, 0, 1], [0, 0, 0]].
#[derive(Debug, Clone)]
struct FirstOrderHold<const N: usize> {
    phi: SMatrix<f64, N, N>,
    gamma0: SMatrix<f64, N, 1>,
    gamma1: SMatrix<f64, N, 1>,
}

impl<const N: usize> FirstOrderHold<N> {
    fn new(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, 1>, dt: f64) -> Self {
        let mut m = DMatrix::<f64>::zeros(N + 2, N + 2);
        m.view_mut((0, 0), (N, N)).copy_from(&(a * dt));
        m.view_mut((0, N), (N, 1)).copy_from(&(b * dt));
        m[(N, N + 1)] = 1.0;
        let e = m.exp();
        Self {
            phi: e.fixed_view::<N, N>(0, 0).into(),
            gamma0: e.fixed_view::<N, 1>(0, N).into(),
            gamma1: e.fixed_view::<N, 1>(0, N + 1).into(),
        }
    }

    /// The state one interval on, from `x` under the input going from `u` to `u_next`.
    #[inline]
    fn step(&self, x: &SMatrix<f64, N, 1>, u: f64, u_next: f64) -> SMatrix<f64, N, 1> {
        self.phi * x + self.gamma0 * u + self.gamma1 * (u_next - u)
    }
}

impl HousingChain {
    /// The chain with masses `housing_mass_kg`, `frame_mass_kg` whose undamped natural
    /// frequencies are `low_hz` < `high_hz`, with damping ratios `zeta_low`, `zeta_high` at
    /// them (Rayleigh damping through both).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] for a non-positive mass, frequency or
    /// damping ratio, a damping ratio ≥ 1, `low_hz ≥ high_hz`, or a pair of frequencies no
    /// chain with these masses has (the closed form needs
    /// (ω₁² + ω₂²)² ≥ 4 (1 + m₁/m₂) ω₁²ω₂²); [`BearingError::InvalidGeometry`] for damping
    /// ratios that need negative Rayleigh coefficients.
    pub fn from_modes(
        housing_mass_kg: f64,
        frame_mass_kg: f64,
        low_hz: f64,
        high_hz: f64,
        zeta_low: f64,
        zeta_high: f64,
    ) -> Result<Self, BearingError> {
        positive("housing mass (kg)", housing_mass_kg)?;
        positive("frame mass (kg)", frame_mass_kg)?;
        positive("lower natural frequency (Hz)", low_hz)?;
        positive("higher natural frequency (Hz)", high_hz)?;
        for (name, z) in [
            ("damping ratio of the lower mode", zeta_low),
            ("damping ratio of the higher mode", zeta_high),
        ] {
            if !(z.is_finite() && z > 0.0 && z < 1.0) {
                return Err(BearingError::InvalidOperatingPoint {
                    name,
                    value: z,
                    range: "(0, 1)",
                });
            }
        }
        if low_hz >= high_hz {
            return Err(BearingError::InvalidOperatingPoint {
                name: "lower natural frequency (Hz), not below the higher",
                value: low_hz,
                range: "(0, higher frequency)",
            });
        }
        let (m1, m2) = (housing_mass_kg, frame_mass_kg);
        let w1 = std::f64::consts::TAU * low_hz;
        let w2 = std::f64::consts::TAU * high_hz;
        let s = w1 * w1 + w2 * w2;
        let p = w1 * w1 * w2 * w2;
        // k₁k₂ = m₁m₂p and k₁(1/m₁ + 1/m₂) + k₂/m₂ = s: a k₁² − s k₁ + m₁ p = 0.
        let a = 1.0 / m1 + 1.0 / m2;
        let disc = s * s - 4.0 * a * m1 * p;
        if disc < 0.0 {
            return Err(BearingError::InvalidOperatingPoint {
                name: "housing-to-frame mass ratio m₁/m₂ for these two frequencies",
                value: m1 / m2,
                range: "m₁/m₂ ≤ (ω₁² + ω₂²)²/(4ω₁²ω₂²) − 1",
            });
        }
        let k1 = (s + disc.sqrt()) / (2.0 * a);
        let k2 = m1 * m2 * p / k1;
        // ζᵢ = α/(2ωᵢ) + βωᵢ/2 at both modes.
        let beta = 2.0 * (zeta_high * w2 - zeta_low * w1) / (w2 * w2 - w1 * w1);
        let alpha = 2.0 * zeta_low * w1 - beta * w1 * w1;
        if alpha < 0.0 || beta < 0.0 {
            return Err(BearingError::InvalidGeometry {
                reason: format!(
                    "damping ratios {zeta_low} at {low_hz} Hz and {zeta_high} at {high_hz} Hz \
                     need a negative Rayleigh coefficient (α = {alpha:.3e} 1/s, β = {beta:.3e} s)"
                ),
            });
        }
        Ok(Self {
            housing_mass_kg: m1,
            frame_mass_kg: m2,
            housing_stiffness_n_m: k1,
            frame_stiffness_n_m: k2,
            rayleigh_alpha: alpha,
            rayleigh_beta: beta,
        })
    }

    /// The chain's parameters checked: positive masses and stiffnesses, non-negative
    /// Rayleigh coefficients.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] naming the offending value.
    pub fn validate(&self) -> Result<(), BearingError> {
        positive("housing mass (kg)", self.housing_mass_kg)?;
        positive("frame mass (kg)", self.frame_mass_kg)?;
        positive(
            "housing-to-frame stiffness (N/m)",
            self.housing_stiffness_n_m,
        )?;
        positive(
            "frame-to-foundation stiffness (N/m)",
            self.frame_stiffness_n_m,
        )?;
        non_negative("Rayleigh mass coefficient α (1/s)", self.rayleigh_alpha)?;
        non_negative("Rayleigh stiffness coefficient β (s)", self.rayleigh_beta)
    }

    /// The undamped natural frequencies (Hz), lower first, in closed form.
    pub fn natural_frequencies_hz(&self) -> [f64; 2] {
        let (m1, m2) = (self.housing_mass_kg, self.frame_mass_kg);
        let (k1, k2) = (self.housing_stiffness_n_m, self.frame_stiffness_n_m);
        let s = k1 / m1 + (k1 + k2) / m2;
        let root = (s * s - 4.0 * k1 * k2 / (m1 * m2)).max(0.0).sqrt();
        [(s - root) / 2.0, (s + root) / 2.0].map(|w2| w2.sqrt() / std::f64::consts::TAU)
    }

    /// The modal damping ratios ζᵢ = α/(2ωᵢ) + βωᵢ/2, lower mode first.
    pub fn damping_ratios(&self) -> [f64; 2] {
        self.natural_frequencies_hz().map(|f| {
            let w = std::f64::consts::TAU * f;
            self.rayleigh_alpha / (2.0 * w) + self.rayleigh_beta * w / 2.0
        })
    }

    /// The housing's accelerance at `f_hz`: its acceleration per unit force on it
    /// ((m/s²)/N), from M q̈ + C q̇ + K q = [F, 0]ᵀ in the frequency domain.
    pub fn accelerance(&self, f_hz: f64) -> Complex64 {
        let w = std::f64::consts::TAU * f_hz;
        let (m1, m2) = (self.housing_mass_kg, self.frame_mass_kg);
        let (k1, k2) = (self.housing_stiffness_n_m, self.frame_stiffness_n_m);
        let (a, b) = (self.rayleigh_alpha, self.rayleigh_beta);
        let iw = Complex64::new(0.0, w);
        // Dynamic stiffness D = K − ω²M + iω C.
        let d11 = k1 - w * w * m1 + iw * (a * m1 + b * k1);
        let d12 = -k1 - iw * (b * k1);
        let d22 = k1 + k2 - w * w * m2 + iw * (a * m2 + b * (k1 + k2));
        let receptance = d22 / (d11 * d22 - d12 * d12);
        -w * w * receptance
    }

    /// The static housing displacement under a constant force `force_n` (m).
    pub fn static_displacement(&self, force_n: f64) -> f64 {
        force_n / self.housing_stiffness_n_m + force_n / self.frame_stiffness_n_m
    }

    /// The first-order state equations ẋ = A x + B F for x = (q₁, q₂, q̇₁, q̇₂).
    pub fn state_matrices(&self) -> (Matrix4<f64>, Vector4<f64>) {
        let (m1, m2) = (self.housing_mass_kg, self.frame_mass_kg);
        let (k1, k2) = (self.housing_stiffness_n_m, self.frame_stiffness_n_m);
        let (a, b) = (self.rayleigh_alpha, self.rayleigh_beta);
        let (c11, c12, c22) = (a * m1 + b * k1, -b * k1, a * m2 + b * (k1 + k2));
        #[rustfmt::skip]
        let am = Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -k1 / m1, k1 / m1, -c11 / m1, -c12 / m1,
            k1 / m2, -(k1 + k2) / m2, -c12 / m2, -c22 / m2,
        );
        (am, Vector4::new(0.0, 0.0, 1.0 / m1, 0.0))
    }
}

/// A mode of the rotor on its supports (a critical speed): the share of the imbalance it
/// carries reaches the housing through it, amplified near its critical speed. Mass-normalised,
/// q̈ + 2ζω_c q̇ + ω_c² q = U Ω² cos φ, and the force on the housing is ω_c² q + 2ζω_c q̇, whose
/// steady-state ratio to U Ω² is the transmissibility (1 + 2iζr)/(1 − r² + 2iζr),
/// r = Ω/ω_c (Den Hartog, *Mechanical Vibrations*, §2.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorMode {
    /// Critical speed (Hz).
    pub critical_speed_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Share of the imbalance the mode carries (the rest reaches the housing directly).
    pub share: f64,
}

impl RotorMode {
    /// No mode: no share.
    pub const NONE: Self = Self {
        critical_speed_hz: 1.0,
        damping_ratio: 1.0,
        share: 0.0,
    };

    /// The steady-state transmissibility at shaft speed `shaft_hz`.
    pub fn transmissibility(&self, shaft_hz: f64) -> Complex64 {
        let r = shaft_hz / self.critical_speed_hz;
        let d = Complex64::new(0.0, 2.0 * self.damping_ratio * r);
        (1.0 + d) / (1.0 - r * r + d)
    }

    /// The mode's state matrices for the states (q, q̇) with the imbalance force per unit
    /// modal mass as input, and the output row giving the transmitted force.
    fn matrices(&self) -> (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 1>, [f64; 2]) {
        let w = std::f64::consts::TAU * self.critical_speed_hz;
        let z = self.damping_ratio;
        (
            SMatrix::<f64, 2, 2>::new(0.0, 1.0, -w * w, -2.0 * z * w),
            SMatrix::<f64, 2, 1>::new(0.0, 1.0),
            [w * w, 2.0 * z * w],
        )
    }
}

/// The rotor's forces on the housing: residual imbalance at 1× shaft speed, rotating with
/// the shaft, partly through the rotor's modes (its critical speeds); and a misalignment's
/// fixed-direction forces at 1× and 2× (a coupling's bending reaction; Piotrowski, *Shaft
/// Alignment Handbook*, ch. 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorExcitation {
    /// Imbalance U = m·e carried by this bearing (kg·m): a force U Ω² rotating with the
    /// shaft.
    pub imbalance_kg_m: f64,
    /// Misalignment force at 1× (N amplitude, vertical and horizontal alike).
    pub misalignment_1x_n: f64,
    /// Misalignment force at 2× (N amplitude).
    pub misalignment_2x_n: f64,
    /// The rotor's modes (critical speeds); shares of 0 for a rigid rotor.
    pub modes: [RotorMode; 2],
}

impl RotorExcitation {
    /// No rotor forces.
    pub const NONE: Self = Self {
        imbalance_kg_m: 0.0,
        misalignment_1x_n: 0.0,
        misalignment_2x_n: 0.0,
        modes: [RotorMode::NONE; 2],
    };

    /// The share of the imbalance that reaches the housing directly, not through a mode.
    fn direct_share(&self) -> f64 {
        1.0 - self.modes.iter().map(|m| m.share).sum::<f64>()
    }

    /// The misalignment's force (N, each direction) at shaft angle `phase` (rad).
    fn misalignment(&self, phase: f64) -> f64 {
        self.misalignment_1x_n * phase.cos() + self.misalignment_2x_n * (2.0 * phase).cos()
    }

    /// The steady-state forces (vertical, horizontal) (N) at time `t_s` for the shaft
    /// turning steadily at `shaft_hz`, the imbalance at angle 0 (horizontal) at t = 0: the
    /// imbalance through the modes' transmissibilities, the misalignment directly.
    pub fn force(&self, shaft_hz: f64, t_s: f64) -> (f64, f64) {
        let w = std::f64::consts::TAU * shaft_hz;
        let phase = w * t_s;
        let direct = self.direct_share();
        let t = self
            .modes
            .iter()
            .filter(|m| m.share > 0.0)
            .fold(Complex64::new(direct, 0.0), |acc, m| {
                acc + m.share * m.transmissibility(shaft_hz)
            });
        // U Ω² e^{iφ} times the transmissibility: horizontal the real part, vertical the
        // imaginary (the force rotates with the shaft).
        let f = t * Complex64::from_polar(self.imbalance_kg_m * w * w, phase);
        let m = self.misalignment(phase);
        (f.im + m, f.re + m)
    }

    fn validate(&self) -> Result<(), BearingError> {
        non_negative("imbalance (kg·m)", self.imbalance_kg_m)?;
        non_negative("misalignment force at 1× (N)", self.misalignment_1x_n)?;
        non_negative("misalignment force at 2× (N)", self.misalignment_2x_n)?;
        let mut total = 0.0;
        for m in &self.modes {
            if !(m.share.is_finite() && (0.0..=1.0).contains(&m.share)) {
                return Err(BearingError::InvalidOperatingPoint {
                    name: "rotor mode's share of the imbalance",
                    value: m.share,
                    range: "[0, 1]",
                });
            }
            total += m.share;
            if m.share > 0.0 {
                positive("rotor critical speed (Hz)", m.critical_speed_hz)?;
                positive("rotor mode's damping ratio", m.damping_ratio)?;
            }
        }
        if total > 1.0 + 1e-12 {
            return Err(BearingError::InvalidOperatingPoint {
                name: "rotor modes' total share of the imbalance",
                value: total,
                range: "[0, 1]",
            });
        }
        Ok(())
    }
}

/// The rotor's forces in the time domain for a varying speed (a run-up): the modes
/// integrated exactly between samples with the imbalance force held linearly, so the
/// critical speeds' transients are in the result. The non-allocating kernel of the run-up.
#[derive(Debug, Clone)]
pub struct RotorStepper {
    rotor: RotorExcitation,
    dt: f64,
    /// The imbalance's share that bypasses the modes.
    direct: f64,
    /// Per mode: its discretisation, output row, share, and per direction its state.
    modes: Vec<ModeStepper>,
    phase: f64,
    speed_hz: f64,
}

#[derive(Debug, Clone)]
struct ModeStepper {
    hold: FirstOrderHold<2>,
    out: [f64; 2],
    share: f64,
    /// (horizontal, vertical) states and inputs.
    x: [SMatrix<f64, 2, 1>; 2],
    u: [f64; 2],
}

impl RotorStepper {
    /// The rotor at rest (speed 0, phase 0) for samples at `fs`.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] for a bad rotor or rate.
    pub fn new(rotor: &RotorExcitation, fs: f64) -> Result<Self, BearingError> {
        rotor.validate()?;
        positive("sampling rate (Hz)", fs)?;
        let dt = 1.0 / fs;
        let modes = rotor
            .modes
            .iter()
            .filter(|m| m.share > 0.0)
            .map(|m| {
                let (a, b, out) = m.matrices();
                ModeStepper {
                    hold: FirstOrderHold::new(&a, &b, dt),
                    out,
                    share: m.share,
                    x: [SMatrix::zeros(); 2],
                    u: [0.0; 2],
                }
            })
            .collect();
        Ok(Self {
            rotor: *rotor,
            dt,
            direct: rotor.direct_share(),
            modes,
            phase: 0.0,
            speed_hz: 0.0,
        })
    }

    /// Advances one sample to the shaft speed `shaft_hz` (its angle integrated by the
    /// trapezoidal rule) and returns the forces on the housing (vertical, horizontal) (N).
    pub fn step(&mut self, shaft_hz: f64) -> (f64, f64) {
        let w_old = std::f64::consts::TAU * self.speed_hz;
        let w = std::f64::consts::TAU * shaft_hz;
        self.phase += 0.5 * (w_old + w) * self.dt;
        self.speed_hz = shaft_hz;
        let u = self.rotor.imbalance_kg_m * w * w;
        let input = [u * self.phase.cos(), u * self.phase.sin()];
        let mut force = [self.direct * input[0], self.direct * input[1]];
        for m in &mut self.modes {
            for d in 0..2 {
                m.x[d] = m.hold.step(&m.x[d], m.u[d], input[d]);
                m.u[d] = input[d];
                force[d] += m.share * (m.out[0] * m.x[d][0] + m.out[1] * m.x[d][1]);
            }
        }
        let mis = self.rotor.misalignment(self.phase);
        (force[1] + mis, force[0] + mis)
    }
}

/// The structure in both directions with the rotor's forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachineStructure {
    /// The vertical chain.
    pub vertical: HousingChain,
    /// The horizontal chain.
    pub horizontal: HousingChain,
    /// The rotor's forces on the housing.
    pub rotor: RotorExcitation,
}

/// Natural frequencies of the dissertation's rig from its hammer test (§3.3, fig. 20) (Hz).
pub const RIG_NATURAL_FREQUENCIES_HZ: [f64; 2] = [480.0, 2100.0];

/// Critical speeds of the dissertation's rig from its run-up (§3.3, fig. 18) (Hz).
pub const RIG_CRITICAL_SPEEDS_HZ: [f64; 2] = [70.0, 85.0];

impl MachineStructure {
    /// The dissertation's rig as far as the dissertation gives it: the hammer test's
    /// 480 and 2100 Hz in both directions. What it does not give is assumed and stated
    /// (docs/BEARING_MODEL.md): a 1.5 kg housing (a cast-iron plummer block for a 25 mm
    /// shaft weighs 1–2 kg) on a 10 kg share of the frame, 3 % damping in both modes
    /// (bolted steel structures: 1–5 %), a 2 kg rotor share balanced to ISO 21940-11
    /// grade G 6.3 at 35 Hz (e = 6.3 mm/s ÷ Ω, U = 57 g·mm), and misalignment forces of
    /// 1 N at 1× and 2 N at 2×; the run-up's critical speeds of 70 and 85 Hz as two rotor
    /// modes carrying half the imbalance each, 5 % damped (a rotor on rolling bearings:
    /// 2–10 %).
    pub fn rig() -> Self {
        let [low, high] = RIG_NATURAL_FREQUENCIES_HZ;
        let chain = HousingChain::from_modes(1.5, 10.0, low, high, 0.03, 0.03)
            .expect("the rig's chain exists");
        let omega = std::f64::consts::TAU * 35.0;
        Self {
            vertical: chain,
            horizontal: chain,
            rotor: RotorExcitation {
                imbalance_kg_m: 2.0 * 6.3e-3 / omega,
                misalignment_1x_n: 1.0,
                misalignment_2x_n: 2.0,
                modes: RIG_CRITICAL_SPEEDS_HZ.map(|f| RotorMode {
                    critical_speed_hz: f,
                    damping_ratio: 0.05,
                    share: 0.5,
                }),
            },
        }
    }

    /// Checks both chains and the rotor's forces.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] naming the offending value.
    pub fn validate(&self) -> Result<(), BearingError> {
        self.vertical.validate()?;
        self.horizontal.validate()?;
        self.rotor.validate()
    }
}

/// The exact first-order-hold step of a [`HousingChain`] for a sampling interval: the
/// non-allocating kernel behind [`housing_response`].
#[derive(Debug, Clone)]
pub struct ChainStepper {
    hold: FirstOrderHold<4>,
    a: Matrix4<f64>,
    b: Vector4<f64>,
    x: Vector4<f64>,
    force: f64,
}

impl ChainStepper {
    /// The stepper for `chain` at `fs` samples per second, at rest in the static
    /// equilibrium of the force `initial_force_n` (so a constant load does not ring).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] for a bad chain, rate or force.
    pub fn new(chain: &HousingChain, fs: f64, initial_force_n: f64) -> Result<Self, BearingError> {
        chain.validate()?;
        positive("sampling rate (Hz)", fs)?;
        finite_force(initial_force_n)?;
        let (a, b) = chain.state_matrices();
        // The static equilibrium: the frame deflects by F/k₂, the housing by F/k₁ more.
        let x = Vector4::new(
            chain.static_displacement(initial_force_n),
            initial_force_n / chain.frame_stiffness_n_m,
            0.0,
            0.0,
        );
        Ok(Self {
            hold: FirstOrderHold::new(&a, &b, 1.0 / fs),
            a,
            b,
            x,
            force: initial_force_n,
        })
    }

    /// The housing's acceleration (m/s²) and displacement (m) now.
    pub fn output(&self) -> (f64, f64) {
        let dx = self.a * self.x + self.b * self.force;
        (dx[2], self.x[0])
    }

    /// Advances one sample to the force `next_force_n` (linear in between).
    pub fn step(&mut self, next_force_n: f64) {
        self.x = self.hold.step(&self.x, self.force, next_force_n);
        self.force = next_force_n;
    }

    /// The state (q₁, q₂, q̇₁, q̇₂) (m, m/s).
    pub fn state(&self) -> [f64; 4] {
        [self.x[0], self.x[1], self.x[2], self.x[3]]
    }
}

/// The housing's acceleration (m/s²) under `force_n` sampled at `fs`, starting at rest in
/// the static equilibrium of the first force: convenience over [`ChainStepper`].
///
/// # Errors
///
/// As [`ChainStepper::new`]; [`BearingError::InvalidOperatingPoint`] for a non-finite force.
pub fn housing_response(
    chain: &HousingChain,
    fs: f64,
    force_n: &[f64],
) -> Result<Vec<f64>, BearingError> {
    let Some(&first) = force_n.first() else {
        return Ok(Vec::new());
    };
    let mut stepper = ChainStepper::new(chain, fs, first)?;
    let mut out = Vec::with_capacity(force_n.len());
    out.push(stepper.output().0);
    for &f in &force_n[1..] {
        finite_force(f)?;
        stepper.step(f);
        out.push(stepper.output().0);
    }
    Ok(out)
}

/// A [`HousingChain`] as a [`System`] for the integrators: states (q₁, q₂, q̇₁, q̇₂) (m,
/// m/s), one parameter, the force on the housing (N), outputs the housing's acceleration
/// (m/s²) and displacement (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructureSystem(pub HousingChain);

impl System for StructureSystem {
    fn n_states(&self) -> usize {
        4
    }
    fn n_params(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        2
    }
    fn rhs<S: Scalar>(&self, _t: S, x: &[S], p: &[S], dx: &mut [S]) {
        let c = &self.0;
        let (m1, m2) = (c.housing_mass_kg, c.frame_mass_kg);
        let (k1, k2) = (c.housing_stiffness_n_m, c.frame_stiffness_n_m);
        let (a, b) = (c.rayleigh_alpha, c.rayleigh_beta);
        let spring = (x[0] - x[1]) * k1 + (x[2] - x[3]) * (b * k1);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (p[0] - spring - x[2] * (a * m1)) * (1.0 / m1);
        dx[3] = (spring - x[1] * k2 - x[3] * (a * m2 + b * k2)) * (1.0 / m2);
    }
    fn output<S: Scalar>(&self, t: S, x: &[S], p: &[S], y: &mut [S]) {
        let mut dx = [S::zero(); 4];
        self.rhs(t, x, p, &mut dx);
        y[0] = dx[2];
        y[1] = x[0];
    }
    fn default_params(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; 4]
    }
    fn state_names(&self) -> Vec<String> {
        ["housing_q", "frame_q", "housing_v", "frame_v"]
            .map(String::from)
            .to_vec()
    }
    fn param_names(&self) -> Vec<String> {
        vec!["force_n".into()]
    }
    fn output_names(&self) -> Vec<String> {
        vec!["housing_accel".into(), "housing_disp".into()]
    }
}

/// The chain as a bond graph (mechanical: effort force, flow velocity): a 1-junction per
/// mass with its I and its mass-proportional R to ground, a 0-junction carrying k₁'s force
/// between them with k₁'s C and R on the relative velocity, and k₂'s C and R on the frame:
///
/// ```text
///  Se:F ─→ 1_v₁ ─→ I:m₁, R:αm₁        1_v₂ ─→ I:m₂, R:αm₂, C:1/k₂, R:βk₂
///            └──→ 0_F₁₂ ──→ 1_v₂
///                   └──→ 1_v₁−v₂ ─→ C:1/k₁, R:βk₁
/// ```
///
/// Parameter "F" is the force (N). States (by SCAP): the momenta m₁v₁, m₂v₂ and the
/// springs' deflections q₁ − q₂, q₂. Sensors: "housing_force" (the effort on m₁'s I, m₁q̈₁)
/// and "housing_velocity".
///
/// # Errors
///
/// The bond graph's compile errors (none for a valid chain).
pub fn housing_chain_bond_graph(
    chain: &HousingChain,
) -> Result<BondGraphModel<NoLaw>, BearingError> {
    chain.validate()?;
    let c = chain;
    let mut g: BondGraph = BondGraph::new();
    let f = g.param("F", 0.0);
    let m1 = g.param("m1", c.housing_mass_kg);
    let m2 = g.param("m2", c.frame_mass_kg);
    let c1 = g.param("c_k1", 1.0 / c.housing_stiffness_n_m);
    let c2 = g.param("c_k2", 1.0 / c.frame_stiffness_n_m);
    let r1g = g.param("alpha_m1", c.rayleigh_alpha * c.housing_mass_kg);
    let r2g = g.param("alpha_m2", c.rayleigh_alpha * c.frame_mass_kg);
    let r12 = g.param("beta_k1", c.rayleigh_beta * c.housing_stiffness_n_m);
    let r2 = g.param("beta_k2", c.rayleigh_beta * c.frame_stiffness_n_m);
    let source = g.effort_source("Se", vec![Entry::param(f)]);
    let v1 = g.one_named("v1");
    let v2 = g.one_named("v2");
    let rel = g.one_named("v1-v2");
    let force12 = g.zero_named("F12");
    let i1 = g.inertia("I_m1", m1);
    let i2 = g.inertia("I_m2", m2);
    let damp1 = g.resistor("R_alpha_m1", r1g);
    let damp2 = g.resistor("R_alpha_m2", r2g);
    let spring1 = g.capacitor("C_k1", c1);
    let spring2 = g.capacitor("C_k2", c2);
    let rdamp1 = g.resistor("R_beta_k1", r12);
    let rdamp2 = g.resistor("R_beta_k2", r2);
    g.bond(source, v1);
    let b_i1 = g.bond(v1, i1);
    g.bond(v1, damp1);
    g.bond(v1, force12);
    g.bond(force12, v2);
    g.bond(force12, rel);
    g.bond(rel, spring1);
    g.bond(rel, rdamp1);
    g.bond(v2, i2);
    g.bond(v2, damp2);
    g.bond(v2, spring2);
    g.bond(v2, rdamp2);
    g.sensor("housing_force", b_i1, Quantity::Effort, 0);
    g.sensor("housing_velocity", b_i1, Quantity::Flow, 0);
    g.compile().map_err(|e| BearingError::InvalidGeometry {
        reason: format!("structure bond graph: {e}"),
    })
}
