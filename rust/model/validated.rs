//! `Model`: a [`ModelSpec`] validated and designed, immutable, shared by every simulation of
//! a batch.
//!
//! All validation happens in [`Model::new`], once: a `Model` that exists is runnable.

use nalgebra::{DMatrix, DVector};

use super::coverage::{self, Shape};
use super::integrator::IntegratorSpec;
use super::l1::L1Controller;
use super::plant::{InputChannel, Plant, Unmodeled};
use super::reference::Reference;
use super::signals::Signals;
use super::spec::{Feedback, ModelSpec, PlantSpec, ScheduleSpec};
use super::timing::{noise_ticks, validate_timing, Timing};
use crate::control::design;
use crate::control::lti::Siso;
use crate::control::projection::ProjectionSet;
use crate::error::{check_all_finite, check_finite, check_positive, CoreError, Result, G};
use crate::num::MAX_N;

/// A validated, designed model: immutable, `Send + Sync`, shared by all threads of a batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub plant: Plant,
    pub l1: L1Controller,
    pub schedule: ScheduleSpec,
    pub reference: Reference,
    /// Initial states, disturbance and sensor noise.
    pub signals: Signals,
    pub timing: Timing,
    /// The integrator the runs use: the one asked for, or RK4 at `dt` when the multirate
    /// scheme was asked for with `fallback` on a shape it is not shown accurate on.
    pub integrator: IntegratorSpec,
    /// Why the model runs RK4 although the multirate scheme was asked for (`None` when it
    /// runs what was asked for).
    pub integrator_note: Option<String>,
    /// The RK4 grid at `dt` of the guarded default path: present when the multirate
    /// scheme was asked for with `fallback` (the default) and `dt` divides the sample and
    /// gain periods. The run then checks itself, takes RK4 from this grid (refined as the
    /// stiffness needs) where a check fails or the model's shape is not covered, and
    /// confirms every divergence on a finer grid (`run::guarded`).
    pub guard: Option<Timing>,
    pub sample_dt: f64,
    /// The RK4 step `dt` (s): the step of RK4 runs and of the plant between the samples of
    /// the discrete controller.
    pub dt: f64,
    pub gamma1: f64,
    pub gamma2: f64,
    /// `P` (row-major `n × n`), kept for reporting.
    pub p: Vec<f64>,
}

fn square(field: &str, v: &[f64], n: usize) -> Result<DMatrix<f64>> {
    if v.len() != n * n {
        return Err(CoreError::shape(
            field,
            format!("{n}x{n} = {} entries", n * n),
            format!("{} entries", v.len()),
        ));
    }
    check_all_finite(field, v)?;
    Ok(DMatrix::from_row_slice(n, n, v))
}

fn vector(field: &str, v: &[f64], n: usize) -> Result<DVector<f64>> {
    if v.len() != n {
        return Err(CoreError::shape(
            field,
            format!("{n} entries"),
            format!("{}", v.len()),
        ));
    }
    check_all_finite(field, v)?;
    Ok(DVector::from_column_slice(v))
}

fn to_fixed_matrix(m: &DMatrix<f64>) -> [[f64; MAX_N]; MAX_N] {
    let mut out = [[0.0; MAX_N]; MAX_N];
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out[i][j] = m[(i, j)];
        }
    }
    out
}

fn to_fixed_vector(v: &DVector<f64>) -> [f64; MAX_N] {
    let mut out = [0.0; MAX_N];
    out[..v.len()].copy_from_slice(v.as_slice());
    out
}

fn validate_schedule(s: &ScheduleSpec) -> Result<()> {
    check_positive("schedule.k_fixed", s.k_fixed)?;
    check_positive("schedule.kp", s.kp)?;
    check_positive("schedule.kd", s.kd)?;
    check_finite("schedule.ke", s.ke)?;
    if s.ke < 0.0 {
        return Err(CoreError::OutOfRange {
            field: "schedule.ke".into(),
            value: s.ke,
            allowed: ">= 0".into(),
        });
    }
    Ok(())
}

/// The validated plant with its `A`, `b`, `c` as dense matrices for the design step.
type DesignedPlant = (Plant, DMatrix<f64>, DVector<f64>, DVector<f64>);

