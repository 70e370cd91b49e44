//! Stability margins of a loop opened at the plant input, `L(s) = −C_o(sI − A_o)⁻¹B_o`
//! (strictly proper): gain crossovers `|L(jω)| = 1`, phase crossovers `Im L(jω) = 0,
//! Re L < 0`, each bracketed on a logarithmic grid and refined by bisection.
//!
//! With the loop stable at zero delay, a closed-loop pole reaches the imaginary axis at the
//! smallest delay `τ` with `L(jω_c) e^{−jω_cτ} = −1`, so the time-delay margin is
//! `min over crossovers of mod(arg L(jω_c) + π, 2π) / ω_c` (Cao & Hovakimyan, IEEE TAC 2010).
//! A sign-change search can miss two crossovers closer together than the grid spacing;
//! the grid (60 points per decade over the system's own frequency span) makes that a
//! near-tangency of `|L|` to 1, which changes the margin only to the same near-tangency.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

use crate::design;

/// Grid density of the bracketing search.
const PER_DECADE: f64 = 60.0;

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

/// Frequency response of `L(jw) = −C_o (jwI − A_o)⁻¹ B_o`.
pub struct LoopResponse<'a> {
    a: &'a DMatrix<f64>,
    b: DVector<Complex<f64>>,
    c: DMatrix<Complex<f64>>,
}

impl<'a> LoopResponse<'a> {
    /// The response of the open loop `(A_o, B_o, C_o)`.
    pub fn new(a: &'a DMatrix<f64>, b: &DVector<f64>, c: &DMatrix<f64>) -> Self {
        LoopResponse {
            a,
            b: b.map(|v| Complex::new(v, 0.0)),
            c: c.map(|v| Complex::new(v, 0.0)),
        }
    }

    /// `L(jw)`; infinite where `jw` is a pole.
    pub fn eval(&self, w: f64) -> Complex<f64> {
        let n = self.a.nrows();
        let m = DMatrix::from_fn(n, n, |i, j| {
            let re = -self.a[(i, j)];
            Complex::new(re, if i == j { w } else { 0.0 })
        });
        match m.lu().solve(&self.b) {
            Some(x) => -(&self.c * x)[(0, 0)],
            None => Complex::new(f64::INFINITY, 0.0),
        }
    }
}

/// Bisection of a sign change of `g` on `[lo, hi]` (geometric mid-points), to 1e-13 relative.
fn refine(mut lo: f64, mut hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    let g_lo = g(lo);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if hi - lo <= 1e-13 * hi {
            break;
        }
        if (g(mid) > 0.0) == (g_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// The frequency span to search: three decades beyond the fastest and slowest dynamics.
fn span(a_open: &DMatrix<f64>, a_closed: &DMatrix<f64>) -> (f64, f64) {
    let mags: Vec<f64> = design::eigenvalues(a_open)
        .into_iter()
        .chain(design::eigenvalues(a_closed))
        .map(|l| l.re.hypot(l.im))
        .filter(|&m| m > 0.0 && m.is_finite())
        .collect();
    let lo = mags.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().cloned().fold(0.0, f64::max);
    if mags.is_empty() {
        (1e-3, 1e3)
    } else {
        (lo * 1e-3, hi * 1e3)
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
