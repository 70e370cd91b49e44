//! The multirate integrator end to end: its cost against fine RK4 and its divergence flag.
//! These run whole simulations, so they live with the run layer.

use crate::fuzzy::{paper_system, PAPER_REFERENCE_PARAMS};
use crate::model::schedule::GainSchedule;
use crate::model::{IntegratorSpec, Model, ModelSpec, MultirateSettings};
use crate::run::simulate::simulate;

fn cost(case: u32, t_end: f64, integrator: IntegratorSpec, dt: f64, g: &GainSchedule) -> f64 {
    let mut spec = ModelSpec::paper(case).unwrap();
    spec.t_end = t_end;
    spec.dt = dt;
    spec.integrator = integrator;
    simulate(&Model::new(&spec).unwrap(), g, false, None)
        .unwrap()
        .metrics
        .cost
}

/// Default settings with the start-up sub-step ratio scaled by `scale`: the start-up
/// transient is where the scheme's error in `J` comes from. No fallback: these tests are
/// about the multirate scheme itself.
fn settings(scale: f64) -> IntegratorSpec {
    let d = MultirateSettings::default();
    IntegratorSpec::Multirate(MultirateSettings {
        startup_ratio: d.startup_ratio * scale,
        fallback: false,
        ..d
    })
}

#[test]
fn agrees_with_fine_rk4_and_converges() {
    let fuzzy = GainSchedule::Fuzzy(Box::new(paper_system(&PAPER_REFERENCE_PARAMS).unwrap()));
    for (case, g) in [
        (1, &GainSchedule::Fixed),
        (2, &GainSchedule::Fixed),
        (1, &fuzzy),
    ] {
        let reference = cost(case, 1.0, IntegratorSpec::Rk4, 2.5e-6, g);
        let errs: Vec<f64> = [4.0, 2.0, 1.0]
            .iter()
            .map(|&k| ((cost(case, 1.0, settings(k), 1e-5, g) - reference) / reference).abs())
            .collect();
        assert!(errs[2] < 1e-7, "case {case}: default error {:e}", errs[2]);
        assert!(
            errs[1] < errs[0] && errs[2] < errs[1],
            "case {case}: no convergence {errs:?}"
        );
    }
}

#[test]
fn flags_case3_fixed_gain_as_diverging() {
    let mut spec = ModelSpec::paper(3).unwrap();
    spec.integrator = settings(0.2);
    let out = simulate(
        &Model::new(&spec).unwrap(),
        &GainSchedule::Fixed,
        false,
        None,
    )
    .unwrap();
    let t = out.t_diverged.expect("diverges");
    assert!(out.diverged && t > 0.05 && t < 0.2, "t_div = {t}");
    assert!(out.metrics.cost.is_finite());
}

#[test]
fn input_delay_is_checked() {
    let mut spec = ModelSpec::paper(1).unwrap();
    for (tau, what) in [
        (-1e-3, "plant.input_delay"),
        (f64::NAN, "plant.input_delay"),
    ] {
        spec.plant.input_delay = tau;
        let err = Model::new(&spec).unwrap_err();
        assert_eq!(err.field(), Some(what));
    }
    spec.plant.input_delay = 0.5 * spec.dt;
    assert!(format!("{}", Model::new(&spec).unwrap_err()).contains("at least"));
    spec.plant.input_delay = spec.t_end;
    assert!(format!("{}", Model::new(&spec).unwrap_err()).contains("< t_end"));
    // The multirate scheme carries the delay through the lag; without one it refuses.
    spec.plant.input_delay = 1e-3;
    spec.integrator = settings(1.0);
    assert!(Model::new(&spec).is_ok());
    spec.plant.channel = crate::model::plant::InputChannel::Identity;
    assert!(format!("{}", Model::new(&spec).unwrap_err()).contains("lag input channel"));
}
