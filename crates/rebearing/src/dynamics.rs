//! The planar multibody model of a deep-groove ball bearing (dissertation ch. 2–3) as a
//! [`System`]: inner ring, Z balls and outer ring as rigid bodies in the plane of the
//! bearing, coupled by Hertzian contacts with damping and traction.
//!
//! # States (SI)
//!
//! | index | state |
//! |---|---|
//! | 0–3 | inner ring x, y (m), ẋ, ẏ (m/s) |
//! | 4 | inner ring angle θᵢ (rad; its rate is the prescribed shaft speed) |
//! | 5 + 6k … 10 + 6k | ball k: x, y (m), θ (rad), ẋ, ẏ (m/s), θ̇ (rad/s) |
//! | 5 + 6Z … 8 + 6Z | outer ring x, y (m), ẋ, ẏ (m/s) |
//!
//! Positions are in a frame fixed to the housing, y up; gravity −y; the radial load pushes
//! the inner ring down (−y). The balls are free bodies: their orbit, and with it the
//! centrifugal loading, comes from their own motion.
//!
//! # Contacts
//!
//! Ball k at distance ρ from the inner-ring centre compresses the inner contact by
//! δᵢ = Rᵢ + r_b − ρ − zᵢ, and at distance s from the outer-ring centre the outer contact by
//! δₒ = s − (Rₒ − r_b) − zₒ, with Rᵢ, Rₒ the raceway radii, r_b the ball radius and z the
//! drop into a fault at the contact point ([`crate::Fault::effective_depth`]). The normal
//! force is F = K δ^{3/2} + c δ̇ for δ > 0 (clamped at 0: no tension), with
//! c = ζ_c × 1.5 K δ^{1/2}, the contact damping a fraction ζ_c (default 10⁻⁵ s, Kramer's
//! 0.25–2.5·10⁻⁵) of the local linear stiffness. Traction μ·F acts along the contact
//! tangent against the slip of the ball's surface over the race's.

use bondgraph_core::{Scalar, System};

use crate::error::BearingError;
use crate::fault::{Fault, FaultLocation};
use crate::geometry::BearingGeometry;
use crate::hertz::HertzContact;
use crate::roughness::{Roughness, SurfaceProfile};
use crate::traction::{BoundaryLubrication, TractionLaw};
use std::sync::Arc;

/// Standard gravity (m/s²).
pub(crate) const G: f64 = 9.81;

/// Operating conditions and model settings.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingModelConfig {
    /// Shaft (inner ring) speed (Hz).
    pub shaft_hz: f64,
    /// Radial load on the inner ring (N, downwards).
    pub radial_load_n: f64,
    /// Mass moving with the inner ring (kg): the ring, plus whatever share of the shaft and
    /// rotor the bearing carries. [`BearingModelConfig::table_1`] puts the ring alone
    /// (Table 1 gives no shaft mass); see docs/BEARING_MODEL.md, "Parameters".
    pub inner_mass_kg: f64,
    /// Outer-ring mass (kg).
    pub outer_mass_kg: f64,
    /// Housing stiffness, vertical and horizontal (N/m).
    pub housing_stiffness_n_m: (f64, f64),
    /// Housing damping, vertical and horizontal (N·s/m).
    pub housing_damping_n_s_m: (f64, f64),
    /// Contact damping time constant ζ_c (s): c = ζ_c · dF/dδ.
    pub contact_damping_s: f64,
    /// Localized faults.
    pub faults: Vec<Fault>,
    /// Rough surfaces (distributed roughness, [`crate::roughness`]), alone or with faults.
    pub roughness: Vec<Roughness>,
    /// Include gravity on every body.
    pub gravity: bool,
    /// The cage that keeps the balls apart ([`crate::cage`]); `None`, the dissertation's
    /// model, lets them drift in the unloaded zone until two meet (about a second of
    /// simulated time), where [`crate::simulate()`] stops with
    /// [`BearingError::BallsMeet`].
    pub cage: Option<crate::cage::Cage>,
}

impl BearingModelConfig {
    /// The dissertation's operating point for `g`: 35 Hz, 110 N, housing 4·10⁷ N/mm both
    /// ways (Table 1 as printed) with 2 % of critical damping for the outer ring, ring masses
    /// from the geometry (a ring of the raceway's width about the ball diameter).
    pub fn table_1(g: &BearingGeometry) -> Self {
        let outer_mass = ring_mass(
            g,
            g.outer_raceway_diameter_m(),
            g.outer_raceway_diameter_m() + 1.6 * g.ball_diameter_m(),
        );
        let inner_mass = ring_mass(
            g,
            g.inner_raceway_diameter_m() - 1.6 * g.ball_diameter_m(),
            g.inner_raceway_diameter_m(),
        );
        let k = 4e7 * 1e3;
        let c = 2.0 * 0.02 * (k * outer_mass).sqrt();
        Self {
            shaft_hz: 35.0,
            radial_load_n: 110.0,
            inner_mass_kg: inner_mass,
            outer_mass_kg: outer_mass,
            housing_stiffness_n_m: (k, k),
            housing_damping_n_s_m: (c, c),
            contact_damping_s: 1e-5,
            faults: Vec::new(),
            roughness: Vec::new(),
            gravity: true,
            cage: None,
        }
    }
}

/// The Hertz pressure at which bearing steel starts to deform permanently: ISO 76 defines
/// a ball bearing's static load rating C₀ as the load giving 4200 MPa at the most loaded
/// contact (a permanent deformation of 10⁻⁴ of the ball diameter). The model is elastic.
pub const YIELD_CONTACT_PRESSURE_MPA: f64 = 4200.0;

/// The highest speed factor n·d_m (rpm × pitch diameter in mm) ball bearings reach: grease
/// lubrication allows a few 10⁵, oil 10⁶, hybrid bearings with jet or oil–air lubrication
/// about 3·10⁶; 4·10⁶ is above any rolling bearing.
pub const MAX_SPEED_FACTOR: f64 = 4e6;

