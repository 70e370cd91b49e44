//! Criterion benches of the design analysis: one L1-norm bracket (paper reference loops and
//! an 8-state system), one margin search, and a 100 k × 3 ω grid in parallel.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use fuzzy_l1::analysis::{
    analyse_grid, l1_norm, margins, Form, ReferenceLoop, Settings, DEFAULT_RTOL,
};
use fuzzy_l1::{Model, ModelSpec};
use nalgebra::{DMatrix, DVector};

fn model(case: u32) -> Model {
    Model::new(&ModelSpec::paper(case).expect("paper case")).expect("valid model")
}

/// A stable 8-state chain with a lightly damped pair (deterministic entries).
fn eight_states() -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>) {
    let mut a = DMatrix::<f64>::zeros(8, 8);
    for i in 0..8 {
        a[(i, i)] = -1.0 - i as f64;
        if i + 1 < 8 {
            a[(i, i + 1)] = 2.0 + 0.5 * i as f64;
        }
    }
    a[(0, 1)] = 6.0;
    a[(1, 0)] = -6.0;
    let b = DVector::from_fn(8, |i, _| 1.0 / (1.0 + i as f64));
    let c = DMatrix::from_fn(2, 8, |i, j| if (i + j) % 3 == 0 { 1.0 } else { -0.5 });
    (a, b, c)
}

fn bench_l1(c: &mut Criterion) {
    for (case, k) in [(1u32, 20.0), (3, 18.0)] {
        let m = model(case);
        let lp = ReferenceLoop::new(&m, k, 1.0, Form::Model).expect("loop");
        let d = vec![0.0; lp.n];
        c.bench_function(&format!("l1_norm case {case} k={k}"), |b| {
            b.iter(|| l1_norm(black_box(&lp.a_closed), &lp.b_f, &lp.c_x, &d, DEFAULT_RTOL).unwrap())
        });
        c.bench_function(&format!("margins case {case} k={k}"), |b| {
            b.iter(|| {
                margins(
                    black_box(&lp.a_open),
                    &lp.b_open,
                    &lp.c_open,
                    &lp.a_closed,
                    true,
                )
            })
        });
    }
    let (a, bv, cm) = eight_states();
    c.bench_function("l1_norm 8 states", |b| {
        b.iter(|| l1_norm(black_box(&a), &bv, &cm, &[0.0, 0.0], DEFAULT_RTOL).unwrap())
    });
}

fn bench_grid(c: &mut Criterion) {
    let m = model(3);
    let ks: Vec<f64> = (0..100).map(|i| 0.5 + 0.2 * i as f64).collect();
    let omegas = [0.1, 1.0, 10.0];
    let s = Settings {
        form: Form::Model,
        lipschitz: 10.0,
        rtol: DEFAULT_RTOL,
    };
    let mut g = c.benchmark_group("grid");
    g.sample_size(10);
    g.bench_function("case 3, 100 k x 3 omega", |b| {
        b.iter(|| analyse_grid(black_box(&m), &ks, &omegas, &s).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_l1, bench_grid);
criterion_main!(benches);
