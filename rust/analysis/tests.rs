//! Unit tests of the analysis: closed forms and series as oracles.

use nalgebra::{DMatrix, DVector};

use super::expm::expm;
use super::l1_norm::{l1_norm, DEFAULT_RTOL};
use super::reference_loop::Form;
use super::vanloan;
use super::{analyse_point, Settings};
use crate::model::{Model, ModelSpec};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn expm_rotation_and_jordan_block() {
    let th = 2.5;
    let r = expm("A", &DMatrix::from_row_slice(2, 2, &[0.0, th, -th, 0.0])).unwrap();
    assert!(close(r[(0, 0)], th.cos(), 1e-14) && close(r[(0, 1)], th.sin(), 1e-14));
    assert!(close(r[(1, 0)], -th.sin(), 1e-14) && close(r[(1, 1)], th.cos(), 1e-14));
    // Jordan block λ = −3, t = 0.7: e^{λt} [[1, t], [0, 1]].
    let t = 0.7;
    let j = expm(
        "A",
        &DMatrix::from_row_slice(2, 2, &[-3.0 * t, t, 0.0, -3.0 * t]),
    )
    .unwrap();
    let e = (-3.0 * t).exp();
    assert!(close(j[(0, 0)], e, 1e-14) && close(j[(0, 1)], t * e, 1e-14));
    assert_eq!(j[(1, 0)], 0.0);
}

#[test]
fn expm_large_norm_and_series() {
    // Diagonal with a large spread: scaling and squaring must keep every entry.
    let d = DMatrix::from_diagonal(&DVector::from_vec(vec![-50.0, -0.1, 3.0]));
    let e = expm("A", &d).unwrap();
    for (i, v) in [-50.0f64, -0.1, 3.0].iter().enumerate() {
        assert!(
            close(e[(i, i)], v.exp(), 1e-13),
            "{} vs {}",
            e[(i, i)],
            v.exp()
        );
    }
    // A small general matrix against its Taylor series (60 terms, converged).
    let a = DMatrix::from_row_slice(3, 3, &[0.1, -0.4, 0.3, 0.2, -0.5, 0.05, -0.3, 0.25, 0.15]);
    let mut term = DMatrix::<f64>::identity(3, 3);
    let mut sum = term.clone();
    for k in 1..60 {
        term = &term * &a / k as f64;
        sum += &term;
    }
    assert!((expm("A", &a).unwrap() - sum).amax() < 1e-15);
    assert!(expm("A", &DMatrix::from_element(1, 1, f64::NAN)).is_err());
}

#[test]
fn van_loan_integral_closed_form() {
    // ∫₀^τ e^{as} ds = (e^{aτ} − 1)/a for a scalar, and the Jordan block's (1,2) entry.
    let st = vanloan::step(&DMatrix::from_element(1, 1, -2.0), 0.3).unwrap();
    assert!(close(st.psi[(0, 0)], ((-0.6f64).exp() - 1.0) / -2.0, 1e-14));
    assert!(close(st.phi[(0, 0)], (-0.6f64).exp(), 1e-14));
    let j = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]);
    let st = vanloan::step(&j, 2.0).unwrap();
    // ∫₀² s e^{−s} ds = 1 − 3e^{−2}.
    assert!(close(st.psi[(0, 1)], 1.0 - 3.0 * (-2.0f64).exp(), 1e-14));
}

fn siso(den: &[f64], num: &[f64]) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>) {
    // Controllable canonical form of num/den, den monic, lowest power first.
    let n = den.len();
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..n {
        a[(n - 1, j)] = -den[j];
    }
    let mut b = DVector::zeros(n);
    b[n - 1] = 1.0;
    let c = DMatrix::from_row_slice(1, n, num);
    (a, b, c)
}

