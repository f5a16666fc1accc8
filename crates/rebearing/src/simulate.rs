//! Simulation of the bearing model: a start-up transient that settles, then outputs sampled
//! at a fixed rate by the integrator's dense output.

use bondgraph_core::integrate::{
    Ark, Dopri5, Dopri5Options, Observer, Outcome, SampleGrid, Ssprk43, Stats, SystemOde,
};
use bondgraph_core::{CoreError, System};

use crate::acquisition::{AntiAliasFilter, Mounting, Recorder, SeatForce};
use crate::dynamics::BearingModel;
use crate::error::BearingError;
use crate::quasi_static::QuasiStaticBearing;
use crate::stiff_split::{BearingOde, HousingLinearPart};
use crate::structure::MachineStructure;
use crate::traction::TractionLaw;
use crate::vectorized_rhs::VectorizedOde;

/// The time integrator of a simulation (`examples/bearing_solver_accuracy.rs` measures
/// each one's error against cost).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Solver {
    /// SSPRK(4,3) by Lawson's integrating factor with the housing's springs and dampers
    /// integrated exactly ([`HousingLinearPart`]), the default: the housing mode then
    /// limits neither the stability nor the accuracy of a step; the slip modes' stability
    /// bound (−5.15 on the real axis with four evaluations) and the contact forces'
    /// accuracy set it instead. At the default tolerances it is 2–6 times more accurate
    /// than DOPRI5 at 1.45 times the speed (docs/BEARING_MODEL.md).
    #[default]
    LawsonSsprk43,
    /// Four-stage third-order SSPRK(4,3) with a 3(2) error estimate on the whole right-hand
    /// side: the housing mode's accuracy holds it to ≈ 1.4 µs steps between fault impacts.
    Ssprk43,
    /// Explicit Dormand–Prince 5(4): limited to ≈ 1.2 µs steps by the slip modes, which
    /// makes it accurate well beyond its tolerances (the method of SciPy's RK45).
    Dopri5,
    /// Implicit–explicit ARK3(2)4L\[2\]SA with the balls' slip blocks implicit
    /// ([`BearingOde`]): steps up to the housing mode's limit (≈ 3.4 µs), faster at loose
    /// tolerances, but third order: at equal accuracy it needs as many steps as DOPRI5
    /// (docs/PERFORMANCE.md).
    Imex,
}

impl Solver {
    /// Every solver, the default first.
    pub const ALL: [Solver; 4] = [
        Solver::LawsonSsprk43,
        Solver::Ssprk43,
        Solver::Dopri5,
        Solver::Imex,
    ];

    /// The solver named `name` (as [`Solver::name`] gives it, any case).
    pub fn from_name(name: &str) -> Option<Solver> {
        named(&Self::ALL, Solver::name, name)
    }

    /// Every solver's name, comma-separated (for messages about an unknown name).
    pub fn names() -> String {
        names(&Self::ALL, Solver::name)
    }

    /// The solver's name in the CLI and the JSON metadata.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ssprk43 => "ssprk43",
            Self::LawsonSsprk43 => "lawson-ssprk43",
            Self::Dopri5 => "dopri5",
            Self::Imex => "imex",
        }
    }
}

/// The choice among `all` whose `name_of` is `name`, any case.
fn named<T: Copy>(all: &[T], name_of: fn(T) -> &'static str, name: &str) -> Option<T> {
    all.iter()
        .copied()
        .find(|c| name_of(*c).eq_ignore_ascii_case(name))
}

