//! The bearing's right-hand side for `f64` states with the balls evaluated [`LANES`] at a
//! time in SIMD lanes: the same equations as `System::rhs`, written once more in a form a
//! compiler vectorises ([`Lanes`] arithmetic, branches as selects, `exp` as a polynomial),
//! and run through [`pulp::Arch::dispatch`], which compiles it for the widest instruction
//! set the processor has (AVX2 and FMA on current x86-64) and picks it at run time.
//!
//! Why a second form: the generic model is the definition, differentiated by complex steps
//! and dual numbers and shared with the bond graph; but a simulated second of the nine-ball
//! bearing calls it five million times, and in scalar form it is a chain of square roots,
//! divisions and calls into libm's `exp` per ball. `tests/vectorized_rhs.rs` checks this form
//! against `System::rhs` on random states of healthy and faulty bearings.

use bondgraph_core::integrate::Ode;
use bondgraph_core::{CoreError, System};

use crate::dynamics::{BearingModel, BearingModelConfig, Rings, G};
use crate::geometry::BearingGeometry;
use crate::hertz::HertzContact;
use crate::lanes::{Lanes, LANES};
use crate::traction::TractionLaw;

/// The right-hand side's constants, computed with the model (a division per call adds its
/// latency to every evaluation).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Constants {
    rb: f64,
    ri: f64,
    inner_reach: f64,
    outer_reach: f64,
    k_inner: f64,
    k_outer: f64,
    damping_inner: f64,
    damping_outer: f64,
    inv_mass: f64,
    inv_inertia: f64,
    g: f64,
}

impl Constants {
    /// The constants of a model with these parts.
    pub(crate) fn new(
        geometry: &BearingGeometry,
        contacts: (&HertzContact, &HertzContact),
        ball: (f64, f64),
        config: &BearingModelConfig,
    ) -> Self {
        let rb = geometry.ball_diameter_m() / 2.0;
        let ri = geometry.inner_raceway_diameter_m() / 2.0;
        let ro = geometry.outer_raceway_diameter_m() / 2.0;
        let zeta = 1.5 * config.contact_damping_s;
        Self {
            rb,
            ri,
            inner_reach: ri + rb,
            outer_reach: ro - rb,
            k_inner: contacts.0.stiffness,
            k_outer: contacts.1.stiffness,
            damping_inner: zeta * contacts.0.stiffness,
            damping_outer: zeta * contacts.1.stiffness,
            inv_mass: 1.0 / ball.0,
            inv_inertia: 1.0 / ball.1,
            g: if config.gravity { G } else { 0.0 },
        }
    }
}

/// A chunk of balls' accelerations (ẍ, ÿ, θ̈) and their forces on the rings.
#[derive(Debug, Clone, Copy, Default)]
struct ChunkForces {
    accel: [Lanes; 3],
    on_inner: [Lanes; 2],
    on_outer: [Lanes; 2],
    /// Normal loads and deflections, inner and outer, for the outputs.
    loads: [Lanes; 2],
    deflections: [Lanes; 2],
    /// The balls' torques on the cage through their pockets (zero without a cage).
    cage_torque: Lanes,
}

/// What the pocket contacts need per right-hand side: the cage's parameters, the reference
/// direction (cos θ_c, sin θ_c) and its speed.
#[derive(Debug, Clone, Copy)]
struct CageState {
    cage: crate::cage::Cage,
    turn: (f64, f64),
    speed: f64,
}

/// One right-hand side as a [`pulp::WithSimd`] operation: pulp compiles `with_simd` for
/// each instruction set and calls the one the processor has. (A closure would do, but its
/// call shim is not always inlined into the target-feature function, and then nothing is
/// vectorised.)
struct RhsLanes<'a, T> {
    model: &'a BearingModel<T>,
    x: &'a [f64],
    p: &'a [f64],
    dx: &'a mut [f64],
    /// Per ball [Q_inner, Q_outer, δ_inner, δ_outer], for the outputs.
    contacts: Option<&'a mut [f64]>,
}

impl<T: TractionLaw> pulp::WithSimd for RhsLanes<'_, T> {
    type Output = (f64, f64);
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> (f64, f64) {
        // Every vector instruction set pulp dispatches to has fused multiply–adds.
        if S::IS_SCALAR {
            self.model
                .rhs_lanes::<false>(self.x, self.p, self.dx, self.contacts)
        } else {
            self.model
                .rhs_lanes::<true>(self.x, self.p, self.dx, self.contacts)
        }
    }
}

