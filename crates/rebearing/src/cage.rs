//! The cage: a rigid ring turning about the bearing's axis, one pocket per ball, that keeps
//! the balls apart.
//!
//! The dissertation's model has no cage (§ 2.2: "dynamics of the cage were neglected"). Its
//! balls then keep their spacing only while they roll in the load zone: in the unloaded
//! zone nothing drives them, they fall behind or run ahead, and over about a second of
//! simulated time (the MB ER-16K at 35 Hz: about 1.4 s; the SKF 6203 at 30 Hz: under 1 s)
//! two neighbours meet. Without a cage or ball–ball contacts they then pass through each
//! other, and the bearing's load distribution, and so its vibration, stop being physical.
//! [`crate::simulate()`] refuses to go on from that moment ([`crate::BearingError::BallsMeet`])
//! unless the model has a cage.
//!
//! Each pocket is a slot whose walls are parallel to the plane through the bearing's axis
//! and the pocket's centre, `clearance_m` from the ball on either side when the ball is
//! centred. With the pocket's direction u = (cos(θ_c + 2πk/Z), sin(θ_c + 2πk/Z)) and the
//! normal u⊥ = (−u_y, u_x), ball k's centre r is s = u⊥·r from the pocket's mid-plane;
//! beyond the clearance the wall pushes it back with a linear spring and damper,
//! F = k p + c ṗ ≥ 0 for p = |s| − clearance > 0, along ∓u⊥, and the ball pushes the cage
//! with the torque sign(s)·F·(u·r) about the axis. The spring's energy ½ k p² and the
//! damper's loss (F − k p) ṗ enter [`crate::StoredEnergy`] and [`crate::PowerFlows`].
//! Friction between the balls and the pockets, and the cage's own radial motion and
//! guidance, are left out: the cage's job here is the balls' spacing.

use crate::error::BearingError;
use crate::geometry::BearingGeometry;

/// Young's modulus of the cage's steel (Pa).
const STEEL_YOUNG_PA: f64 = 2.08e11;

/// The cage's parameters (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cage {
    /// Moment of inertia about the bearing's axis (kg·m²).
    pub inertia_kg_m2: f64,
    /// Tangential play of a centred ball to either wall of its pocket (m).
    pub clearance_m: f64,
    /// Stiffness of a pocket wall against its ball (N/m).
    pub stiffness_n_m: f64,
    /// Damping of a pocket wall (N·s/m).
    pub damping_n_s_m: f64,
}

impl Cage {
    /// A pressed-steel cage for `geometry`, its parameters from the geometry alone (none is
    /// given by the dissertation): a steel band on the pitch circle 0.6 d wide and 0.1 d
    /// thick (its mass, all at the pitch radius, gives the inertia); pockets with 2 % of
    /// the ball diameter of play to either side; each bar between two pockets a beam of
    /// that cross-section and of the length between the pockets, π D/Z − d, clamped at
    /// both ends and loaded at its middle, k = 192 E I / L³; damping with the Hertz
    /// contacts' time constant `contact_damping_s` (c = ζ_c k).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] when the balls leave no room for the cage's bars
    /// (π D/Z ≤ d: a full-complement bearing has no cage).
    pub fn pressed_steel(
        geometry: &BearingGeometry,
        contact_damping_s: f64,
    ) -> Result<Self, BearingError> {
        let d = geometry.ball_diameter_m();
        let pitch = geometry.pitch_diameter_m();
        let z = geometry.balls() as f64;
        let bar = std::f64::consts::PI * pitch / z - d;
        if bar <= 0.0 {
            return Err(BearingError::InvalidGeometry {
                reason: format!(
                    "{} balls of {:.3} mm on a {:.3} mm pitch circle touch each other: \
                     no room for a cage",
                    geometry.balls(),
                    d * 1e3,
                    pitch * 1e3
                ),
            });
        }
        let (width, thickness) = (0.6 * d, 0.1 * d);
        let mass =
            geometry.material().density_kg_m3 * std::f64::consts::PI * pitch * width * thickness;
        let second_moment = width * thickness.powi(3) / 12.0;
        let stiffness = 192.0 * STEEL_YOUNG_PA * second_moment / bar.powi(3);
        Ok(Self {
            inertia_kg_m2: mass * (0.5 * pitch).powi(2),
            clearance_m: 0.02 * d,
            stiffness_n_m: stiffness,
            damping_n_s_m: contact_damping_s * stiffness,
        })
    }

    /// Checks that every parameter is finite and positive (the damping and the clearance
    /// may be zero).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), BearingError> {
        let check = |name: &'static str, value: f64, zero_ok: bool| {
            if value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0)) {
                Ok(())
            } else {
                Err(BearingError::InvalidOperatingPoint {
                    name,
                    value,
                    range: if zero_ok { "[0, ∞)" } else { "(0, ∞)" },
                })
            }
        };
        check("cage inertia (kg·m²)", self.inertia_kg_m2, false)?;
        check("cage pocket clearance (m)", self.clearance_m, true)?;
        check("cage pocket stiffness (N/m)", self.stiffness_n_m, false)?;
        check("cage pocket damping (N·s/m)", self.damping_n_s_m, true)
    }
}

/// One pocket's contact with its ball: the wall's penetration p (m, > 0 in contact), its
/// rate ṗ, the force F ≥ 0 and the side (+1: the ball runs ahead of its pocket).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PocketContact<S> {
    pub penetration: S,
    pub rate: S,
    pub force: S,
    pub side: f64,
    /// u⊥ = (−u_y, u_x): the pocket's normal, along which the wall pushes.
    pub normal: (S, S),
    /// u·r: the ball's distance from the axis along the pocket (the torque's lever).
    pub lever: S,
}

/// Ball `pos`/`vel` (x, y, ẋ, ẏ) in the pocket of direction `u` of a cage turning at
/// `cage_speed` (rad/s): `None` while the ball is clear of both walls.
#[inline]
pub(crate) fn pocket_contact<S: bondgraph_core::Scalar>(
    cage: &Cage,
    u: (S, S),
    cage_speed: S,
    pos: (S, S),
    vel: (S, S),
) -> Option<PocketContact<S>> {
    let normal = (-u.1, u.0);
    let s = normal.0 * pos.0 + normal.1 * pos.1;
    let side = if s.re() >= 0.0 { 1.0 } else { -1.0 };
    let penetration = s * side - cage.clearance_m;
    if penetration.re() <= 0.0 {
        return None;
    }
    let lever = u.0 * pos.0 + u.1 * pos.1;
    // d(u⊥)/dt = −ω u, so ṡ = u⊥·v − ω (u·r).
    let rate = (normal.0 * vel.0 + normal.1 * vel.1 - cage_speed * lever) * side;
    let force = (penetration * cage.stiffness_n_m + rate * cage.damping_n_s_m).max(S::zero());
    Some(PocketContact {
        penetration,
        rate,
        force,
        side,
        normal,
        lever,
    })
}
