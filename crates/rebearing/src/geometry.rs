//! Bearing geometry, materials and the catalog (SI units inside; constructors from mm).

use crate::error::BearingError;

const MM: f64 = 1e-3;
const INCH: f64 = 25.4e-3;

/// An isotropic elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
}

impl Material {
    /// Bearing steel as in the dissertation's Table 1: E = 210 GPa (the table's "210 MPa" is
    /// a typo), ν = 0.25, ρ = 7750 kg/m³.
    pub const TABLE_1_STEEL: Material = Material {
        youngs_modulus_pa: 210e9,
        poisson_ratio: 0.25,
        density_kg_m3: 7750.0,
    };

    /// A material, validated.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidMaterial`] unless E > 0, −1 < ν < 0.5 and ρ > 0 (all finite).
    pub fn new(
        youngs_modulus_pa: f64,
        poisson_ratio: f64,
        density_kg_m3: f64,
    ) -> Result<Self, BearingError> {
        let bad = |name, value, range| Err(BearingError::InvalidMaterial { name, value, range });
        if !(youngs_modulus_pa > 0.0 && youngs_modulus_pa.is_finite()) {
            return bad("Young's modulus (Pa)", youngs_modulus_pa, "(0, ∞)");
        }
        if !(poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return bad("Poisson's ratio", poisson_ratio, "(-1, 0.5)");
        }
        if !(density_kg_m3 > 0.0 && density_kg_m3.is_finite()) {
            return bad("density (kg/m³)", density_kg_m3, "(0, ∞)");
        }
        Ok(Self {
            youngs_modulus_pa,
            poisson_ratio,
            density_kg_m3,
        })
    }

    /// The contact modulus of two bodies of this material, E' = E/(1 − ν²) (Pa), such that
    /// 2/E' = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂.
    pub fn contact_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (1.0 - self.poisson_ratio * self.poisson_ratio)
    }
}

/// A deep-groove ball bearing (radial, single row, zero nominal contact angle unless given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingGeometry {
    balls: usize,
    ball_diameter_m: f64,
    pitch_diameter_m: f64,
    inner_raceway_diameter_m: f64,
    outer_raceway_diameter_m: f64,
    inner_groove_radius_m: f64,
    outer_groove_radius_m: f64,
    contact_angle_rad: f64,
    material: Material,
}

impl BearingGeometry {
    /// A bearing from its dimensions in millimetres: `balls` of diameter `ball_mm`, pitch
    /// diameter, inner and outer raceway (groove-bottom) diameters, groove radii. The
    /// diametral clearance is what the raceways leave: d_o − d_i − 2 d (negative: preload).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for fewer than 3 balls, non-positive sizes, balls that
    /// do not fit around the pitch circle, raceways not on either side of the pitch circle,
    /// or groove radii not larger than the ball radius (a ball in a tighter groove would be
    /// an edge contact, outside Hertz theory).
    pub fn from_mm(
        balls: usize,
        ball_mm: f64,
        pitch_mm: f64,
        inner_raceway_mm: f64,
        outer_raceway_mm: f64,
        inner_groove_radius_mm: f64,
        outer_groove_radius_mm: f64,
        material: Material,
    ) -> Result<Self, BearingError> {
        let g = Self {
            balls,
            ball_diameter_m: ball_mm * MM,
            pitch_diameter_m: pitch_mm * MM,
            inner_raceway_diameter_m: inner_raceway_mm * MM,
            outer_raceway_diameter_m: outer_raceway_mm * MM,
            inner_groove_radius_m: inner_groove_radius_mm * MM,
            outer_groove_radius_m: outer_groove_radius_mm * MM,
            contact_angle_rad: 0.0,
            material,
        };
        g.validate()?;
        Ok(g)
    }

    fn validate(&self) -> Result<(), BearingError> {
        let bad = |reason: String| Err(BearingError::InvalidGeometry { reason });
        let d = self.ball_diameter_m;
        let sizes = [
            ("ball diameter", d),
            ("pitch diameter", self.pitch_diameter_m),
            ("inner raceway diameter", self.inner_raceway_diameter_m),
            ("outer raceway diameter", self.outer_raceway_diameter_m),
            ("inner groove radius", self.inner_groove_radius_m),
            ("outer groove radius", self.outer_groove_radius_m),
        ];
        for (name, v) in sizes {
            if !(v > 0.0 && v.is_finite()) {
                return bad(format!("{name} {} (must be positive)", mm(v)));
            }
        }
        if self.balls < 3 {
            return bad(format!("{} balls (at least 3)", self.balls));
        }
        if d > self.pitch_diameter_m * (std::f64::consts::PI / self.balls as f64).sin() {
            return bad(format!(
                "{} balls of {} do not fit on a {} pitch circle",
                self.balls,
                mm(d),
                mm(self.pitch_diameter_m)
            ));
        }
        if !(self.inner_raceway_diameter_m < self.pitch_diameter_m
            && self.outer_raceway_diameter_m > self.pitch_diameter_m)
        {
            return bad("the raceways must lie inside and outside the pitch circle".into());
        }
        for (name, r) in [
            ("inner", self.inner_groove_radius_m),
            ("outer", self.outer_groove_radius_m),
        ] {
            if r <= d / 2.0 {
                return bad(format!(
                    "{name} groove radius {} is not larger than the ball radius {}",
                    mm(r),
                    mm(d / 2.0)
                ));
            }
        }
        // A clearance or preload larger than the ball itself is not a bearing.
        if self.diametral_clearance_m().abs() >= d / 2.0 {
            return bad(format!(
                "diametral clearance {} (|clearance| < the ball radius {} is needed)",
                mm(self.diametral_clearance_m()),
                mm(d / 2.0)
            ));
        }
        Ok(())
    }

