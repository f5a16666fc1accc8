//! The bearing with quasi-static balls: the rings' dynamics with massless balls that roll
//! without slip, the faster of [`crate::simulate()`]'s two models
//! ([`crate::Balls::QuasiStatic`]).
//!
//! The multibody model ([`BearingModel`]) gives every ball its mass, spin inertia and
//! traction; its stiffest modes are the loaded balls' slips (≈ −2.5·10⁶ s⁻¹) and the balls
//! between their two Hertz springs (tens of kHz), and they set its step. Here the balls
//! carry no inertia (the assumption of the quasi-static load distribution, Harris ch. 7,
//! applied at every instant, as in the lumped-parameter fault models of Sawalhi & Randall
//! 2008): ball k sits on the pitch circle at the cage angle φₖ(t) = −π/2 + 2πk/Z + ω_c t
//! (ω_c the fundamental train frequency, pure rolling, the ideal cage's even spacing) and
//! turns at the rolling spin −ω_c R/r_b; its two contacts are springs in series, one
//! load Q = K δ^{3/2} with K = (Kᵢ^{−2/3} + Kₒ^{−2/3})^{−3/2} ([`crate::series_stiffness`])
//! and the total deflection
//!
//! δ = (cᵢ − cₒ)·eₖ − (Rₒ − Rᵢ − 2 r_b) − dropᵢ − dropₒ,
//!
//! cᵢ, cₒ the ring centres, eₖ the ball's direction, the drops those of the dents and
//! rough surfaces the multibody model uses ([`crate::Fault`], [`crate::Roughness`]) at the
//! inner contact (inner race and ball) and the outer one (outer race and ball). The contact
//! damping is the multibody model's, c = ζ_c dQ/dδ: two Kelvin–Voigt contacts with one
//! time constant ζ_c in series are one with the same ζ_c. The state is the two rings'
//! positions and velocities (8 values); the outer ring sits on the housing spring and
//! damper, integrated exactly by [`HousingLinearPart::quasi_static`].
//!
//! What it leaves out, and so what its records lack against the multibody model's: the
//! balls' inertia (the time a ball takes to fall into a dent and the impulse of its
//! landing; centrifugal loading, whose sum over evenly spaced balls vanishes on the rings),
//! their slip and traction, the unloaded balls' rattle, and the cage's own dynamics.
//! docs/BEARING_MODEL.md, "The quasi-static balls", measures the difference
//! (`cargo run --release --example quasi_static_balls`).
//!
//! ```
//! use rebearing::{simulate, Balls, BearingGeometry, BearingModel, BearingModelConfig,
//!     SimulationOptions};
//!
//! let g = BearingGeometry::mb_er16k();
//! let model = BearingModel::new(g, BearingModelConfig::table_1(&g)).unwrap();
//! let options = SimulationOptions { duration_s: 0.002, settle_s: 0.0,
//!     balls: Balls::QuasiStatic, ..SimulationOptions::default() };
//! let sim = simulate(&model, &options, &mut ()).unwrap();
//! // At the start ball 0 is at the bottom and carries the largest share of the 110 N and
//! // the inner ring's weight: Stribeck's 4.37 W/Z for zero clearance (his constant for
//! // many balls; with Z = 8 the ball gets 0.35 % more), asserted to 1 %.
//! let q = sim.channel("ball0_q_inner").unwrap()[0];
//! let w = 110.0 + 9.81 * model.config().inner_mass_kg;
//! let stribeck = 4.37 * w / g.balls() as f64;
//! assert!((q / stribeck - 1.0).abs() < 0.01, "{q} against {stribeck}");
//! ```

use bondgraph_core::{Scalar, System};

use crate::dynamics::{
    hertz_with_damping, ring_motion, BearingModel, BearingModelConfig, PlacedFaults, G,
};
use crate::error::BearingError;
use crate::geometry::BearingGeometry;
use crate::stiff_split::HousingLinearPart;
use crate::traction::TractionLaw;

/// Index of the outer ring's first state (x, y, ẋ, ẏ) in the quasi-static state.
pub const OUTER_INDEX: usize = 4;

/// The bearing with massless balls rolling without slip (module docs).
#[derive(Debug, Clone)]
pub struct QuasiStaticBearing {
    geometry: BearingGeometry,
    config: BearingModelConfig,
    /// The two contacts in series (N/m^{3/2}).
    stiffness: f64,
    /// The inner contact's share of the total deflection, (Kᵢ^{−2/3})/(Kᵢ^{−2/3} + Kₒ^{−2/3}).
    inner_share: f64,
    placed: PlacedFaults,
    /// (cos, sin) of each ball's angle at t = 0, −π/2 + 2πk/Z.
    start_directions: Vec<(f64, f64)>,
    /// The rolling ring's radial gap to the balls at zero displacement, Rₒ − Rᵢ − 2 r_b (m).
    gap_m: f64,
    /// ω_c/ωᵢ = Rᵢ/(Rᵢ + Rₒ) and the balls' spin per shaft radian, −ω_c R/(r_b ωᵢ).
    cage_ratio: f64,
    spin_ratio: f64,
}