impl<T: TractionLaw> BearingModel<T> {
    /// `System::rhs` for `f64` states, with the balls in SIMD lanes (see the module docs):
    /// equal to it to rounding, and [`crate::simulate()`] integrates this one.
    ///
    /// `x`, `p` and `dx` must have `n_states`, `n_params` and `n_states` entries (the
    /// same contract as `System::rhs`).
    pub fn rhs_f64(&self, x: &[f64], p: &[f64], dx: &mut [f64]) {
        self.arch().dispatch(RhsLanes {
            model: self,
            x,
            p,
            dx,
            contacts: None,
        });
    }

    /// `System::output` for `f64` states by the same vectorised evaluation: housing
    /// acceleration (vertical, horizontal), displacement (vertical, horizontal), then per
    /// ball the inner and outer normal loads and deflections into `y`.
    ///
    /// # Errors
    ///
    /// [`crate::BearingError::StateLength`] unless `x`, `p` and `y` have `n_states`,
    /// `n_params` and `n_outputs` entries.
    pub fn output_f64(
        &self,
        x: &[f64],
        p: &[f64],
        y: &mut [f64],
    ) -> Result<(), crate::BearingError> {
        self.check_lengths(x, p, Some(y.len()))?;
        let mut dx: smallvec::SmallVec<[f64; 96]> = smallvec::smallvec![0.0; x.len()];
        let acceleration = self.arch().dispatch(RhsLanes {
            model: self,
            x,
            p,
            dx: &mut dx,
            contacts: Some(&mut y[4..]),
        });
        self.housing_outputs(x, acceleration, y);
        Ok(())
    }

    #[inline(always)]
    fn rhs_lanes<const FMA: bool>(
        &self,
        x: &[f64],
        p: &[f64],
        dx: &mut [f64],
        mut contacts: Option<&mut [f64]>,
    ) -> (f64, f64) {
        let c = self.lane_constants();
        let rings = self.rings(x, p);
        let inner_speed_r = rings.inner_speed * c.ri;
        let z = self.balls();
        let cage_index = self.cage_index();
        let cage = self
            .config()
            .cage
            .zip(cage_index)
            .map(|(cage, c)| CageState {
                cage,
                turn: (x[c].cos(), x[c].sin()),
                speed: x[c + 1],
            });
        let mut cage_torque = Lanes::default();
        let mut on_inner = [Lanes::default(); 2];
        let mut on_outer = [Lanes::default(); 2];
        let mut start = 0;
        while start < z {
            let count = LANES.min(z - start);
            // Gather the chunk's states; spare lanes repeat the last ball and are masked.
            let mut b = [Lanes::default(); 6];
            for l in 0..LANES {
                let state = ball_slice(x, BearingModel::<T>::ball_index(start + l.min(count - 1)));
                for q in 0..6 {
                    b[q].0[l] = state[q];
                }
            }
            let mut f = self.chunk_forces::<FMA>(c, &rings, inner_speed_r, start, count, &b);
            if let Some(cage) = &cage {
                self.pocket_forces::<FMA>(c, cage, start, count, &b, &mut f);
            }
            for l in 0..count {
                let k = BearingModel::<T>::ball_index(start + l);
                let (out, state) = (&mut dx[k..k + 6], ball_slice(x, k));
                out[..3].copy_from_slice(&state[3..]);
                out[3] = f.accel[0].0[l];
                out[4] = f.accel[1].0[l];
                out[5] = f.accel[2].0[l];
                if let Some(c) = contacts.as_deref_mut() {
                    let j = 4 * (start + l);
                    c[j] = f.loads[0].0[l];
                    c[j + 1] = f.loads[1].0[l];
                    c[j + 2] = f.deflections[0].0[l];
                    c[j + 3] = f.deflections[1].0[l];
                }
            }
            let used = Lanes(std::array::from_fn(|l| if l < count { 1.0 } else { 0.0 }));
            for q in 0..2 {
                on_inner[q] = on_inner[q] + used * f.on_inner[q];
                on_outer[q] = on_outer[q] + used * f.on_outer[q];
            }
            cage_torque = cage_torque + used * f.cage_torque;
            start += LANES;
        }
        let fi = (on_inner[0].sum(), on_inner[1].sum());
        let fo = (on_outer[0].sum(), on_outer[1].sum());
        if let (Some(cage), Some(i)) = (&cage, cage_index) {
            dx[i] = cage.speed;
            dx[i + 1] = cage_torque.sum() / cage.cage.inertia_kg_m2;
        }
        self.ring_derivatives(x, p, &rings, fi, fo, dx)
    }