    /// Sets the diametral clearance (m; negative = preload) by moving the outer raceway.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] when the result is not a valid bearing.
    pub fn with_clearance_m(mut self, clearance_m: f64) -> Result<Self, BearingError> {
        self.outer_raceway_diameter_m =
            self.inner_raceway_diameter_m + 2.0 * self.ball_diameter_m + clearance_m;
        self.validate()?;
        Ok(self)
    }

    /// The dissertation's test bearing MB ER-16K (Table 1): 9 balls of 7.94 mm, pitch
    /// 39.32 mm, raceways 31.38 / 47.26 mm (zero clearance), groove radii 4.1 mm, Table 1
    /// steel.
    pub fn mb_er16k() -> Self {
        Self::from_mm(
            9,
            7.94,
            39.32,
            31.38,
            47.26,
            4.1,
            4.1,
            Material::TABLE_1_STEEL,
        )
        .expect("catalog geometry is valid")
    }

    /// SKF 6205 (CWRU drive end): 9 balls of 0.3126 in on a 1.537 in pitch diameter;
    /// raceways at pitch ∓ ball (zero clearance), groove radii 0.52 d (a typical deep-groove
    /// conformity; the catalog does not publish them).
    pub fn skf_6205() -> Self {
        Self::catalog_inch(9, 0.3126, 1.537)
    }

    /// SKF 6203 (CWRU fan end): 8 balls of 0.2656 in on 1.122 in; assumptions as for 6205.
    pub fn skf_6203() -> Self {
        Self::catalog_inch(8, 0.2656, 1.122)
    }

    fn catalog_inch(balls: usize, ball_in: f64, pitch_in: f64) -> Self {
        let d = ball_in * INCH / MM;
        let p = pitch_in * INCH / MM;
        Self::from_mm(
            balls,
            d,
            p,
            p - d,
            p + d,
            0.52 * d,
            0.52 * d,
            Material::TABLE_1_STEEL,
        )
        .expect("catalog geometry is valid")
    }

    /// The same bearing with one ball: the one-ball bearing of the dissertation's fig. 11,
    /// for model studies (the dynamic model and its bond graph take any number of balls;
    /// load distributions and catalogue kinematics need at least 3).
    pub fn single_ball(&self) -> Self {
        Self { balls: 1, ..*self }
    }

    /// The same bearing with `balls` balls, for model studies (one or two included, as in
    /// [`Self::single_ball`]).
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for no ball or more than fit on the pitch circle.
    pub fn with_balls(&self, balls: usize) -> Result<Self, BearingError> {
        let fits = balls == 1
            || (balls >= 2
                && self.ball_diameter_m
                    <= self.pitch_diameter_m * (std::f64::consts::PI / balls as f64).sin());
        if !fits {
            return Err(BearingError::InvalidGeometry {
                reason: format!(
                    "{balls} balls of {} do not fit on a {} pitch circle",
                    mm(self.ball_diameter_m),
                    mm(self.pitch_diameter_m)
                ),
            });
        }
        Ok(Self { balls, ..*self })
    }

    /// Number of balls Z.
    pub fn balls(&self) -> usize {
        self.balls
    }
    /// Ball diameter d (m).
    pub fn ball_diameter_m(&self) -> f64 {
        self.ball_diameter_m
    }
    /// Pitch diameter D (m).
    pub fn pitch_diameter_m(&self) -> f64 {
        self.pitch_diameter_m
    }
    /// Inner raceway (groove-bottom) diameter (m).
    pub fn inner_raceway_diameter_m(&self) -> f64 {
        self.inner_raceway_diameter_m
    }
    /// Outer raceway (groove-bottom) diameter (m).
    pub fn outer_raceway_diameter_m(&self) -> f64 {
        self.outer_raceway_diameter_m
    }
    /// Inner groove radius (m).
    pub fn inner_groove_radius_m(&self) -> f64 {
        self.inner_groove_radius_m
    }
    /// Outer groove radius (m).
    pub fn outer_groove_radius_m(&self) -> f64 {
        self.outer_groove_radius_m
    }
    /// Nominal contact angle (rad).
    pub fn contact_angle_rad(&self) -> f64 {
        self.contact_angle_rad
    }
    /// The material of balls and rings.
    pub fn material(&self) -> Material {
        self.material
    }
    /// Diametral clearance d_o − d_i − 2d (m; negative = preload).
    pub fn diametral_clearance_m(&self) -> f64 {
        self.outer_raceway_diameter_m - self.inner_raceway_diameter_m - 2.0 * self.ball_diameter_m
    }
    /// Mass of one ball (kg).
    pub fn ball_mass_kg(&self) -> f64 {
        self.material.density_kg_m3 * std::f64::consts::PI / 6.0 * self.ball_diameter_m.powi(3)
    }
}

/// A length in metres as millimetres, without the float noise of the conversion
/// (0.00794 m → "7.94 mm"): error messages speak the units the user typed.
pub(crate) fn mm(m: f64) -> String {
    format!("{} mm", short(m * 1e3))
}

/// `x` rounded to nine significant digits, for messages.
pub(crate) fn short(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(8 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}
