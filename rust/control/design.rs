//! Controller design helpers: pole placement (Ackermann), the Lyapunov matrix `P` and the
//! feedforward gain `kg` of the L1 controller (docs/MODEL.md §2).
//!
//! Matrices are dense `nalgebra::DMatrix<f64>`; the plants here are small (n ≤ 8) so the
//! Kronecker-product Lyapunov solve (an n²×n² LU) is exact enough and simple to verify.

use nalgebra::{DMatrix, DVector};

use crate::error::{CoreError, Result};

/// A pole of the desired closed loop, `re + i·im` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    pub re: f64,
    pub im: f64,
}

/// The characteristic polynomial of `poles`, monic, coefficients highest power first
/// (`[1, a_{n-1}, …, a_0]`). Fails unless complex poles come in conjugate pairs.
pub fn poly_from_poles(field: &str, poles: &[Pole]) -> Result<Vec<f64>> {
    for (i, p) in poles.iter().enumerate() {
        if !p.re.is_finite() || !p.im.is_finite() {
            return Err(CoreError::NonFinite {
                field: format!("{field}[{i}]"),
            });
        }
    }
    // Multiply out in complex arithmetic, then insist the imaginary parts cancel.
    let mut coef: Vec<(f64, f64)> = vec![(1.0, 0.0)];
    for p in poles {
        let mut next = vec![(0.0, 0.0); coef.len() + 1];
        for (k, &(cr, ci)) in coef.iter().enumerate() {
            next[k].0 += cr;
            next[k].1 += ci;
            // −p · c
            next[k + 1].0 -= p.re * cr - p.im * ci;
            next[k + 1].1 -= p.re * ci + p.im * cr;
        }
        coef = next;
    }
    let scale = coef.iter().map(|c| c.0.abs()).fold(1.0, f64::max);
    if coef.iter().any(|c| c.1.abs() > 1e-9 * scale) {
        return Err(CoreError::invalid(
            field,
            "complex poles must come in conjugate pairs so that the gain is real",
        ));
    }
    Ok(coef.into_iter().map(|c| c.0).collect())
}

/// Controllability matrix `[b, A b, …, A^{n-1} b]`.
pub fn controllability(a: &DMatrix<f64>, b: &DVector<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut m = DMatrix::zeros(n, n);
    let mut col = b.clone();
    for j in 0..n {
        m.set_column(j, &col);
        col = a * &col;
    }
    m
}

/// State feedback `km` with `eig(A − b kmᵀ) = poles`, by Ackermann's formula
/// `kmᵀ = e_nᵀ 𝒞⁻¹ φ(A)`. Fails with a `Design` error if `(A, b)` is not controllable.
pub fn place_poles(a: &DMatrix<f64>, b: &DVector<f64>, poles: &[Pole]) -> Result<DVector<f64>> {
    let n = a.nrows();
    if poles.len() != n {
        return Err(CoreError::shape(
            "plant.poles",
            format!("{n} poles (one per state)"),
            format!("{}", poles.len()),
        ));
    }
    let phi = poly_from_poles("plant.poles", poles)?;
    let ctrb = controllability(a, b);
    let sv = ctrb.clone().svd(false, false).singular_values;
    let smax = sv.max();
    if !(sv.min() > 1e-10 * smax.max(1e-300)) {
        return Err(CoreError::design(
            "plant",
            "the pair (A, b) is not controllable, so the poles cannot be placed",
        ));
    }
    // φ(A) by Horner's rule.
    let mut phi_a = DMatrix::<f64>::zeros(n, n);
    for &c in &phi {
        phi_a = &phi_a * a + DMatrix::identity(n, n) * c;
    }
    let lu = ctrb.lu();
    // Row e_nᵀ 𝒞⁻¹ = solve 𝒞ᵀ w = e_n.
    let mut en = DVector::zeros(n);
    en[n - 1] = 1.0;
    let w = ctrb_transpose_solve(&lu, &en, n)?;
    Ok(phi_a.transpose() * w)
}

