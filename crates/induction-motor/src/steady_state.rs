//! The steady state of the symmetric machine on a balanced supply, from the phasor
//! (equivalent-circuit) solution of the same equations: with every α–β quantity rotating
//! as e^{jω_s t}, the stator and rotor equations become a 2 × 2 complex linear system in
//! the flux phasors φ̂_s, φ̂_r at a given rotor speed, the torque is
//! T_e = n_p b Im(φ̂_s* φ̂_r), and the speed follows from T_e(ω) = R_br ω + T_L on the
//! motoring branch (the crossing nearest synchronous speed).

use bondgraph_core::System;
use num_complex::Complex64;

use crate::error::MotorError;
use crate::model::InductionMotor;
use crate::supply::Supply;

/// A steady operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Mechanical speed (rad/s).
    pub speed_rad_s: f64,
    /// Slip (ω_s − n_p ω)/ω_s.
    pub slip: f64,
    /// Electromagnetic torque (N·m).
    pub torque_nm: f64,
    /// Peak phase current (A).
    pub phase_current_peak_a: f64,
    /// Flux phasors φ̂_s, φ̂_r (α + jβ at t = 0, Wb per turn).
    pub stator_flux: Complex64,
    /// Rotor flux phasor.
    pub rotor_flux: Complex64,
}

impl SteadyState {
    /// The state vector of this operating point at t = 0 (θ = 0).
    pub fn state(&self, inertia_kg_m2: f64) -> [f64; 6] {
        [
            self.stator_flux.re,
            self.stator_flux.im,
            self.rotor_flux.re,
            self.rotor_flux.im,
            inertia_kg_m2 * self.speed_rad_s,
            0.0,
        ]
    }
}

impl InductionMotor {
    /// The phasor solution at mechanical speed `speed_rad_s` with parameters `p`.
    ///
    /// # Errors
    ///
    /// [`MotorError::ParameterLength`] or [`MotorError::InvalidParameter`] for a wrong `p`
    /// or a non-finite speed, [`MotorError::NotSymmetric`] for unequal phases or bars or a
    /// supply other than [`Supply::Balanced`].
    pub fn phasor_solution(&self, speed_rad_s: f64, p: &[f64]) -> Result<SteadyState, MotorError> {
        self.check_params(p)?;
        if !speed_rad_s.is_finite() {
            return Err(MotorError::InvalidParameter {
                name: "speed (rad/s)",
                value: speed_rad_s,
                range: "finite",
            });
        }
        self.phasor(speed_rad_s, p)
    }

    /// [`InductionMotor::phasor_solution`] for a checked `p`.
    fn phasor(&self, speed_rad_s: f64, p: &[f64]) -> Result<SteadyState, MotorError> {
        let (peak, f) = match self.supply() {
            Supply::Balanced {
                peak_v,
                frequency_hz,
            } => (*peak_v, *frequency_hz),
            _ => {
                return Err(MotorError::NotSymmetric {
                    what: "the phasor solution (balanced supply)",
                })
            }
        };
        let l = self.layout();
        let symmetric = (1..3).all(|k| {
            p[l.stator_resistance(k)] == p[0]
                && p[l.magnetic_resistance(k)] == p[3]
                && p[l.stator_turns(k)] == p[6]
        }) && (1..self.params().bars())
            .all(|k| p[l.bar_resistance(k)] == p[l.bar_resistance(0)]);
        if !symmetric {
            return Err(MotorError::NotSymmetric {
                what: "the phasor solution",
            });
        }
        let (a, b, c) = self.reluctances();
        let (rs, rm, n) = (p[0], p[3], p[6]);
        let rr = p[l.bar_resistance(0)];
        let nr = self.params().rotor_turns;
        let n_p = f64::from(self.params().pole_pairs);
        let ws = std::f64::consts::TAU * f;
        let we = n_p * speed_rad_s;
        let g = 1.0 / (n + rs * rm / n);
        let r = rs / n;
        let kr = rr / (nr * nr);
        let j = Complex64::i();
        // v_αβ = √(3/2) V (sin ω_s t, −cos ω_s t) = Re, Im of −j √(3/2) V e^{jω_s t}.
        let v = -j * (1.5f64).sqrt() * peak;
        // [jω_s + g r a, g r b; kr b, jω_s + kr c − jω_e] [φ_s; φ_r] = [g v; 0]
        let m11 = j * ws + g * r * a;
        let m12 = Complex64::new(g * r * b, 0.0);
        let m21 = Complex64::new(kr * b, 0.0);
        let m22 = j * (ws - we) + kr * c;
        let det = m11 * m22 - m12 * m21;
        let phi_s = g * v * m22 / det;
        let phi_r = -(g * v) * m21 / det;
        let torque = n_p * b * (phi_s.conj() * phi_r).im;
        let i_s = (a * phi_s + b * phi_r + rm * j * ws * phi_s) / n;
        Ok(SteadyState {
            speed_rad_s,
            slip: (ws - we) / ws,
            torque_nm: torque,
            phase_current_peak_a: i_s.norm() * (2.0f64 / 3.0).sqrt(),
            stator_flux: phi_s,
            rotor_flux: phi_r,
        })
    }