/// The names of `all`, comma-separated.
fn names<T: Copy>(all: &[T], name_of: fn(T) -> &'static str) -> String {
    all.iter()
        .map(|c| name_of(*c))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The model of the balls a simulation integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Balls {
    /// Every ball a body with mass, spin inertia, two Hertz contacts and traction: the
    /// dissertation's multibody model ([`BearingModel`]), the default.
    #[default]
    Dynamic,
    /// Massless balls rolling without slip at the cage speed, evenly spaced, each one load
    /// on both contacts ([`QuasiStaticBearing`]): the rings' dynamics alone, eight states,
    /// tens of times faster; the balls' inertia, slip and rattle are left out
    /// (docs/BEARING_MODEL.md, "The quasi-static balls", measures what that changes).
    /// The model's cage, if any, has nothing to act on; [`Solver::Imex`] does not apply.
    QuasiStatic,
}

impl Balls {
    /// Both models, the default first.
    pub const ALL: [Balls; 2] = [Balls::Dynamic, Balls::QuasiStatic];

    /// The model named `name` (as [`Balls::name`] gives it, any case).
    pub fn from_name(name: &str) -> Option<Balls> {
        named(&Self::ALL, Balls::name, name)
    }

    /// Both names, comma-separated (for messages about an unknown name).
    pub fn names() -> String {
        names(&Self::ALL, Balls::name)
    }

    /// The model's name in the CLI and the JSON metadata.
    pub fn name(self) -> &'static str {
        match self {
            Self::Dynamic => "dynamic",
            Self::QuasiStatic => "quasi-static",
        }
    }
}

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOptions {
    /// Recorded duration (s).
    pub duration_s: f64,
    /// Output sampling rate (Hz).
    pub fs: f64,
    /// Settling time before recording (s).
    pub settle_s: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Multiplier on the per-component absolute tolerances of
    /// [`BearingModel::absolute_tolerances`].
    pub atol_scale: f64,
    /// The integrator.
    pub solver: Solver,
    /// The machine structure the housing sits on, or `None` for a rigid foundation
    /// ([`crate::structure`]). With one, `accel_v` and `accel_h` are the housing's
    /// acceleration (where the accelerometer sits) under the outer ring's force and the
    /// rotor's, and the outer ring's own acceleration moves to `ring_accel_v`,
    /// `ring_accel_h`; the forces on the housing are `housing_force_v`, `housing_force_h`.
    pub structure: Option<MachineStructure>,
    /// RMS of white Gaussian measurement noise added to `accel_v` and `accel_h` (m/s²; 0:
    /// none), the accelerometer's and acquisition's noise floor.
    pub sensor_noise_rms_m_s2: f64,
    /// Seed of the measurement noise.
    pub noise_seed: u64,
    /// The balls' model: the multibody model's dynamic balls (default) or quasi-static ones.
    pub balls: Balls,
    /// Low-pass the recorded accelerations (`accel_v`, `accel_h`) as an accelerometer's
    /// acquisition does before it samples ([`crate::acquisition`]: computed at a rate that
    /// holds the housing mode, an eighth-order Butterworth at 0.4 `fs`, then sampled at
    /// `fs`). Off by default, the dissertation's record of the model's own acceleration;
    /// `machdiag simulate` and `simulate_bearing` turn it on. The other channels are sampled
    /// as they are.
    pub anti_alias: bool,
}

impl Default for SimulationOptions {
    /// 0.1 s at 76.8 kHz after 0.05 s of settling, Lawson SSPRK(4,3), rtol 1e-6 with the
    /// model's per-component absolute tolerances.
    fn default() -> Self {
        Self {
            duration_s: 0.1,
            fs: 76_800.0,
            settle_s: 0.05,
            rtol: 1e-6,
            atol_scale: 1.0,
            solver: Solver::LawsonSsprk43,
            structure: None,
            sensor_noise_rms_m_s2: 0.0,
            noise_seed: 1,
            balls: Balls::Dynamic,
            anti_alias: false,
        }
    }
}

/// A recorded simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Sample times (s, from the end of settling).
    pub times: Vec<f64>,
    /// Outputs, row-major, [`Simulation::names`] per row.
    pub outputs: Vec<f64>,
    /// Output names.
    pub names: Vec<String>,
    /// State at the end: the model's ([`System::state_names`] of [`BearingModel`], or of
    /// [`QuasiStaticBearing`] with [`Balls::QuasiStatic`]).
    pub final_state: Vec<f64>,
    /// Integrator statistics (settling and recording).
    pub stats: Stats,
}

impl Simulation {
    /// One output channel over time.
    pub fn channel(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        let m = self.names.len();
        Some(self.outputs.iter().skip(j).step_by(m).copied().collect())
    }
}