/// Refuses a load or a speed the model cannot describe (before any integration: the step
/// size the contacts need falls as the load grows, so an absurd load makes a run endless).
fn check_physical_limits(
    geometry: &BearingGeometry,
    config: &BearingModelConfig,
) -> Result<(), BearingError> {
    let rpm = config.shaft_hz * 60.0;
    let ndm = rpm * geometry.pitch_diameter_m() * 1e3;
    if ndm > MAX_SPEED_FACTOR {
        return Err(BearingError::Overspeed {
            shaft_hz: config.shaft_hz,
            rpm,
            ndm,
            limit: MAX_SPEED_FACTOR,
        });
    }
    if config.radial_load_n > 0.0 {
        // The most loaded ball's share (model studies with one or two balls: all of it).
        let q = if geometry.balls() >= 3 {
            crate::radial_load_distribution(geometry, config.radial_load_n, 0.0)?.max_load_n()
        } else {
            config.radial_load_n
        };
        let (inner, outer) = crate::HertzContact::of_bearing(geometry)?;
        let pressure = |c: &crate::HertzContact| {
            let (a, b) = c.semi_axes(q);
            if a > 0.0 && b > 0.0 {
                1.5 * q / (std::f64::consts::PI * a * b)
            } else {
                0.0
            }
        };
        let p_mpa = pressure(&inner).max(pressure(&outer)) * 1e-6;
        if p_mpa > YIELD_CONTACT_PRESSURE_MPA {
            return Err(BearingError::Overload {
                load_n: config.radial_load_n,
                pressure_mpa: p_mpa,
                limit_mpa: YIELD_CONTACT_PRESSURE_MPA,
            });
        }
    }
    Ok(())
}

/// Mass of a steel ring between two diameters, as wide as the ball.
fn ring_mass(g: &BearingGeometry, inner_d: f64, outer_d: f64) -> f64 {
    let area = std::f64::consts::PI / 4.0 * (outer_d * outer_d - inner_d.max(0.0).powi(2));
    g.material().density_kg_m3 * area * g.ball_diameter_m()
}

/// The bearing model.
#[derive(Debug, Clone)]
pub struct BearingModel<T = BoundaryLubrication> {
    geometry: BearingGeometry,
    config: BearingModelConfig,
    inner: HertzContact,
    outer: HertzContact,
    traction: T,
    ball_mass: f64,
    ball_inertia: f64,
    placed: PlacedFaults,
    /// The instruction set [`BearingModel::rhs_f64`] dispatches to, detected once.
    arch: pulp::Arch,
    /// The constants of [`BearingModel::rhs_f64`].
    lane_constants: crate::vectorized_rhs::Constants,
    /// (cos, sin) of each pocket's angle from the cage's reference, 2πk/Z.
    pocket_turns: Vec<(f64, f64)>,
}

/// A fault with what the right-hand side needs precomputed: its centre direction in the
/// body's frame and the cosine of its half-width angle (contacts beyond it skip the fault).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlacedFault {
    fault: Fault,
    centre: (f64, f64),
    surface_radius: f64,
    cos_half_angle: f64,
}

impl PlacedFault {
    fn new(fault: Fault, surface_radius: f64) -> Self {
        let half_angle = (0.5 * fault.width_m / surface_radius).min(std::f64::consts::PI);
        Self {
            fault,
            centre: (fault.angle_rad.cos(), fault.angle_rad.sin()),
            surface_radius,
            cos_half_angle: half_angle.cos(),
        }
    }

    /// The drop at a contact in direction `n` (unit vector, housing frame) on a body turned
    /// by `turn` = (cos θ, sin θ).
    #[inline]
    fn drop<S: Scalar>(&self, n: (S, S), turn: (S, S), r_ball: f64) -> S {
        // The fault centre's direction in the housing frame.
        let (c, s) = self.centre;
        let d = (turn.0 * c - turn.1 * s, turn.1 * c + turn.0 * s);
        let dot = d.0 * n.0 + d.1 * n.1;
        if dot.re() < self.cos_half_angle {
            return S::zero();
        }
        let cross = d.0 * n.1 - d.1 * n.0;
        let x = cross.atan2(dot) * self.surface_radius;
        self.fault.effective_depth_generic(x, r_ball)
    }
}

/// The dents and the roughness of one surface.
#[derive(Debug, Clone, Default)]
pub(crate) struct Surface {
    pub dents: Vec<PlacedFault>,
    pub rough: Option<Arc<SurfaceProfile>>,
}

impl Surface {
    /// Neither dent nor roughness.
    pub fn is_empty(&self) -> bool {
        self.dents.is_empty() && self.rough.is_none()
    }

    /// How far the surface lies below its nominal radius at a contact in direction `n` on a
    /// body turned by `turn` (m): the deepest dent's drop less the roughness height there.
    #[inline(always)]
    pub fn drop<S: Scalar>(&self, n: (S, S), turn: (S, S), r_ball: f64) -> S {
        let mut drop = deepest(&self.dents, n, turn, r_ball);
        if let Some(profile) = &self.rough {
            drop -= rough_height(profile, n, turn);
        }
        drop
    }
}

/// The roughness height at a contact in direction `n` on a body turned by `turn`: out of
/// line, so that the right-hand side of a bearing without roughness keeps its size.
#[inline(never)]
fn rough_height<S: Scalar>(profile: &SurfaceProfile, n: (S, S), turn: (S, S)) -> S {
    // The contact's direction in the body's frame: n turned back by θ.
    let x = n.0 * turn.0 + n.1 * turn.1;
    let y = n.1 * turn.0 - n.0 * turn.1;
    profile.height(y.atan2(x))
}

/// The faults sorted by the body they sit on.
#[derive(Debug, Clone, Default)]
pub(crate) struct PlacedFaults {
    pub inner: Surface,
    pub outer: Surface,
    /// Per ball.
    pub balls: Vec<Surface>,
}

impl PlacedFaults {
    /// No fault anywhere.
    pub fn is_empty(&self) -> bool {
        self.inner.is_empty() && self.outer.is_empty() && self.balls.iter().all(Surface::is_empty)
    }

    /// The surface at `location`, `None` for a ball beyond the bearing's.
    fn surface_mut(&mut self, location: FaultLocation) -> Option<&mut Surface> {
        match location {
            FaultLocation::InnerRace => Some(&mut self.inner),
            FaultLocation::OuterRace => Some(&mut self.outer),
            FaultLocation::Ball(k) => self.balls.get_mut(k),
        }
    }

