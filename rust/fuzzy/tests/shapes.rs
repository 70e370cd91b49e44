//! Each shape against its closed form, written out independently of the implementation.

use crate::fuzzy::shapes::*;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-14, "{a} vs {b}");
}

fn build(name: &str, p: &[f64]) -> Shape {
    Shape::from_name("t", name, p).unwrap().unwrap()
}

#[test]
fn smooth_shapes_match_their_definitions() {
    let g = |x: f64, s: f64, c: f64| (-(x - c) * (x - c) / (2.0 * s * s)).exp();
    let sg = |x: f64, a: f64, c: f64| 1.0 / (1.0 + (-a * (x - c)).exp());
    for i in 0..=200 {
        let x = -2.0 + 0.03 * i as f64;
        let g2 = build("gauss2mf", &[0.3, 0.2, 0.5, 1.0]);
        let want =
            if x < 0.2 { g(x, 0.3, 0.2) } else { 1.0 } * if x > 1.0 { g(x, 0.5, 1.0) } else { 1.0 };
        close(g2.eval(x), want);
        let bell = build("gbellmf", &[0.4, 2.5, 0.1]);
        close(
            bell.eval(x),
            1.0 / (1.0 + ((x - 0.1) / 0.4).abs().powf(5.0)),
        );
        close(build("sigmf", &[3.0, 0.5]).eval(x), sg(x, 3.0, 0.5));
        let d = build("dsigmf", &[5.0, -0.5, 4.0, 1.5]);
        close(d.eval(x), (sg(x, 5.0, -0.5) - sg(x, 4.0, 1.5)).abs());
        let p = build("psigmf", &[5.0, -0.5, -4.0, 1.5]);
        close(p.eval(x), sg(x, 5.0, -0.5) * sg(x, -4.0, 1.5));
        close(build("constant", &[0.25]).eval(x), 0.25);
    }
}

#[test]
fn spline_shapes_match_their_definitions() {
    let (a, b) = (-1.0, 2.0);
    let s = build("smf", &[a, b]);
    let z = build("zmf", &[a, b]);
    let pi = build("pimf", &[-1.0, 0.0, 0.5, 2.0]);
    for i in 0..=100 {
        let x = -1.5 + 0.04 * i as f64;
        let t: f64 = (x - a) / (b - a);
        let want = if x <= a {
            0.0
        } else if x <= 0.5 * (a + b) {
            2.0 * t * t
        } else if x <= b {
            1.0 - 2.0 * (1.0 - t).powi(2)
        } else {
            1.0
        };
        close(s.eval(x), want);
        close(z.eval(x), 1.0 - want);
        let up = build("smf", &[-1.0, 0.0]).eval(x);
        let down = build("zmf", &[0.5, 2.0]).eval(x);
        close(pi.eval(x), up.min(down));
    }
    close(s.eval(0.5), 0.5);
    assert_eq!(s.kinks(), ([a, 0.5, b, 0.0], 3));
}

#[test]
fn shapes_are_validated_and_named() {
    let bad = |name: &str, p: &[f64]| Shape::from_name("f", name, p).unwrap().unwrap_err();
    assert_eq!(bad("gbellmf", &[0.0, 1.0, 0.0]).field(), Some("f"));
    assert_eq!(bad("gbellmf", &[1.0, 1.0]).field(), Some("f"));
    assert_eq!(bad("gauss2mf", &[0.0, 1.0, 1.0, 1.0]).field(), Some("f"));
    assert_eq!(bad("smf", &[1.0, 1.0]).field(), Some("f"));
    assert_eq!(bad("pimf", &[0.0, 2.0, 1.0, 3.0]).field(), Some("f"));
    assert_eq!(bad("constant", &[1.5]).field(), Some("f"));
    assert_eq!(bad("sigmf", &[f64::NAN, 0.0]).field(), Some("f[0]"));
    assert!(Shape::from_name("f", "trimf", &[0.0, 1.0, 2.0]).is_none());
    for name in [
        "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "smf", "zmf", "pimf",
    ] {
        let n = match name {
            "gbellmf" => 3,
            "sigmf" | "smf" | "zmf" => 2,
            _ => 4,
        };
        let p: Vec<f64> = (0..n).map(|i| 0.5 + i as f64).collect();
        let shape = build(name, &p);
        assert_eq!(shape.name(), name);
        assert_eq!(shape.params(), p);
    }
}
