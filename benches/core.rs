//! Criterion benches of the simulation core: one fuzzy evaluation, one RK4 step of the
//! closed loop, whole fitness evaluations, and a parallel batch.

use std::hint::black_box;
use std::sync::atomic::AtomicBool;

use criterion::{criterion_group, criterion_main, Criterion};
use fuzzy_l1::fuzzy::{paper_system, PAPER_REFERENCE_PARAMS};
use fuzzy_l1::integrate::closed_loop::{ClosedLoop, MAX_STATE};
use fuzzy_l1::integrate::Rk4;
use fuzzy_l1::{
    cost_batch, paper_schedules, simulate, GainSchedule, IntegratorSpec, Model, ModelSpec,
    MultirateSettings,
};

fn model(case: u32, t_end: f64) -> Model {
    let mut spec = ModelSpec::paper(case).expect("paper case");
    spec.t_end = t_end;
    spec.integrator = IntegratorSpec::Rk4;
    Model::new(&spec).expect("valid model")
}

fn multirate_model(case: u32, t_end: f64) -> Model {
    let mut spec = ModelSpec::paper(case).expect("paper case");
    spec.t_end = t_end;
    spec.integrator = IntegratorSpec::Multirate(MultirateSettings::default());
    Model::new(&spec).expect("valid model")
}

fn bench_flc(c: &mut Criterion) {
    let sys = paper_system(&PAPER_REFERENCE_PARAMS).expect("paper FLC");
    let mut ws = sys.workspace();
    let mut i = 0u32;
    c.bench_function("paper_flc_evaluate", |b| {
        b.iter(|| {
            // Walk a fixed grid so every branch of the inference is exercised.
            i = (i + 7) % 400;
            let e = (i % 20) as f64 / 19.0;
            let de = (i / 20) as f64 / 19.0;
            black_box(sys.evaluate(black_box(&[e, de]), &mut ws))
        })
    });
}

fn bench_step(c: &mut Criterion) {
    for case in [1u32, 2] {
        let m = model(case, 8.0);
        let cl = ClosedLoop::new(&m, 20.0);
        let mut rk = Rk4::<MAX_STATE>::default();
        // Start from a state on the trajectory, not from rest.
        let mut s = cl.initial_state();
        for i in 0..20_000 {
            rk.step(&cl, i as f64 * 1e-5, 1e-5, &mut s);
        }
        let s0 = s;
        c.bench_function(&format!("rk4_step_case{case}"), |b| {
            b.iter(|| {
                let mut s = s0;
                rk.step(&cl, 0.2, 1e-5, &mut s);
                black_box(s[0])
            })
        });
    }
}

fn bench_fitness(c: &mut Criterion) {
    let fuzzy = GainSchedule::Fuzzy(Box::new(
        paper_system(&PAPER_REFERENCE_PARAMS).expect("FLC"),
    ));
    let mut g = c.benchmark_group("fitness_8s_case1");
    g.sample_size(10);
    for (name, m) in [
        ("rk4", model(1, 8.0)),
        ("multirate", multirate_model(1, 8.0)),
    ] {
        g.bench_function(format!("{name}_fixed"), |b| {
            b.iter(|| black_box(simulate(&m, &GainSchedule::Fixed, false, None).expect("run")))
        });
        g.bench_function(format!("{name}_fuzzy"), |b| {
            b.iter(|| black_box(simulate(&m, &fuzzy, false, None).expect("run")))
        });
    }
    g.finish();
}

fn bench_batch(c: &mut Criterion) {
    // The paper's population on its 8 s scenario with the multirate integrator.
    let m = multirate_model(1, 8.0);
    let rows: Vec<[f64; 9]> = (0..150)
        .map(|i| {
            let mut p = PAPER_REFERENCE_PARAMS;
            p[0] = 8.0 + 4.0 * (i as f64) / 149.0;
            p
        })
        .collect();
    let gains = paper_schedules(&rows).expect("rows");
    let cancel = AtomicBool::new(false);
    let mut g = c.benchmark_group("batch_150_case1_8s_multirate");
    g.sample_size(10);
    g.bench_function("all_threads", |b| {
        b.iter(|| black_box(cost_batch(&m, &gains, &cancel).expect("batch")))
    });
    g.finish();
}

criterion_group!(benches, bench_flc, bench_step, bench_fitness, bench_batch);
criterion_main!(benches);