fn ctrb_transpose_solve(
    lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    rhs: &DVector<f64>,
    n: usize,
) -> Result<DVector<f64>> {
    let inv = lu
        .try_inverse()
        .ok_or_else(|| CoreError::design("plant", "the controllability matrix is singular"))?;
    debug_assert_eq!(inv.nrows(), n);
    Ok(inv.transpose() * rhs)
}

/// Eigenvalues of a real square matrix as `(re, im)` pairs.
pub fn eigenvalues(m: &DMatrix<f64>) -> Vec<Pole> {
    m.clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| Pole { re: z.re, im: z.im })
        .collect()
}

/// Fails with a `Design` error naming `field` unless every eigenvalue of `m` has a
/// negative real part.
pub fn check_hurwitz(field: &str, m: &DMatrix<f64>) -> Result<()> {
    let eig = eigenvalues(m);
    if let Some(p) = eig.iter().find(|p| !(p.re < 0.0)) {
        return Err(CoreError::design(
            field,
            format!(
                "Am = A - b km^T must be Hurwitz, but it has the eigenvalue {:.6} {:+.6}i",
                p.re, p.im
            ),
        ));
    }
    Ok(())
}

/// Solves `Amᵀ P + P Am = −Q` for symmetric positive definite `P`.
///
/// `Q` must be symmetric positive definite and `Am` Hurwitz (checked by the caller).
/// The result is symmetrised; its relative residual is checked to be ≤ 1e-12.
pub fn lyapunov(am: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = am.nrows();
    let amt = am.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    // vec(Amᵀ P + P Am) = (I ⊗ Amᵀ + Amᵀ ⊗ I) vec(P) for column-major vec.
    let kron = eye.kronecker(&amt) + amt.kronecker(&eye);
    let rhs = DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let sol = kron
        .lu()
        .solve(&rhs)
        .ok_or_else(|| CoreError::design("l1.Q", "the Lyapunov equation is singular"))?;
    let p = DMatrix::from_column_slice(n, n, sol.as_slice());
    let p = (&p + p.transpose()) * 0.5;
    let residual = (&amt * &p + &p * am + q).norm();
    let scale = q.norm() + 2.0 * am.norm() * p.norm();
    if !(residual <= 1e-12 * scale) {
        return Err(CoreError::design(
            "l1.Q",
            format!("the Lyapunov solve is inaccurate (relative residual {residual:.3e})"),
        ));
    }
    if p.clone().cholesky().is_none() {
        return Err(CoreError::design(
            "l1.Q",
            "the Lyapunov solution P is not positive definite",
        ));
    }
    Ok(p)
}

/// `kg = −1 / (c Am⁻¹ b)`, the feedforward gain that gives unit DC gain from `r` to `y`.
///
/// Rejects an output with (numerically) zero DC gain through `Am`. This is exactly what
/// happens with the paper's printed `C = [0 1]` on a double integrator: the velocity of a
/// stable loop settles to zero for a constant reference, so no `kg` exists.
pub fn feedforward_gain(am: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>) -> Result<f64> {
    let x = am
        .clone()
        .lu()
        .solve(b)
        .ok_or_else(|| CoreError::design("plant", "Am is singular"))?;
    let dc = c.dot(&x);
    if !(dc.abs() > 1e-12 * c.norm() * b.norm()) {
        return Err(CoreError::design(
            "plant.c",
            "c Am^-1 b = 0: the output has zero DC gain through the desired closed loop, \
             so the feedforward gain kg = -1/(c Am^-1 b) is undefined (the paper's printed \
             C = [0 1] measures the velocity of a double integrator; use c = [1, 0])",
        ));
    }
    Ok(-1.0 / dc)
}

