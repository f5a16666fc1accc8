//! Energy bookkeeping of the bearing model: the stored energy of a state and the power
//! flows that change it.
//!
//! With E = kinetic + elastic (Hertz ⅖Kδ^{5/2} per contact, ½kx² of the housing) + potential
//! (gravity and the constant radial load), the model's equations give exactly
//!
//! $$ \dot E = P_\text{drive} + P_\text{fault} - P_\text{contact damping} - P_\text{slip}
//!            - P_\text{housing damping} - P_\text{cage damping}, $$
//!
//! where P_drive = −ωᵢ Rᵢ Σ T is the power the prescribed-speed drive feeds through the
//! inner-race tractions T, P_slip = Σ T·(u_ball − u_race) ≥ 0 the traction loss, the contact
//! damping loss Σ (Q − Kδ^{3/2})·δ̇ also covers the contacts whose damping would pull (the
//! force is clamped at zero), and P_fault = −Σ Kδ^{3/2}·ż is the work of the fault drop z:
//! the model applies the contact force along the line of centres even inside a dent, so
//! the dent's edges act as a (small) non-conservative source. It is zero for a healthy
//! bearing. With a cage ([`crate::cage`]) E also holds its kinetic energy ½J_cω_c² and the
//! pocket springs' ½kp², and P_cage damping = Σ (F − kp)·ṗ is the pocket dampers' loss.

use bondgraph_core::System;
use num_complex::Complex64;

use crate::dynamics::{BearingModel, G};
use crate::error::BearingError;
use crate::traction::TractionLaw;

/// Stored energy of a state (J).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StoredEnergy {
    /// Kinetic energy of the ring translations, the balls' translation and spin and the
    /// cage's rotation (the inner ring's constant rotational energy is left out: its speed
    /// is prescribed).
    pub kinetic_j: f64,
    /// Hertz contacts, housing springs and cage pockets.
    pub elastic_j: f64,
    /// Gravity and the radial load (a constant force on the inner ring).
    pub potential_j: f64,
}

impl StoredEnergy {
    /// The sum.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.elastic_j + self.potential_j
    }
}

/// Power flows of a state (W), each positive in its natural direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowerFlows {
    /// Fed by the drive that holds the inner ring's speed.
    pub drive_w: f64,
    /// Work of the fault drop on the contact forces (zero without faults).
    pub fault_geometry_w: f64,
    /// Lost in the contact dampers.
    pub contact_damping_w: f64,
    /// Lost to traction slip.
    pub slip_w: f64,
    /// Lost in the housing dampers.
    pub housing_damping_w: f64,
    /// Lost in the cage pockets' dampers (zero without a cage).
    pub cage_damping_w: f64,
}

impl PowerFlows {
    /// dE/dt: sources minus losses.
    pub fn net_w(&self) -> f64 {
        self.drive_w + self.fault_geometry_w
            - self.contact_damping_w
            - self.slip_w
            - self.housing_damping_w
            - self.cage_damping_w
    }
}

impl<T: TractionLaw> BearingModel<T> {
    /// The stored energy of state `x` with parameters `p` = [load (N), speed (Hz)].
    ///
    /// # Errors
    ///
    /// [`BearingError::StateLength`] for a state or parameter vector of the wrong length.
    pub fn stored_energy(&self, x: &[f64], p: &[f64]) -> Result<StoredEnergy, BearingError> {
        self.check_lengths(x, p, None)?;
        let g = if self.config().gravity { G } else { 0.0 };
        let (mb, jb) = self.ball_mass_and_inertia();
        let cfg = self.config();
        let (mi, mo) = (cfg.inner_mass_kg, cfg.outer_mass_kg);
        let o = self.outer_index();
        let mut e = StoredEnergy {
            kinetic_j: 0.5 * mi * (x[2] * x[2] + x[3] * x[3])
                + 0.5 * mo * (x[o + 2] * x[o + 2] + x[o + 3] * x[o + 3]),
            elastic_j: 0.5 * cfg.housing_stiffness_n_m.1 * x[o] * x[o]
                + 0.5 * cfg.housing_stiffness_n_m.0 * x[o + 1] * x[o + 1],
            potential_j: p[0] * x[1] + g * (mi * x[1] + mo * x[o + 1]),
        };
        let rings = self.rings(x, p);
        let (inner, outer) = self.contacts();
        for k in 0..self.balls() {
            let b = Self::ball_index(k);
            e.kinetic_j += 0.5 * mb * (x[b + 3] * x[b + 3] + x[b + 4] * x[b + 4])
                + 0.5 * jb * x[b + 5] * x[b + 5];
            e.potential_j += g * mb * x[b + 1];
            let c = self.ball_geometry(k, &rings, [x[b], x[b + 1], x[b + 2]]);
            for (delta, k_hertz) in [
                (c.delta_inner, inner.stiffness),
                (c.delta_outer, outer.stiffness),
            ] {
                if delta > 0.0 {
                    e.elastic_j += 0.4 * k_hertz * delta.powf(2.5);
                }
            }
        }
        if let Some(cage) = &cfg.cage {
            self.for_each_pocket_contact(x, |_, contact| {
                e.elastic_j += 0.5 * cage.stiffness_n_m * contact.penetration * contact.penetration;
            });
        }
        if let (Some(cage), Some(c)) = (&cfg.cage, self.cage_index()) {
            e.kinetic_j += 0.5 * cage.inertia_kg_m2 * x[c + 1] * x[c + 1];
        }
        Ok(e)
    }

