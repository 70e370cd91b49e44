//! Stability margins of a loop opened at the plant input, `L(s) = −C_o(sI − A_o)⁻¹B_o`
//! (strictly proper): gain crossovers `|L(jω)| = 1`, phase crossovers `Im L(jω) = 0,
//! Re L < 0`, each bracketed on a logarithmic grid and refined by bisection.
//!
//! With the loop stable at zero delay, a closed-loop pole reaches the imaginary axis at the
//! smallest delay `τ` with `L(jω_c) e^{−jω_cτ} = −1`, so the time-delay margin is
//! `min over crossovers of mod(arg L(jω_c) + π, 2π) / ω_c` (Cao & Hovakimyan, IEEE TAC 2010).
//! A sign-change search can miss two crossovers closer together than the grid spacing;
//! the grid (30 points per decade, two decades beyond the system's own frequency span) makes that a
//! near-tangency of `|L|` to 1, which changes the margin only to the same near-tangency.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

use crate::control::design;

/// Grid density of the bracketing search.
const PER_DECADE: f64 = 30.0;

/// Margins of one loop (angles in rad, frequencies in rad/s, delays in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Time-delay margin (∞ without a gain crossover; 0 if the loop is unstable).
    pub tdm: f64,
    /// Crossover frequency that sets the time-delay margin (NaN without one).
    pub tdm_crossover: f64,
    /// Phase margin in (−π, π] at the crossover with the smallest |margin| (∞ without one).
    pub phase_margin: f64,
    /// Crossover frequency of the phase margin.
    pub crossover: f64,
    /// Smallest loop-gain factor > 1 that destabilises (∞ if none is found).
    pub gain_margin_upper: f64,
    /// Largest loop-gain factor < 1 that destabilises (0 if none is found).
    pub gain_margin_lower: f64,
    /// Phase-crossover frequency of the upper gain margin (NaN if none).
    pub phase_crossover: f64,
}

/// Largest loop order evaluated on the stack (larger loops use the heap).
const STACK: usize = 24;

/// Frequency response of `L(jw) = −C_o (jwI − A_o)⁻¹ B_o`, by Gaussian elimination with
/// partial pivoting on `(jwI − A_o)` (small dense systems; no allocation up to 24 states).
pub struct LoopResponse<'a> {
    a: &'a DMatrix<f64>,
    b: &'a DVector<f64>,
    c: &'a DMatrix<f64>,
}

impl<'a> LoopResponse<'a> {
    /// The response of the open loop `(A_o, B_o, C_o)`.
    pub fn new(a: &'a DMatrix<f64>, b: &'a DVector<f64>, c: &'a DMatrix<f64>) -> Self {
        LoopResponse { a, b, c }
    }

    /// `L(jw)`; infinite where `jw` is a pole.
    pub fn eval(&self, w: f64) -> Complex<f64> {
        let n = self.a.nrows();
        if n > STACK {
            let m = DMatrix::from_fn(n, n, |i, j| {
                Complex::new(-self.a[(i, j)], if i == j { w } else { 0.0 })
            });
            let b = self.b.map(|v| Complex::new(v, 0.0));
            return match m.lu().solve(&b) {
                Some(x) => -(0..n).map(|j| x[j] * self.c[(0, j)]).sum::<Complex<f64>>(),
                None => Complex::new(f64::INFINITY, 0.0),
            };
        }
        let zero = Complex::new(0.0, 0.0);
        let mut m = [[zero; STACK + 1]; STACK];
        for i in 0..n {
            for j in 0..n {
                m[i][j] = Complex::new(-self.a[(i, j)], if i == j { w } else { 0.0 });
            }
            m[i][n] = Complex::new(self.b[i], 0.0);
        }
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&p, &q| m[p][col].norm_sqr().total_cmp(&m[q][col].norm_sqr()))
                .unwrap_or(col);
            if m[piv][col].norm_sqr() == 0.0 {
                return Complex::new(f64::INFINITY, 0.0);
            }
            m.swap(piv, col);
            let inv = m[col][col].inv();
            for r in col + 1..n {
                let f = m[r][col] * inv;
                if f != zero {
                    for j in col..=n {
                        let v = m[col][j];
                        m[r][j] -= f * v;
                    }
                }
            }
        }
        let mut x = [zero; STACK];
        for i in (0..n).rev() {
            let mut acc = m[i][n];
            for j in i + 1..n {
                acc -= m[i][j] * x[j];
            }
            x[i] = acc / m[i][i];
        }
        -(0..n).map(|j| x[j] * self.c[(0, j)]).sum::<Complex<f64>>()
    }
}