fn integration(e: CoreError) -> BearingError {
    BearingError::Integration { source: e }
}

/// [`BearingError::BlewUp`] naming the state for a non-finite state, else the integrator's
/// error.
fn failure<Sys: System>(model: &Sys, e: CoreError) -> BearingError {
    match e {
        CoreError::NonFiniteState { time, index, value } => BearingError::BlewUp {
            time,
            state: model
                .state_names()
                .get(index)
                .cloned()
                .unwrap_or_else(|| format!("#{index}")),
            value,
        },
        other => integration(other),
    }
}

/// The largest record [`simulate`] writes: duration × sampling rate samples per channel.
pub const MAX_OUTPUT_SAMPLES: f64 = 1e8;

/// Simulates `model` from its rolling start, observing each accepted step with `observer`
/// (with [`Balls::QuasiStatic`], its [`QuasiStaticBearing`], whose state is the rings').
///
/// # Errors
///
/// [`BearingError::InvalidOperatingPoint`] for a non-positive duration, rate or tolerance, a
/// negative settling time, or more than [`MAX_OUTPUT_SAMPLES`] output samples; [`BearingError::BlewUp`] (with the time and the state) when a
/// state becomes non-finite; [`BearingError::Integration`] when the integration fails
/// otherwise (step size underflow, with the time); [`BearingError::SolverNotApplicable`]
/// for [`Solver::Imex`] with quasi-static balls.
pub fn simulate<T: TractionLaw, O: Observer>(
    model: &BearingModel<T>,
    options: &SimulationOptions,
    observer: &mut O,
) -> Result<Simulation, BearingError> {
    let bad = |name, value, range| Err(BearingError::InvalidOperatingPoint { name, value, range });
    if !(options.duration_s > 0.0 && options.duration_s.is_finite()) {
        return bad("duration (s)", options.duration_s, "(0, ∞)");
    }
    if !(options.fs > 0.0 && options.fs.is_finite()) {
        return bad("sampling rate (Hz)", options.fs, "(0, ∞)");
    }
    if !(options.settle_s >= 0.0 && options.settle_s.is_finite()) {
        return bad("settling time (s)", options.settle_s, "[0, ∞)");
    }
    if !(options.rtol > 0.0 && options.rtol.is_finite()) {
        return bad("relative tolerance", options.rtol, "(0, ∞)");
    }
    if !(options.atol_scale > 0.0 && options.atol_scale.is_finite()) {
        return bad("absolute tolerance scale", options.atol_scale, "(0, ∞)");
    }
    // The output holds every sample of every channel: refuse a record that cannot fit in
    // memory before allocating it (1e8 samples are 22 min at 76.8 kHz).
    let samples = options.duration_s * options.fs;
    if samples > MAX_OUTPUT_SAMPLES {
        return bad("output samples (duration × rate)", samples, "[1, 1e8]");
    }
    if let Some(s) = &options.structure {
        s.validate()?;
    }
    let noise = options.sensor_noise_rms_m_s2;
    if !(noise.is_finite() && noise >= 0.0) {
        return bad("sensor noise RMS (m/s²)", noise, "[0, ∞)");
    }
    if options.balls == Balls::QuasiStatic && options.solver == Solver::Imex {
        return Err(BearingError::SolverNotApplicable {
            solver: options.solver.name(),
            balls: options.balls.name(),
            reason: "its implicit part is the balls' slips, which massless balls do not have",
        });
    }
    let t0 = options.settle_s;
    let n = (options.duration_s * options.fs).round().max(1.0) as usize;
    // With the anti-aliasing the integrator samples `keep_every` times faster.
    let keep_every = if options.anti_alias {
        crate::acquisition::samples_per_output(options.fs, model.config())
    } else {
        1
    };
    let rate_hz = options.fs * keep_every as f64;
    let internal = (n - 1) * keep_every + 1;
    let grid = SampleGrid::uniform(t0, rate_hz, internal).map_err(integration)?;
    let t_end = t0 + (internal - 1) as f64 / rate_hz;
    let span = Span {
        t0,
        t_end,
        grid: &grid,
        samples: n,
        keep_every,
        rate_hz,
    };
    let mut run = match options.balls {
        Balls::Dynamic => multibody_run(model, options, &span, observer)?,
        Balls::QuasiStatic => {
            quasi_static_run(&QuasiStaticBearing::of(model), options, &span, observer)?
        }
    };
    for t in &mut run.times {
        *t -= t0;
    }
    if noise > 0.0 {
        add_sensor_noise(&mut run.outputs, run.names.len(), noise, options.noise_seed);
    }
    Ok(Simulation {
        times: run.times,
        outputs: run.outputs,
        names: run.names,
        final_state: run.final_state,
        stats: run.stats,
    })
}

