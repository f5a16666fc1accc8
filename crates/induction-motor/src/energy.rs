//! Energy bookkeeping: the stored energy of a state and the power flows that change it,
//!
//! $$ P_\text{in} = P_{\text{Cu},s} + P_\text{mag} + P_{\text{Cu},r} + P_\text{friction}
//!    + P_\text{load} + \frac{d}{dt}\Bigl(W_\text{mag} + \frac{p^2}{2J}\Bigr), $$
//!
//! with P_in = Σ v_k i_k, the stator copper losses Σ R_s,k i_k², the magnetic losses
//! Σ R_m,k φ̇_k², the bar losses Σ R_r,k i_bar,k², friction R_br ω², the load power T_L ω,
//! and the air-gap energy W_mag = ½ Σ_axes (a φ_s² + 2b φ_s φ_r + c φ_r²).

use crate::error::MotorError;
use crate::model::InductionMotor;
use bondgraph_core::System;

/// Power flows at a state (W).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorPowers {
    /// Electrical input Σ v_k i_k.
    pub input_w: f64,
    /// Stator copper losses.
    pub stator_copper_w: f64,
    /// Magnetic (iron) losses.
    pub magnetic_w: f64,
    /// Rotor bar losses.
    pub rotor_copper_w: f64,
    /// Bearing friction.
    pub friction_w: f64,
    /// Power into the load.
    pub load_w: f64,
}

impl MotorPowers {
    /// d/dt of the stored energy: input minus every loss and the load.
    pub fn storage_rate_w(&self) -> f64 {
        self.input_w
            - self.stator_copper_w
            - self.magnetic_w
            - self.rotor_copper_w
            - self.friction_w
            - self.load_w
    }
}

impl InductionMotor {
    fn check_state(&self, x: &[f64]) -> Result<(), MotorError> {
        if x.len() != self.n_states() {
            return Err(MotorError::StateLength {
                expected: self.n_states(),
                found: x.len(),
            });
        }
        Ok(())
    }

    /// Magnetic plus kinetic energy of state `x` (J).
    ///
    /// # Errors
    ///
    /// [`MotorError::StateLength`] for a wrong `x`.
    pub fn stored_energy(&self, x: &[f64]) -> Result<f64, MotorError> {
        self.check_state(x)?;
        let (a, b, c) = self.reluctances();
        let magnetic: f64 = (0..2)
            .map(|k| 0.5 * (a * x[k] * x[k] + 2.0 * b * x[k] * x[k + 2] + c * x[k + 2] * x[k + 2]))
            .sum();
        Ok(magnetic + 0.5 * x[4] * x[4] / self.params().inertia_kg_m2)
    }

    /// The power flows at time `t`, state `x`, parameters `p`.
    ///
    /// # Errors
    ///
    /// [`MotorError::StateLength`] or [`MotorError::ParameterLength`] for a wrong `x` or
    /// `p`.
    pub fn powers(&self, t: f64, x: &[f64], p: &[f64]) -> Result<MotorPowers, MotorError> {
        self.check_state(x)?;
        self.check_param_length(p)?;
        let l = self.layout();
        let e = self.evaluate(t, x, p);
        let v = self.supply().voltages(t);
        let bars = self.bar_currents(x, p, &e);
        let mut out = MotorPowers::default();
        for k in 0..3 {
            let i = e.currents[k];
            out.input_w += v[k] * i;
            out.stator_copper_w += p[l.stator_resistance(k)] * i * i;
            out.magnetic_w += p[l.magnetic_resistance(k)] * e.phase_flux_rates[k].powi(2);
        }
        out.rotor_copper_w = bars
            .iter()
            .enumerate()
            .map(|(k, i)| p[l.bar_resistance(k)] * i * i)
            .sum();
        out.friction_w = p[l.friction()] * e.speed * e.speed;
        out.load_w = (p[l.load_torque()] + self.load().at(t)) * e.speed;
        Ok(out)
    }
}
