//! Bearing kinematics: the characteristic fault frequencies of a rolling-element bearing
//! with a stationary outer race, and the catalog of the bearings this project uses.
//!
//! With Z rolling elements of diameter d on pitch diameter D, contact angle φ and shaft
//! frequency f_r (Hz):
//!
//! | frequency | formula |
//! |---|---|
//! | inner-race fault, BPFI | Z/2 · f_r · (1 + d/D cos φ) |
//! | outer-race fault, BPFO | Z/2 · f_r · (1 − d/D cos φ) |
//! | fundamental train (cage), FTF | f_r/2 · (1 − d/D cos φ) |
//! | ball spin, BSF | D/(2d) · f_r · (1 − (d/D)² cos² φ) |
//! | ball fault, BF = 2 BSF | D/d · f_r · (1 − (d/D)² cos² φ) |
//!
//! The ball fault frequency is twice the spin frequency because a defect on a ball strikes
//! the inner and the outer race once each per spin revolution; this is the dissertation's
//! convention (its eq. 10) and the one behind CWRU's published "BSF" multiplier 4.7135.

use crate::error::FeatureError;

const MM: f64 = 1e-3;
const INCH: f64 = 25.4e-3;

/// The geometry that fixes the fault frequencies (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BearingKinematics {
    balls: usize,
    ball_diameter_m: f64,
    pitch_diameter_m: f64,
    contact_angle_rad: f64,
}

impl BearingKinematics {
    /// A bearing with `balls` elements of diameter `ball_diameter_m` on pitch diameter
    /// `pitch_diameter_m` and contact angle `contact_angle_rad`.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidGeometry`] unless there are at least 3 balls, the diameters
    /// are positive and finite, the ball is smaller than the pitch diameter, the balls fit
    /// around the pitch circle, and |φ| < π/2.
    pub fn new(
        balls: usize,
        ball_diameter_m: f64,
        pitch_diameter_m: f64,
        contact_angle_rad: f64,
    ) -> Result<Self, FeatureError> {
        let bad = |reason: String| Err(FeatureError::InvalidGeometry { reason });
        if balls < 3 {
            return bad(format!("{balls} balls (at least 3 are needed)"));
        }
        if !(ball_diameter_m > 0.0 && ball_diameter_m.is_finite()) {
            return bad(format!(
                "ball diameter {} (must be positive)",
                mm(ball_diameter_m)
            ));
        }
        if !(pitch_diameter_m > ball_diameter_m && pitch_diameter_m.is_finite()) {
            return bad(format!(
                "pitch diameter {} is not larger than the ball diameter {}",
                mm(pitch_diameter_m),
                mm(ball_diameter_m)
            ));
        }
        // Z balls of diameter d fit on a circle of diameter D when d ≤ D sin(π/Z).
        let max_ball = pitch_diameter_m * (std::f64::consts::PI / balls as f64).sin();
        if ball_diameter_m > max_ball {
            return bad(format!(
                "{balls} balls of {} do not fit on a {} pitch circle (at most {})",
                mm(ball_diameter_m),
                mm(pitch_diameter_m),
                mm(max_ball)
            ));
        }
        if contact_angle_rad.is_nan() || contact_angle_rad.abs() >= std::f64::consts::FRAC_PI_2 {
            return bad(format!(
                "contact angle {}° (|angle| < 90° is needed)",
                short(contact_angle_rad.to_degrees())
            ));
        }
        Ok(Self {
            balls,
            ball_diameter_m,
            pitch_diameter_m,
            contact_angle_rad,
        })
    }

    /// Like [`BearingKinematics::new`] with diameters in millimetres and the angle in degrees.
    ///
    /// # Errors
    ///
    /// As [`BearingKinematics::new`].
    pub fn from_mm(
        balls: usize,
        ball_diameter_mm: f64,
        pitch_diameter_mm: f64,
        contact_angle_deg: f64,
    ) -> Result<Self, FeatureError> {
        Self::new(
            balls,
            ball_diameter_mm * MM,
            pitch_diameter_mm * MM,
            contact_angle_deg.to_radians(),
        )
    }

    /// The dissertation's test bearing, MB ER-16K (Table 1): 9 balls of 7.94 mm on a
    /// 39.32 mm pitch diameter, zero contact angle.
    pub fn mb_er16k() -> Self {
        Self::catalog(9, 7.94 * MM, 39.32 * MM)
    }

    /// SKF 6205-2RS JEM, the CWRU drive-end bearing: 9 balls of 0.3126 in on 1.537 in.
    pub fn skf_6205() -> Self {
        Self::catalog(9, 0.3126 * INCH, 1.537 * INCH)
    }