/// The time span of a simulation: settling until `t0`, then the samples of `grid` at
/// `rate_hz` until `t_end`, of which every `keep_every`-th is recorded (`samples` rows).
struct Span<'a> {
    t0: f64,
    t_end: f64,
    grid: &'a SampleGrid,
    samples: usize,
    keep_every: usize,
    rate_hz: f64,
}

impl Span<'_> {
    /// The recorder of a model with `outputs` outputs (`evaluate`) and seat force `seat`.
    fn recorder<'a>(
        &self,
        options: &'a SimulationOptions,
        evaluate: &'a mut crate::acquisition::OutputFn<'a>,
        outputs: usize,
        seat: &'a SeatForce<'a>,
        shaft_hz: f64,
    ) -> Result<Recorder<'a>, BearingError> {
        let filters = if options.anti_alias {
            let corner = crate::acquisition::CORNER_OF_OUTPUT_RATE * options.fs;
            let filter = AntiAliasFilter::new(corner, self.rate_hz)?;
            Some([filter.clone(), filter])
        } else {
            None
        };
        Ok(Recorder::new(
            evaluate,
            outputs,
            options
                .structure
                .as_ref()
                .map(|s| Mounting::new(s, seat, shaft_hz)),
            filters,
            self.keep_every,
            self.rate_hz,
            self.samples,
        ))
    }
}

/// A finished integration's record (on its structure, anti-aliased), before the sensor
/// noise.
struct Run {
    stats: Stats,
    times: Vec<f64>,
    outputs: Vec<f64>,
    names: Vec<String>,
    final_state: Vec<f64>,
}

/// Settles `x` (no samples), then records `span`'s samples into `rec`, each by `run`; `stop`
/// turns an observer's stop into its error. Returns the statistics of both.
fn settle_and_record<Sys: System, R>(
    sys: &Sys,
    span: &Span<'_>,
    x: &mut Vec<f64>,
    rec: &mut R,
    mut run: impl FnMut(
        &mut Vec<f64>,
        f64,
        f64,
        &SampleGrid,
        Option<&mut R>,
    ) -> Result<Outcome, CoreError>,
    stop: impl Fn() -> Option<BearingError>,
) -> Result<Stats, BearingError> {
    let mut stats = Stats::default();
    if span.t0 > 0.0 {
        let out = run(x, 0.0, span.t0, &SampleGrid::None, None).map_err(|e| failure(sys, e))?;
        if let Some(e) = stop() {
            return Err(e);
        }
        stats = out.stats;
    }
    let out = run(x, span.t0, span.t_end, span.grid, Some(rec)).map_err(|e| failure(sys, e))?;
    if let Some(e) = stop() {
        return Err(e);
    }
    stats.accepted_steps += out.stats.accepted_steps;
    stats.rejected_steps += out.stats.rejected_steps;
    stats.rhs_evaluations += out.stats.rhs_evaluations;
    stats.samples = out.stats.samples;
    stats.last_step = out.stats.last_step;
    Ok(stats)
}

/// The integrators' options of `options` with per-state absolute tolerances `atol`.
fn explicit_options(options: &SimulationOptions, atol: &[f64]) -> Result<Dopri5Options, CoreError> {
    Dopri5Options::default()
        .with_rtol(options.rtol)?
        .with_atol_per_component(atol.to_vec())
}

