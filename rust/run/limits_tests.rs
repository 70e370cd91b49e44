//! Limits checked before any work starts, and results that are finite or flagged: each
//! a typed error naming its field, never a saturated counter or a silently wrong cost.

use std::sync::atomic::AtomicBool;

use crate::error::CoreError;
use crate::fuzzy::PAPER_REFERENCE_PARAMS;
use crate::model::schedule::GainSchedule;
use crate::model::{IntegratorSpec, Model, ModelSpec, MultirateSettings, MAX_TICKS};
use crate::run::batch::{paper_cost_batch, with_threads, MAX_WORKERS};
use crate::run::simulate::simulate;

fn out_of_range(spec: &ModelSpec) -> String {
    match Model::new(spec).unwrap_err() {
        CoreError::OutOfRange { field, .. } => field,
        other => panic!("expected OutOfRange, got {other}"),
    }
}

#[test]
fn tick_count_is_bounded_before_any_conversion() {
    // RK4 counts ticks of dt (the paper's case 1 runs the multirate scheme by default).
    let rk4 = || ModelSpec {
        integrator: IntegratorSpec::Rk4,
        ..ModelSpec::paper(1).unwrap()
    };
    let mut s = rk4();
    s.dt = 1e-300;
    assert_eq!(out_of_range(&s), "dt");
    let mut s = rk4();
    s.t_end = 1e9;
    assert_eq!(out_of_range(&s), "dt");
    let mut s = rk4();
    s.sample_dt = 1e300;
    assert_eq!(out_of_range(&s), "sample_dt");
    let mut s = ModelSpec::paper(1).unwrap();
    s.integrator = IntegratorSpec::Multirate(MultirateSettings {
        startup_step: 1e-300,
        ..MultirateSettings::default()
    });
    assert_eq!(out_of_range(&s), "integrator.macro_step");
    // Just inside the limit is accepted (and not run here).
    let mut s = rk4();
    s.dt = 8.0 / MAX_TICKS as f64;
    s.sample_dt = 8.0 / 1024.0;
    s.schedule.gain_period = s.sample_dt;
    assert_eq!(Model::new(&s).unwrap().timing.n_ticks, MAX_TICKS);
}

#[test]
fn huge_startup_time_is_the_whole_run() {
    let cost = |ts: f64| {
        let mut s = ModelSpec::paper(1).unwrap();
        s.t_end = 0.2;
        s.integrator = IntegratorSpec::Multirate(MultirateSettings {
            startup_time: Some(ts),
            ..MultirateSettings::default()
        });
        let m = Model::new(&s).unwrap();
        assert!(m.timing.startup_ticks <= m.timing.n_ticks + m.timing.ticks_per_step);
        simulate(&m, &GainSchedule::Fixed, false, None).unwrap()
    };
    let whole = cost(0.2);
    for ts in [1.0, 1e30, 1e300, f64::MAX] {
        let out = cost(ts);
        assert_eq!(
            out.metrics.cost.to_bits(),
            whole.metrics.cost.to_bits(),
            "{ts}"
        );
        assert!(!out.diverged);
    }
}

#[test]
fn workers_and_rows_are_bounded() {
    let e = with_threads(Some(MAX_WORKERS + 1), || ()).unwrap_err();
    assert_eq!(e.field(), Some("workers"));
    assert!(with_threads(Some(2), || ()).is_ok());
    let m = Model::new(&ModelSpec::paper(1).unwrap()).unwrap();
    let mut bad = [PAPER_REFERENCE_PARAMS; 3];
    bad[2][0] = f64::NAN;
    let e = paper_cost_batch(&m, &bad, &AtomicBool::new(false)).unwrap_err();
    assert!(e.field().unwrap().starts_with("params[2]"), "{e}");
}

#[test]
fn cancelled_batch_stops_between_rows() {
    let mut s = ModelSpec::paper(1).unwrap();
    s.t_end = 0.01;
    let m = Model::new(&s).unwrap();
    let rows = vec![PAPER_REFERENCE_PARAMS; 1000];
    let e = paper_cost_batch(&m, &rows, &AtomicBool::new(true)).unwrap_err();
    assert_eq!(e, CoreError::Cancelled);
}

#[test]
fn overflowing_cost_is_flagged_and_finite() {
    let mut s = ModelSpec::paper(1).unwrap();
    s.t_end = 0.5;
    s.gamma1 = 1e308;
    s.gamma2 = 1e308;
    let out = simulate(&Model::new(&s).unwrap(), &GainSchedule::Fixed, false, None).unwrap();
    assert!(out.diverged && out.metrics.cost.is_finite());
    // Ordinary weights: unchanged and not flagged.
    s.gamma1 = 1.0;
    s.gamma2 = 1e-3;
    let out = simulate(&Model::new(&s).unwrap(), &GainSchedule::Fixed, false, None).unwrap();
    assert!(!out.diverged && out.metrics.cost.is_finite());
}

#[test]
fn unstable_filter_is_refused_integrator_kept() {
    let mut s = ModelSpec::paper(1).unwrap();
    for den in [vec![1.0, -5.0], vec![1.0, 0.0, 0.0], vec![1.0, 0.0, 4.0]] {
        s.l1.filter_den = den.clone();
        let e = Model::new(&s).unwrap_err();
        assert!(matches!(e, CoreError::Design { .. }), "{den:?}: {e}");
        assert_eq!(e.field(), Some("l1.filter.den"));
    }
    for den in [vec![1.0, 0.0], vec![1.0, 3.0, 0.0], vec![1.0, 2.0]] {
        s.l1.filter_den = den;
        assert!(Model::new(&s).is_ok());
    }
}