#[test]
fn l1_norm_closed_forms() {
    // 1/(s + a) → 1/a.
    let (a, b, c) = siso(&[4.0], &[1.0]);
    let br = l1_norm(&a, &b, &c, &[0.0], DEFAULT_RTOL).unwrap();
    assert!(
        br.lower <= 0.25 && 0.25 <= br.upper && br.relative_width() <= 1e-6,
        "{br:?}"
    );
    // (s − 1)/((s + 1)(s + 2)) = −2e^{−t} + 3e^{−2t}: one sign change, norm 5/6.
    let (a, b, c) = siso(&[2.0, 3.0], &[-1.0, 1.0]);
    let br = l1_norm(&a, &b, &c, &[0.0], DEFAULT_RTOL).unwrap();
    let want = 5.0 / 6.0;
    assert!(
        br.lower <= want && want <= br.upper && br.relative_width() <= 1e-6,
        "{br:?}"
    );
    assert_eq!(br.sign_changes, 1);
    // Feedthrough adds |D|.
    let br = l1_norm(&a, &b, &c, &[-0.5], DEFAULT_RTOL).unwrap();
    assert!(br.lower <= want + 0.5 && want + 0.5 <= br.upper);
}

#[test]
fn l1_norm_underdamped_against_fine_integral() {
    // 1/(s² + 0.4 s + 4): h = e^{−0.2t} sin(ωd t)/ωd with ωd = √3.96; many sign changes.
    let (a, b, c) = siso(&[4.0, 0.4], &[1.0, 0.0]);
    let br = l1_norm(&a, &b, &c, &[0.0], DEFAULT_RTOL).unwrap();
    let wd = 3.96f64.sqrt();
    // Exact: Σ over half-periods of ∫|e^{−0.2t} sin(ωd t)|/ωd, each in closed form.
    let (s, w) = (-0.2f64, wd);
    let prim = |t: f64| (s * t).exp() * (s * (w * t).sin() - w * (w * t).cos()) / (s * s + w * w);
    let mut exact = 0.0;
    for j in 0..4000 {
        let (t0, t1) = (
            j as f64 * std::f64::consts::PI / w,
            (j + 1) as f64 * std::f64::consts::PI / w,
        );
        exact += (prim(t1) - prim(t0)).abs() / w;
    }
    assert!(
        br.lower <= exact * (1.0 + 1e-12) && exact <= br.upper * (1.0 + 1e-12),
        "{br:?} vs {exact}"
    );
    assert!(br.relative_width() <= 1e-6);
    assert!(br.sign_changes > 50);
}

#[test]
fn l1_norm_rejects_unstable_and_nan() {
    let (a, b, c) = siso(&[-1.0], &[1.0]);
    assert!(l1_norm(&a, &b, &c, &[0.0], DEFAULT_RTOL).is_err());
    let (a, b, c) = siso(&[1.0], &[f64::NAN]);
    assert!(l1_norm(&a, &b, &c, &[0.0], DEFAULT_RTOL).is_err());
}

#[test]
fn standard_form_delay_margin_closed_form() {
    let model = Model::new(&ModelSpec::paper(1).unwrap()).unwrap();
    let s = Settings {
        form: Form::Standard,
        lipschitz: 10.0,
        rtol: DEFAULT_RTOL,
    };
    for (k, w) in [(20.0, 1.0), (3.0, 0.1), (50.0, 10.0)] {
        let p = analyse_point(&model, k, w, &s).unwrap();
        let want = std::f64::consts::FRAC_PI_2 / (w * k);
        assert!(
            close(p.margins.tdm, want, 1e-10),
            "{} vs {want}",
            p.margins.tdm
        );
        assert!(close(p.margins.crossover, w * k, 1e-10));
        assert!(p.certified);
    }
}

#[test]
fn hermite_abs_matches_fine_sum() {
    use super::interp::hermite_abs;
    // H(t) = (t − 0.3)(t − 0.8) t-ish cubic from its end data on [0, 2].
    let h = |s: f64| (s - 0.6) * (s - 1.6) * (s + 0.5);
    let dh = |s: f64| (s - 1.6) * (s + 0.5) + (s - 0.6) * (s + 0.5) + (s - 0.6) * (s - 1.6);
    let (got, min_abs) = hermite_abs(h(0.0), h(2.0), dh(0.0), dh(2.0), 2.0);
    let n = 2_000_000;
    let fine: f64 = (0..n)
        .map(|i| h((i as f64 + 0.5) * 2.0 / n as f64).abs())
        .sum::<f64>()
        * 2.0
        / n as f64;
    assert!((got - fine).abs() < 1e-9, "{got} vs {fine}");
    assert_eq!(min_abs, 0.0);
}
