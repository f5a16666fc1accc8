//! Localized faults (dents, pits, spalls) and the depth a ball actually sinks into them.
//!
//! A dent of width w (along the raceway or ball surface) and depth h, centred at the
//! surface coordinate x = 0. A ball of radius R whose contact point is at x cannot follow
//! the dent's bottom where the dent is narrow: it rests on the dent edges. Its drop is the
//! smallest of the bottom profile and the two edge constraints,
//!
//! $$ z(x) = \min\Bigl(h_{\text{shape}}(x),\; R - \sqrt{R^2 - (x + w/2)^2},\;
//!                 R - \sqrt{R^2 - (w/2 - x)^2}\Bigr), \quad |x| < w/2, $$
//!
//! and 0 outside. Entering, the ball rolls over the leading edge and sinks gradually (the
//! entry event); leaving, it meets the trailing edge, which stops its fall abruptly (the
//! exit impact). A dent narrower than 2√(2Rh − h²) never lets the ball touch its bottom.

use bondgraph_core::Scalar;

use crate::error::BearingError;
use crate::geometry::{mm, short};

/// The bottom profile of a dent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultShape {
    /// Flat bottom, vertical walls.
    Rectangular,
    /// Depth growing linearly from 0 at the entry edge to h at a fraction `ramp` of the
    /// width, flat after (a spall with a sloped entry).
    Ramped {
        /// Fraction of the width over which the depth grows (0, 1].
        ramp: f64,
    },
}

/// Where a fault is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultLocation {
    /// On the inner raceway (turns with the inner ring).
    InnerRace,
    /// On the outer raceway (fixed).
    OuterRace,
    /// On ball number `k` (spins with the ball, meets both raceways).
    Ball(usize),
}

impl FaultLocation {
    /// The diameter (m) of the surface this location is on in `g`: the raceway's or the
    /// ball's.
    pub fn surface_diameter_m(self, g: &crate::geometry::BearingGeometry) -> f64 {
        match self {
            Self::InnerRace => g.inner_raceway_diameter_m(),
            Self::OuterRace => g.outer_raceway_diameter_m(),
            Self::Ball(_) => g.ball_diameter_m(),
        }
    }
}

/// A localized fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// Where.
    pub location: FaultLocation,
    /// Width along the surface (m).
    pub width_m: f64,
    /// Depth (m).
    pub depth_m: f64,
    /// Bottom profile.
    pub shape: FaultShape,
    /// Angular position of the centre in the body's frame (rad).
    pub angle_rad: f64,
}

impl Fault {
    /// A fault, checked against the geometry of the surface it sits on: `surface_diameter_m`
    /// (raceway or ball diameter) and `ball_diameter_m`.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for non-positive sizes, a fault wider than half the
    /// surface's circumference, deeper than the ball's radius, or a ramp outside (0, 1].
    pub fn new(
        location: FaultLocation,
        width_m: f64,
        depth_m: f64,
        shape: FaultShape,
        angle_rad: f64,
        surface_diameter_m: f64,
        ball_diameter_m: f64,
    ) -> Result<Self, BearingError> {
        let bad = |reason: String| Err(BearingError::InvalidGeometry { reason });
        if !(width_m > 0.0
            && width_m.is_finite()
            && depth_m > 0.0
            && depth_m.is_finite()
            && angle_rad.is_finite())
        {
            return bad(format!(
                "fault {} wide, {} deep at {}° (width and depth must be positive)",
                mm(width_m),
                mm(depth_m),
                short(angle_rad.to_degrees())
            ));
        }
        let half_circumference = 0.5 * std::f64::consts::PI * surface_diameter_m;
        if width_m >= half_circumference {
            return bad(format!(
                "fault width {} exceeds half the surface circumference {}",
                mm(width_m),
                mm(half_circumference)
            ));
        }
        if depth_m >= 0.5 * ball_diameter_m {
            return bad(format!(
                "fault depth {} is not less than the ball radius {}",
                mm(depth_m),
                mm(0.5 * ball_diameter_m)
            ));
        }
        if let FaultShape::Ramped { ramp } = shape {
            if !(ramp > 0.0 && ramp <= 1.0) {
                return bad(format!("ramp fraction {ramp}"));
            }
        }
        Ok(Self {
            location,
            width_m,
            depth_m,
            shape,
            angle_rad,
        })
    }

    /// The depth of the bottom profile at surface coordinate `x` (m) from the centre.
    pub fn bottom_depth(&self, x: f64) -> f64 {
        self.bottom_depth_generic(x)
    }

    fn bottom_depth_generic<S: Scalar>(&self, x: S) -> S {
        let half = 0.5 * self.width_m;
        if x.re().abs() >= half {
            return S::zero();
        }
        match self.shape {
            FaultShape::Rectangular => S::from_f64(self.depth_m),
            FaultShape::Ramped { ramp } => {
                ((x + half) * (self.depth_m / (ramp * self.width_m))).min(S::from_f64(self.depth_m))
            }
        }
    }

    /// The drop of a ball of radius `ball_radius_m` whose contact is at `x` (m) from the
    /// centre: the bottom profile, limited by the two edges (see the module docs).
    pub fn effective_depth(&self, x: f64, ball_radius_m: f64) -> f64 {
        self.effective_depth_generic(x, ball_radius_m)
    }

    /// [`Fault::effective_depth`] generic over the scalar, for the dynamic model (branches
    /// by the real part, so complex-step derivatives are those of the active branch).
    pub fn effective_depth_generic<S: Scalar>(&self, x: S, ball_radius_m: f64) -> S {
        let half = 0.5 * self.width_m;
        if x.re().abs() >= half {
            return S::zero();
        }
        let r = ball_radius_m;
        let edge = |d: S| {
            if d.re() >= r {
                S::from_f64(f64::INFINITY)
            } else {
                S::from_f64(r) - (S::from_f64(r * r) - d * d).sqrt()
            }
        };
        self.bottom_depth_generic(x)
            .min(edge(x + half))
            .min(edge(-x + half))
    }

    /// The largest drop a ball of radius `ball_radius_m` can reach in this fault.
    pub fn max_drop(&self, ball_radius_m: f64) -> f64 {
        let half = 0.5 * self.width_m;
        let edge = if half >= ball_radius_m {
            f64::INFINITY
        } else {
            ball_radius_m - (ball_radius_m * ball_radius_m - half * half).sqrt()
        };
        self.depth_m.min(edge)
    }
}
