//! Nanoseconds per `step` of the deployed controller (`fuzzy_l1_deploy`) on the host:
//! paper case 1 at Ts = 1 ms, with the fixed gain (`k` never changes) and with the
//! hand-picked fuzzy gain evaluated at every step (gain period = Ts, inputs kept above
//! `ke` so the FLC runs), in `f32` and `f64`. Targets (docs/DEPLOY.md): ≤ 50 ns fixed,
//! ≤ 500 ns with the FLC.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use fuzzy_l1::fuzzy::{paper_system, PAPER_REFERENCE_PARAMS};
use fuzzy_l1::run::discrete_design::DiscreteDesign;
use fuzzy_l1::{GainSchedule, IntegratorSpec, Model, ModelSpec};
use fuzzy_l1_deploy::{Controller, Design, Real};

fn design(fuzzy: bool) -> DiscreteDesign {
    let mut s = ModelSpec::paper(1).expect("paper case");
    s.integrator = IntegratorSpec::Rk4;
    let model = Model::new(&s).expect("model");
    let gain = if fuzzy {
        GainSchedule::Fuzzy(Box::new(
            paper_system(&PAPER_REFERENCE_PARAMS).expect("flc"),
        ))
    } else {
        GainSchedule::Fixed
    };
    DiscreteDesign::new(&model, &gain, 1e-3).expect("design")
}

fn run<F: Real>(c: &mut Criterion, name: &str, d: &Design<F, 2>) {
    let mut ctl = Controller::new(d);
    let mut i = 0u32;
    c.bench_function(name, |b| {
        b.iter(|| {
            // A slowly varying state with |e| > ke, so the fuzzy system is consulted.
            i = i.wrapping_add(1);
            let s = F::from_f64((i % 1000) as f64 * 1e-3);
            let x = [F::from_f64(-0.5) + s, F::from_f64(0.3) - s];
            black_box(ctl.step(black_box(&x), F::ONE, F::ZERO))
        })
    });
}

fn bench_step(c: &mut Criterion) {
    let fixed = design(false);
    let mut fuzzy = design(true);
    fuzzy.gain_every = 1;
    run(c, "step_fixed_f64", &fixed.to_fixed::<f64, 2>());
    run(c, "step_fixed_f32", &fixed.to_fixed::<f32, 2>());
    run(c, "step_flc_f64", &fuzzy.to_fixed::<f64, 2>());
    run(c, "step_flc_f32", &fuzzy.to_fixed::<f32, 2>());
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = bench_step
}
criterion_main!(benches);
