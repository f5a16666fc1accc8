//! Element kinds, moduli and the trait of user constitutive laws.

use std::fmt::Debug;

use crate::error::CoreError;
use crate::scalar::Scalar;

/// Index of an element in a [`super::BondGraph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(pub(crate) usize);

/// Index of a bond in a [`super::BondGraph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BondId(pub(crate) usize);

/// Index of a named parameter of a [`super::BondGraph`]: a component of the derived
/// system's parameter vector `p`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParamId(pub(crate) usize);

impl ElementId {
    /// Position of the element in the graph's element list.
    pub fn index(self) -> usize {
        self.0
    }
}

impl BondId {
    /// Position of the bond in the graph's bond list (bonds are numbered from 0).
    pub fn index(self) -> usize {
        self.0
    }
}

impl ParamId {
    /// Position of the parameter in the derived system's parameter vector.
    pub fn index(self) -> usize {
        self.0
    }
}

/// What a user constitutive law sees besides its inputs: time, the full state vector and
/// the full parameter vector of the derived system.
///
/// State indices are known while the graph is built ([`super::BondGraph::states_of`]), so a
/// law that needs a state (a modulating angle, a contact's positions) stores its index.
#[derive(Debug, Clone, Copy)]
pub struct LawContext<'a, S> {
    /// Time (s).
    pub t: S,
    /// States of the derived system.
    pub x: &'a [S],
    /// Parameters of the derived system.
    pub p: &'a [S],
}

/// A user constitutive law, generic over the scalar type so that the derived system can be
/// simulated (`f64`), differentiated by complex step (`Complex64`) and expanded in Taylor
/// series (Lie derivatives) through it.
///
/// A graph holds laws of one type `L`; a model with several nonlinear elements uses an enum
/// with one variant per law. What `input` and `output` hold depends on the element:
///
/// | element | input | output |
/// |---|---|---|
/// | C (field) | displacements q | efforts e |
/// | I (field) | momenta p | flows f |
/// | R (field), resistance causality | flows f | efforts e |
/// | R (field), conductance causality | efforts e | flows f |
/// | Se, Sf | nothing | effort or flow |
/// | modulated TF, GY, R (linear) | nothing | the modulus matrix, row-major |
///
/// Flows and efforts are the element's own: positive when power flows into the element.
///
/// ```
/// use bondgraph_core::bond_graph::{Law, LawContext};
/// use bondgraph_core::Scalar;
///
/// /// A hardening spring e = k q + k₃ q³.
/// #[derive(Debug, Clone)]
/// struct Duffing { k: f64, k3: f64 }
///
/// impl Law for Duffing {
///     fn eval<S: Scalar>(&self, _ctx: &LawContext<'_, S>, q: &[S], e: &mut [S]) {
///         e[0] = q[0] * self.k + q[0].powi(3) * self.k3;
///     }
///     fn name(&self) -> String { "duffing".into() }
/// }
///
/// let ctx = LawContext { t: 0.0, x: &[], p: &[] };
/// let mut e = [0.0];
/// Duffing { k: 2.0, k3: 1.0 }.eval(&ctx, &[2.0], &mut e);
/// assert_eq!(e[0], 12.0);
/// ```
pub trait Law: Clone + Debug + Send + Sync {
    /// Evaluates the law: writes `output` from `input` (see the table above).
    fn eval<S: Scalar>(&self, ctx: &LawContext<'_, S>, input: &[S], output: &mut [S]);

    /// A short name for printed equations (`Φ_name(…)`).
    fn name(&self) -> String;
}

/// The law type of graphs without user laws: it has no values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoLaw {}

impl Law for NoLaw {
    fn eval<S: Scalar>(&self, _ctx: &LawContext<'_, S>, _input: &[S], _output: &mut [S]) {
        match *self {}
    }
    fn name(&self) -> String {
        match *self {}
    }
}

/// One entry of a constant modulus matrix: a number, a parameter or the reciprocal of a
/// parameter, each times a constant factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Entry {
    /// A number.
    Const(f64),
    /// `scale · p[id]`.
    Param {
        /// The parameter.
        id: ParamId,
        /// Constant factor.
        scale: f64,
    },
    /// `scale / p[id]` (a capacitance or a mass entering a stiffness or an inverse inertia).
    InverseParam {
        /// The parameter.
        id: ParamId,
        /// Constant factor.
        scale: f64,
    },
}

impl Entry {
    /// `p[id]`.
    pub fn param(id: ParamId) -> Self {
        Entry::Param { id, scale: 1.0 }
    }

    /// `1 / p[id]`.
    pub fn inverse(id: ParamId) -> Self {
        Entry::InverseParam { id, scale: 1.0 }
    }

    /// The entry times a constant.
    pub fn scaled(self, factor: f64) -> Self {
        match self {
            Entry::Const(v) => Entry::Const(v * factor),
            Entry::Param { id, scale } => Entry::Param {
                id,
                scale: scale * factor,
            },
            Entry::InverseParam { id, scale } => Entry::InverseParam {
                id,
                scale: scale * factor,
            },
        }
    }