/// True if `m` is symmetric (to 1e-12 relative) and positive definite.
pub fn is_spd(m: &DMatrix<f64>) -> bool {
    let asym = (m - m.transpose()).norm();
    asym <= 1e-12 * m.norm().max(1e-300) && m.clone().cholesky().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn double_integrator() -> (DMatrix<f64>, DVector<f64>) {
        (
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DVector::from_column_slice(&[0.0, 1.0]),
        )
    }

    #[test]
    fn ackermann_places_paper_poles() {
        let (a, b) = double_integrator();
        let poles = [
            Pole {
                re: -21.0,
                im: 0.743,
            },
            Pole {
                re: -21.0,
                im: -0.743,
            },
        ];
        let km = place_poles(&a, &b, &poles).unwrap();
        assert!((km[0] - 441.552049).abs() < 1e-9);
        assert!((km[1] - 42.0).abs() < 1e-12);
        let am = &a - &b * km.transpose();
        let mut eig = eigenvalues(&am);
        eig.sort_by(|p, q| p.im.partial_cmp(&q.im).unwrap());
        assert!((eig[0].re + 21.0).abs() < 1e-9 && (eig[0].im + 0.743).abs() < 1e-9);
        assert!((eig[1].re + 21.0).abs() < 1e-9 && (eig[1].im - 0.743).abs() < 1e-9);
    }

    #[test]
    fn ackermann_third_order_real_poles() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -2.0, -1.0, 0.5]);
        let b = DVector::from_column_slice(&[0.0, 0.0, 1.0]);
        let poles = [
            Pole { re: -1.0, im: 0.0 },
            Pole { re: -2.0, im: 0.0 },
            Pole { re: -3.0, im: 0.0 },
        ];
        let km = place_poles(&a, &b, &poles).unwrap();
        let mut eig: Vec<f64> = eigenvalues(&(&a - &b * km.transpose()))
            .iter()
            .map(|p| p.re)
            .collect();
        eig.sort_by(|x, y| x.partial_cmp(y).unwrap());
        for (got, want) in eig.iter().zip([-3.0, -2.0, -1.0]) {
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
    }

    #[test]
    fn uncontrollable_pair_is_rejected() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
        let b = DVector::from_column_slice(&[1.0, 0.0]);
        let poles = [Pole { re: -3.0, im: 0.0 }, Pole { re: -4.0, im: 0.0 }];
        let err = place_poles(&a, &b, &poles).unwrap_err();
        assert!(matches!(err, CoreError::Design { .. }));
    }

    #[test]
    fn unpaired_complex_pole_is_rejected() {
        let err = poly_from_poles(
            "p",
            &[Pole { re: -1.0, im: 1.0 }, Pole { re: -1.0, im: 0.0 }],
        )
        .unwrap_err();
        assert!(matches!(err, CoreError::Invalid { .. }));
    }

    #[test]
    fn lyapunov_residual_is_tiny() {
        let am = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -441.552049, -42.0]);
        let q = DMatrix::identity(2, 2);
        let p = lyapunov(&am, &q).unwrap();
        let res = (am.transpose() * &p + &p * &am + &q).norm();
        assert!(res <= 1e-12 * (1.0 + 2.0 * am.norm() * p.norm()));
        assert!(is_spd(&p));
    }

    #[test]
    fn velocity_output_has_no_kg() {
        let am = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -441.552049, -42.0]);
        let b = DVector::from_column_slice(&[0.0, 1.0]);
        let c = DVector::from_column_slice(&[0.0, 1.0]);
        let err = feedforward_gain(&am, &b, &c).unwrap_err();
        assert!(err.to_string().contains("C = [0 1]"));
        let c = DVector::from_column_slice(&[1.0, 0.0]);
        let kg = feedforward_gain(&am, &b, &c).unwrap();
        assert!((kg - 441.552049).abs() < 1e-9);
    }

    #[test]
    fn non_hurwitz_is_rejected() {
        let m = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        assert!(check_hurwitz("plant", &m).is_err());
    }
}
