//! The discrete controller end to end in the core: the deployed FLC equals the engine bit
//! for bit on the paper system, the fixed-order design against its definitions, the
//! sampled-data run's first-order convergence to the continuous J.

use super::discrete_controller::{controller, Precision};
use super::discrete_design::DiscreteDesign;
use super::sampled::{simulate_discrete, DiscreteRun};
use super::simulate::simulate;
use crate::fuzzy::{flc_tables, paper_system, PAPER_REFERENCE_PARAMS};
use crate::model::schedule::GainSchedule;
use crate::model::{Model, ModelSpec};

/// The deployed FLC (`fuzzy_l1_deploy::FlcTables::evaluate`) and the engine
/// (`FuzzySystem::evaluate`) give the same bits on a 301 × 301 grid of the inputs, and
/// the f32 tables stay within 1e-4 of it.
#[test]
fn deployed_flc_is_the_engine_bit_for_bit() {
    let sys = paper_system(&PAPER_REFERENCE_PARAMS).unwrap();
    let tables = flc_tables(&sys).unwrap();
    let t32 = tables.cast::<f32>();
    let mut ws = sys.workspace();
    for i in 0..=300 {
        for j in 0..=300 {
            let (a, b) = (i as f64 / 300.0, j as f64 / 300.0 * 1.2 - 0.1);
            let want = sys.evaluate(&[a, b], &mut ws);
            assert_eq!(tables.evaluate([a, b]), want, "at ({a}, {b})");
            let got32 = t32.evaluate([a as f32, b as f32]).unwrap() as f64;
            assert!(
                (got32 - want.unwrap()).abs() < 1e-4 * want.unwrap(),
                "f32 at ({a}, {b})"
            );
        }
    }
}

fn model(case: u32, t_end: f64) -> Model {
    let mut spec = ModelSpec::paper(case).unwrap();
    spec.t_end = t_end;
    spec.integrator = crate::model::IntegratorSpec::Rk4;
    Model::new(&spec).unwrap()
}

/// `x̂` after one step from rest with `x = 0`, `r = 1`: `E·0 + H [u_ad; 0]` with
/// `u_ad = (1 − e^{−20 Ts}) kg`, checked through the object-safe controller in both
/// precisions.
#[test]
fn first_step_from_rest() {
    let m = model(1, 1.0);
    let d = DiscreteDesign::new(&m, &GainSchedule::Fixed, 1e-3).unwrap();
    let u_ad = (1.0 - (-20.0f64 * 1e-3).exp()) * d.kg;
    for p in [Precision::F64, Precision::F32] {
        let mut c = controller(&d, p);
        let u = c.step(&[0.0, 0.0], 1.0, 0.0);
        let tol = if p == Precision::F64 { 1e-12 } else { 1e-5 };
        assert!((u - u_ad).abs() <= tol * u_ad, "{p:?}: {u} vs {u_ad}");
        let t = c.telemetry();
        for i in 0..2 {
            let want = d.h[i * 2] * u_ad;
            assert!(
                (t.x_hat[i] - want).abs() <= tol * want.abs().max(1e-12),
                "{p:?} x̂[{i}]"
            );
        }
    }
}

/// J of the sampled-data loop approaches the continuous J at first order in Ts
/// (case 1, fixed gain, 1 s).
#[test]
fn sampled_cost_converges_at_first_order() {
    let m = model(1, 1.0);
    let jc = simulate(&m, &GainSchedule::Fixed, false, None)
        .unwrap()
        .metrics
        .cost;
    let dj: Vec<f64> = [1e-4, 2e-4, 4e-4]
        .iter()
        .map(|&ts| {
            let run = DiscreteRun {
                ts,
                precision: Precision::F64,
                delay_samples: 0,
            };
            let out = simulate_discrete(&m, &GainSchedule::Fixed, &run, false, None).unwrap();
            out.metrics.cost - jc
        })
        .collect();
    for w in dj.windows(2) {
        let q = w[1] / w[0];
        assert!((1.6..=2.6).contains(&q), "{dj:?}");
    }
}