    /// The reciprocal entry: 1/v, 1/(s p) = (1/s)/p, 1/(s/p) = p/s.
    pub fn reciprocal(self) -> Self {
        match self {
            Entry::Const(v) => Entry::Const(1.0 / v),
            Entry::Param { id, scale } => Entry::InverseParam {
                id,
                scale: 1.0 / scale,
            },
            Entry::InverseParam { id, scale } => Entry::Param {
                id,
                scale: 1.0 / scale,
            },
        }
    }

    /// Whether the entry is the constant zero (structurally absent).
    pub fn is_zero(&self) -> bool {
        matches!(self, Entry::Const(v) if *v == 0.0)
    }

    /// The value for a parameter vector.
    ///
    /// # Errors
    ///
    /// [`CoreError::IndexOutOfRange`] when the entry names a parameter beyond `p`.
    pub fn value<S: Scalar>(&self, p: &[S]) -> Result<S, CoreError> {
        let get = |id: ParamId| {
            p.get(id.0).copied().ok_or(CoreError::IndexOutOfRange {
                what: "parameter",
                index: id.0,
                len: p.len(),
            })
        };
        Ok(match *self {
            Entry::Const(v) => S::from_f64(v),
            Entry::Param { id, scale } => get(id)? * scale,
            Entry::InverseParam { id, scale } => S::from_f64(scale) / get(id)?,
        })
    }
}

impl From<f64> for Entry {
    fn from(v: f64) -> Self {
        Entry::Const(v)
    }
}

impl From<ParamId> for Entry {
    fn from(id: ParamId) -> Self {
        Entry::param(id)
    }
}

/// A modulus matrix (`rows × cols`): constant entries, or evaluated by a law from time,
/// states and parameters (a modulated element: MTF, MGY, a state-dependent resistance).
#[derive(Debug, Clone)]
pub enum Modulus<L> {
    /// Constant entries, row-major; `Entry::Const(0.0)` entries are structural zeros.
    Matrix {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// Row-major entries.
        entries: Vec<Entry>,
    },
    /// A matrix computed by `law` (no inputs; output row-major).
    Modulated {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The law.
        law: L,
    },
    /// The planar lever arm of a body-fixed point: the 2 × 1 matrix [r_y, −r_x]ᵀ with
    /// r = R(θ) r_body, θ the state `angle_state`: the transformer of a planar rigid
    /// body's diamond, f₂ = −ω ẑ × r, e₁ = −(r × F)_z.
    Arm2d {
        /// Index of the body's angle state.
        angle_state: usize,
        /// The point in body coordinates (m).
        offset: [f64; 2],
    },
}

impl<L> Modulus<L> {
    /// A scalar modulus.
    pub fn scalar(entry: impl Into<Entry>) -> Self {
        Modulus::Matrix {
            rows: 1,
            cols: 1,
            entries: vec![entry.into()],
        }
    }

    /// A diagonal modulus.
    pub fn diagonal(entries: Vec<Entry>) -> Self {
        let n = entries.len();
        let mut all = vec![Entry::Const(0.0); n * n];
        for (k, e) in entries.into_iter().enumerate() {
            all[k * n + k] = e;
        }
        Modulus::Matrix {
            rows: n,
            cols: n,
            entries: all,
        }
    }

    /// A constant matrix from rows of numbers.
    pub fn constant(rows: &[&[f64]]) -> Self {
        let r = rows.len();
        let c = rows.first().map_or(0, |row| row.len());
        Modulus::Matrix {
            rows: r,
            cols: c,
            entries: rows
                .iter()
                .flat_map(|row| row.iter().map(|&v| Entry::Const(v)))
                .collect(),
        }
    }

    /// The shape (rows, columns).
    pub fn shape(&self) -> (usize, usize) {
        match self {
            Modulus::Matrix { rows, cols, .. } | Modulus::Modulated { rows, cols, .. } => {
                (*rows, *cols)
            }
            Modulus::Arm2d { .. } => (2, 1),
        }
    }
}

/// What a source imposes.
#[derive(Debug, Clone)]
pub enum Source<L> {
    /// Constant (or parameter) components.
    Constant(Vec<Entry>),
    /// A time function (or any function of t, x, p) given by a law without inputs.
    Law {
        /// Dimension of the source.
        dim: usize,
        /// The law.
        law: L,
    },
}

/// The constitutive law of a C or I element or field.
#[derive(Debug, Clone)]
pub enum StorageLaw<L> {
    /// Linear: effort = K q (C, K the stiffness matrix) or flow = K p (I, K the inverse
    /// inertia matrix).
    Linear(Modulus<L>),
    /// A user law of dimension `dim` (displacements → efforts, momenta → flows).
    Nonlinear {
        /// Total dimension of the element's ports.
        dim: usize,
        /// The law.
        law: L,
    },
}