    fn new(
        faults: &[Fault],
        roughness: &[Roughness],
        g: &BearingGeometry,
    ) -> Result<Self, BearingError> {
        let mut p = Self {
            balls: vec![Surface::default(); g.balls()],
            ..Self::default()
        };
        for r in roughness {
            let Some(surface) = p.surface_mut(r.location) else {
                // Only a ball's index can lie outside the bearing.
                let k = match r.location {
                    FaultLocation::Ball(k) => k,
                    _ => unreachable!("races always exist"),
                };
                return Err(BearingError::InvalidGeometry {
                    reason: format!("roughness on ball {k}, but there are {} balls", g.balls()),
                });
            };
            if surface.rough.is_some() {
                return Err(BearingError::InvalidGeometry {
                    reason: format!(
                        "two roughness profiles on the same surface ({:?})",
                        r.location
                    ),
                });
            }
            let radius = r.location.surface_diameter_m(g) / 2.0;
            surface.rough = Some(Arc::new(SurfaceProfile::generate(r, radius)?));
        }
        for f in faults {
            let radius = f.location.surface_diameter_m(g) / 2.0;
            p.surface_mut(f.location)
                .expect("fault locations are checked against the ball count before")
                .dents
                .push(PlacedFault::new(*f, radius));
        }
        Ok(p)
    }
}

/// The ring states a ball's contacts see.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rings<S> {
    /// Inner ring x, y, ẋ, ẏ.
    pub inner: (S, S, S, S),
    /// Outer ring x, y, ẋ, ẏ.
    pub outer: (S, S, S, S),
    /// Inner ring angular speed (rad/s).
    pub inner_speed: S,
    /// (cos θᵢ, sin θᵢ) of the inner ring, (1, 0) when it has no fault.
    pub inner_turn: (S, S),
}

/// The position-dependent part of one ball's two contacts.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactGeometry<S> {
    /// Unit normal from the inner-ring centre to the ball centre.
    pub n: (S, S),
    /// (ρ − r_b)/ρ: the inner contact point's share of the ball's orbital speed.
    pub inner_follow: S,
    /// Inner contact deflection (m; negative: clearance).
    pub delta_inner: S,
    /// Unit normal from the outer-ring centre to the ball centre.
    pub m: (S, S),
    /// (s + r_b)/s: the outer contact point's share of the ball's orbital speed.
    pub outer_follow: S,
    /// Outer contact deflection (m).
    pub delta_outer: S,
}

/// One ball's contact forces.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BallContacts<S> {
    /// Contact force on the ball (N).
    pub force: (S, S),
    /// Traction torque on the ball (N·m).
    pub torque: S,
    /// Force of this ball on the inner ring (N).
    pub on_inner: (S, S),
    /// Force of this ball on the outer ring (N).
    pub on_outer: (S, S),
    /// Normal loads (N) and deflections (m).
    pub q_inner: S,
    pub q_outer: S,
    pub delta_inner: S,
    pub delta_outer: S,
    /// Compression rates −ρ̇ and ṡ of the two contacts (m/s, without the fault drop).
    pub rate_inner: S,
    pub rate_outer: S,
    /// Traction forces μQ (N) and slip speeds u_ball − u_race (m/s).
    pub traction_inner: S,
    pub traction_outer: S,
    pub slip_inner: S,
    pub slip_outer: S,
}

/// One contact's forces on the ball.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactForce<S> {
    /// Force on the ball (N).
    pub on_ball: (S, S),
    /// Traction torque on the ball (N·m).
    pub torque_on_ball: S,
    /// Normal load Q (N).
    pub normal: S,
    /// Compression rate (m/s).
    pub rate: S,
    /// Traction force μQ (N).
    pub traction: S,
    /// Slip speed (m/s).
    pub slip: S,
}

impl<S: Scalar> ContactForce<S> {
    fn open(rate: S) -> Self {
        Self {
            on_ball: (S::zero(), S::zero()),
            torque_on_ball: S::zero(),
            normal: S::zero(),
            rate,
            traction: S::zero(),
            slip: S::zero(),
        }
    }
}

/// The deepest drop among `faults` at a contact in direction `n` on a body turned by `turn`.
#[inline]
pub(crate) fn deepest<S: Scalar>(
    faults: &[PlacedFault],
    n: (S, S),
    turn: (S, S),
    r_ball: f64,
) -> S {
    let mut drop = S::zero();
    for f in faults {
        drop = drop.max(f.drop(n, turn, r_ball));
    }
    drop
}

impl BearingModel<BoundaryLubrication> {
    /// A model with the dissertation's traction curve (eq. 13).
    ///
    /// # Errors
    ///
    /// [`BearingError`] for invalid geometry, non-positive speed, load, masses or stiffness.
    pub fn new(
        geometry: BearingGeometry,
        config: BearingModelConfig,
    ) -> Result<Self, BearingError> {
        Self::with_traction(geometry, config, BoundaryLubrication::default())
    }
}

