//! The bearing as the vector bond graph of the dissertation's fig. 11–12, built with
//! bondgraph-core's engine: a diamond per body (inner ring, balls, outer ring), two
//! nonlinear contact fields per ball between them, the housing's C and R on the outer
//! ring, weights and the radial load as effort sources and the shaft speed as a flow
//! source on the inner ring's rotation.
//!
//! ```text
//!  Se:−W_i, Se:−F_r ─→ 1_v_inner ─→ I:m_i            Se:−W_b ─→ 1_v_ball ─→ I:m_b         1_v_outer ─→ I:m_o, C:K_h, R:C_h
//!                        │                                        │    │                    ↑   ←─ Se:−W_o
//!  Sf:Ω ─→ 1_w_inner ────┴──→ R:inner contact ←─────────────────────┘    └──→ R:outer contact ┘
//!                                            ←── 1_w_ball ─→ I:J_b ──→
//! ```
//!
//! Each contact is a multiport R field in resistance causality whose law is the model's
//! Hertz force with damping and traction (eq. 14), modulated by the positions (the flow
//! integrals of the bodies' velocities, and for the outer ring the housing spring's
//! displacement): it receives the velocities of the bodies it touches and returns the
//! forces and moments they exert on it. Its efforts are those of
//! [`BearingModel`]'s `inner_contact`/`outer_contact`, the geometry (normals, deflections,
//! fault drops) that of its `ball_geometry`, so the compiled graph is the same dynamics in
//! the states (momenta, positions) of a bond graph.
//!
//! States: inner ring p (2), x (2), θ; per ball p (2), angular momentum, x (2), θ; outer
//! ring p (2), x (2) (the housing spring's displacement). Parameters: [radial load (N),
//! shaft speed (Hz)], as the model's.

use std::sync::Arc;

use bondgraph_core::bond_graph::{
    BondGraph, Entry, Law, LawContext, Modulus, PlanarBody, Quantity, ResistorCausality,
};
use bondgraph_core::Scalar;

use crate::dynamics::{BearingModel, Rings, G};
use crate::error::BearingError;
use crate::traction::TractionLaw;

/// Where a contact law finds the positions of the bodies it touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContactStates {
    /// Inner ring x (y follows).
    pub inner_position: usize,
    /// Inner ring angle.
    pub inner_angle: usize,
    /// Ball x (y follows).
    pub ball_position: usize,
    /// Ball angle.
    pub ball_angle: usize,
    /// Outer ring x (y follows).
    pub outer_position: usize,
}

/// The contact laws of a bearing's bond graph.
#[derive(Debug, Clone)]
pub enum BearingLaw<T> {
    /// Ball `ball` on the inner race. Flows [v_inner (2), ω_inner, v_ball (2), ω_ball].
    Inner {
        /// The model whose contact law this is.
        model: Arc<BearingModel<T>>,
        /// The ball.
        ball: usize,
        /// Position states.
        states: ContactStates,
    },
    /// Ball `ball` on the outer race. Flows [v_ball (2), ω_ball, v_outer (2)].
    Outer {
        /// The model whose contact law this is.
        model: Arc<BearingModel<T>>,
        /// The ball.
        ball: usize,
        /// Position states.
        states: ContactStates,
    },
}

impl<T: TractionLaw> BearingModel<T> {
    fn rings_from<S: Scalar>(
        &self,
        x: &[S],
        s: &ContactStates,
        inner_vel: (S, S),
        outer_vel: (S, S),
        inner_speed: S,
    ) -> Rings<S> {
        let (i, o) = (s.inner_position, s.outer_position);
        Rings {
            inner: (x[i], x[i + 1], inner_vel.0, inner_vel.1),
            outer: (x[o], x[o + 1], outer_vel.0, outer_vel.1),
            inner_speed,
            inner_turn: self.inner_turn(x[s.inner_angle]),
        }
    }
}

