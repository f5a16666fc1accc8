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
//! unless the model has a cage; [`Cage::ideal`] is the one `machdiag simulate` gives it.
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

/// Natural frequency of a ball on its pocket's wall in [`Cage::ideal`] (Hz): far below the
/// Hertz contacts' (≈ 25 kHz), above the fault lines' region.
pub const IDEAL_POCKET_HZ: f64 = 2000.0;

/// Damping ratio of a ball on its pocket's wall in [`Cage::ideal`]: no ringing.
pub const IDEAL_POCKET_DAMPING_RATIO: f64 = 0.7;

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
    /// The ideal cage of `geometry`: each ball held at its place 2πk/Z behind the cage's
    /// reference, as kinematic bearing models assume, and nothing else. Pockets without
    /// play, each wall a spring and damper on which the ball has a natural frequency of
    /// [`IDEAL_POCKET_HZ`] at [`IDEAL_POCKET_DAMPING_RATIO`] of critical damping; the
    /// inertia of a pressed-steel band 0.6 d wide and 0.1 d thick on the pitch circle (its
    /// mass at the pitch radius). It does not model cage impacts: a real cage has play,
    /// and what its pockets' impacts add to the vibration depends on the play, the
    /// lubrication and the cage's guidance, none of which the model has (a `Cage` with
    /// `clearance_m` > 0 lets the balls strike their pockets; docs/BEARING_MODEL.md).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] when the balls leave no room for a cage between
    /// them (neighbours touching, d = D sin(π/Z): a full-complement bearing).
    pub fn ideal(geometry: &BearingGeometry) -> Result<Self, BearingError> {
        Self::check_room(geometry)?;
        let d = geometry.ball_diameter_m();
        let pitch = geometry.pitch_diameter_m();
        let band_mass = geometry.material().density_kg_m3
            * std::f64::consts::PI
            * pitch
            * (0.6 * d)
            * (0.1 * d);
        let ball = geometry.ball_mass_kg();
        let omega = std::f64::consts::TAU * IDEAL_POCKET_HZ;
        let stiffness = ball * omega * omega;
        Ok(Self {
            inertia_kg_m2: band_mass * (0.5 * pitch).powi(2),
            clearance_m: 0.0,
            stiffness_n_m: stiffness,
            damping_n_s_m: 2.0 * IDEAL_POCKET_DAMPING_RATIO * ball * omega,
        })
    }

    /// `Ok` when `geometry`'s neighbouring balls leave room for a cage between them.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for neighbours touching (d = D sin(π/Z)).
    pub(crate) fn check_room(geometry: &BearingGeometry) -> Result<(), BearingError> {
        let d = geometry.ball_diameter_m();
        let pitch = geometry.pitch_diameter_m();
        if geometry.balls() > 1
            && pitch * (std::f64::consts::PI / geometry.balls() as f64).sin() <= d
        {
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
        Ok(())
    }

    /// Checks that every parameter is finite and positive (the damping and the clearance
    /// may be zero).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidOperatingPoint`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), BearingError> {
        let check = BearingError::check_positive;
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
