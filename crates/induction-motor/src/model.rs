//! The motor as a [`System`]: the state equations of the vector bond graph
//! (docs/MOTOR_MODEL.md derives them and states every sign convention).
//!
//! # States, parameters, outputs
//!
//! x = [φ_sα, φ_sβ, φ_rα, φ_rβ, p, θ]: stator and rotor fluxes per turn (Wb) on the axes of
//! the stationary α–β frame, rotor angular momentum p = Jω (N·m·s), rotor angle θ (rad).
//! The parameters are the fault parameters of [`ParamLayout`]; the outputs
//! y = [i₁, i₂, i₃, ω, θ, T_e] (A, A, A, rad/s, rad, N·m).
//!
//! # Equations
//!
//! Air gap (2-port C field, per axis): F_s = a φ_s + b φ_r, F_r = b φ_s + c φ_r with
//! a = N_s² L_r/Δ, b = −N_s N_r L_m/Δ, c = N_r² L_s/Δ, Δ = L_s L_r − L_m².
//!
//! Stator phase k (winding gyrator N_k, resistance R_s,k, magnetic resistance R_m,k on the
//! magnetic side, Y connection with isolated neutral at potential v_n):
//! v_k − v_n − R_s,k i_k = N_k φ̇_k, the phase flux rates are the air-gap flux rate
//! projected on the phase axes, φ̇_k = (Tᵀ φ̇_s)_k, and the phases' magnetic efforts add up
//! to the air-gap MMF through the power-invariant Clarke transform T,
//! T (N_k i_k − R_m,k φ̇_k) = F_s; Σ i_k = 0 fixes v_n.
//!
//! Rotor bar k at the electrical angle θ_k = n_p θ + 2πk/n_b, direction u_k, resistance
//! R_k: 0 = R_k i_k + d/dt(√(2/n_b) u_kᵀ λ_r), with i_r = √(2/n_b) Σ u_k i_k = F_r/N_r
//! and λ_r = N_r φ_r, which gives λ̇_r = −M⁻¹ (i_r + ω_e K λ_r) with
//! M = (2/n_b) Σ u_k u_kᵀ/R_k and K = (2/n_b) Σ u_k (J u_k)ᵀ/R_k; for equal bars
//! λ̇_r = −R i_r + ω_e J λ_r, the standard two-axis rotor.
//!
//! Mechanics: ṗ = T_e − R_br ω − T_L − T_load(t), θ̇ = ω = p/J, with
//! T_e = n_p (λ_rβ i_rα − λ_rα i_rβ) from the power the rotating bars pass on.

use bondgraph_core::{Scalar, System};

use crate::error::MotorError;
use crate::params::{MotorParams, ParamLayout};
use crate::supply::{LoadTorque, Supply};

/// √(2/3), √(1/6), √(1/2): the power-invariant Clarke transform
/// T = √(2/3) [[1, −½, −½], [0, √3/2, −√3/2]].
pub(crate) const C1: f64 = 0.816_496_580_927_726;
pub(crate) const C2: f64 = 0.408_248_290_463_863;
pub(crate) const C3: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Phase components of an α–β pair (Tᵀ: no zero sequence).
#[inline]
pub(crate) fn inverse_clarke<S: Scalar>(v: [S; 2]) -> [S; 3] {
    [v[0] * C1, -v[0] * C2 + v[1] * C3, -v[0] * C2 - v[1] * C3]
}

/// Everything the right-hand side, the outputs and the energy bookkeeping share.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Evaluation<S> {
    /// Time derivatives of the six states.
    pub dx: [S; 6],
    /// Phase currents (A).
    pub currents: [S; 3],
    /// Phase flux-per-turn rates φ̇_k (V per turn).
    pub phase_flux_rates: [S; 3],
    /// Rotor flux linkage λ_r (Wb), α–β.
    pub rotor_flux_linkage: [S; 2],
    /// Electromagnetic torque (N·m) and angular speed (rad/s).
    pub torque: S,
    pub speed: S,
}