impl<T: TractionLaw + Clone + std::fmt::Debug + Send + Sync> Law for BearingLaw<T> {
    fn eval<S: Scalar>(&self, ctx: &LawContext<'_, S>, f: &[S], e: &mut [S]) {
        let x = ctx.x;
        match self {
            BearingLaw::Inner {
                model,
                ball,
                states,
            } => {
                let rings = model.rings_from(x, states, (f[0], f[1]), (S::zero(), S::zero()), f[2]);
                let b = states.ball_position;
                let pos = [x[b], x[b + 1], x[states.ball_angle]];
                let geometry = model.ball_geometry(*ball, &rings, pos);
                let c = model.inner_contact(&rings, &geometry, [f[3], f[4], f[5]]);
                let ri = model.geometry().inner_raceway_diameter_m() / 2.0;
                // Efforts: what the bodies exert on the contact, the opposite of what it
                // exerts on them. The ring takes −F_ball and the traction's moment r_i μQ.
                e[0] = c.on_ball.0;
                e[1] = c.on_ball.1;
                e[2] = -(c.traction * ri);
                e[3] = -c.on_ball.0;
                e[4] = -c.on_ball.1;
                e[5] = -c.torque_on_ball;
            }
            BearingLaw::Outer {
                model,
                ball,
                states,
            } => {
                let rings =
                    model.rings_from(x, states, (S::zero(), S::zero()), (f[3], f[4]), S::zero());
                let b = states.ball_position;
                let pos = [x[b], x[b + 1], x[states.ball_angle]];
                let geometry = model.ball_geometry(*ball, &rings, pos);
                let c = model.outer_contact(&rings, &geometry, [f[0], f[1], f[2]]);
                e[0] = -c.on_ball.0;
                e[1] = -c.on_ball.1;
                e[2] = -c.torque_on_ball;
                e[3] = c.on_ball.0;
                e[4] = c.on_ball.1;
            }
        }
    }
    fn name(&self) -> String {
        match self {
            BearingLaw::Inner { ball, .. } => format!("inner_contact_{ball}"),
            BearingLaw::Outer { ball, .. } => format!("outer_contact_{ball}"),
        }
    }
}

