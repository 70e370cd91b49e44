//! Lyapunov solves for the L1-norm bracket: the energy norm in which the impulse response
//! cannot grow, and the observability Gramians that bound the tail.
//!
//! For a Hurwitz `A` and a shift `0 ≤ α < −max Re λ(A)`, every solve shares the operator
//! `X ↦ (A + αI)ᵀX + X(A + αI)`, so one LU of its `n² × n²` Kronecker form serves them all.

use nalgebra::{DMatrix, DVector};

use crate::error::{CoreError, Result};

/// A factored Lyapunov operator for `A + αI`.
pub struct Lyapunov {
    n: usize,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Lyapunov {
    /// Factors the operator of `(A + αI)ᵀX + X(A + αI)`.
    pub fn new(a: &DMatrix<f64>, alpha: f64) -> Self {
        let n = a.nrows();
        let shifted = a + DMatrix::<f64>::identity(n, n) * alpha;
        let at = shifted.transpose();
        let eye = DMatrix::<f64>::identity(n, n);
        // vec(Aᵀ X + X A) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(X), column-major vec.
        let kron = eye.kronecker(&at) + at.kronecker(&eye);
        Lyapunov { n, lu: kron.lu() }
    }

    /// `X` with `(A + αI)ᵀX + X(A + αI) = −Q`, symmetrised.
    pub fn solve(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let n = self.n;
        let rhs = DVector::from_iterator(n * n, q.iter().map(|v| -v));
        let sol = self.lu.solve(&rhs).ok_or_else(|| {
            CoreError::design(
                "analysis.A",
                "the Lyapunov equation of the system is singular",
            )
        })?;
        let x = DMatrix::from_column_slice(n, n, sol.as_slice());
        Ok((&x + x.transpose()) * 0.5)
    }
}

/// Diagonal similarity `T = diag(d)` (powers of two, so exact) that balances the row and
/// column norms of `A` (Parlett & Reinsch); returns `d`. Balancing shrinks the condition
/// number of the energy norm and so tightens every bound computed in it.
pub fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    let mut m = a.clone();
    for _sweep in 0..32 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = c + r;
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 {
                c2 *= 2.0;
                r2 /= 2.0;
                f *= 2.0;
            }
            while c2 >= r2 * 2.0 {
                c2 /= 2.0;
                r2 *= 2.0;
                f /= 2.0;
            }
            if (c2 + r2) < 0.95 * s {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}