/// How the state equations read the parameters: the full layout, or LumpedRotor's
/// [R_s1..3, R_m1..3, N_s1..3, R_r, R_br, T_L] with R_r for every bar.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Params<'p, S> {
    pub p: &'p [S],
    pub layout: ParamLayout,
    pub lumped: bool,
}

impl<S: Scalar> Params<'_, S> {
    #[inline]
    fn stator_resistance(&self, k: usize) -> S {
        self.p[self.layout.stator_resistance(k)]
    }
    #[inline]
    fn magnetic_resistance(&self, k: usize) -> S {
        self.p[self.layout.magnetic_resistance(k)]
    }
    #[inline]
    fn stator_turns(&self, k: usize) -> S {
        self.p[self.layout.stator_turns(k)]
    }
    #[inline]
    fn bar_resistance(&self, k: usize) -> S {
        if self.lumped {
            self.p[9]
        } else {
            self.p[self.layout.bar_resistance(k)]
        }
    }
    #[inline]
    fn equal_bars(&self, n_b: usize) -> bool {
        self.lumped || (1..n_b).all(|k| self.bar_resistance(k) == self.bar_resistance(0))
    }
    #[inline]
    fn friction(&self) -> S {
        if self.lumped {
            self.p[10]
        } else {
            self.p[self.layout.friction()]
        }
    }
    #[inline]
    fn load_torque(&self) -> S {
        if self.lumped {
            self.p[11]
        } else {
            self.p[self.layout.load_torque()]
        }
    }
}

/// The three-phase squirrel-cage induction motor.
#[derive(Debug, Clone)]
pub struct InductionMotor {
    params: MotorParams,
    supply: Supply,
    load: LoadTorque,
    layout: ParamLayout,
    a: f64,
    b: f64,
    c: f64,
    /// e^{j·4πk/n_b}: each bar's fixed double-angle rotation.
    bar_rotations: Vec<(f64, f64)>,
}

impl InductionMotor {
    /// A motor with its nominal parameters, supply and load function.
    ///
    /// # Errors
    ///
    /// [`MotorParams::validate`] and [`Supply::validate`].
    pub fn new(params: MotorParams, supply: Supply, load: LoadTorque) -> Result<Self, MotorError> {
        params.validate()?;
        supply.validate()?;
        let (ls, lr, lm) = (
            params.stator_inductance_h,
            params.rotor_inductance_h,
            params.mutual_inductance_h,
        );
        let d = ls * lr - lm * lm;
        let (ns, nr) = (params.nominal_stator_turns, params.rotor_turns);
        let n_b = params.bars();
        let bar_rotations = (0..n_b)
            .map(|k| {
                let a = 4.0 * std::f64::consts::PI * k as f64 / n_b as f64;
                (a.cos(), a.sin())
            })
            .collect();
        Ok(Self {
            layout: ParamLayout::new(n_b),
            a: ns * ns * lr / d,
            b: -ns * nr * lm / d,
            c: nr * nr * ls / d,
            params,
            supply,
            load,
            bar_rotations,
        })
    }

    /// The Table 8 machine on its 167 V, 60 Hz supply, without load.
    pub fn table_8() -> Self {
        Self::new(MotorParams::table_8(), Supply::table_8(), LoadTorque::None)
            .expect("Table 8 is valid")
    }

    /// The nominal parameters.
    pub fn params(&self) -> &MotorParams {
        &self.params
    }

    /// The supply.
    pub fn supply(&self) -> &Supply {
        &self.supply
    }

    /// The load function.
    pub fn load(&self) -> &LoadTorque {
        &self.load
    }

    /// The parameter layout.
    pub fn layout(&self) -> ParamLayout {
        self.layout
    }

    /// The air-gap reluctance coefficients (a, b, c) (A/Wb).
    pub fn reluctances(&self) -> (f64, f64, f64) {
        (self.a, self.b, self.c)
    }

    /// [`MotorError::ParameterLength`] unless `p` has the layout's length.
    pub(crate) fn check_param_length(&self, p: &[f64]) -> Result<(), MotorError> {
        if p.len() != self.layout.len() {
            return Err(MotorError::ParameterLength {
                expected: self.layout.len(),
                found: p.len(),
            });
        }
        Ok(())
    }

