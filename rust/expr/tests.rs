//! Unit tests of the expression compiler: syntax, errors, exactness of the tape against a
//! naive tree walk, and the symbolic derivative against central differences.

use super::tape::{apply_bin, apply_func};
use super::*;

fn walk(n: &Node, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
    match n {
        Node::Num(v) => *v,
        Node::Var(Var::X(i)) => x[*i],
        Node::Var(Var::Z) => z,
        Node::Var(Var::T) => t,
        Node::Var(Var::U) => u,
        Node::Neg(a) => -walk(a, x, z, t, u),
        Node::Call(f, a) => apply_func(*f, walk(a, x, z, t, u)),
        Node::Bin(op, a, b) => apply_bin(*op, walk(a, x, z, t, u), walk(b, x, z, t, u)),
    }
}

fn plant(src: &str) -> Expr {
    Expr::parse(src, Context::Plant).unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn value(src: &str) -> f64 {
    plant(src).eval(&[0.5, -1.5, 2.0], 0.25, 1.75, -3.0)
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(value("-2^2"), -4.0);
    assert_eq!(value("2^-1"), 0.5);
    assert_eq!(value("2^3^2"), 512.0);
    assert_eq!(value("2**3"), 8.0);
    assert_eq!(value("1 - 2 - 3"), -4.0);
    assert_eq!(value("8 / 4 / 2"), 1.0);
    assert_eq!(value("2 * 3 + 4 * 5"), 26.0);
    assert_eq!(value("-(1 + 2) * 3"), -9.0);
    assert_eq!(value("--3"), 3.0);
    assert_eq!(value("+3"), 3.0);
    assert_eq!(value("1e-3 * 1E3"), 1.0);
    assert_eq!(value(".5 + 2."), 2.5);
    assert_eq!(value("x1 + x2 * x3"), 0.5 - 3.0);
    assert_eq!(value("z + z1 + t + u"), 0.25 + 0.25 + 1.75 - 3.0);
    assert_eq!(value("min(3, 1, 2) + max(-1, x1)"), 1.5);
    assert_eq!(value("pi"), std::f64::consts::PI);
    assert_eq!(value("sign(-2) + sign(0) + sign(x3)"), 0.0);
}

#[test]
fn nan_and_infinity_propagate() {
    assert!(value("1/(x1 - x1)").is_infinite());
    assert!(value("log(-1)").is_nan());
    assert!(value("sqrt(x2)").is_nan());
    assert!(value("min(log(-1), 1)").is_nan());
    assert!(value("max(1, log(-1))").is_nan());
    assert!(value("sign(log(-1))").is_nan());
    assert_eq!(value("exp(1000)"), f64::INFINITY);
}

#[test]
fn errors_point_at_the_problem() {
    let cases = [
        ("2*x1 + y", 8, "unknown variable \"y\""),
        ("2*x1 +", 7, "unexpected end"),
        ("2 x1", 3, "expected an operator"),
        ("(x1 + 2", 1, "never closed"),
        ("x1 + 2)", 7, "unmatched ')'"),
        ("foo(x1)", 1, "unknown function \"foo\""),
        ("sin(x1, x2)", 1, "takes 1 argument"),
        ("max(x1)", 1, "at least 2"),
        ("sin + 1", 1, "is a function"),
        ("x0", 1, "numbered from x1"),
        ("x01", 1, "leading zeros"),
        ("z2", 1, "one unmodeled output"),
        ("1 # 2", 3, "unexpected character"),
        ("", 1, "empty expression"),
        ("2 * * 3", 5, "expected a number"),
    ];
    for (src, col, msg) in cases {
        let e = Expr::parse(src, Context::Plant).unwrap_err();
        assert_eq!(e.column(), col, "{src}: {e}");
        assert!(e.message.contains(msg), "{src}: {e}");
    }
    let e = Expr::parse("x1 * t + u", Context::Drive).unwrap_err();
    assert_eq!(e.column(), 10);
    assert!(e.message.contains("cannot be used in the drive"), "{e}");
    let e = Expr::parse("cos(x1)", Context::Reference).unwrap_err();
    assert_eq!(e.column(), 5);
    let f = plant("x1 + x3^2");
    let err = f.check_order(2, "plant.nonlinearity").unwrap_err();
    assert_eq!(err.field(), Some("plant.nonlinearity"));
    assert!(err
        .to_string()
        .contains("x3 is beyond the plant order n = 2 (allowed: x1..x2) at column 6"));
    assert!(f.check_order(3, "f").is_ok());
    assert_eq!(f.max_state(), 3);
}

#[test]
fn hostile_input_is_an_error_not_a_crash() {
    let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
    assert!(Expr::parse(&deep, Context::Plant).is_err());
    let minus = format!("{}1", "-".repeat(5000));
    assert!(Expr::parse(&minus, Context::Plant).is_err());
    // A right-nested chain of distinct factors keeps many values alive at once.
    let chain: String =
        (0..70).map(|i| format!("(x1 + {i})*(")).collect::<String>() + "1" + &")".repeat(70);
    let e = Expr::parse(&chain, Context::Plant).unwrap_err();
    assert!(e.message.contains("intermediate values"), "{e}");
    assert!(Expr::parse("x9", Context::Plant).is_err());
}

#[test]
fn tape_matches_tree_walk_bit_for_bit() {
    let sources = [
        "(sin(0.4*t) + 1)*x1^2 + (2*cos(0.35*t) + 0.5)*x2^2 + (sin(0.3*t) + 0.3)*x1*sin(x1^2) \
         + sin(0.35*t)*cos(0.4*t) + 0.5*x2*cos(x2^2 + 0.5*cos(0.3*t)) + sin(0.3*t)*cos(0.4*t)*z^2",
        "2/x1 - 3/x2 + x1/2 - x2/3 + 2 - x1 + (x1 - 2) + x1^x2 + x3^2.5 + 2^x1",
        "min(x1, x2) * max(t, u) + abs(x2) * sign(x1) + tanh(u) + exp(-t) + log(t) + sqrt(t) \
         + tan(x1)",
        "x1*x1*x1 + (x1*x1)*x1 + -x1 + -(2*3)*x1 + 2*3*x1",
    ];
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    for src in sources {
        let e = plant(src);
        for _ in 0..200 {
            let x = [rnd(), rnd(), rnd().abs()];
            let (z, t, u) = (rnd(), rnd().abs(), rnd());
            let a = e.eval(&x, z, t, u);
            let b = walk(e.tree(), &x, z, t, u);
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{src}"
            );
        }
    }
}