    /// The pocket contacts of balls `start..start + count` (`crate::cage::pocket_contact` in
    /// lanes): adds the walls' forces to the balls' accelerations in `f` and their torques
    /// on the cage.
    #[inline(always)]
    fn pocket_forces<const FMA: bool>(
        &self,
        c: &Constants,
        cage: &CageState,
        start: usize,
        count: usize,
        b: &[Lanes; 6],
        f: &mut ChunkForces,
    ) {
        let turns = self.pocket_turns();
        let mut ck = Lanes::default();
        let mut sk = Lanes::default();
        for l in 0..LANES {
            let (cos, sin) = turns[start + l.min(count - 1)];
            ck.0[l] = cos;
            sk.0[l] = sin;
        }
        let (c0, s0) = cage.turn;
        // The pocket's direction u and normal u⊥ = (−u_y, u_x).
        let ux = ck * c0 - sk * s0;
        let uy = ck * s0 + sk * c0;
        let [xb, yb, _, vxb, vyb, _] = *b;
        let s = (-uy).fused::<FMA>(xb, ux * yb);
        // Branch-free: the side by the sign bit (a ball exactly on the mid-plane gets the
        // sign of its zero; its penetration is −clearance ≤ 0 either way), the spring on
        // the positive part of the penetration, the damper only in contact.
        let side = s.sign();
        let penetration = s.abs() - cage.cage.clearance_m;
        let zero = Lanes::splat(0.0);
        let in_contact = penetration.select_greater(zero, Lanes::splat(1.0), zero);
        let lever = ux.fused::<FMA>(xb, uy * yb);
        let rate = ((-uy).fused::<FMA>(vxb, ux * vyb) - lever * cage.speed) * side;
        let force = (penetration.max_splat(0.0) * cage.cage.stiffness_n_m)
            .fused::<FMA>(
                Lanes::splat(1.0),
                in_contact * rate * cage.cage.damping_n_s_m,
            )
            .max_splat(0.0);
        let push = force * side * -c.inv_mass;
        f.accel[0] = f.accel[0] + push * -uy;
        f.accel[1] = f.accel[1] + push * ux;
        f.cage_torque = force * side * lever;
    }

    /// The contacts of balls `start..start + count` (states `b`: x, y, θ, ẋ, ẏ, θ̇ per lane),
    /// as `ball_geometry`, `inner_contact` and `outer_contact` of the generic model; one
    /// contact after the other, which keeps fewer values live at a time.
    #[inline(always)]
    fn chunk_forces<const FMA: bool>(
        &self,
        c: &Constants,
        rings: &Rings<f64>,
        inner_speed_r: f64,
        start: usize,
        count: usize,
        b: &[Lanes; 6],
    ) -> ChunkForces {
        let placed = self.placed_faults();
        // The balls' own turn, for the faults on them.
        let mut ball_turn = [(1.0, 0.0); LANES];
        for (l, turn) in ball_turn.iter_mut().enumerate().take(count) {
            if !placed.balls[start + l].is_empty() {
                *turn = (b[2].0[l].cos(), b[2].0[l].sin());
            }
        }
        let traction = self.traction_law();
        let (xi, yi, vxi, vyi) = rings.inner;
        let [xb, yb, _, vxb, vyb, wb] = *b;
        // Inner contact: normal n from the inner-ring centre to the ball, Hertz force with
        // damping, traction μQ against the slip of the entrainment speeds along
        // t = (−n_y, n_x), relative to the contact point (an open contact has Q = 0 and so
        // no traction).
        let (rx, ry) = (xb - xi, yb - yi);
        let r2 = rx.fused::<FMA>(rx, ry * ry);
        let inv_rho = 1.0 / r2.sqrt();
        let rho = r2 * inv_rho;
        let (nx, ny) = (rx * inv_rho, ry * inv_rho);
        let mut drop = Lanes::default();
        if !placed.is_empty() {
            for l in 0..count {
                let n = (nx.0[l], ny.0[l]);
                drop.0[l] = placed.inner.drop(n, rings.inner_turn, c.rb)
                    + placed.balls[start + l].drop((-n.0, -n.1), ball_turn[l], c.rb);
            }
        }
        let (rvx, rvy) = (vxb - vxi, vyb - vyi);
        let delta_i = -rho + c.inner_reach - drop;
        let rate = -rvx.fused::<FMA>(nx, rvy * ny);
        let q_i = hertz::<FMA>(delta_i, rate, c.k_inner, c.damping_inner);
        let ring_t = vxi * -ny + vyi * nx;
        let u_contact = ring_t + (rvx * -ny + rvy * nx) * (-(inv_rho * c.rb) + 1.0);
        let u_race = ring_t + inner_speed_r - u_contact;
        let u_ball = vxb * -ny + vyb * nx - wb * c.rb - u_contact;
        let t_i = traction.coefficient_lanes::<FMA>(u_ball, u_race) * q_i;
        let fi = (
            q_i.fused::<FMA>(nx, t_i * ny),
            q_i.fused::<FMA>(ny, -(t_i * nx)),
        );
        // Outer contact: normal m from the outer-ring centre, tangent t₂ = (−m_y, m_x).
        let (xo, yo, vxo, vyo) = rings.outer;
        let (sx, sy) = (xb - xo, yb - yo);
        let s2 = sx.fused::<FMA>(sx, sy * sy);
        let inv_s = 1.0 / s2.sqrt();
        let s = s2 * inv_s;
        let (mx, my) = (sx * inv_s, sy * inv_s);
        let mut drop = Lanes::default();
        if !placed.is_empty() {
            for l in 0..count {
                let m = (mx.0[l], my.0[l]);
                drop.0[l] = placed.outer.drop(m, (1.0, 0.0), c.rb)
                    + placed.balls[start + l].drop(m, ball_turn[l], c.rb);
            }
        }
        let (svx, svy) = (vxb - vxo, vyb - vyo);
        let delta_o = s - c.outer_reach - drop;
        let rate = svx.fused::<FMA>(mx, svy * my);
        let q_o = hertz::<FMA>(delta_o, rate, c.k_outer, c.damping_outer);
        let ring_t = vxo * -my + vyo * mx;
        let u_contact = ring_t + (svx * -my + svy * mx) * (inv_s * c.rb + 1.0);
        let u_race = ring_t - u_contact;
        let u_ball = vxb * -my + vyb * mx + wb * c.rb - u_contact;
        let t_o = traction.coefficient_lanes::<FMA>(u_ball, u_race) * q_o;
        let fo = (
            t_o.fused::<FMA>(my, -(q_o * mx)),
            (-q_o).fused::<FMA>(my, -(t_o * mx)),
        );
        ChunkForces {
            accel: [
                (fi.0 + fo.0) * c.inv_mass,
                (fi.1 + fo.1) * c.inv_mass - c.g,
                (t_i * c.rb - t_o * c.rb) * c.inv_inertia,
            ],
            on_inner: [-fi.0, -fi.1],
            on_outer: [-fo.0, -fo.1],
            loads: [q_i, q_o],
            deflections: [delta_i, delta_o],
            cage_torque: Lanes::default(),
        }
    }
}

