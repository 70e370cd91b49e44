//! Compiled expressions against the hand-written built-ins: one evaluation of the paper
//! nonlinearities, and whole simulations of paper cases 1 and 2 (RK4 at 1e-5 s, 1 s of
//! simulated time) with `f` (and the drive `v`) given as built-ins or as expressions.
//! The target (docs/EXPRESSIONS.md): an expression costs at most 2× the built-in per
//! simulation.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use fuzzy_l1::expr::{Context, Expr};
use fuzzy_l1::model::nonlinearity::{
    Drive, Nonlinearity, PAPER1_EXPR, PAPER2_DRIVE_EXPR, PAPER2_EXPR,
};
use fuzzy_l1::{simulate, GainSchedule, IntegratorSpec, Model, ModelSpec};

fn spec(case: u32, expression: bool) -> ModelSpec {
    let mut s = ModelSpec::paper(case).expect("paper case");
    s.t_end = 1.0;
    s.integrator = IntegratorSpec::Rk4;
    if expression {
        let src = if case == 1 { PAPER1_EXPR } else { PAPER2_EXPR };
        let f = Expr::parse(src, Context::Plant).expect("valid f");
        s.plant.nonlinearity = Nonlinearity::Expr(Box::new(f));
        if let Some(u) = s.plant.unmodeled.as_mut() {
            let v = Expr::parse(PAPER2_DRIVE_EXPR, Context::Drive).expect("valid v");
            u.drive = Drive::Expr(Box::new(v));
        }
    }
    s
}

fn bench_eval(c: &mut Criterion) {
    let mut g = c.benchmark_group("nonlinearity_eval");
    for (case, src, builtin) in [
        (1, PAPER1_EXPR, Nonlinearity::Paper1),
        (2, PAPER2_EXPR, Nonlinearity::Paper2),
    ] {
        let expr = Nonlinearity::Expr(Box::new(Expr::parse(src, Context::Plant).expect("f")));
        for (name, f) in [("builtin", &builtin), ("expr", &expr)] {
            let mut i = 0u32;
            g.bench_function(format!("case{case}_{name}"), |b| {
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = (i % 1000) as f64 * 1e-3;
                    black_box(f.eval(black_box(&[0.3 + s, -0.7 + s]), 0.2 - s, 1.0 + s, 0.0))
                })
            });
        }
    }
    g.finish();
}

fn bench_simulation(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate_1s_rk4");
    g.sample_size(10);
    for case in [1u32, 2] {
        for (name, expression) in [("builtin", false), ("expr", true)] {
            let m = Model::new(&spec(case, expression)).expect("valid model");
            g.bench_function(format!("case{case}_{name}"), |b| {
                b.iter(|| black_box(simulate(&m, &GainSchedule::Fixed, false, None).expect("run")))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench_eval, bench_simulation);
criterion_main!(benches);