impl<T: TractionLaw> BearingModel<T> {
    /// A model with a chosen traction law.
    ///
    /// # Errors
    ///
    /// As [`BearingModel::new`].
    pub fn with_traction(
        geometry: BearingGeometry,
        config: BearingModelConfig,
        traction: T,
    ) -> Result<Self, BearingError> {
        let check = BearingError::check_positive;
        check("shaft speed (Hz)", config.shaft_hz, false)?;
        check("radial load (N)", config.radial_load_n, true)?;
        check("inner mass (kg)", config.inner_mass_kg, false)?;
        check("outer mass (kg)", config.outer_mass_kg, false)?;
        check(
            "housing stiffness (N/m)",
            config.housing_stiffness_n_m.0,
            false,
        )?;
        check(
            "housing stiffness (N/m)",
            config.housing_stiffness_n_m.1,
            false,
        )?;
        check(
            "housing damping (N·s/m)",
            config.housing_damping_n_s_m.0,
            true,
        )?;
        check(
            "housing damping (N·s/m)",
            config.housing_damping_n_s_m.1,
            true,
        )?;
        check("contact damping (s)", config.contact_damping_s, true)?;
        check_physical_limits(&geometry, &config)?;
        for f in &config.faults {
            if let FaultLocation::Ball(k) = f.location {
                if k >= geometry.balls() {
                    return Err(BearingError::InvalidGeometry {
                        reason: format!(
                            "fault on ball {k}, but there are {} balls",
                            geometry.balls()
                        ),
                    });
                }
            }
        }
        let (inner, outer) = HertzContact::of_bearing(&geometry)?;
        let ball_mass = geometry.ball_mass_kg();
        let r = geometry.ball_diameter_m() / 2.0;
        let placed = PlacedFaults::new(&config.faults, &config.roughness, &geometry)?;
        let ball_inertia = 0.4 * ball_mass * r * r;
        if let Some(cage) = &config.cage {
            cage.validate()?;
            crate::cage::Cage::check_room(&geometry)?;
        }
        let pocket_turns = (0..geometry.balls())
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / geometry.balls() as f64;
                (a.cos(), a.sin())
            })
            .collect();
        let lane_constants = crate::vectorized_rhs::Constants::new(
            &geometry,
            (&inner, &outer),
            (ball_mass, ball_inertia),
            &config,
        );
        Ok(Self {
            geometry,
            config,
            inner,
            outer,
            traction,
            ball_mass,
            ball_inertia,
            placed,
            arch: pulp::Arch::new(),
            lane_constants,
            pocket_turns,
        })
    }

    /// The faults by body, with their precomputed directions.
    pub(crate) fn placed_faults(&self) -> &PlacedFaults {
        &self.placed
    }

    /// The traction law.
    pub fn traction_law(&self) -> &T {
        &self.traction
    }

    /// The constants of the vectorised right-hand side.
    pub(crate) fn lane_constants(&self) -> &crate::vectorized_rhs::Constants {
        &self.lane_constants
    }

    /// The instruction set of the vectorised right-hand side.
    pub(crate) fn arch(&self) -> pulp::Arch {
        self.arch
    }

    /// Ball mass (kg) and rotational inertia about its centre (kg·m²).
    pub fn ball_mass_and_inertia(&self) -> (f64, f64) {
        (self.ball_mass, self.ball_inertia)
    }

    /// The geometry.
    pub fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    /// The configuration.
    pub fn config(&self) -> &BearingModelConfig {
        &self.config
    }

    /// Number of balls.
    pub fn balls(&self) -> usize {
        self.geometry.balls()
    }

    /// Index of ball k's first state.
    pub fn ball_index(k: usize) -> usize {
        5 + 6 * k
    }

    /// Index of the outer ring's first state.
    pub fn outer_index(&self) -> usize {
        5 + 6 * self.balls()
    }

    /// (cos, sin) of each pocket's angle from the cage's reference, for the lane kernel.
    #[inline]
    pub(crate) fn pocket_turns(&self) -> &[(f64, f64)] {
        &self.pocket_turns
    }

    /// Index of the cage's angle (its speed follows), after the outer ring's four states;
    /// `None` without a cage.
    pub fn cage_index(&self) -> Option<usize> {
        self.config.cage.map(|_| self.outer_index() + 4)
    }

    /// Calls `f(ball, contact)` for every ball of state `x` touching a wall of its pocket
    /// ([`crate::cage::pocket_contact`]); nothing without a cage.
    #[inline]
    pub(crate) fn for_each_pocket_contact<S: Scalar>(
        &self,
        x: &[S],
        mut f: impl FnMut(usize, &crate::cage::PocketContact<S>),
    ) {
        let (Some(cage), Some(c)) = (&self.config.cage, self.cage_index()) else {
            return;
        };
        let (cos0, sin0) = (x[c].cos(), x[c].sin());
        for (k, &(ck, sk)) in self.pocket_turns.iter().enumerate() {
            let u = (cos0 * ck - sin0 * sk, sin0 * ck + cos0 * sk);
            let b = Self::ball_index(k);
            let (pos, vel) = ((x[b], x[b + 1]), (x[b + 3], x[b + 4]));
            if let Some(p) = crate::cage::pocket_contact(cage, u, x[c + 1], pos, vel) {
                f(k, &p);
            }
        }
    }

    /// The pocket contacts' forces on the balls, added to their accelerations in `dx`, and
    /// the cage's derivatives ([`crate::cage`]). Nothing without a cage.
    #[inline]
    pub(crate) fn cage_derivatives<S: Scalar>(&self, x: &[S], dx: &mut [S]) {
        let (Some(cage), Some(c)) = (&self.config.cage, self.cage_index()) else {
            return;
        };
        let mut torque = S::zero();
        self.for_each_pocket_contact(x, |k, p| {
            // The wall pushes the ball back along ∓u⊥; the ball turns the cage.
            let b = Self::ball_index(k);
            let push = p.force * (-p.side / self.ball_mass);
            dx[b + 3] += push * p.normal.0;
            dx[b + 4] += push * p.normal.1;
            torque += p.force * p.side * p.lever;
        });
        dx[c] = x[c + 1];
        dx[c + 1] = torque / cage.inertia_kg_m2;
    }

    /// The inner and outer contact constants.
    pub fn contacts(&self) -> (&HertzContact, &HertzContact) {
        (&self.inner, &self.outer)
    }

    /// Shaft angular speed (rad/s).
    pub fn shaft_rad_s(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.config.shaft_hz
    }

    /// Normal force of a contact (Hertz with damping, no tension) for deflection `delta` and
    /// its rate `rate`.
    #[inline]
    fn normal_force<S: Scalar>(&self, k: f64, delta: S, rate: S) -> S {
        hertz_with_damping(k, self.config.contact_damping_s, delta, rate)
    }

    /// The ring states and constants every ball's contacts need.
    #[inline]
    pub(crate) fn rings<S: Scalar>(&self, x: &[S], p: &[S]) -> Rings<S> {
        let o = self.outer_index();
        let thi = x[4];
        Rings {
            inner: (x[0], x[1], x[2], x[3]),
            outer: (x[o], x[o + 1], x[o + 2], x[o + 3]),
            inner_speed: p[1] * std::f64::consts::TAU,
            inner_turn: self.inner_turn(thi),
        }
    }

    /// (cos θᵢ, sin θᵢ) of the inner ring, or (1, 0) when no fault sits on it.
    #[inline]
    pub(crate) fn inner_turn<S: Scalar>(&self, theta: S) -> (S, S) {
        if self.placed.inner.is_empty() {
            (S::one(), S::zero())
        } else {
            (theta.cos(), theta.sin())
        }
    }

    /// Forces on ball `k` at position (x, y, θ) = `pos` with velocities (ẋ, ẏ, θ̇) = `vel`.
    #[inline]
    pub(crate) fn ball_contacts<S: Scalar>(
        &self,
        k: usize,
        rings: &Rings<S>,
        pos: [S; 3],
        vel: [S; 3],
    ) -> BallContacts<S> {
        let geometry = self.ball_geometry(k, rings, pos);
        self.ball_forces(rings, &geometry, vel)
    }

    /// The position-dependent part of ball `k`'s contacts: normals and deflections.
    #[inline]
    pub(crate) fn ball_geometry<S: Scalar>(
        &self,
        k: usize,
        rings: &Rings<S>,
        pos: [S; 3],
    ) -> ContactGeometry<S> {
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let ri = self.geometry.inner_raceway_diameter_m() / 2.0;
        let ro = self.geometry.outer_raceway_diameter_m() / 2.0;
        let (xi, yi, _, _) = rings.inner;
        let (xo, yo, _, _) = rings.outer;
        let [xb, yb, thb] = pos;
        let no_turn = (S::one(), S::zero());
        let ball_faults = &self.placed.balls[k];
        let ball_turn = if ball_faults.is_empty() {
            no_turn
        } else {
            (thb.cos(), thb.sin())
        };
        // Inner contact: normal n from the inner-ring centre to the ball centre.
        let (rx, ry) = (xb - xi, yb - yi);
        let inv_rho = S::one() / (rx * rx + ry * ry).sqrt();
        let rho = (rx * rx + ry * ry) * inv_rho;
        let n = (rx * inv_rho, ry * inv_rho);
        let drop_i = self.placed.inner.drop(n, rings.inner_turn, rb)
            + ball_faults.drop((-n.0, -n.1), ball_turn, rb);
        // Outer contact: normal m from the outer-ring centre to the ball centre.
        let (sx, sy) = (xb - xo, yb - yo);
        let inv_s = S::one() / (sx * sx + sy * sy).sqrt();
        let s = (sx * sx + sy * sy) * inv_s;
        let m = (sx * inv_s, sy * inv_s);
        let drop_o = self.placed.outer.drop(m, no_turn, rb) + ball_faults.drop(m, ball_turn, rb);
        ContactGeometry {
            n,
            inner_follow: -(inv_rho * rb) + 1.0,
            delta_inner: -rho + (ri + rb) - drop_i,
            m,
            outer_follow: inv_s * rb + 1.0,
            delta_outer: s - (ro - rb) - drop_o,
        }
    }

    /// The forces of ball contacts of `geometry` with ball velocities `vel`.
    #[inline]
    pub(crate) fn ball_forces<S: Scalar>(
        &self,
        rings: &Rings<S>,
        geometry: &ContactGeometry<S>,
        vel: [S; 3],
    ) -> BallContacts<S> {
        let i = self.inner_contact(rings, geometry, vel);
        let o = self.outer_contact(rings, geometry, vel);
        BallContacts {
            force: (i.on_ball.0 + o.on_ball.0, i.on_ball.1 + o.on_ball.1),
            torque: i.torque_on_ball + o.torque_on_ball,
            on_inner: (-i.on_ball.0, -i.on_ball.1),
            on_outer: (-o.on_ball.0, -o.on_ball.1),
            q_inner: i.normal,
            q_outer: o.normal,
            delta_inner: geometry.delta_inner,
            delta_outer: geometry.delta_outer,
            rate_inner: i.rate,
            rate_outer: o.rate,
            traction_inner: i.traction,
            traction_outer: o.traction,
            slip_inner: i.slip,
            slip_outer: o.slip,
        }
    }

    /// The ball–inner-race contact: Hertz force with damping along the normal n, traction
    /// μ(u_ball, u_race)·Q along the tangent against the slip of the entrainment speeds.
    #[inline]
    pub(crate) fn inner_contact<S: Scalar>(
        &self,
        rings: &Rings<S>,
        geometry: &ContactGeometry<S>,
        vel: [S; 3],
    ) -> ContactForce<S> {
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let ri = self.geometry.inner_raceway_diameter_m() / 2.0;
        let (_, _, vxi, vyi) = rings.inner;
        let [vxb, vyb, wb] = vel;
        let (nx, ny) = geometry.n;
        let (tx, ty) = (-ny, nx);
        let (rvx, rvy) = (vxb - vxi, vyb - vyi);
        let rho_dot = rvx * nx + rvy * ny;
        let mut out = ContactForce::open(-rho_dot);
        out.normal = self.normal_force(self.inner.stiffness, geometry.delta_inner, -rho_dot);
        let q_i = out.normal;
        if q_i.re() > 0.0 {
            // Surface speeds relative to the contact point, which sits on the raceway
            // (radius ρ − r_b about the ring centre) and follows the ball round: the
            // traction law sees entrainment speeds, not absolute ones.
            let ring_t = vxi * tx + vyi * ty;
            let u_contact = ring_t + (rvx * tx + rvy * ty) * geometry.inner_follow;
            let u_race = ring_t + rings.inner_speed * ri - u_contact;
            let u_ball = vxb * tx + vyb * ty - wb * rb - u_contact;
            let traction = self.traction.coefficient(u_ball, u_race) * q_i;
            out.traction = traction;
            out.slip = u_ball - u_race;
            out.on_ball = (q_i * nx - traction * tx, q_i * ny - traction * ty);
            out.torque_on_ball = traction * rb;
        }
        out
    }

    /// The ball–outer-race contact, as [`Self::inner_contact`] with the normal m.
    #[inline]
    pub(crate) fn outer_contact<S: Scalar>(
        &self,
        rings: &Rings<S>,
        geometry: &ContactGeometry<S>,
        vel: [S; 3],
    ) -> ContactForce<S> {
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let (_, _, vxo, vyo) = rings.outer;
        let [vxb, vyb, wb] = vel;
        let (mx, my) = geometry.m;
        let (t2x, t2y) = (-my, mx);
        let (svx, svy) = (vxb - vxo, vyb - vyo);
        let s_dot = svx * mx + svy * my;
        let mut out = ContactForce::open(s_dot);
        out.normal = self.normal_force(self.outer.stiffness, geometry.delta_outer, s_dot);
        let q_o = out.normal;
        if q_o.re() > 0.0 {
            let ring_t = vxo * t2x + vyo * t2y;
            let u_contact = ring_t + (svx * t2x + svy * t2y) * geometry.outer_follow;
            let u_outer = ring_t - u_contact;
            let u_ball = vxb * t2x + vyb * t2y + wb * rb - u_contact;
            let traction = self.traction.coefficient(u_ball, u_outer) * q_o;
            out.traction = traction;
            out.slip = u_ball - u_outer;
            out.on_ball = (-q_o * mx - traction * t2x, -q_o * my - traction * t2y);
            out.torque_on_ball = -(traction * rb);
        }
        out
    }

    /// ∂(ẍ, ÿ, θ̈)/∂(ẋ, ẏ, θ̇) of one ball, in closed form: the contact damping and the
    /// traction, differentiated through the entrainment speeds of [`Self::ball_forces`].
    pub(crate) fn ball_velocity_jacobian(
        &self,
        rings: &Rings<f64>,
        geometry: &ContactGeometry<f64>,
        vel: [f64; 3],
    ) -> [[f64; 3]; 3] {
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let ri = self.geometry.inner_raceway_diameter_m() / 2.0;
        let (_, _, vxi, vyi) = rings.inner;
        let (_, _, vxo, vyo) = rings.outer;
        let [vxb, vyb, wb] = vel;
        // Rows: force x, force y, torque; columns: ẋ, ẏ, θ̇.
        let mut d = [[0.0; 3]; 3];
        let mut add = |normal: (f64, f64),
                       tangent: (f64, f64),
                       sign: f64,
                       q: f64,
                       mu: f64,
                       dq: [f64; 3],
                       dmu: [f64; 3]| {
            // F = sign·Q n − T t, τ = sign·T r_b with T = μ Q.
            for j in 0..3 {
                let dt = q * dmu[j] + mu * dq[j];
                d[0][j] += sign * normal.0 * dq[j] - tangent.0 * dt;
                d[1][j] += sign * normal.1 * dq[j] - tangent.1 * dt;
                d[2][j] += sign * rb * dt;
            }
        };
        let damping = 1.5 * self.config.contact_damping_s;
        let (nx, ny) = geometry.n;
        let (tx, ty) = (-ny, nx);
        let (rvx, rvy) = (vxb - vxi, vyb - vyi);
        let q_i = self.normal_force(
            self.inner.stiffness,
            geometry.delta_inner,
            -(rvx * nx + rvy * ny),
        );
        if q_i > 0.0 {
            let c = damping * self.inner.stiffness * geometry.delta_inner.sqrt();
            let dq = [-c * nx, -c * ny, 0.0];
            let ring_t = vxi * tx + vyi * ty;
            let follow = geometry.inner_follow;
            let u_contact = ring_t + (rvx * tx + rvy * ty) * follow;
            let u_race = ring_t + rings.inner_speed * ri - u_contact;
            let u_ball = vxb * tx + vyb * ty - wb * rb - u_contact;
            let mu = self.traction.coefficient(u_ball, u_race);
            let (m1, m2) = self.traction.slopes(u_ball, u_race);
            // ∂u_ball/∂v = t (1 − follow), ∂u_ball/∂ω = −r_b; ∂u_race/∂v = −t follow.
            let dv = m1 * (1.0 - follow) - m2 * follow;
            let dmu = [dv * tx, dv * ty, -m1 * rb];
            add((nx, ny), (tx, ty), 1.0, q_i, mu, dq, dmu);
        }
        let (mx, my) = geometry.m;
        let (t2x, t2y) = (-my, mx);
        let (svx, svy) = (vxb - vxo, vyb - vyo);
        let q_o = self.normal_force(
            self.outer.stiffness,
            geometry.delta_outer,
            svx * mx + svy * my,
        );
        if q_o > 0.0 {
            let c = damping * self.outer.stiffness * geometry.delta_outer.sqrt();
            let dq = [c * mx, c * my, 0.0];
            let ring_t = vxo * t2x + vyo * t2y;
            let follow = geometry.outer_follow;
            let u_contact = ring_t + (svx * t2x + svy * t2y) * follow;
            let u_outer = ring_t - u_contact;
            let u_ball = vxb * t2x + vyb * t2y + wb * rb - u_contact;
            let mu = self.traction.coefficient(u_ball, u_outer);
            let (m1, m2) = self.traction.slopes(u_ball, u_outer);
            let dv = m1 * (1.0 - follow) - m2 * follow;
            let dmu = [dv * t2x, dv * t2y, m1 * rb];
            add((mx, my), (t2x, t2y), -1.0, q_o, mu, dq, dmu);
        }
        let (m, j) = (self.ball_mass, self.ball_inertia);
        [
            [d[0][0] / m, d[0][1] / m, d[0][2] / m],
            [d[1][0] / m, d[1][1] / m, d[1][2] / m],
            [d[2][0] / j, d[2][1] / j, d[2][2] / j],
        ]
    }

    /// Ball `k`'s accelerations (ẍ, ÿ, θ̈) from its contacts and gravity.
    #[inline]
    pub(crate) fn ball_acceleration<S: Scalar>(&self, c: &BallContacts<S>) -> [S; 3] {
        let g = if self.config.gravity { G } else { 0.0 };
        [
            c.force.0 / self.ball_mass,
            c.force.1 / self.ball_mass - g,
            c.torque / self.ball_inertia,
        ]
    }

    /// Derivatives and, if `contacts` is given, per ball [Q_inner, Q_outer, δ_inner, δ_outer].
    /// Also returns the outer ring's acceleration (vertical, horizontal).
    fn evaluate<S: Scalar>(
        &self,
        x: &[S],
        p: &[S],
        dx: &mut [S],
        mut contacts: Option<&mut [S]>,
    ) -> (S, S) {
        let rings = self.rings(x, p);
        let mut fi = (S::zero(), S::zero()); // force on the inner ring
        let mut fo = (S::zero(), S::zero()); // force on the outer ring
        for k in 0..self.balls() {
            let b = Self::ball_index(k);
            let c = self.ball_contacts(
                k,
                &rings,
                [x[b], x[b + 1], x[b + 2]],
                [x[b + 3], x[b + 4], x[b + 5]],
            );
            fi = (fi.0 + c.on_inner.0, fi.1 + c.on_inner.1);
            fo = (fo.0 + c.on_outer.0, fo.1 + c.on_outer.1);
            let a = self.ball_acceleration(&c);
            dx[b] = x[b + 3];
            dx[b + 1] = x[b + 4];
            dx[b + 2] = x[b + 5];
            dx[b + 3] = a[0];
            dx[b + 4] = a[1];
            dx[b + 5] = a[2];
            if let Some(out) = contacts.as_deref_mut() {
                out[4 * k] = c.q_inner;
                out[4 * k + 1] = c.q_outer;
                out[4 * k + 2] = c.delta_inner;
                out[4 * k + 3] = c.delta_outer;
            }
        }
        self.cage_derivatives(x, dx);
        self.ring_derivatives(x, p, &rings, fi, fo, dx)
    }

    /// The first four outputs: the housing's acceleration (vertical, horizontal), as
    /// [`Self::ring_derivatives`] returns it, and its displacement (vertical, horizontal).
    #[inline]
    pub(crate) fn housing_outputs<S: Scalar>(&self, x: &[S], acceleration: (S, S), y: &mut [S]) {
        let o = self.outer_index();
        y[0] = acceleration.0;
        y[1] = acceleration.1;
        y[2] = x[o + 1];
        y[3] = x[o];
    }

    /// The force the outer ring exerts on its seat through the housing spring and damper
    /// (vertical, horizontal) (N; up and towards +x positive): k x_o + c ẋ_o, the static
    /// load included.
    ///
    /// # Errors
    ///
    /// [`BearingError::StateLength`] unless `x` has the model's number of states.
    pub fn housing_force(&self, x: &[f64]) -> Result<(f64, f64), BearingError> {
        let expected = self.n_states();
        if x.len() != expected {
            return Err(BearingError::StateLength {
                expected,
                found: x.len(),
            });
        }
        Ok(self.seat_force_of(x))
    }

    /// [`Self::housing_force`] of a state the integrator hands (of the model's length).
    pub(crate) fn seat_force_of(&self, x: &[f64]) -> (f64, f64) {
        let o = self.outer_index();
        seat_force(&self.config, &x[o..o + 4])
    }

    /// The rings' derivatives from the balls' total forces on them, `fi` on the inner and
    /// `fo` on the outer ring; returns the outer ring's acceleration (vertical, horizontal).
    #[inline]
    pub(crate) fn ring_derivatives<S: Scalar>(
        &self,
        x: &[S],
        p: &[S],
        rings: &Rings<S>,
        fi: (S, S),
        fo: (S, S),
        dx: &mut [S],
    ) -> (S, S) {
        dx[4] = rings.inner_speed;
        ring_motion(&self.config, p[0], x, self.outer_index(), fi, fo, dx)
    }

    /// Absolute tolerances per state for the integrators, times `scale`: 10⁻¹⁰ m on the
    /// inner ring's and the balls' positions (10⁻⁴ of a micrometre contact deflection),
    /// 10⁻⁵ m/s on their velocities, 10⁻⁶ rad on angles and 10⁻² rad/s on ball spins
    /// (4·10⁻⁵ m/s of surface speed). The outer ring carries the output, the housing
    /// acceleration k x / m: 10⁻¹³ m on its displacement (0.06 m/s² of acceleration at the
    /// Table 1 housing) and 10⁻⁸ m/s on its velocity, which is what sets the step in the
    /// ringing after a fault impact (`examples/bearing_solver_accuracy.rs`: at 7.8·10⁻⁸ m/s,
    /// the velocity that balances the two in the housing mode's energy, the impact windows'
    /// errors grow fivefold).
    pub fn absolute_tolerances(&self, scale: f64) -> Vec<f64> {
        let mut atol = vec![1e-10, 1e-10, 1e-5, 1e-5, 1e-6];
        for _ in 0..self.balls() {
            atol.extend_from_slice(&[1e-10, 1e-10, 1e-6, 1e-5, 1e-5, 1e-2]);
        }
        atol.extend_from_slice(&[1e-13, 1e-13, 1e-8, 1e-8]);
        if self.config.cage.is_some() {
            // The cage: 10⁻⁶ rad (2·10⁻⁸ m at a 40 mm pitch circle), 10⁻³ rad/s.
            atol.extend_from_slice(&[1e-6, 1e-3]);
        }
        atol.iter().map(|a| a * scale).collect()
    }

    /// A consistent start: balls on the pitch circle (ball 0 at the bottom, in the load
    /// direction) orbiting at the cage speed and spinning to roll without slip, the rings
    /// displaced by their static deflections (quasi-static solution of the radial load).
    ///
    /// # Errors
    ///
    /// As [`crate::radial_load_distribution`].
    pub fn rolling_start(&self) -> Result<Vec<f64>, BearingError> {
        let z = self.balls();
        let mut x = vec![0.0; self.n_states()];
        let g = if self.config.gravity { G } else { 0.0 };
        let total =
            self.config.radial_load_n + g * (self.config.inner_mass_kg + z as f64 * self.ball_mass);
        let sag = total / self.config.housing_stiffness_n_m.0;
        let stiffness = crate::hertz::series_stiffness(self.inner.stiffness, self.outer.stiffness);
        let clearance = self.geometry.diametral_clearance_m();
        let ring = if total <= 0.0 {
            0.0
        } else if z < 3 {
            // The one-ball (or two-ball) bearing of model studies: the ball at the bottom
            // carries the whole load, δ = (W/K)^{2/3} beyond the radial clearance.
            0.5 * clearance + (total / stiffness).powf(2.0 / 3.0)
        } else {
            crate::load_distribution::solve(z, stiffness, clearance, total, 0.0)?.displacement_m
        };
        let o = self.outer_index();
        x[o + 1] = -sag;
        x[1] = -sag - ring;
        let wi = self.shaft_rad_s();
        let rb = self.geometry.ball_diameter_m() / 2.0;
        let ri = self.geometry.inner_raceway_diameter_m() / 2.0;
        let ro = self.geometry.outer_raceway_diameter_m() / 2.0;
        // Rolling at both contacts with the outer ring fixed: the ball surface is at rest at
        // the outer contact (v_c + ω_b r_b = 0) and moves with the inner ring at the inner
        // one (v_c − ω_b r_b = ωᵢ Rᵢ), so v_c = ωᵢ Rᵢ/2 and the orbit (cage) speed is
        // ω_c = ωᵢ Rᵢ/(Rᵢ + Rₒ) = ωᵢ (1 − d/D)/2, the FTF.
        let orbit_radius = 0.5 * (ri + ro);
        let wc = wi * ri / (ri + ro);
        let spin = -(wc * orbit_radius) / rb;
        for k in 0..z {
            let b = Self::ball_index(k);
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / z as f64;
            // On the pitch circle about the outer-ring centre: the loaded balls then take
            // the inner ring's static displacement as contact deflection.
            x[b] = orbit_radius * a.cos();
            x[b + 1] = -sag + orbit_radius * a.sin();
            x[b + 2] = 0.0;
            x[b + 3] = -wc * orbit_radius * a.sin();
            x[b + 4] = wc * orbit_radius * a.cos();
            x[b + 5] = spin;
        }
        if let Some(c) = self.cage_index() {
            // Every ball centred in its pocket, the cage turning with them.
            x[c] = -std::f64::consts::FRAC_PI_2;
            x[c + 1] = wc;
        }
        Ok(x)
    }
}