impl QuasiStaticBearing {
    /// The quasi-static counterpart of `model`: its geometry, operating point, ring masses,
    /// housing, contact damping, dents and roughness (its traction law and cage have
    /// nothing to act on).
    pub fn of<T: TractionLaw>(model: &BearingModel<T>) -> Self {
        let g = *model.geometry();
        let (inner, outer) = model.contacts();
        let compliance = |k: f64| k.powf(-2.0 / 3.0);
        let rb = g.ball_diameter_m() / 2.0;
        let ri = g.inner_raceway_diameter_m() / 2.0;
        let ro = g.outer_raceway_diameter_m() / 2.0;
        let z = g.balls();
        let cage_ratio = ri / (ri + ro);
        Self {
            geometry: g,
            config: model.config().clone(),
            stiffness: crate::hertz::series_stiffness(inner.stiffness, outer.stiffness),
            inner_share: compliance(inner.stiffness)
                / (compliance(inner.stiffness) + compliance(outer.stiffness)),
            placed: model.placed_faults().clone(),
            start_directions: (0..z)
                .map(|k| {
                    let a =
                        -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / z as f64;
                    (a.cos(), a.sin())
                })
                .collect(),
            gap_m: ro - ri - 2.0 * rb,
            cage_ratio,
            spin_ratio: -(cage_ratio * 0.5 * (ri + ro)) / rb,
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    /// The configuration (the multibody model's).
    pub fn config(&self) -> &BearingModelConfig {
        &self.config
    }

    /// The rings' start: their static deflections under the load and the inner ring's
    /// weight (the quasi-static load distribution), at rest.
    ///
    /// # Errors
    ///
    /// As [`crate::radial_load_distribution`].
    pub fn rolling_start(&self) -> Result<Vec<f64>, BearingError> {
        let g = if self.config.gravity { G } else { 0.0 };
        let total = self.config.radial_load_n + g * self.config.inner_mass_kg;
        let sag = total / self.config.housing_stiffness_n_m.0;
        let z = self.geometry.balls();
        let clearance = self.geometry.diametral_clearance_m();
        let ring = if total <= 0.0 {
            0.0
        } else if z < 3 {
            0.5 * clearance + (total / self.stiffness).powf(2.0 / 3.0)
        } else {
            crate::load_distribution::solve(z, self.stiffness, clearance, total, 0.0)?
                .displacement_m
        };
        let mut x = vec![0.0; 8];
        x[1] = -sag - ring;
        x[OUTER_INDEX + 1] = -sag;
        Ok(x)
    }

    /// Absolute tolerances per state, times `scale`: the multibody model's for the inner
    /// ring ([`BearingModel::absolute_tolerances`]); for the outer ring, which carries the
    /// output (k x / m), 3·10⁻¹⁵ m and 3·10⁻¹⁰ m/s, 1/30 of the multibody model's. Here the
    /// outer ring's error is what sets the step (the balls' modes, which hold the
    /// multibody model's step far below it, are gone), and it sits in the housing mode,
    /// which an output sampled below 124 kHz aliases into its band: on the noise-free
    /// healthy SKF 6205 (29.3 Hz, 230 N, rigid foundation, 48 kHz), whose own vibration is
    /// 3·10⁻⁵ m/s² RMS, 10⁻¹⁴ m left 2.7·10⁻³ m/s² of integration error with the ball-pass
    /// period in it (the fused diagnosis called that record with 7.9·10⁻⁴ m/s² of noise
    /// `outer_race`, margin 40), 3·10⁻¹⁵ m with the ramp 3·10⁻⁴ m/s² (healthy)
    /// (docs/BEARING_MODEL.md, "The quasi-static balls").
    pub fn absolute_tolerances(&self, scale: f64) -> Vec<f64> {
        [1e-10, 1e-10, 1e-5, 1e-5, 3e-15, 3e-15, 3e-10, 3e-10]
            .iter()
            .map(|a| a * scale)
            .collect()
    }

    /// The force the outer ring exerts on its seat (vertical, horizontal) (N), as
    /// [`BearingModel::housing_force`].
    ///
    /// # Errors
    ///
    /// [`BearingError::StateLength`] unless `x` has the model's eight states.
    pub fn housing_force(&self, x: &[f64]) -> Result<(f64, f64), BearingError> {
        if x.len() != self.n_states() {
            return Err(BearingError::StateLength {
                expected: self.n_states(),
                found: x.len(),
            });
        }
        Ok(self.seat_force_of(x))
    }

    /// [`Self::housing_force`] of a state the integrator hands (of the model's length).
    pub(crate) fn seat_force_of(&self, x: &[f64]) -> (f64, f64) {
        crate::dynamics::seat_force(&self.config, &x[OUTER_INDEX..OUTER_INDEX + 4])
    }

    /// The exact housing part of the Lawson integrator for this state layout.
    pub(crate) fn housing_part(&self) -> HousingLinearPart {
        HousingLinearPart::quasi_static(self)
    }

    /// Derivatives; with `loads`, per ball [Q, Q, δᵢ, δₒ] (the one load on both contacts,
    /// the total deflection split between them as the series springs share it). Returns the
    /// outer ring's acceleration (vertical, horizontal).
    fn evaluate<S: Scalar>(
        &self,
        t: S,
        x: &[S],
        p: &[S],
        dx: &mut [S],
        mut loads: Option<&mut [S]>,
    ) -> (S, S) {
        let load = p[0];
        let shaft = p[1] * std::f64::consts::TAU;
        let (xi, yi, vxi, vyi) = (x[0], x[1], x[2], x[3]);
        let o = OUTER_INDEX;
        let (xo, yo, vxo, vyo) = (x[o], x[o + 1], x[o + 2], x[o + 3]);
        let (ux, uy) = (xi - xo, yi - yo);
        let (wx, wy) = (vxi - vxo, vyi - vyo);
        let wc = shaft * self.cage_ratio;
        let orbit = wc * t;
        let (c, s) = (orbit.cos(), orbit.sin());
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let no_turn = (S::one(), S::zero());
        let inner_turn = if self.placed.inner.is_empty() {
            no_turn
        } else {
            let a = shaft * t;
            (a.cos(), a.sin())
        };
        let zeta = self.config.contact_damping_s;
        let mut f = (S::zero(), S::zero()); // the balls' force on the outer ring
        for (k, &(c0, s0)) in self.start_directions.iter().enumerate() {
            let e = (c * c0 - s * s0, s * c0 + c * s0);
            let ball = &self.placed.balls[k];
            let mut drop =
                self.placed.inner.drop(e, inner_turn, rb) + self.placed.outer.drop(e, no_turn, rb);
            if !ball.is_empty() {
                let a = shaft * self.spin_ratio * t;
                let turn = (a.cos(), a.sin());
                drop = drop + ball.drop((-e.0, -e.1), turn, rb) + ball.drop(e, turn, rb);
            }
            let delta = ux * e.0 + uy * e.1 - self.gap_m - drop;
            // dδ/dt without the drop's rate (as the multibody model's contacts): the rings'
            // relative velocity along eₖ and the turning of eₖ, ė = ω_c (−e_y, e_x).
            let rate = wx * e.0 + wy * e.1 + wc * (uy * e.0 - ux * e.1);
            let q = hertz_with_damping(self.stiffness, zeta, delta, rate);
            f = (f.0 + q * e.0, f.1 + q * e.1);
            if let Some(out) = loads.as_deref_mut() {
                out[4 * k] = q;
                out[4 * k + 1] = q;
                out[4 * k + 2] = delta * self.inner_share;
                out[4 * k + 3] = delta * (1.0 - self.inner_share);
            }
        }
        ring_motion(&self.config, load, x, o, (-f.0, -f.1), f, dx)
    }
}

impl System for QuasiStaticBearing {
    fn n_states(&self) -> usize {
        8
    }
    fn n_params(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        4 + 4 * self.geometry.balls()
    }
    fn rhs<S: Scalar>(&self, t: S, x: &[S], p: &[S], dx: &mut [S]) {
        self.evaluate(t, x, p, dx, None);
    }
    fn output<S: Scalar>(&self, t: S, x: &[S], p: &[S], y: &mut [S]) {
        let mut dx = [S::zero(); 8];
        let (ay, ax) = self.evaluate(t, x, p, &mut dx, Some(&mut y[4..]));
        y[0] = ay;
        y[1] = ax;
        y[2] = x[OUTER_INDEX + 1];
        y[3] = x[OUTER_INDEX];
    }
    fn default_params(&self) -> Vec<f64> {
        vec![self.config.radial_load_n, self.config.shaft_hz]
    }
    fn initial_state(&self) -> Vec<f64> {
        self.rolling_start().unwrap_or_else(|_| vec![0.0; 8])
    }
    fn state_names(&self) -> Vec<String> {
        [
            "inner_x", "inner_y", "inner_vx", "inner_vy", "outer_x", "outer_y", "outer_vx",
            "outer_vy",
        ]
        .map(String::from)
        .to_vec()
    }
    fn param_names(&self) -> Vec<String> {
        vec!["radial_load_n".into(), "shaft_hz".into()]
    }
    fn output_names(&self) -> Vec<String> {
        crate::dynamics::output_names(self.geometry.balls())
    }
}