    /// Checks a parameter vector against the layout and the admissible ranges.
    ///
    /// # Errors
    ///
    /// [`MotorError::ParameterLength`], [`MotorError::InvalidParameter`].
    pub fn check_params(&self, p: &[f64]) -> Result<(), MotorError> {
        self.check_param_length(p)?;
        let mut m = self.params.clone();
        let l = self.layout;
        for k in 0..3 {
            m.stator_resistance_ohm[k] = p[l.stator_resistance(k)];
            m.magnetic_resistance[k] = p[l.magnetic_resistance(k)];
            m.stator_turns[k] = p[l.stator_turns(k)];
        }
        for k in 0..m.bars() {
            m.bar_resistance_ohm[k] = p[l.bar_resistance(k)];
        }
        m.friction_n_m_s = p[l.friction()];
        m.load_torque_nm = p[l.load_torque()];
        m.validate()
    }

    /// The supply voltages at `t`, checked.
    ///
    /// # Errors
    ///
    /// [`MotorError::NonFiniteSupply`].
    pub fn checked_voltages(&self, t: f64) -> Result<[f64; 3], MotorError> {
        let v = self.supply.voltages(t);
        for (k, &value) in v.iter().enumerate() {
            if !value.is_finite() {
                return Err(MotorError::NonFiniteSupply {
                    time: t,
                    phase: k + 1,
                    value,
                });
            }
        }
        Ok(v)
    }

    /// The state equations and everything derived on the way.
    pub(crate) fn evaluate<S: Scalar>(&self, t: S, x: &[S], p: &[S]) -> Evaluation<S> {
        self.evaluate_with(
            t,
            x,
            Params {
                p,
                layout: self.layout,
                lumped: false,
            },
        )
    }

