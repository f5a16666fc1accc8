//! Hertzian point contact of a ball on a raceway, from the exact elliptic-integral solution.
//!
//! With principal curvatures ρ (positive for convex surfaces, negative for concave ones;
//! Harris's convention), the curvature sum and difference are
//!
//! $$ \Sigma\rho = \rho_{I1} + \rho_{I2} + \rho_{II1} + \rho_{II2}, \qquad
//!    F(\rho) = \frac{(\rho_{I1} - \rho_{I2}) + (\rho_{II1} - \rho_{II2})}{\Sigma\rho}. $$
//!
//! For the ball ρ_I1 = ρ_I2 = 2/d; the raceway has ±2/d_race in the rolling direction (+ for
//! the convex inner ring, − for the concave outer ring) and −1/r_groove across. The
//! ellipticity κ = a/b of the contact ellipse solves
//!
//! $$ F(\rho) = \frac{(\kappa^2 + 1)\,\mathcal E(e) - 2\,\mathcal K(e)}{(\kappa^2 - 1)\,\mathcal E(e)},
//!    \qquad e^2 = 1 - 1/\kappa^2, $$
//!
//! with the complete elliptic integrals 𝒦 and ℰ, here by the arithmetic–geometric mean
//! (exact to rounding) and the root by bisection on ln κ, not read from a chart. Then
//! δ* = (2𝒦/π)(π/(2κ²ℰ))^{1/3}, and with E' = E/(1 − ν²) the normal load and deflection obey
//! Q = K δ^{3/2}, K = 2√2 E' / (3 δ*^{3/2} √Σρ) (Harris's K_p = 2.15·10⁵ (Σρ)^{-1/2} δ*^{-3/2}
//! N/mm^1.5 for E = 207.8 GPa, ν = 0.3). The semi-axes are a = a*(3Q/(E'Σρ))^{1/3},
//! b = b*(3Q/(E'Σρ))^{1/3} with a* = (2κ²ℰ/π)^{1/3}, b* = (2ℰ/(πκ))^{1/3}.

use crate::error::BearingError;
use crate::geometry::{mm, short, BearingGeometry, Material};

/// Complete elliptic integrals of the first and second kind, 𝒦(e) and ℰ(e), of modulus
/// `e` ∈ [0, 1), by the arithmetic–geometric mean.
///
/// # Panics
///
/// Never; for `e` ≥ 1 or NaN the result is infinite or NaN.
pub fn complete_elliptic_integrals(e: f64) -> (f64, f64) {
    // AGM: a₀ = 1, b₀ = √(1 − e²), c₀ = e; 𝒦 = π/(2 a_∞), ℰ = 𝒦 (1 − Σ 2^{n−1} c_n²).
    // c_{n+1} = c_n² / (4 a_{n+1}) avoids the cancellation of (a_n − b_n)/2.
    let (mut a, mut b) = (1.0_f64, (1.0 - e * e).sqrt());
    let mut c = e;
    let mut sum = 0.5 * c * c;
    let mut weight = 0.5;
    for _ in 0..60 {
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = c * c / (4.0 * an);
        a = an;
        b = bn;
        weight *= 2.0;
        sum += weight * c * c;
        if weight * c * c <= 1e-18 * sum.max(f64::MIN_POSITIVE) && (a - b).abs() <= 1e-16 * a {
            break;
        }
    }
    let k = std::f64::consts::FRAC_PI_2 / a;
    (k, k * (1.0 - sum))
}

/// F(ρ) of an ellipticity κ.
fn curvature_difference_of(kappa: f64) -> f64 {
    let e = (1.0 - 1.0 / (kappa * kappa)).sqrt();
    let (k, ee) = complete_elliptic_integrals(e);
    ((kappa * kappa + 1.0) * ee - 2.0 * k) / ((kappa * kappa - 1.0) * ee)
}

/// The ellipticity κ = a/b ≥ 1 for a curvature difference `f` ∈ [0, 1).
///
/// # Errors
///
/// [`BearingError::InvalidOperatingPoint`] outside [0, 1 − 1e-12).
pub fn ellipticity(f: f64) -> Result<f64, BearingError> {
    if !(0.0..1.0 - 1e-12).contains(&f) {
        return Err(BearingError::InvalidOperatingPoint {
            name: "curvature difference F(ρ)",
            value: f,
            range: "[0, 1)",
        });
    }
    if f == 0.0 {
        return Ok(1.0);
    }
    // F increases monotonically from 0 (κ = 1) to 1 (κ → ∞): bisection on ln κ.
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while curvature_difference_of(hi.exp()) < f {
        hi *= 2.0;
        if hi > 50.0 {
            return Err(BearingError::NoConvergence {
                what: "ellipticity bracket",
                residual: f,
            });
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if curvature_difference_of(mid.exp()) < f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi)).exp())
}

/// Which raceway a ball touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Raceway {
    /// The inner ring (convex in the rolling direction).
    Inner,
    /// The outer ring (concave in the rolling direction).
    Outer,
}