    /// The power flows at state `x` with parameters `p`.
    ///
    /// # Errors
    ///
    /// [`BearingError::StateLength`] for a state or parameter vector of the wrong length.
    pub fn power_flows(&self, x: &[f64], p: &[f64]) -> Result<PowerFlows, BearingError> {
        self.check_lengths(x, p, None)?;
        let cfg = self.config();
        let o = self.outer_index();
        let ri = self.geometry().inner_raceway_diameter_m() / 2.0;
        let wi = self.shaft_rad_s_of(p);
        let (cv, ch) = cfg.housing_damping_n_s_m;
        let mut flows = PowerFlows {
            housing_damping_w: ch * x[o + 2] * x[o + 2] + cv * x[o + 3] * x[o + 3],
            ..PowerFlows::default()
        };
        // dδ/dt of every contact including the fault drop, by complex step of the contact
        // geometry along the motion (positions moved by i·h·ẋ).
        let mut dx = vec![0.0; self.n_states()];
        self.rhs(0.0, x, p, &mut dx);
        let h = 1e-30;
        let xc: Vec<Complex64> = x
            .iter()
            .zip(&dx)
            .map(|(&v, &d)| Complex64::new(v, h * d))
            .collect();
        let pc: Vec<Complex64> = p.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        let rings = self.rings(x, p);
        let rings_c = self.rings(&xc, &pc);
        let (inner, outer) = self.contacts();
        for k in 0..self.balls() {
            let b = Self::ball_index(k);
            let pos = [x[b], x[b + 1], x[b + 2]];
            let c = self.ball_contacts(k, &rings, pos, [x[b + 3], x[b + 4], x[b + 5]]);
            let geometry_c = self.ball_geometry(k, &rings_c, [xc[b], xc[b + 1], xc[b + 2]]);
            for (delta, delta_rate, rate, q, k_hertz) in [
                (
                    c.delta_inner,
                    geometry_c.delta_inner.im / h,
                    c.rate_inner,
                    c.q_inner,
                    inner.stiffness,
                ),
                (
                    c.delta_outer,
                    geometry_c.delta_outer.im / h,
                    c.rate_outer,
                    c.q_outer,
                    outer.stiffness,
                ),
            ] {
                if delta > 0.0 {
                    let elastic = k_hertz * delta.powf(1.5);
                    flows.contact_damping_w += (q - elastic) * rate;
                    // δ̇ = rate − ż, so −K δ^{3/2} ż = K δ^{3/2} (δ̇ − rate).
                    flows.fault_geometry_w += elastic * (delta_rate - rate);
                }
            }
            flows.slip_w += c.traction_inner * c.slip_inner + c.traction_outer * c.slip_outer;
            flows.drive_w -= wi * ri * c.traction_inner;
        }
        if let Some(cage) = &cfg.cage {
            self.for_each_pocket_contact(x, |_, contact| {
                let elastic = cage.stiffness_n_m * contact.penetration;
                flows.cage_damping_w += (contact.force - elastic) * contact.rate;
            });
        }
        Ok(flows)
    }

    fn shaft_rad_s_of(&self, p: &[f64]) -> f64 {
        p[1] * std::f64::consts::TAU
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BearingGeometry, BearingModelConfig};

    #[test]
    fn stored_energy_of_the_unloaded_bearing_at_rest_is_zero() {
        let g = BearingGeometry::mb_er16k();
        let mut c = BearingModelConfig::table_1(&g);
        c.radial_load_n = 0.0;
        c.gravity = false;
        c.shaft_hz = 1e-9;
        let m = BearingModel::new(g, c).unwrap();
        let mut x = m.rolling_start().unwrap();
        for k in 0..m.balls() {
            let b = BearingModel::<crate::BoundaryLubrication>::ball_index(k);
            x[b + 3..b + 6].fill(0.0);
        }
        let e = m.stored_energy(&x, &[0.0, 0.0]).unwrap();
        // (rounding leaves deflections of ~1e-19 m on the pitch circle)
        assert!(e.total_j().abs() < 1e-25, "{e:?}");
        assert!(m.power_flows(&x, &[0.0, 0.0]).unwrap().net_w().abs() < 1e-20);
    }
}