    /// [`Self::evaluate`] with the parameters read through `params` (the full layout, or
    /// one rotor resistance for the whole cage without expanding it).
    pub(crate) fn evaluate_with<S: Scalar>(
        &self,
        t: S,
        x: &[S],
        params: Params<'_, S>,
    ) -> Evaluation<S> {
        let (a, b, c) = (self.a, self.b, self.c);
        let phi_s = [x[0], x[1]];
        let phi_r = [x[2], x[3]];
        let stator_mmf = [phi_s[0] * a + phi_r[0] * b, phi_s[1] * a + phi_r[1] * b];
        let rotor_mmf = [phi_s[0] * b + phi_r[0] * c, phi_s[1] * b + phi_r[1] * c];

        // Stator: the phases link the air-gap flux projected on their axes, φ̇_k = (Tᵀ u)_k
        // with u = φ̇_s, and their magnetic efforts add up to the air-gap MMF,
        // T (N_k i_k − R_m,k φ̇_k) = F_s. With i_k = (v_k − v_n − N_k φ̇_k)/R_s,k and
        // Σ i_k = 0 this is a symmetric 3 × 3 system in (u_α, u_β, v_n):
        // [T D Tᵀ, T E 1; (T E 1)ᵀ, Σ 1/R_s,k] = [T E v − F_s; Σ v_k/R_s,k],
        // D = diag(N_k²/R_s,k + R_m,k), E = diag(N_k/R_s,k).
        let v = self.supply.voltages_at(t);
        let q = [[C1, 0.0], [-C2, C3], [-C2, -C3]]; // rows of Tᵀ
        let (mut a11, mut a12, mut a22) = (S::zero(), S::zero(), S::zero());
        let (mut a13, mut a23, mut a33) = (S::zero(), S::zero(), S::zero());
        let (mut b1, mut b2, mut b3) = (-stator_mmf[0], -stator_mmf[1], S::zero());
        for k in 0..3 {
            let rs = params.stator_resistance(k);
            let n = params.stator_turns(k);
            let inv_rs = S::one() / rs;
            let d = n * n * inv_rs + params.magnetic_resistance(k);
            let e = n * inv_rs;
            a11 += d * (q[k][0] * q[k][0]);
            a12 += d * (q[k][0] * q[k][1]);
            a22 += d * (q[k][1] * q[k][1]);
            a13 += e * q[k][0];
            a23 += e * q[k][1];
            a33 += inv_rs;
            b1 += e * (v[k] * q[k][0]);
            b2 += e * (v[k] * q[k][1]);
            b3 += inv_rs * v[k];
        }
        // Cramer's rule on the symmetric matrix.
        let c11 = a22 * a33 - a23 * a23;
        let c12 = a13 * a23 - a12 * a33;
        let c13 = a12 * a23 - a13 * a22;
        let det = a11 * c11 + a12 * c12 + a13 * c13;
        let c22 = a11 * a33 - a13 * a13;
        let c23 = a12 * a13 - a11 * a23;
        let c33 = a11 * a22 - a12 * a12;
        let stator_rate = [
            (c11 * b1 + c12 * b2 + c13 * b3) / det,
            (c12 * b1 + c22 * b2 + c23 * b3) / det,
        ];
        let v_n = (c13 * b1 + c23 * b2 + c33 * b3) / det;
        let phase_flux_rates = inverse_clarke(stator_rate);
        let mut currents = [S::zero(); 3];
        for k in 0..3 {
            let n = params.stator_turns(k);
            currents[k] = (-v_n - n * phase_flux_rates[k] + v[k]) / params.stator_resistance(k);
        }

        // Rotor: M = (1/n_b)[(Σ g) I + [[C, S], [S, −C]]], K = (1/n_b)[(Σ g)[[0, 1], [−1, 0]]
        // + [[−S, C], [C, S]]], C + jS = Σ (g_k − g_0) e^{j2θ_k} (Σ e^{j2θ_k} = 0 for
        // n_b ≥ 3, so equal bars leave no θ at all).
        let n_p = f64::from(self.params.pole_pairs);
        let inertia = self.params.inertia_kg_m2;
        let speed = x[4] / inertia;
        let omega_e = speed * n_p;
        let theta_e = x[5] * n_p;
        let g0 = S::one() / params.bar_resistance(0);
        let n_b = self.bar_rotations.len();
        let equal_bars = params.equal_bars(n_b);
        let (sum_g, cc, ss) = if equal_bars {
            // All g_k − g₀ vanish (exactly, derivative parts included): no angle dependence.
            (g0 * n_b as f64, S::zero(), S::zero())
        } else {
            let (c2, s2) = ((theta_e * 2.0).cos(), (theta_e * 2.0).sin());
            let mut sum_g = S::zero();
            let (mut cc, mut ss) = (S::zero(), S::zero());
            for (k, &(rc, rs)) in self.bar_rotations.iter().enumerate() {
                let gk = S::one() / params.bar_resistance(k);
                sum_g += gk;
                let d = gk - g0;
                // e^{j2θ_k} = e^{j2θ_e} e^{j4πk/n_b}
                cc += d * (c2 * rc - s2 * rs);
                ss += d * (s2 * rc + c2 * rs);
            }
            (sum_g, cc, ss)
        };
        let inv_nb = 1.0 / self.bar_rotations.len() as f64;
        let m11 = (sum_g + cc) * inv_nb;
        let m22 = (sum_g - cc) * inv_nb;
        let m12 = ss * inv_nb;
        let k11 = -ss * inv_nb;
        let k12 = (sum_g + cc) * inv_nb;
        let k21 = (-sum_g + cc) * inv_nb;
        let k22 = ss * inv_nb;
        let nr = self.params.rotor_turns;
        let lambda_r = [phi_r[0] * nr, phi_r[1] * nr];
        let i_r = [rotor_mmf[0] / nr, rotor_mmf[1] / nr];
        let rhs0 = -(i_r[0] + omega_e * (k11 * lambda_r[0] + k12 * lambda_r[1]));
        let rhs1 = -(i_r[1] + omega_e * (k21 * lambda_r[0] + k22 * lambda_r[1]));
        let det = m11 * m22 - m12 * m12;
        let lambda_rate = [
            (m22 * rhs0 - m12 * rhs1) / det,
            (m11 * rhs1 - m12 * rhs0) / det,
        ];

        let torque = (lambda_r[1] * i_r[0] - lambda_r[0] * i_r[1]) * n_p;
        let load = params.load_torque() + self.load.at(t.re());
        let dp = torque - params.friction() * speed - load;
        Evaluation {
            dx: [
                stator_rate[0],
                stator_rate[1],
                lambda_rate[0] / nr,
                lambda_rate[1] / nr,
                dp,
                speed,
            ],
            currents,
            phase_flux_rates,
            rotor_flux_linkage: lambda_r,
            torque,
            speed,
        }
    }