/// The multibody model's integration.
fn multibody_run<T: TractionLaw, O: Observer>(
    model: &BearingModel<T>,
    options: &SimulationOptions,
    span: &Span<'_>,
    observer: &mut O,
) -> Result<Run, BearingError> {
    let p = model.default_params();
    let atol = model.absolute_tolerances(options.atol_scale);
    let mut x = model.rolling_start()?;
    let housing = |x: &[f64]| model.seat_force_of(x);
    // The samples' outputs by the vectorised evaluation, like the right-hand side (the
    // recorder hands the model's own state and output lengths).
    let mut evaluate = |_t: f64, x: &[f64], y: &mut [f64]| {
        let _ = model.output_f64(x, &p, y);
    };
    let mut rec = span.recorder(
        options,
        &mut evaluate,
        model.n_outputs(),
        &housing,
        model.config().shaft_hz,
    )?;
    // Set when two balls of a cage-less model meet (the run stops there).
    let met: std::cell::RefCell<Option<BearingError>> = std::cell::RefCell::new(None);
    let run = |x: &mut Vec<f64>,
               from: f64,
               to: f64,
               grid: &SampleGrid,
               rec: Option<&mut Recorder<'_>>|
     -> Result<Outcome, CoreError> {
        let mut none = NoSamples;
        let mut inner = Both(
            rec.map_or(&mut none as &mut dyn Observer, |r| r),
            &mut *observer,
        );
        let mut both = MeetingGuard {
            inner: &mut inner,
            model,
            met: &met,
        };
        match options.solver {
            Solver::Imex => {
                let mut ode = BearingOde::new(model, &p)?;
                Ark::new(options.rtol, 1.0)?
                    .with_atol_per_component(atol.clone())?
                    .integrate(&mut ode, from, x, to, grid, &mut both)
            }
            Solver::Dopri5 | Solver::Ssprk43 | Solver::LawsonSsprk43 => {
                let mut ode = VectorizedOde::new(model, &p)?;
                let o = explicit_options(options, &atol)?;
                match options.solver {
                    Solver::Dopri5 => {
                        Dopri5::new(o).integrate(&mut ode, from, x, to, grid, &mut both)
                    }
                    Solver::LawsonSsprk43 => Ssprk43::new(o).integrate_lawson(
                        &mut ode,
                        &mut HousingLinearPart::new(model),
                        from,
                        x,
                        to,
                        grid,
                        &mut both,
                    ),
                    _ => Ssprk43::new(o).integrate(&mut ode, from, x, to, grid, &mut both),
                }
            }
        }
    };
    let stats = settle_and_record(model, span, &mut x, &mut rec, run, || met.take())?;
    recorded(rec, stats, model.output_names(), x)
}

/// The run's record from its recorder, or the recorder's error.
fn recorded(
    rec: Recorder<'_>,
    stats: Stats,
    model_names: Vec<String>,
    final_state: Vec<f64>,
) -> Result<Run, BearingError> {
    let names = rec.names(model_names);
    if let Some(e) = rec.error {
        return Err(e);
    }
    Ok(Run {
        stats,
        times: rec.times,
        outputs: rec.rows,
        names,
        final_state,
    })
}