/// A ball–raceway Hertz contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Curvature sum Σρ (1/m).
    pub curvature_sum: f64,
    /// Curvature difference F(ρ).
    pub curvature_difference: f64,
    /// Ellipticity κ = a/b.
    pub ellipticity: f64,
    /// Dimensionless deflection δ*.
    pub delta_star: f64,
    /// Dimensionless semi-axes a*, b*.
    pub semi_axes_star: (f64, f64),
    /// Contact modulus E' (Pa).
    pub contact_modulus_pa: f64,
    /// Load-deflection constant K (N/m^1.5): Q = K δ^{3/2}.
    pub stiffness: f64,
}

impl HertzContact {
    /// The contact of a ball of diameter `ball_m` on a raceway of diameter `raceway_m` with
    /// groove radius `groove_m`, both bodies of `material`.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for non-positive sizes or a non-positive curvature
    /// sum (a groove tighter than the ball).
    pub fn new(
        ball_m: f64,
        raceway_m: f64,
        groove_m: f64,
        raceway: Raceway,
        material: Material,
    ) -> Result<Self, BearingError> {
        for (name, v) in [
            ("ball diameter", ball_m),
            ("raceway diameter", raceway_m),
            ("groove radius", groove_m),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(BearingError::InvalidGeometry {
                    reason: format!("{name} {} (must be positive)", mm(v)),
                });
            }
        }
        if groove_m <= ball_m / 2.0 {
            return Err(BearingError::InvalidGeometry {
                reason: format!(
                    "groove radius {} is not larger than the ball radius {}",
                    mm(groove_m),
                    mm(ball_m / 2.0)
                ),
            });
        }
        let rho_race = match raceway {
            Raceway::Inner => 2.0 / raceway_m,
            Raceway::Outer => -2.0 / raceway_m,
        };
        let sum = 4.0 / ball_m + rho_race - 1.0 / groove_m;
        if sum.is_nan() || sum <= 0.0 {
            return Err(BearingError::InvalidGeometry {
                reason: format!(
                    "curvature sum {} 1/mm: groove radius {} too tight for a {} ball",
                    short(sum * 1e-3),
                    mm(groove_m),
                    mm(ball_m)
                ),
            });
        }
        let f = (rho_race + 1.0 / groove_m) / sum;
        let kappa = ellipticity(f)?;
        let e = (1.0 - 1.0 / (kappa * kappa)).sqrt();
        let (k, ee) = complete_elliptic_integrals(e);
        let pi = std::f64::consts::PI;
        let delta_star = (2.0 * k / pi) * (pi / (2.0 * kappa * kappa * ee)).cbrt();
        let a_star = (2.0 * kappa * kappa * ee / pi).cbrt();
        let b_star = (2.0 * ee / (pi * kappa)).cbrt();
        let ep = material.contact_modulus_pa();
        let stiffness = 2.0 * 2.0_f64.sqrt() * ep / (3.0 * delta_star.powf(1.5) * sum.sqrt());
        Ok(Self {
            curvature_sum: sum,
            curvature_difference: f,
            ellipticity: kappa,
            delta_star,
            semi_axes_star: (a_star, b_star),
            contact_modulus_pa: ep,
            stiffness,
        })
    }

    /// The inner and outer contacts of a bearing.
    ///
    /// # Errors
    ///
    /// As [`HertzContact::new`].
    pub fn of_bearing(g: &BearingGeometry) -> Result<(Self, Self), BearingError> {
        Ok((
            Self::new(
                g.ball_diameter_m(),
                g.inner_raceway_diameter_m(),
                g.inner_groove_radius_m(),
                Raceway::Inner,
                g.material(),
            )?,
            Self::new(
                g.ball_diameter_m(),
                g.outer_raceway_diameter_m(),
                g.outer_groove_radius_m(),
                Raceway::Outer,
                g.material(),
            )?,
        ))
    }

    /// Normal load (N) at deflection `delta_m` (m): K δ^{3/2} in contact, 0 when separated.
    pub fn load(&self, delta_m: f64) -> f64 {
        if delta_m > 0.0 {
            self.stiffness * delta_m.powf(1.5)
        } else {
            0.0
        }
    }

    /// Deflection (m) under load `load_n` (N).
    pub fn deflection(&self, load_n: f64) -> f64 {
        (load_n.max(0.0) / self.stiffness).powf(2.0 / 3.0)
    }

    /// Semi-axes (a, b) of the contact ellipse (m) under `load_n` (N).
    pub fn semi_axes(&self, load_n: f64) -> (f64, f64) {
        let s = (3.0 * load_n.max(0.0) / (self.contact_modulus_pa * self.curvature_sum)).cbrt();
        (self.semi_axes_star.0 * s, self.semi_axes_star.1 * s)
    }

    /// Equivalent linear stiffness dQ/dδ = 1.5 K δ^{1/2} (N/m) at load `load_n`.
    pub fn linear_stiffness(&self, load_n: f64) -> f64 {
        1.5 * self.stiffness * self.deflection(load_n).sqrt()
    }
}

/// The combined constant of an inner and an outer contact in series (one ball between two
/// rings): δ = δ_i + δ_o gives Q = K_n δ^{3/2} with
/// K_n = [K_i^{-2/3} + K_o^{-2/3}]^{-3/2}.
pub fn series_stiffness(k_inner: f64, k_outer: f64) -> f64 {
    (k_inner.powf(-2.0 / 3.0) + k_outer.powf(-2.0 / 3.0)).powf(-1.5)
}