/// Ball k's six states, from its first index `k` (one bounds check instead of six).
#[inline(always)]
fn ball_slice(x: &[f64], k: usize) -> &[f64; 6] {
    x[k..k + 6].try_into().expect("six ball states")
}

/// Hertz contact force K δ^{3/2} + 1.5 ζ K δ^{1/2} δ̇ for δ > 0, clamped at 0 (no tension),
/// with the damping coefficient 1.5 ζ K given as `damping`.
#[inline(always)]
fn hertz<const FMA: bool>(delta: Lanes, rate: Lanes, k: f64, damping: f64) -> Lanes {
    let zero = Lanes::splat(0.0);
    let closed = delta.select_greater(zero, delta, zero);
    let root = closed.sqrt();
    let force = root * closed.fused::<FMA>(Lanes::splat(k), rate * damping);
    // Open (δ ≤ 0) or pulling: no force.
    force.select_greater(zero, force, zero)
}

/// A [`BearingModel`] with fixed parameters as an [`Ode`] evaluated by
/// [`BearingModel::rhs_f64`]: what [`crate::simulate()`] hands to the explicit integrator.
#[derive(Debug, Clone)]
pub struct VectorizedOde<'a, T> {
    model: &'a BearingModel<T>,
    params: Vec<f64>,
}

impl<'a, T: TractionLaw> VectorizedOde<'a, T> {
    /// The model with parameters [radial load (N), shaft speed (Hz)].
    ///
    /// # Errors
    ///
    /// [`CoreError::DimensionMismatch`] or [`CoreError::NonFiniteInput`] for bad parameters.
    pub fn new(model: &'a BearingModel<T>, params: &[f64]) -> Result<Self, CoreError> {
        CoreError::check_len("parameters", model.n_params(), params.len())?;
        CoreError::check_finite("parameters", params)?;
        Ok(Self {
            model,
            params: params.to_vec(),
        })
    }
}

impl<T: TractionLaw> Ode for VectorizedOde<'_, T> {
    fn dimension(&self) -> usize {
        self.model.n_states()
    }
    #[inline]
    fn eval(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.model.rhs_f64(x, &self.params, dx);
    }
}