    /// The steady state carrying the parameters' load T_L plus `extra_load_nm` (N·m).
    ///
    /// # Errors
    ///
    /// As [`InductionMotor::phasor_solution`]; [`MotorError::NoSteadyState`] when the load
    /// exceeds the pull-out torque.
    pub fn steady_state(&self, p: &[f64], extra_load_nm: f64) -> Result<SteadyState, MotorError> {
        self.check_params(p)?;
        if !extra_load_nm.is_finite() {
            return Err(MotorError::InvalidParameter {
                name: "extra load (N·m)",
                value: extra_load_nm,
                range: "finite",
            });
        }
        let l = self.layout();
        let load = p[l.load_torque()] + extra_load_nm;
        let friction = p[l.friction()];
        let n_p = f64::from(self.params().pole_pairs);
        let sync = std::f64::consts::TAU * self.supply().frequency_hz() / n_p;
        let excess = |w: f64| -> Result<f64, MotorError> {
            Ok(self.phasor(w, p)?.torque_nm - friction * w - load)
        };
        // From synchronous speed down: the first sign change brackets the stable point.
        let steps = 2000;
        let mut hi = sync;
        let mut f_hi = excess(hi)?;
        let mut best = f_hi;
        let mut bracket = None;
        for s in 1..=steps {
            let w = sync * (1.0 - s as f64 / steps as f64);
            let f = excess(w)?;
            best = best.max(f);
            if f_hi < 0.0 && f >= 0.0 {
                bracket = Some((w, hi));
                break;
            }
            hi = w;
            f_hi = f;
        }
        let Some((mut lo, mut hi)) = bracket else {
            return Err(MotorError::NoSteadyState {
                load_nm: load,
                pull_out_nm: best + load,
            });
        };
        // Bisection to the last bit: excess(lo) ≥ 0 > excess(hi).
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if excess(mid)? >= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.phasor(0.5 * (lo + hi), p)
    }

    /// The steady no-load magnitudes of the six states at the default parameters (the
    /// stator and rotor flux linkages per turn for the α and β states, the momentum J·ω,
    /// and π for the angle): the column scales that make an observability matrix's
    /// singular values comparable (figs. 53–56).
    ///
    /// # Errors
    ///
    /// As [`InductionMotor::steady_state`].
    pub fn state_magnitudes(&self) -> Result<[f64; 6], MotorError> {
        let ss = self.steady_state(&self.default_params(), 0.0)?;
        Ok([
            ss.stator_flux.norm(),
            ss.stator_flux.norm(),
            ss.rotor_flux.norm(),
            ss.rotor_flux.norm(),
            self.params().inertia_kg_m2 * ss.speed_rad_s,
            std::f64::consts::PI,
        ])
    }
}