/// Which way round a nonlinear resistor's law is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResistorCausality {
    /// e = Φ(f): the resistor receives flow (resistance causality).
    Resistance,
    /// f = Φ(e): the resistor receives effort (conductance causality).
    Conductance,
}

/// The constitutive law of an R element or field.
#[derive(Debug, Clone)]
pub enum ResistorLaw<L> {
    /// e = R f with a (possibly modulated) matrix R: either causality.
    Linear(Modulus<L>),
    /// A user law in a fixed causality.
    Nonlinear {
        /// Total dimension of the element's ports.
        dim: usize,
        /// Which way the law is written.
        causality: ResistorCausality,
        /// The law.
        law: L,
    },
}

/// The element kinds of a bond graph.
#[derive(Debug, Clone)]
pub enum ElementKind<L> {
    /// Effort source Se.
    EffortSource(Source<L>),
    /// Flow source Sf.
    FlowSource(Source<L>),
    /// Capacitive storage C (a field when it has several bonds); state: displacements q.
    Capacitor(StorageLaw<L>),
    /// Inertial storage I (a field when it has several bonds); state: momenta p.
    Inertia(StorageLaw<L>),
    /// Resistor R (a field when it has several bonds).
    Resistor(ResistorLaw<L>),
    /// Transformer TF: e₁ = Mᵀ e₂, f₂ = M f₁ (M is dim₂ × dim₁; port 1 is the bond into
    /// the TF, port 2 the bond out of it).
    Transformer(Modulus<L>),
    /// Gyrator GY: e₂ = G f₁, e₁ = Gᵀ f₂ (G is dim₂ × dim₁).
    Gyrator(Modulus<L>),
    /// 0-junction: common effort, flows sum to zero.
    ZeroJunction,
    /// 1-junction: common flow, efforts sum to zero.
    OneJunction,
    /// Eulerian junction of a rigid body's angular-velocity junction: the gyroscopic
    /// effort e = ω × h on a 3-dimensional bond, with h the momentum states of `body`, a
    /// 3-dimensional I element, and ω this bond's flow. Conservative: e · ω = 0.
    Eulerian {
        /// The body's rotational inertia.
        body: ElementId,
    },
}

impl<L> ElementKind<L> {
    /// The element's symbol: "Se", "Sf", "C", "I", "R", "TF", "GY", "0", "1", "EJ"
    /// (modulated two-ports and resistors get an "M" in front).
    pub fn symbol(&self) -> &'static str {
        match self {
            ElementKind::EffortSource(_) => "Se",
            ElementKind::FlowSource(_) => "Sf",
            ElementKind::Capacitor(_) => "C",
            ElementKind::Inertia(_) => "I",
            ElementKind::Resistor(ResistorLaw::Linear(Modulus::Matrix { .. })) => "R",
            ElementKind::Resistor(ResistorLaw::Linear(_)) => "MR",
            ElementKind::Resistor(_) => "R",
            ElementKind::Transformer(Modulus::Matrix { .. }) => "TF",
            ElementKind::Transformer(_) => "MTF",
            ElementKind::Gyrator(Modulus::Matrix { .. }) => "GY",
            ElementKind::Gyrator(_) => "MGY",
            ElementKind::ZeroJunction => "0",
            ElementKind::OneJunction => "1",
            ElementKind::Eulerian { .. } => "EJ",
        }
    }

    /// Whether the element stores energy (C or I): its ports carry states.
    pub fn is_storage(&self) -> bool {
        matches!(self, ElementKind::Capacitor(_) | ElementKind::Inertia(_))
    }

    /// Whether the element is a junction.
    pub fn is_junction(&self) -> bool {
        matches!(self, ElementKind::ZeroJunction | ElementKind::OneJunction)
    }
}

/// What a sensor reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The effort of a bond.
    Effort,
    /// The flow of a bond.
    Flow,
}

impl BondId {
    /// The bond with number `index` (bonds are numbered in the order they were added).
    pub fn from_index(index: usize) -> Self {
        BondId(index)
    }
}

impl ElementId {
    /// The element with number `index` (elements are numbered in the order they were
    /// added).
    pub fn from_index(index: usize) -> Self {
        ElementId(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_values_and_a_parameter_beyond_the_vector() {
        let p = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(Entry::Const(1.5).value(&p).unwrap(), 1.5);
        let id = ParamId(3);
        assert_eq!(Entry::Param { id, scale: 2.0 }.value(&p).unwrap(), 8.0);
        assert_eq!(
            Entry::InverseParam { id, scale: 2.0 }.value(&p).unwrap(),
            0.5
        );
        assert!(matches!(
            Entry::Param { id, scale: 2.0 }.value(&p[..2]),
            Err(CoreError::IndexOutOfRange {
                index: 3,
                len: 2,
                ..
            })
        ));
    }
}
