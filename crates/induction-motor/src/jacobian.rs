//! Hand-derived Jacobians ∂f/∂x and ∂h/∂x of the symmetric machine (equal phases, equal
//! bars), to validate the complex-step Jacobians as the dissertation does.
//!
//! With g = 1/(N + R_s R_m/N) and r = R_s/N the stator equations reduce on the α–β axes to
//! φ̇_s = g (v_s − r F_s); the rotor to φ̇_r = −(R_r/N_r²) F_r + ω_e J φ_r; the torque to
//! T_e = n_p b (φ_rβ φ_sα − φ_rα φ_sβ); the stator currents to
//! i_s = (F_s + R_m φ̇_s)/N and i₁₂₃ = Tᵀ i_s.

use nalgebra::DMatrix;

use crate::error::MotorError;
use crate::model::{inverse_clarke, InductionMotor};

/// ∂f/∂x and ∂h/∂x (6 × 6 each).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticJacobians {
    /// ∂f/∂x.
    pub state: DMatrix<f64>,
    /// ∂h/∂x for h = [i₁, i₂, i₃, ω, θ, T_e].
    pub output: DMatrix<f64>,
}

impl InductionMotor {
    /// The analytic Jacobians at state `x` with parameters `p`.
    ///
    /// # Errors
    ///
    /// [`MotorError::NotSymmetric`] unless the phases and the bars of `p` are equal;
    /// [`MotorError::ParameterLength`] for a wrong `p`.
    pub fn analytic_jacobians(
        &self,
        x: &[f64],
        p: &[f64],
    ) -> Result<AnalyticJacobians, MotorError> {
        self.check_param_length(p)?;
        let l = self.layout();
        let same = |f: &dyn Fn(usize) -> usize, n: usize| (1..n).all(|k| p[f(k)] == p[f(0)]);
        if !(same(&|k| l.stator_resistance(k), 3)
            && same(&|k| l.magnetic_resistance(k), 3)
            && same(&|k| l.stator_turns(k), 3)
            && same(&|k| l.bar_resistance(k), self.params().bars()))
        {
            return Err(MotorError::NotSymmetric {
                what: "the analytic Jacobian",
            });
        }
        let (a, b, c) = self.reluctances();
        let (rs, rm, n) = (p[0], p[3], p[6]);
        let rr = p[l.bar_resistance(0)];
        let nr = self.params().rotor_turns;
        let n_p = f64::from(self.params().pole_pairs);
        let inertia = self.params().inertia_kg_m2;
        let g = 1.0 / (n + rs * rm / n);
        let r = rs / n;
        let omega_e = n_p * x[4] / inertia;
        let kr = rr / (nr * nr);

        let mut df = DMatrix::zeros(6, 6);
        for k in 0..2 {
            // φ̇_s = g (v_s − r (a φ_s + b φ_r))
            df[(k, k)] = -g * r * a;
            df[(k, k + 2)] = -g * r * b;
            // φ̇_r = −kr (b φ_s + c φ_r) + ω_e J φ_r
            df[(k + 2, k)] = -kr * b;
            df[(k + 2, k + 2)] = -kr * c;
        }
        // ω_e J φ_r = ω_e (−φ_rβ, φ_rα)
        df[(2, 3)] = -omega_e;
        df[(3, 2)] = omega_e;
        df[(2, 4)] = -n_p / inertia * x[3];
        df[(3, 4)] = n_p / inertia * x[2];
        // ṗ = n_p b (φ_rβ φ_sα − φ_rα φ_sβ) − R_br p/J − T_L
        let torque_row = [
            n_p * b * x[3],
            -n_p * b * x[2],
            -n_p * b * x[1],
            n_p * b * x[0],
        ];
        for (j, v) in torque_row.iter().enumerate() {
            df[(4, j)] = *v;
        }
        df[(4, 4)] = -p[l.friction()] / inertia;
        df[(5, 4)] = 1.0 / inertia;

        let mut dh = DMatrix::zeros(6, 6);
        // i_s = (F_s + R_m φ̇_s)/N: ∂/∂φ_s = (a − R_m g r a)/N, ∂/∂φ_r = (b − R_m g r b)/N.
        let ds = (a - rm * g * r * a) / n;
        let dr = (b - rm * g * r * b) / n;
        for axis in 0..2 {
            let mut unit = [0.0; 2];
            unit[axis] = 1.0;
            let col = inverse_clarke(unit);
            for k in 0..3 {
                dh[(k, axis)] = col[k] * ds;
                dh[(k, axis + 2)] = col[k] * dr;
            }
        }
        dh[(3, 4)] = 1.0 / inertia;
        dh[(4, 5)] = 1.0;
        for (j, v) in torque_row.iter().enumerate() {
            dh[(5, j)] = *v;
        }
        Ok(AnalyticJacobians {
            state: df,
            output: dh,
        })
    }
}
