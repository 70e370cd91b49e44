//! The crate comparison of docs/EXPRESSIONS.md: the paper nonlinearities evaluated by the
//! built-ins, by `fuzzy_l1::expr`, and by exmex, fasteval and evalexpr.
//! Run: `cargo run --release` in benches/expr_crates (downloads the three crates).

use std::hint::black_box;
use std::time::Instant;

use fuzzy_l1::expr::{Context, Expr};
use fuzzy_l1::model::nonlinearity::{Nonlinearity, PAPER1_EXPR, PAPER2_EXPR};

const N: usize = 2_000_000;

fn inputs(i: usize) -> (f64, f64, f64, f64) {
    let s = (i % 1000) as f64 * 1e-3;
    (0.3 + s, -0.7 + s, 0.2 - s, 1.0 + s)
}

fn time(name: &str, mut f: impl FnMut(usize) -> f64) -> f64 {
    // warm up
    let mut acc = 0.0;
    for i in 0..N / 10 {
        acc += f(i);
    }
    let t0 = Instant::now();
    for i in 0..N {
        acc += f(black_box(i));
    }
    let ns = t0.elapsed().as_nanos() as f64 / N as f64;
    black_box(acc);
    println!("{name:<40} {ns:8.1} ns/eval");
    ns
}

fn main() {
    for (case, src, builtin) in [
        (1, PAPER1_EXPR, Nonlinearity::Paper1),
        (2, PAPER2_EXPR, Nonlinearity::Paper2),
    ] {
        let src = src.replace('\n', " ");
        println!("--- paper case {case}: {src}");
        time("built-in (hand-written Rust)", |i| {
            let (x1, x2, z, t) = inputs(i);
            builtin.eval(&[x1, x2], z, t, 0.0)
        });
        let tape = Expr::parse(&src, Context::Plant).unwrap();
        println!("    own tape: {} instructions", tape.tape().ops.len());
        time("fuzzy_l1::expr tape (own)", |i| {
            let (x1, x2, z, t) = inputs(i);
            tape.eval(&[x1, x2], z, t, 0.0)
        });
        // exmex: variables sorted alphabetically: t, x1, x2, z
        {
            use exmex::prelude::*;
            let s = src.replace("z^2", "z*z");
            let ex = exmex::parse::<f64>(&s).unwrap();
            let vars: Vec<String> = ex.var_names().to_vec();
            println!("    exmex vars {vars:?}");
            let mut buf = vec![0.0; vars.len()];
            time("exmex 0.20 FlatEx::eval", |i| {
                let (x1, x2, z, t) = inputs(i);
                for (k, v) in vars.iter().enumerate() {
                    buf[k] = match v.as_str() {
                        "x1" => x1,
                        "x2" => x2,
                        "z" => z,
                        _ => t,
                    };
                }
                ex.eval(&buf).unwrap()
            });
        }
        {
            use fasteval::{Compiler, Evaler};
            let s = src.replace('^', "^");
            let parser = fasteval::Parser::new();
            let mut slab = fasteval::Slab::new();
            let compiled = parser
                .parse(&s, &mut slab.ps)
                .unwrap()
                .from(&slab.ps)
                .compile(&slab.ps, &mut slab.cs);
            time("fasteval 0.2 compiled + callback", |i| {
                let (x1, x2, z, t) = inputs(i);
                let mut cb = |name: &str, _args: Vec<f64>| -> Option<f64> {
                    match name {
                        "x1" => Some(x1),
                        "x2" => Some(x2),
                        "z" => Some(z),
                        "t" => Some(t),
                        _ => None,
                    }
                };
                compiled.eval(&slab, &mut cb).unwrap()
            });
        }
        {
            use evalexpr::*;
            let s = src
                .replace("sin(", "math::sin(")
                .replace("cos(", "math::cos(");
            let node = build_operator_tree::<DefaultNumericTypes>(&s).unwrap();
            let mut ctx = HashMapContext::<DefaultNumericTypes>::new();
            time("evalexpr 12 precompiled Node", |i| {
                let (x1, x2, z, t) = inputs(i);
                ctx.set_value("x1".into(), Value::Float(x1)).unwrap();
                ctx.set_value("x2".into(), Value::Float(x2)).unwrap();
                ctx.set_value("z".into(), Value::Float(z)).unwrap();
                ctx.set_value("t".into(), Value::Float(t)).unwrap();
                node.eval_float_with_context(&ctx).unwrap()
            });
        }
    }
}