/// A sign change of `g` on `[lo, hi]`, refined in `ln w` by the Illinois variant of
/// regula falsi (bracketing, superlinear) to 1e-13 relative.
fn refine(lo: f64, hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let (mut fa, mut fb) = (g(lo), g(hi));
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() <= 1e-13 {
            break;
        }
        let mut c = b - fb * (b - a) / (fb - fa);
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let fc = g(c.exp());
        if fc == 0.0 {
            return c.exp();
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        // Stop once the bracket is tight in the variable we return.
        if (b - a).abs() <= 1e-13 * (1.0 + a.abs().max(b.abs())) {
            break;
        }
    }
    (0.5 * (a + b)).exp()
}

/// The frequency span to search: two decades beyond the fastest and slowest dynamics.
fn span(a_open: &DMatrix<f64>, a_closed: &DMatrix<f64>) -> (f64, f64) {
    let mags: Vec<f64> = design::eigenvalues(a_open)
        .into_iter()
        .chain(design::eigenvalues(a_closed))
        .map(|l| l.re.hypot(l.im))
        .filter(|&m| m.is_finite())
        .collect();
    // Integrators come out of the eigenvalue solver as ~1e-13 rather than 0; only modes
    // above roundoff of the largest one set the span.
    let top = mags.iter().cloned().fold(0.0, f64::max);
    let mags: Vec<f64> = mags.into_iter().filter(|&m| m > 1e-9 * top).collect();
    let lo = mags.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().cloned().fold(0.0, f64::max);
    if mags.is_empty() {
        (1e-3, 1e3)
    } else {
        (lo * 1e-2, hi * 1e2)
    }
}

/// Margins of the loop `(A_o, B_o, C_o)` whose closed loop is `a_closed`; `stable` says
/// whether `a_closed` is Hurwitz (if not, the delay margin is 0).
pub fn margins(
    a_open: &DMatrix<f64>,
    b_open: &DVector<f64>,
    c_open: &DMatrix<f64>,
    a_closed: &DMatrix<f64>,
    stable: bool,
) -> Margins {
    let resp = LoopResponse::new(a_open, b_open, c_open);
    let (w_lo, mut w_hi) = span(a_open, a_closed);
    // A strictly proper loop falls below 1 eventually; make sure the grid reaches that.
    for _ in 0..40 {
        if resp.eval(w_hi).norm() < 0.5 {
            break;
        }
        w_hi *= 10.0;
    }
    let count = ((w_hi / w_lo).log10() * PER_DECADE).ceil().max(2.0) as usize;
    let grid: Vec<f64> = (0..=count)
        .map(|i| w_lo * (w_hi / w_lo).powf(i as f64 / count as f64))
        .collect();
    let vals: Vec<Complex<f64>> = grid.iter().map(|&w| resp.eval(w)).collect();
    let mut out = Margins {
        tdm: f64::INFINITY,
        tdm_crossover: f64::NAN,
        phase_margin: f64::INFINITY,
        crossover: f64::NAN,
        gain_margin_upper: f64::INFINITY,
        gain_margin_lower: 0.0,
        phase_crossover: f64::NAN,
    };
    let log_mag = |w: f64| resp.eval(w).norm().ln();
    let imag = |w: f64| resp.eval(w).im;
    for i in 0..count {
        let (g0, g1) = (vals[i].norm().ln(), vals[i + 1].norm().ln());
        if g0.is_finite() && g1.is_finite() && (g0 > 0.0) != (g1 > 0.0) {
            let wc = refine(grid[i], grid[i + 1], log_mag);
            let phase = resp.eval(wc).arg();
            let lag = (phase + PI).rem_euclid(2.0 * PI);
            let pm = if lag > PI { lag - 2.0 * PI } else { lag };
            if lag / wc < out.tdm {
                out.tdm = lag / wc;
                out.tdm_crossover = wc;
            }
            if pm.abs() < out.phase_margin.abs() {
                out.phase_margin = pm;
                out.crossover = wc;
            }
        }
        let (i0, i1) = (vals[i].im, vals[i + 1].im);
        if (i0 > 0.0) != (i1 > 0.0) && i0.is_finite() && i1.is_finite() {
            let wp = refine(grid[i], grid[i + 1], imag);
            let l = resp.eval(wp);
            if l.re < 0.0 {
                let kappa = 1.0 / l.norm();
                if kappa > 1.0 && kappa < out.gain_margin_upper {
                    out.gain_margin_upper = kappa;
                    out.phase_crossover = wp;
                } else if kappa < 1.0 && kappa > out.gain_margin_lower {
                    out.gain_margin_lower = kappa;
                }
            }
        }
    }
    // A real pole crossing the origin: L(0) real and negative.
    let l0 = resp.eval(0.0);
    if l0.re.is_finite() && l0.re < 0.0 && l0.im.abs() <= 1e-12 * l0.re.abs() {
        let kappa = -1.0 / l0.re;
        if kappa > 1.0 && kappa < out.gain_margin_upper {
            out.gain_margin_upper = kappa;
            out.phase_crossover = 0.0;
        } else if kappa < 1.0 && kappa > out.gain_margin_lower {
            out.gain_margin_lower = kappa;
        }
    }
    if !stable {
        out.tdm = 0.0;
    }
    out
}