fn build_plant(p: &PlantSpec) -> Result<DesignedPlant> {
    let n = p.b.len();
    if n == 0 || n > MAX_N {
        return Err(CoreError::OutOfRange {
            field: "plant.b".into(),
            value: n as f64,
            allowed: format!("1 to {MAX_N} states"),
        });
    }
    let a = square("plant.A", &p.a, n)?;
    let b = vector("plant.b", &p.b, n)?;
    let c = vector("plant.c", &p.c, n)?;
    let km = match &p.feedback {
        Feedback::Poles(poles) => design::place_poles(&a, &b, poles)?,
        Feedback::Gains(k) => vector("plant.km", k, n)?,
    };
    let channel = p.channel;
    match channel {
        InputChannel::Identity => {}
        InputChannel::Lag { omega_a } => check_positive("plant.input_channel.omega_a", omega_a)?,
        InputChannel::Gain(g) => {
            check_finite("plant.input_channel.gain", g)?;
            if g == 0.0 {
                return Err(CoreError::OutOfRange {
                    field: "plant.input_channel.gain".into(),
                    value: g,
                    allowed: "non-zero".into(),
                });
            }
        }
    }
    p.nonlinearity.validate(n)?;
    let unmodeled = match &p.unmodeled {
        None => {
            if p.nonlinearity.uses_z() {
                return Err(CoreError::invalid(
                    "plant.unmodeled",
                    "this nonlinearity reads z, so the unmodeled block must be given",
                ));
            }
            None
        }
        Some(u) => {
            let block = Siso::from_tf("plant.unmodeled", &u.num, &u.den, false)?;
            block.check_stable("plant.unmodeled")?;
            u.drive.validate(n)?;
            Some(Unmodeled {
                block,
                drive: u.drive.clone(),
            })
        }
    };
    let plant = Plant {
        n,
        a: to_fixed_matrix(&a),
        b: to_fixed_vector(&b),
        c: to_fixed_vector(&c),
        km: to_fixed_vector(&km),
        channel,
        unmodeled,
        nonlinearity: p.nonlinearity.clone(),
        input_delay: p.input_delay,
    };
    Ok((plant, a, b, c))
}

/// `plant.input_delay`: finite, ≥ 0 and below the horizon; a positive delay needs at
/// least one tick (`dt` for RK4, the start-up step for the multirate scheme), so that
/// every delayed value a stage reads is already in the history, and on the multirate
/// scheme a lag input channel, through which alone the delayed input reaches the plant
/// there (with `fallback`, a delayed model without a lag runs RK4, see
/// [`fallback_reason`]) (docs/MODEL.md §1).
fn check_input_delay(
    plant: &PlantSpec,
    integrator: &IntegratorSpec,
    tick: f64,
    t_end: f64,
) -> Result<()> {
    let tau = plant.input_delay;
    let field = "plant.input_delay";
    check_finite(field, tau)?;
    if tau < 0.0 {
        return Err(CoreError::OutOfRange {
            field: field.into(),
            value: tau,
            allowed: ">= 0 (s)".into(),
        });
    }
    if tau == 0.0 {
        return Ok(());
    }
    if !(tau < t_end) {
        return Err(CoreError::OutOfRange {
            field: field.into(),
            value: tau,
            allowed: format!("< t_end = {t_end} s"),
        });
    }
    let lag = matches!(plant.channel, InputChannel::Lag { .. });
    if !lag && !matches!(integrator, IntegratorSpec::Rk4) {
        return Err(CoreError::invalid(
            field,
            "a delay > 0 on the multirate integrator needs the lag input channel; use \
             integrator kind = rk4, or multirate with fallback on",
        ));
    }
    if !(tau >= tick) {
        return Err(CoreError::OutOfRange {
            field: field.into(),
            value: tau,
            allowed: format!("0, or at least the integration step dt = {} s", G(tick)),
        });
    }
    Ok(())
}

/// The start-up tracking error `|r(0) − c x(0)|` (an `x0` of the wrong length counts as
/// rest here; the signals' own check reports it).
fn start_error(spec: &ModelSpec, plant: &Plant) -> f64 {
    let x0 = &spec.signals.x0;
    let y0 = if x0.len() == plant.n {
        plant.output(x0)
    } else {
        0.0
    };
    (spec.reference.eval(0.0).0 - y0).abs()
}