    /// y = [i₁, i₂, i₃, ω, θ, T_e] from an evaluation.
    pub(crate) fn write_outputs<S: Scalar>(e: &Evaluation<S>, x: &[S], y: &mut [S]) {
        y[0] = e.currents[0];
        y[1] = e.currents[1];
        y[2] = e.currents[2];
        y[3] = e.speed;
        y[4] = x[5];
        y[5] = e.torque;
    }

    /// The currents of the rotor bars (A, in the normalisation of [`MotorParams`]) at a
    /// state, for the bar losses.
    pub(crate) fn bar_currents(&self, x: &[f64], p: &[f64], e: &Evaluation<f64>) -> Vec<f64> {
        let l = self.layout;
        let n_b = self.bar_rotations.len();
        let scale = (2.0 / n_b as f64).sqrt();
        let n_p = f64::from(self.params.pole_pairs);
        let theta_e = n_p * x[5];
        let omega_e = n_p * e.speed;
        let lambda_rate = [
            e.dx[2] * self.params.rotor_turns,
            e.dx[3] * self.params.rotor_turns,
        ];
        (0..n_b)
            .map(|k| {
                let angle = theta_e + std::f64::consts::TAU * k as f64 / n_b as f64;
                let (uc, us) = (angle.cos(), angle.sin());
                // i_k = −√(2/n_b)/R_k (u_kᵀ λ̇_r + ω_e (J u_k)ᵀ λ_r), J u_k = (−sin, cos).
                let flux_rate = uc * lambda_rate[0]
                    + us * lambda_rate[1]
                    + omega_e * (-us * e.rotor_flux_linkage[0] + uc * e.rotor_flux_linkage[1]);
                -scale * flux_rate / p[l.bar_resistance(k)]
            })
            .collect()
    }
}

impl System for InductionMotor {
    fn n_states(&self) -> usize {
        6
    }
    fn n_params(&self) -> usize {
        self.layout.len()
    }
    fn n_outputs(&self) -> usize {
        6
    }
    fn rhs<S: Scalar>(&self, t: S, x: &[S], p: &[S], dx: &mut [S]) {
        dx.copy_from_slice(&self.evaluate(t, x, p).dx);
    }
    fn output<S: Scalar>(&self, t: S, x: &[S], p: &[S], y: &mut [S]) {
        Self::write_outputs(&self.evaluate(t, x, p), x, y);
    }
    fn default_params(&self) -> Vec<f64> {
        self.params.to_vector()
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; 6]
    }
    fn state_names(&self) -> Vec<String> {
        [
            "phi_s_alpha",
            "phi_s_beta",
            "phi_r_alpha",
            "phi_r_beta",
            "p",
            "theta",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }
    fn param_names(&self) -> Vec<String> {
        let mut n: Vec<String> = Vec::with_capacity(self.layout.len());
        for q in ["R_s", "R_m", "N_s"] {
            for k in 1..=3 {
                n.push(format!("{q}{k}"));
            }
        }
        for k in 1..=self.params.bars() {
            n.push(format!("R_r{k}"));
        }
        n.push("R_br".into());
        n.push("T_L".into());
        n
    }
    fn output_names(&self) -> Vec<String> {
        ["i1", "i2", "i3", "omega", "theta", "torque"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }
}
