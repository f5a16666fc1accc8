//! Distributed surface roughness of a raceway or a ball (dissertation §4.5, "rough
//! surface" faults): a band-limited random height profile around the surface, entering the
//! contact deflections as a dent does (a crest deepens the contact, a valley relieves it).
//!
//! # The profile
//!
//! A stationary Gaussian random profile h(s) along the surface's circumference L = 2πR,
//! with RMS height σ and the Gaussian autocorrelation σ² exp(−s²/ℓ²) (ℓ the correlation
//! length), synthesised as a periodic sum of cosines (the spectral method of Rice 1944;
//! Persson et al., J. Phys.: Condens. Matter 17 (2005) R1 for surfaces):
//!
//! $$ h(s) = \sum_{n=1}^{N} A_n \cos(k_n s + \varphi_n), \qquad k_n = n/R, \qquad
//!    A_n^2 \propto e^{-k_n^2 \ell^2/4}, \qquad \tfrac12 \sum A_n^2 = \sigma^2, $$
//!
//! the amplitudes from the autocorrelation's Fourier transform, the phases φₙ uniform from a
//! seeded generator (the same seed, the same surface), N where the spectrum has fallen to
//! 10⁻⁸ of its peak (kℓ/2 ≈ 4.3). On a closed surface the profile has no mean (no n = 0
//! term), so its autocorrelation is σ² (G e^{−s²/ℓ²} − 1)/(G − 1) with G = 2√π R/ℓ, within
//! 1/G of the Gaussian (0.2 % for ℓ = 0.2 mm on a 47 mm raceway). It is tabulated at 16 points per correlation length
//! and read by cubic (Catmull–Rom) interpolation, so the model's right-hand side stays
//! smooth (continuous slope) and costs one table look-up per contact.
//!
//! The contact is a point in the model, so the roughness acts unfiltered: the real contact
//! patch (a half-width of 0.1–0.3 mm at these loads) averages out wavelengths shorter than
//! itself. Choose ℓ at least the patch's half-width.

use bondgraph_core::Scalar;

use crate::error::BearingError;
use crate::fault::FaultLocation;

/// A rough surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roughness {
    /// Which surface: a raceway or ball k.
    pub location: FaultLocation,
    /// RMS height σ (m).
    pub rms_m: f64,
    /// Correlation length ℓ (m) of the Gaussian autocorrelation σ² exp(−s²/ℓ²).
    pub correlation_length_m: f64,
    /// Seed of the random phases.
    pub seed: u64,
}

/// The most table points a profile may need (16 per correlation length around the surface).
pub const MAX_PROFILE_POINTS: usize = 1 << 22;

/// A tabulated periodic height profile around a surface of radius R.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceProfile {
    heights: Vec<f64>,
    /// Table points per radian.
    per_radian: f64,
}

/// splitmix64 (Steele, Lea & Flood 2014): the phases' generator, a few lines, seeded.
pub(crate) fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

impl SurfaceProfile {
    /// The profile of `roughness` on a surface of radius `surface_radius_m`.
    ///
    /// # Errors
    ///
    /// [`BearingError::InvalidGeometry`] for a non-positive or non-finite RMS height or
    /// correlation length, an RMS height of a millimetre or more (beyond any roughness), or
    /// a correlation length so short against the circumference that the table would exceed
    /// [`MAX_PROFILE_POINTS`].
    pub fn generate(roughness: &Roughness, surface_radius_m: f64) -> Result<Self, BearingError> {
        let (sigma, ell) = (roughness.rms_m, roughness.correlation_length_m);
        let bad = |reason: String| Err(BearingError::InvalidGeometry { reason });
        if !(sigma.is_finite() && sigma > 0.0 && sigma < 1e-3) {
            return bad(format!(
                "roughness RMS height {sigma} m (must be in (0, 1 mm))"
            ));
        }
        if !(ell.is_finite() && ell > 0.0) {
            return bad(format!(
                "roughness correlation length {ell} m (must be positive)"
            ));
        }
        let r = surface_radius_m;
        let circumference = std::f64::consts::TAU * r;
        let points = (16.0 * circumference / ell).ceil();
        if points > MAX_PROFILE_POINTS as f64 {
            return bad(format!(
                "roughness correlation length {:.3} µm is too short for a {:.1} mm \
                 circumference (more than {MAX_PROFILE_POINTS} table points)",
                ell * 1e6,
                circumference * 1e3
            ));
        }
        let points = (points as usize).max(64);
        // Harmonics until the spectrum e^{−k²ℓ²/4} falls to 1e-8: kℓ/2 = √(ln 1e8).
        let n_max = ((2.0 * (1e8f64).ln().sqrt() / ell) * r).ceil().max(1.0) as usize;
        let n_max = n_max.min(points / 2);
        let mut state = roughness.seed;
        let mut amplitudes = Vec::with_capacity(n_max);
        let mut phases = Vec::with_capacity(n_max);
        for n in 1..=n_max {
            let k = n as f64 / r;
            amplitudes.push((-(k * ell) * (k * ell) / 4.0).exp().sqrt());
            phases.push(std::f64::consts::TAU * splitmix(&mut state));
        }
        let power: f64 = amplitudes.iter().map(|a| 0.5 * a * a).sum();
        let scale = sigma / power.sqrt();
        // The sum on the table by rotating phasors (no cosine per point and harmonic).
        let mut heights = vec![0.0; points];
        let dphi = std::f64::consts::TAU / points as f64;
        for (j, (&a, &p)) in amplitudes.iter().zip(&phases).enumerate() {
            let n = (j + 1) as f64;
            let (step_s, step_c) = (n * dphi).sin_cos();
            let (mut s, mut c) = p.sin_cos();
            let amp = a * scale;
            for (i, h) in heights.iter_mut().enumerate() {
                *h += amp * c;
                // Re-anchor every 4096 points against the rounding of the recurrence.
                if (i + 1) % 4096 == 0 {
                    (s, c) = (n * dphi * (i + 1) as f64 + p).sin_cos();
                } else {
                    (s, c) = (s * step_c + c * step_s, c * step_c - s * step_s);
                }
            }
        }
        Ok(Self {
            heights,
            per_radian: points as f64 / std::f64::consts::TAU,
        })
    }

    /// The tabulated heights (m), evenly spaced over one turn from angle 0.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// The RMS of the table (m).
    pub fn rms(&self) -> f64 {
        (self.heights.iter().map(|h| h * h).sum::<f64>() / self.heights.len() as f64).sqrt()
    }

    /// The height (m) at `angle` (rad, any value: the profile is periodic), by cubic
    /// Catmull–Rom interpolation of the table; generic over the scalar (the cell is chosen
    /// by the real part, the derivative is the interpolant's).
    #[inline]
    pub fn height<S: Scalar>(&self, angle: S) -> S {
        let n = self.heights.len();
        let u = angle * self.per_radian;
        let floor = u.re().floor();
        let t = u - floor;
        let i = (floor.rem_euclid(n as f64)) as usize % n;
        let p = |k: isize| self.heights[((i as isize + k).rem_euclid(n as isize)) as usize];
        let (p0, p1, p2, p3) = (p(-1), p(0), p(1), p(2));
        // Catmull–Rom: p1 + t(c1 + t(c2 + t c3)).
        let c1 = 0.5 * (p2 - p0);
        let c2 = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
        let c3 = 0.5 * (p3 - p0) + 1.5 * (p1 - p2);
        ((t * c3 + c2) * t + c1) * t + p1
    }
}