/// Why a model asking for the multirate scheme (with `fallback`) runs RK4, or `None`.
fn fallback_reason(
    spec: &ModelSpec,
    signals: &Signals,
    plant: &Plant,
    am: &DMatrix<f64>,
    filter: &Siso,
) -> Option<String> {
    let IntegratorSpec::Multirate(m) = &spec.integrator else {
        return None;
    };
    if !m.fallback {
        return None;
    }
    if plant.input_delay > 0.0 {
        // The scheme carries the delay (history of u at its sub-steps), but only small
        // delays are shown accurate: on case 1 it agrees with RK4 to 1e-7 in J up to
        // 4 ms, and at half the delay margin its sub-steps blow up once ω̂ reaches its
        // projection bound, where RK4 does not.
        return Some(
            "multirate not used: the plant input is delayed (plant.input_delay > 0), which \
             the multirate integrator is checked accurate on only for small delays; RK4 at dt"
                .into(),
        );
    }
    let mut poles = design::eigenvalues(am);
    // The unmodeled block is part of the slow half too.
    if let Some(u) = &plant.unmodeled {
        poles.extend(u.block.poles());
    }
    let shape = Shape {
        n: plant.n,
        filter_order: filter.order(),
        integrating_filter: filter.first_order().is_some_and(|(_, a)| a == 0.0),
        slow_rate: Shape::fastest(&poles),
        macro_step: m.macro_step,
        lag_channel: matches!(plant.channel, InputChannel::Lag { .. }),
        late_jump: spec
            .reference
            .jump_times()
            .into_iter()
            .chain(signals.jump_times())
            .filter(|&t| t > 0.0 && t < spec.t_end)
            .reduce(f64::min),
        start_error: start_error(spec, plant),
        lag_rate: match plant.channel {
            InputChannel::Lag { omega_a } => omega_a,
            _ => 0.0,
        },
    };
    coverage::uncovered(&shape).map(|why| format!("multirate not used: {why}; RK4 at dt"))
}

/// The RK4 grid at `dt` when `spec` asks for the guarded default path (multirate with
/// `fallback`), else `None`; also `None` when `dt` does not divide the periods (such a
/// model runs the multirate scheme unguarded, as it was asked for).
fn guard_grid(spec: &ModelSpec) -> Option<Timing> {
    match &spec.integrator {
        IntegratorSpec::Multirate(m) if m.fallback => {
            let rk4 = ModelSpec {
                integrator: IntegratorSpec::Rk4,
                ..spec.clone()
            };
            validate_timing(&rk4, f64::INFINITY).ok()
        }
        _ => None,
    }
}

/// The integrator the runs use, the reason for a fallback, and the time grid of that
/// integrator (`timing` is the grid of the one asked for).
fn chosen_integrator(
    spec: &ModelSpec,
    signals: &Signals,
    plant: &Plant,
    am: &DMatrix<f64>,
    filter: &Siso,
    timing: Timing,
) -> Result<(IntegratorSpec, Option<String>, Timing)> {
    Ok(match fallback_reason(spec, signals, plant, am, filter) {
        Some(reason) => {
            let rk4 = ModelSpec {
                integrator: IntegratorSpec::Rk4,
                ..spec.clone()
            };
            // RK4's grid does not read the slowest pole.
            let timing = validate_timing(&rk4, f64::INFINITY)?;
            (IntegratorSpec::Rk4, Some(reason), timing)
        }
        None => (spec.integrator, None, timing),
    })
}