/// The quasi-static model's integration (the same solvers; [`Solver::Imex`] refused
/// before).
fn quasi_static_run<O: Observer>(
    model: &QuasiStaticBearing,
    options: &SimulationOptions,
    span: &Span<'_>,
    observer: &mut O,
) -> Result<Run, BearingError> {
    let p = model.default_params();
    let atol = model.absolute_tolerances(options.atol_scale);
    let mut x = model.rolling_start()?;
    let housing = |x: &[f64]| model.seat_force_of(x);
    let mut evaluate = |t: f64, x: &[f64], y: &mut [f64]| model.output(t, x, &p, y);
    let mut rec = span.recorder(
        options,
        &mut evaluate,
        model.n_outputs(),
        &housing,
        model.config().shaft_hz,
    )?;
    let run = |x: &mut Vec<f64>,
               from: f64,
               to: f64,
               grid: &SampleGrid,
               rec: Option<&mut Recorder<'_>>|
     -> Result<Outcome, CoreError> {
        let mut none = NoSamples;
        let mut both = Both(
            rec.map_or(&mut none as &mut dyn Observer, |r| r),
            &mut *observer,
        );
        let mut ode = SystemOde::new(model, &p)?;
        let o = explicit_options(options, &atol)?;
        match options.solver {
            Solver::Dopri5 => Dopri5::new(o).integrate(&mut ode, from, x, to, grid, &mut both),
            Solver::LawsonSsprk43 => Ssprk43::new(o).integrate_lawson(
                &mut ode,
                &mut model.housing_part(),
                from,
                x,
                to,
                grid,
                &mut both,
            ),
            _ => Ssprk43::new(o).integrate(&mut ode, from, x, to, grid, &mut both),
        }
    };
    let stats = settle_and_record(model, span, &mut x, &mut rec, run, || None)?;
    recorded(rec, stats, model.output_names(), x)
}

/// Adds white Gaussian noise of RMS `rms` to the first two channels (`accel_v`, `accel_h`)
/// of row-major `outputs` with `m` channels (Box–Muller on the seeded generator of the
/// roughness profiles).
fn add_sensor_noise(outputs: &mut [f64], m: usize, rms: f64, seed: u64) {
    let mut state = seed;
    for row in outputs.chunks_exact_mut(m) {
        // One Box–Muller pair per sample: the two channels.
        let u1 = crate::roughness::splitmix(&mut state).max(f64::MIN_POSITIVE);
        let u2 = crate::roughness::splitmix(&mut state);
        let r = rms * (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        row[0] += r * c;
        row[1] += r * s;
    }
}

/// Forwards samples to the first observer and steps to the second.
struct Both<'a, 'b>(&'a mut dyn Observer, &'b mut dyn Observer);

impl Observer for Both<'_, '_> {
    fn on_step(&mut self, t: f64, x: &[f64], s: &Stats) -> bondgraph_core::integrate::Control {
        self.1.on_step(t, x, s)
    }
    fn on_sample(&mut self, i: usize, t: f64, x: &[f64]) -> bondgraph_core::integrate::Control {
        self.0.on_sample(i, t, x)
    }
}

/// Stops a run of a cage-less model when two neighbouring balls come closer than a ball
/// diameter ([`BearingError::BallsMeet`]); otherwise passes everything to `inner`.
struct MeetingGuard<'a, 'b, T> {
    inner: &'a mut dyn Observer,
    model: &'b BearingModel<T>,
    met: &'a std::cell::RefCell<Option<BearingError>>,
}

impl<T: TractionLaw> Observer for MeetingGuard<'_, '_, T> {
    fn on_step(&mut self, t: f64, x: &[f64], s: &Stats) -> bondgraph_core::integrate::Control {
        let m = self.model;
        if m.config().cage.is_none() && m.balls() > 1 {
            let d = m.geometry().ball_diameter_m();
            let z = m.balls();
            for k in 0..z {
                let l = (k + 1) % z;
                let (a, b) = (
                    BearingModel::<T>::ball_index(k),
                    BearingModel::<T>::ball_index(l),
                );
                let (dx, dy) = (x[a] - x[b], x[a + 1] - x[b + 1]);
                let distance = (dx * dx + dy * dy).sqrt();
                if distance < d {
                    *self.met.borrow_mut() = Some(BearingError::BallsMeet {
                        time_s: t,
                        first: k.min(l),
                        second: k.max(l),
                        distance_mm: distance * 1e3,
                        diameter_mm: d * 1e3,
                    });
                    return bondgraph_core::integrate::Control::Stop;
                }
            }
        }
        self.inner.on_step(t, x, s)
    }
    fn on_sample(&mut self, i: usize, t: f64, x: &[f64]) -> bondgraph_core::integrate::Control {
        self.inner.on_sample(i, t, x)
    }
}

/// Observes nothing (the settling run records no samples).
struct NoSamples;

impl Observer for NoSamples {}