#[test]
fn common_subexpressions_are_computed_once() {
    let e = plant("sin(0.3*t)*x1 + sin(0.3*t)*x2");
    let sines = e
        .tape()
        .ops
        .iter()
        .filter(|o| matches!(o.op, Op::Func(Func::Sin)))
        .count();
    assert_eq!(sines, 1, "{:?}", e.tape().ops);
}

#[test]
fn derivatives_match_central_differences() {
    let sources = [
        "cos(0.5*t)",
        "3*sin(2*t + 0.3) - 0.5",
        "t^3 - 2*t^2 + t/3",
        "exp(-t)*cos(t)",
        "tan(0.2*t) + tanh(t - 1)",
        "sqrt(1 + t^2) + log(2 + t)",
        "2^t + t^t",
        "1/(1 + t^2)",
        "min(sin(t), cos(t)) + max(t, 1.5) + abs(t - 2)",
        "sign(t - 1) + 4",
        "-(t - 1)^2",
    ];
    for src in sources {
        let r = Expr::parse(src, Context::Reference).unwrap();
        let dr = r.derivative_t().unwrap();
        // The printed derivative parses back to the same values.
        let again = Expr::parse(dr.source(), Context::Reference).unwrap();
        for &t in &[0.3, 0.77, 1.3, 2.6, 3.1] {
            let h = 1e-6;
            let fd = (r.eval_t(t + h) - r.eval_t(t - h)) / (2.0 * h);
            let d = dr.eval_t(t);
            assert!(
                (d - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                "{src} at {t}: {d} vs {fd}"
            );
            assert_eq!(
                d.to_bits(),
                again.eval_t(t).to_bits(),
                "{src} -> {}",
                dr.source()
            );
        }
    }
    let c = Expr::parse("7", Context::Reference).unwrap();
    assert_eq!(c.derivative_t().unwrap().source(), "0.0");
}

#[test]
fn usage_flags() {
    let e = plant("x1 + z^2");
    assert!(e.uses_z() && !e.uses_u());
    assert!(plant("u*0").uses_u());
    assert_eq!(plant("1"), plant("1"));
    assert_ne!(plant("1"), plant("1.0"));
}

/// Runs `f` on a thread with a small stack (512 KiB, as on some platforms' secondary
/// threads; unoptimised builds have larger frames and get 4 MiB), so that a pass whose
/// stack use grows with the input fails the test loudly.
fn on_small_stack(f: impl FnOnce() + Send + 'static) {
    let kib = if cfg!(debug_assertions) { 4096 } else { 512 };
    std::thread::Builder::new()
        .stack_size(kib * 1024)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap();
}

fn balanced(levels: u32) -> String {
    if levels == 0 {
        "x1".into()
    } else {
        let s = balanced(levels - 1);
        format!("({s}+{s})")
    }
}

#[test]
fn long_flat_chains_are_refused_not_overflowed() {
    on_small_stack(|| {
        let long = "x1+".repeat(100_000) + "x1";
        let e = Expr::parse(&long, Context::Plant).unwrap_err();
        assert!(e.message.contains("bytes long"), "{e}");
        let deep = "x1+".repeat(5_000) + "x1";
        let e = Expr::parse(&deep, Context::Plant).unwrap_err();
        assert!(e.message.contains("chain of more than 1000"), "{e}");
        let wide = balanced(14);
        let e = Expr::parse(&wide, Context::Plant).unwrap_err();
        assert!(e.message.contains("more than 10000"), "{e}");
    });
}

#[test]
fn expressions_at_the_limits_work_on_a_small_stack() {
    on_small_stack(|| {
        // A chain exactly MAX_DEPTH nodes deep, and a wide tree of almost MAX_NODES.
        let deep = "t+".repeat(MAX_DEPTH - 1) + "t";
        let e = Expr::parse(&deep, Context::Reference).unwrap();
        assert_eq!(e.eval_t(2.0), 2.0 * MAX_DEPTH as f64);
        let printed = e.tree().to_string();
        assert_eq!(
            Expr::parse(&printed, Context::Reference).unwrap().tree(),
            e.tree()
        );
        assert_eq!(e.derivative_t().unwrap().eval_t(0.0), MAX_DEPTH as f64);
        let wide = balanced(12).replace("x1", "t");
        let w = Expr::parse(&wide, Context::Reference).unwrap();
        assert_eq!(w.eval_t(1.0), 4096.0);
        assert!(w.derivative_t().is_ok());
        drop((e, w));
    });
}

#[test]
fn a_derivative_too_large_is_refused_quickly() {
    let start = std::time::Instant::now();
    // 7000 factors: refused by depth while parsing.
    let src = "sin(t)*".repeat(7000) + "t";
    assert!(Expr::parse(&src, Context::Reference).is_err());
    // 600 factors parse, but the product rule would give 600 terms of 600 factors.
    let src = "sin(t)*".repeat(600) + "t";
    let e = Expr::parse(&src, Context::Reference).unwrap();
    let err = e.derivative_t().unwrap_err();
    assert!(err.message.contains("rate_expr"), "{err}");
    // A product of 50 factors still has its exact rate.
    let src = "sin(t)*".repeat(50) + "t";
    let e = Expr::parse(&src, Context::Reference).unwrap();
    let d = e.derivative_t().unwrap();
    let h = 1e-6;
    let fd = (e.eval_t(1.0 + h) - e.eval_t(1.0 - h)) / (2.0 * h);
    assert!((d.eval_t(1.0) - fd).abs() < 1e-6 * fd.abs().max(1e-3));
    assert!(start.elapsed().as_secs_f64() < 2.0);
}