impl<T: TractionLaw> BearingModel<T> {
    /// Checks a state, parameter and (when given) output vector's lengths against the
    /// model's (the public functions outside the `System` contract return this error
    /// instead of panicking on a slice index).
    pub(crate) fn check_lengths(
        &self,
        x: &[f64],
        p: &[f64],
        y: Option<usize>,
    ) -> Result<(), BearingError> {
        let check = |expected: usize, found: usize| {
            if expected == found {
                Ok(())
            } else {
                Err(BearingError::StateLength { expected, found })
            }
        };
        check(self.n_states(), x.len())?;
        check(self.n_params(), p.len())?;
        if let Some(n) = y {
            check(self.n_outputs(), n)?;
        }
        Ok(())
    }
}

impl<T: TractionLaw> System for BearingModel<T> {
    fn n_states(&self) -> usize {
        9 + 6 * self.balls() + if self.config.cage.is_some() { 2 } else { 0 }
    }
    fn n_params(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        4 + 4 * self.balls()
    }
    fn rhs<S: Scalar>(&self, _t: S, x: &[S], p: &[S], dx: &mut [S]) {
        self.evaluate(x, p, dx, None);
    }
    fn output<S: Scalar>(&self, _t: S, x: &[S], p: &[S], y: &mut [S]) {
        let mut dx: smallvec::SmallVec<[S; 96]> =
            smallvec::SmallVec::from_elem(S::zero(), self.n_states());
        let acceleration = self.evaluate(x, p, &mut dx, Some(&mut y[4..]));
        self.housing_outputs(x, acceleration, y);
    }
    fn default_params(&self) -> Vec<f64> {
        vec![self.config.radial_load_n, self.config.shaft_hz]
    }
    fn initial_state(&self) -> Vec<f64> {
        self.rolling_start()
            .unwrap_or_else(|_| vec![0.0; self.n_states()])
    }
    fn state_names(&self) -> Vec<String> {
        let mut n: Vec<String> = ["inner_x", "inner_y", "inner_vx", "inner_vy", "inner_angle"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for k in 0..self.balls() {
            for q in ["x", "y", "angle", "vx", "vy", "spin"] {
                n.push(format!("ball{k}_{q}"));
            }
        }
        n.extend(
            ["outer_x", "outer_y", "outer_vx", "outer_vy"]
                .iter()
                .map(|s| s.to_string()),
        );
        if self.config.cage.is_some() {
            n.extend(["cage_angle".to_string(), "cage_speed".to_string()]);
        }
        n
    }
    fn param_names(&self) -> Vec<String> {
        vec!["radial_load_n".into(), "shaft_hz".into()]
    }
    fn output_names(&self) -> Vec<String> {
        output_names(self.balls())
    }
}

/// The outputs of a bearing with `balls` balls: the housing's acceleration and displacement
/// (vertical, horizontal), then per ball its contacts' loads and deflections.
pub(crate) fn output_names(balls: usize) -> Vec<String> {
    let mut n: Vec<String> = ["accel_v", "accel_h", "disp_v", "disp_h"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for k in 0..balls {
        for q in ["q_inner", "q_outer", "delta_inner", "delta_outer"] {
            n.push(format!("ball{k}_{q}"));
        }
    }
    n
}

/// Normal force of a Hertz contact of stiffness `k` (N/m^{3/2}) with damping c = ζ dF/dδ
/// (`zeta` in s), for deflection `delta` (m) and its rate `rate` (m/s); no tension.
#[inline]
pub(crate) fn hertz_with_damping<S: Scalar>(k: f64, zeta: f64, delta: S, rate: S) -> S {
    if delta.re() <= 0.0 {
        return S::zero();
    }
    let root = delta.sqrt();
    let elastic = delta * root * k;
    let damping = root * (1.5 * k * zeta) * rate;
    (elastic + damping).max(S::zero())
}

/// The rings' translations under the balls' forces `fi` on the inner and `fo` on the outer
/// ring (N), the radial `load` (N, downwards) on the inner ring, gravity and the housing of
/// `config`: the inner ring's (x, y, ẋ, ẏ) at `x[0..4]`, the outer ring's at `x[o..o + 4]`,
/// their derivatives written to the same places of `dx`. Returns the outer ring's
/// acceleration (vertical, horizontal).
#[inline]
pub(crate) fn ring_motion<S: Scalar>(
    config: &BearingModelConfig,
    load: S,
    x: &[S],
    o: usize,
    fi: (S, S),
    fo: (S, S),
    dx: &mut [S],
) -> (S, S) {
    let g = if config.gravity { G } else { 0.0 };
    let mi = config.inner_mass_kg;
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = fi.0 / mi;
    dx[3] = (fi.1 - load) / mi - g;
    let (xo, yo, vxo, vyo) = (x[o], x[o + 1], x[o + 2], x[o + 3]);
    let (kv, kh) = config.housing_stiffness_n_m;
    let (cv, ch) = config.housing_damping_n_s_m;
    let mo = config.outer_mass_kg;
    let ax = (fo.0 - xo * kh - vxo * ch) / mo;
    let ay = (fo.1 - yo * kv - vyo * cv) / mo - g;
    dx[o] = vxo;
    dx[o + 1] = vyo;
    dx[o + 2] = ax;
    dx[o + 3] = ay;
    (ay, ax)
}

/// The force of an outer ring with state `ring` = (x, y, ẋ, ẏ) on its seat through the
/// housing spring and damper of `config` (vertical, horizontal) (N).
pub(crate) fn seat_force(config: &BearingModelConfig, ring: &[f64]) -> (f64, f64) {
    let (kv, kh) = config.housing_stiffness_n_m;
    let (cv, ch) = config.housing_damping_n_s_m;
    (kv * ring[1] + cv * ring[3], kh * ring[0] + ch * ring[2])
}