impl Model {
    /// Validates `spec` and designs the controller (km, Am, P, kg).
    pub fn new(spec: &ModelSpec) -> Result<Self> {
        validate_schedule(&spec.schedule)?;
        spec.reference.validate()?;
        spec.reference.check_covers(spec.t_end)?;
        for (field, v) in [("gamma1", spec.gamma1), ("gamma2", spec.gamma2)] {
            check_finite(field, v)?;
            if v < 0.0 {
                return Err(CoreError::OutOfRange {
                    field: field.into(),
                    value: v,
                    allowed: ">= 0".into(),
                });
            }
        }
        let (plant, a, b, c) = build_plant(&spec.plant)?;
        let n = plant.n;
        let km = DVector::from_column_slice(&plant.km[..n]);
        let am = &a - &b * km.transpose();
        design::check_hurwitz("plant", &am)?;
        let slowest = design::eigenvalues(&am)
            .iter()
            .map(|p| -p.re)
            .fold(f64::INFINITY, f64::min);
        let timing = validate_timing(spec, slowest)?;

        let l1 = &spec.l1;
        check_positive("l1.gamma", l1.gamma)?;
        check_positive("l1.eps", l1.eps)?;
        check_positive("l1.theta_bound", l1.theta_bound)?;
        check_positive("l1.sigma_bound", l1.sigma_bound)?;
        let [wl, wu] = l1.omega_bounds;
        check_finite("l1.omega_bounds", wl)?;
        check_finite("l1.omega_bounds", wu)?;
        if !(wl > 0.0) {
            return Err(CoreError::OutOfRange {
                field: "l1.omega_bounds".into(),
                value: wl,
                allowed: "0 < lower < upper (the filter gain omega*k must stay positive)".into(),
            });
        }
        if !(wu > wl) {
            return Err(CoreError::OutOfRange {
                field: "l1.omega_bounds".into(),
                value: wu,
                allowed: format!("upper > lower = {}", G(wl)),
            });
        }
        let q = square("l1.Q", &l1.q, n)?;
        if !design::is_spd(&q) {
            return Err(CoreError::invalid(
                "l1.Q",
                "Q must be symmetric positive definite",
            ));
        }
        let p = design::lyapunov(&am, &q)?;
        let kg = design::feedforward_gain(&am, &b, &c)?;
        let pb = &p * &b;
        let filter = Siso::from_tf("l1.filter", &l1.filter_num, &l1.filter_den, true)?;
        filter.check_stable_or_integrator("l1.filter")?;

        let controller = L1Controller {
            am: to_fixed_matrix(&am),
            pb: to_fixed_vector(&pb),
            kg,
            gamma: l1.gamma,
            omega_set: ProjectionSet::new(wl, wu, l1.eps),
            theta_set: ProjectionSet::symmetric(l1.theta_bound, l1.eps),
            sigma_set: ProjectionSet::symmetric(l1.sigma_bound, l1.eps),
            filter,
        };
        let signals = spec.signals.build(n, spec.t_end)?;
        let (integrator, integrator_note, mut timing) =
            chosen_integrator(spec, &signals, &plant, &am, &controller.filter, timing)?;
        check_input_delay(&spec.plant, &integrator, timing.tick, spec.t_end)?;
        timing.ticks_per_noise = noise_ticks(&signals, &timing)?;
        let mut p_rows = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                p_rows.push(p[(i, j)]);
            }
        }
        Ok(Model {
            plant,
            l1: controller,
            schedule: spec.schedule.clone(),
            reference: spec.reference.clone(),
            signals,
            timing,
            integrator,
            integrator_note,
            guard: guard_grid(spec),
            sample_dt: spec.sample_dt,
            dt: spec.dt,
            gamma1: spec.gamma1,
            gamma2: spec.gamma2,
            p: p_rows,
        })
    }

    /// Number of recorded samples over the horizon (including `t = 0`).
    pub fn n_samples(&self) -> usize {
        (self.timing.n_ticks / self.timing.ticks_per_sample + 1) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_models_design() {
        for case in 1..=3 {
            let m = Model::new(&ModelSpec::paper(case).unwrap()).unwrap();
            let want = if case == 3 { 7056.552049 } else { 441.552049 };
            assert!((m.plant.km[0] - want).abs() < 1e-8);
            assert!((m.l1.kg - want).abs() < 1e-6);
            assert_eq!(m.n_samples(), 801);
        }
    }

    #[test]
    fn velocity_output_is_rejected_with_reason() {
        let mut s = ModelSpec::paper(1).unwrap();
        s.plant.c = vec![0.0, 1.0];
        let e = Model::new(&s).unwrap_err();
        assert_eq!(e.field(), Some("plant.c"));
        assert!(e.to_string().contains("zero DC gain"));
    }

    #[test]
    fn timing_must_be_multiples() {
        let mut s = ModelSpec::paper(1).unwrap();
        s.sample_dt = 0.010_003;
        assert_eq!(Model::new(&s).unwrap_err().field(), Some("sample_dt"));
        let mut s = ModelSpec::paper(1).unwrap();
        s.dt = -1.0;
        assert_eq!(Model::new(&s).unwrap_err().field(), Some("dt"));
    }

    #[test]
    fn a_run_needs_two_samples() {
        let mut s = ModelSpec::paper(1).unwrap();
        s.sample_dt = 2.0 * s.t_end;
        let e = Model::new(&s).unwrap_err();
        assert_eq!(e.field(), Some("sample_dt"));
        assert!(e.to_string().contains("at least two samples"), "{e}");
        s.sample_dt = s.t_end;
        assert!(Model::new(&s).is_ok());
    }

    #[test]
    fn tiny_numbers_in_messages_are_short() {
        let mut s = ModelSpec::paper(1).unwrap();
        s.dt = -1e-300;
        let e = Model::new(&s).unwrap_err().to_string();
        assert_eq!(e, "dt: -1e-300 is out of range, allowed > 0");
    }

    #[test]
    fn omega_lower_bound_must_be_positive() {
        let mut s = ModelSpec::paper(1).unwrap();
        s.l1.omega_bounds = [0.0, 10.0];
        assert_eq!(Model::new(&s).unwrap_err().field(), Some("l1.omega_bounds"));
    }
}