impl<T: TractionLaw + Clone + std::fmt::Debug + Send + Sync> BearingModel<T> {
    /// The bearing's bond graph (fig. 11 for one ball, fig. 12 for Z). Sensors: the outer
    /// ring's inertial force (N: m_o × acceleration, vertical then horizontal) and its
    /// displacement (m, vertical then horizontal). It is the dissertation's model: a cage
    /// ([`crate::cage`], `BearingModelConfig::cage`) is not in it, so for a model with one
    /// the graph is its cage-less counterpart (and [`BearingModel::to_bond_graph_state`]
    /// drops the cage's two states).
    pub fn bond_graph(&self) -> BondGraph<BearingLaw<T>> {
        let model = Arc::new(self.clone());
        let cfg = self.config();
        let gravity = if cfg.gravity { G } else { 0.0 };
        let mut g = BondGraph::new();
        let load = g.param("radial_load_n", cfg.radial_load_n);
        let shaft = g.param("shaft_hz", cfg.shaft_hz);

        // Inner ring: translation with its weight and the load, prescribed rotation.
        let mi = cfg.inner_mass_kg;
        let v_inner = g.one_named("1_v_inner");
        let inner_mass = g.inverse_inertia(
            "m_inner",
            Modulus::diagonal(vec![Entry::Const(1.0 / mi); 2]),
        );
        let b = g.vector_bond(v_inner, inner_mass, 2);
        let inner_position = g.integrate_flow("x_inner", b, 2).start;
        let weight = g.effort_source(
            "W_inner",
            vec![Entry::Const(0.0), Entry::Const(-mi * gravity)],
        );
        g.vector_bond(weight, v_inner, 2);
        let radial = g.effort_source(
            "F_radial",
            vec![
                Entry::Const(0.0),
                Entry::Param {
                    id: load,
                    scale: -1.0,
                },
            ],
        );
        g.vector_bond(radial, v_inner, 2);
        let w_inner = g.one_named("1_w_inner");
        let speed = g.flow_source(
            "shaft",
            vec![Entry::Param {
                id: shaft,
                scale: std::f64::consts::TAU,
            }],
        );
        let sb = g.bond(speed, w_inner);
        let inner_angle = g.integrate_flow("theta_inner", sb, 1).start;

        // Balls.
        let (mb, jb) = self.ball_mass_and_inertia();
        let balls: Vec<PlanarBody> = (0..self.balls())
            .map(|k| {
                let body = PlanarBody::add(&mut g, &format!("ball{k}"), mb, jb);
                let w = g.effort_source(
                    &format!("W_ball{k}"),
                    vec![Entry::Const(0.0), Entry::Const(-mb * gravity)],
                );
                g.vector_bond(w, body.translation, 2);
                body
            })
            .collect();

        // Outer ring in its housing.
        let mo = cfg.outer_mass_kg;
        let (kv, kh) = cfg.housing_stiffness_n_m;
        let (cv, ch) = cfg.housing_damping_n_s_m;
        let v_outer = g.one_named("1_v_outer");
        let outer_mass = g.inverse_inertia(
            "m_outer",
            Modulus::diagonal(vec![Entry::Const(1.0 / mo); 2]),
        );
        let mass_bond = g.vector_bond(v_outer, outer_mass, 2);
        let housing = g.stiffness(
            "K_housing",
            Modulus::diagonal(vec![Entry::Const(kh), Entry::Const(kv)]),
        );
        g.vector_bond(v_outer, housing, 2);
        let outer_position = g.states_of(housing).expect("C has states").start;
        let damping = g.resistor_matrix(
            "C_housing",
            Modulus::diagonal(vec![Entry::Const(ch), Entry::Const(cv)]),
        );
        g.vector_bond(v_outer, damping, 2);
        let weight = g.effort_source(
            "W_outer",
            vec![Entry::Const(0.0), Entry::Const(-mo * gravity)],
        );
        g.vector_bond(weight, v_outer, 2);

        // Two contacts per ball.
        for (k, body) in balls.iter().enumerate() {
            let states = ContactStates {
                inner_position,
                inner_angle,
                ball_position: body.position.start,
                ball_angle: body.angle,
                outer_position,
            };
            let inner = g.resistor_law(
                &format!("inner_contact{k}"),
                6,
                ResistorCausality::Resistance,
                BearingLaw::Inner {
                    model: model.clone(),
                    ball: k,
                    states,
                },
            );
            g.vector_bond(v_inner, inner, 2);
            g.bond(w_inner, inner);
            g.vector_bond(body.translation, inner, 2);
            g.bond(body.rotation, inner);
            let outer = g.resistor_law(
                &format!("outer_contact{k}"),
                5,
                ResistorCausality::Resistance,
                BearingLaw::Outer {
                    model: model.clone(),
                    ball: k,
                    states,
                },
            );
            g.vector_bond(body.translation, outer, 2);
            g.bond(body.rotation, outer);
            g.vector_bond(v_outer, outer, 2);
        }
        g.sensor("outer_force_v", mass_bond, Quantity::Effort, 1);
        g.sensor("outer_force_h", mass_bond, Quantity::Effort, 0);
        g.state_sensor("disp_v", outer_position + 1);
        g.state_sensor("disp_h", outer_position);
        g
    }
}

impl<T: TractionLaw> BearingModel<T> {
    /// The model's state (positions, velocities) as the bond graph's (momenta and
    /// positions, in the order of [`BearingModel::bond_graph`]; a cage's angle and speed,
    /// which the graph has not, are left out).
    ///
    /// # Errors
    ///
    /// [`BearingError::StateLength`] unless `x` has the model's number of states.
    pub fn to_bond_graph_state(&self, x: &[f64]) -> Result<Vec<f64>, BearingError> {
        use bondgraph_core::System;
        if x.len() != self.n_states() {
            return Err(BearingError::StateLength {
                expected: self.n_states(),
                found: x.len(),
            });
        }
        let cfg = self.config();
        let (mi, mo) = (cfg.inner_mass_kg, cfg.outer_mass_kg);
        let (mb, jb) = self.ball_mass_and_inertia();
        let mut y = vec![mi * x[2], mi * x[3], x[0], x[1], x[4]];
        for k in 0..self.balls() {
            let b = Self::ball_index(k);
            y.extend_from_slice(&[
                mb * x[b + 3],
                mb * x[b + 4],
                jb * x[b + 5],
                x[b],
                x[b + 1],
                x[b + 2],
            ]);
        }
        let o = self.outer_index();
        y.extend_from_slice(&[mo * x[o + 2], mo * x[o + 3], x[o], x[o + 1]]);
        Ok(y)
    }
}