    /// SKF 6203-2RS JEM, the CWRU fan-end bearing: 8 balls of 0.2656 in on 1.122 in.
    pub fn skf_6203() -> Self {
        Self::catalog(8, 0.2656 * INCH, 1.122 * INCH)
    }

    fn catalog(balls: usize, d: f64, pitch: f64) -> Self {
        Self {
            balls,
            ball_diameter_m: d,
            pitch_diameter_m: pitch,
            contact_angle_rad: 0.0,
        }
    }

    /// The catalog's names, in the spelling [`BearingKinematics::by_name`] documents.
    pub const CATALOG: [&'static str; 3] = ["mb-er16k", "skf-6205", "skf-6203"];

    /// A catalog bearing by name: `mb-er16k`, `skf-6205`, `skf-6203` (case and `_`/`-`
    /// insensitive).
    pub fn by_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().replace('_', "-").as_str() {
            "mb-er16k" | "mb-er-16k" | "er16k" => Some(Self::mb_er16k()),
            "skf-6205" | "6205" => Some(Self::skf_6205()),
            "skf-6203" | "6203" => Some(Self::skf_6203()),
            _ => None,
        }
    }

    /// Number of rolling elements.
    pub fn balls(&self) -> usize {
        self.balls
    }

    /// Ball diameter (m).
    pub fn ball_diameter_m(&self) -> f64 {
        self.ball_diameter_m
    }

    /// Pitch diameter (m).
    pub fn pitch_diameter_m(&self) -> f64 {
        self.pitch_diameter_m
    }

    /// Contact angle (rad).
    pub fn contact_angle_rad(&self) -> f64 {
        self.contact_angle_rad
    }

    /// The fault frequencies at shaft frequency `shaft_hz`.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] unless `shaft_hz` is positive and finite.
    pub fn fault_frequencies(&self, shaft_hz: f64) -> Result<FaultFrequencies, FeatureError> {
        if !(shaft_hz > 0.0 && shaft_hz.is_finite()) {
            return Err(FeatureError::InvalidSetting {
                name: "shaft frequency (Hz)",
                value: shaft_hz,
                range: "(0, ∞)",
            });
        }
        let ratio = self.ball_diameter_m / self.pitch_diameter_m * self.contact_angle_rad.cos();
        let z = self.balls as f64;
        let bsf =
            self.pitch_diameter_m / (2.0 * self.ball_diameter_m) * shaft_hz * (1.0 - ratio * ratio);
        Ok(FaultFrequencies {
            shaft_hz,
            bpfi_hz: z / 2.0 * shaft_hz * (1.0 + ratio),
            bpfo_hz: z / 2.0 * shaft_hz * (1.0 - ratio),
            ftf_hz: shaft_hz / 2.0 * (1.0 - ratio),
            bsf_hz: bsf,
            ball_fault_hz: 2.0 * bsf,
        })
    }
}

/// Characteristic frequencies of a bearing at one shaft speed (Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultFrequencies {
    /// Shaft frequency f_r.
    pub shaft_hz: f64,
    /// Ball-pass frequency of the inner race.
    pub bpfi_hz: f64,
    /// Ball-pass frequency of the outer race.
    pub bpfo_hz: f64,
    /// Fundamental train (cage) frequency.
    pub ftf_hz: f64,
    /// Ball spin frequency.
    pub bsf_hz: f64,
    /// Ball fault frequency, 2 × BSF.
    pub ball_fault_hz: f64,
}

impl FaultFrequencies {
    /// The `k`-th harmonic of BPFI with the `m`-th shaft sideband, k·BPFI + m·f_r
    /// (inner-race faults are amplitude-modulated by the shaft rotation through the load
    /// zone).
    pub fn bpfi_sideband(&self, k: u32, m: i32) -> f64 {
        k as f64 * self.bpfi_hz + m as f64 * self.shaft_hz
    }

    /// The `k`-th harmonic of the ball fault frequency with the `m`-th cage sideband
    /// (ball faults are modulated by the cage rotation through the load zone).
    pub fn ball_sideband(&self, k: u32, m: i32) -> f64 {
        k as f64 * self.ball_fault_hz + m as f64 * self.ftf_hz
    }

    /// The `k`-th harmonic of BPFO (outer-race faults are stationary: no sidebands).
    pub fn bpfo_harmonic(&self, k: u32) -> f64 {
        k as f64 * self.bpfo_hz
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
