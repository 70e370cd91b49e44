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
#[ignore]
fn explore_case3() {
    let model = Model::new(&ModelSpec::paper(3).unwrap()).unwrap();
    let s = Settings {
        form: Form::Model,
        lipschitz: 10.0,
        rtol: DEFAULT_RTOL,
    };
    for k in [
        1.0, 5.0, 10.0, 15.0, 18.0, 18.4, 18.5, 19.0, 19.5, 20.0, 25.0,
    ] {
        let t0 = std::time::Instant::now();
        let p = analyse_point(&model, k, 1.0, &s).unwrap();
        let l1 = p.l1.clone();
        println!("k={k} hurwitz={} absc={:.4} lambda={:.6} up={:.6} cert={} tdm={:.5e} pm={:.4} gm={:.4} [{:?}] {:?}us",
            p.hurwitz, p.abscissa, p.lambda, p.lambda_upper, p.certified, p.margins.tdm, p.margins.phase_margin, p.margins.gain_margin_upper,
            l1.map(|b| (b.relative_width(), b.intervals, b.sign_changes)), t0.elapsed().as_micros());
    }
}

#[test]
#[ignore]
fn explore_cost() {
    use super::reference_loop::ReferenceLoop;
    let model = Model::new(&ModelSpec::paper(3).unwrap()).unwrap();
    let lp = ReferenceLoop::new(&model, 20.0, 10.0, Form::Model).unwrap();
    let d = vec![0.0; 2];
    let t0 = std::time::Instant::now();
    for _ in 0..200 {
        let _ = l1_norm(&lp.a_closed, &lp.b_f, &lp.c_x, &d, DEFAULT_RTOL).unwrap();
    }
    println!("l1 {:?}", t0.elapsed() / 200);
    println!(
        "{:?}",
        l1_norm(&lp.a_closed, &lp.b_f, &lp.c_x, &d, DEFAULT_RTOL).unwrap()
    );
    println!("{:?}", crate::design::eigenvalues(&lp.a_closed));
    println!("{}", lp.a_closed);
    let t0 = std::time::Instant::now();
    for _ in 0..100 {
        let _ = vanloan::step(&lp.a_closed, 0.01).unwrap();
    }
    println!("vanloan {:?}", t0.elapsed() / 100);
    let t0 = std::time::Instant::now();
    for _ in 0..100 {
        let _ = super::margins(&lp.a_open, &lp.b_open, &lp.c_open, &lp.a_closed, true);
    }
    println!("margins {:?}", t0.elapsed() / 100);
    println!("{:?}", crate::design::eigenvalues(&lp.a_open));
}
