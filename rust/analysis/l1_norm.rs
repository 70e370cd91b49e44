//! The L1 norm of a stable LTI system `(A, B, C, D)` with one input and `p` outputs,
//! `‖G‖_L1 = maxᵢ (|Dᵢ| + ∫₀^∞ |Cᵢ e^{At} B| dt)`, as a rigorous bracket `[lower, upper]`.
//!
//! The time axis is cut into intervals on which the impulse response is propagated
//! exactly (`z ← e^{Aτ} z`) and integrated exactly (`∫ h = C Ψ(τ) z`, Van Loan). On an
//! interval `∫|h| ≥ |∫h|` always (the lower bound); it is equal when `h` keeps its sign,
//! which is certified from the endpoint values and a bound `M₂` on `|h''|`:
//! `|h''(a + s)| ≤ ‖Cᵢ‖_{P*} ‖A² z_a‖_P`, valid for all `s ≥ 0` because the energy norm
//! `‖v‖_P = √(vᵀPv)` of `(A + αI)ᵀP + P(A + αI) = −I` never grows along `e^{As}`.
//! If `h'` keeps its sign (`|h'(a)| > M₂τ`) the interval holds at most one zero. Where the
//! sign is not certified the upper bound is `∫|linear interpolant| + M₂τ³/12`, and the
//! interval is bisected until that gap fits its share of the tolerance: a sign change is
//! thereby located to a sub-interval whose gap is below `rtol` times the interval's own
//! lower bound. The tail after the last interval is bounded by
//! Cauchy–Schwarz with the shifted observability Gramian `W`:
//! `∫_T^∞ |h| ≤ √(z_Tᵀ W z_T / 2α)`.
//!
//! The bracket is exact in exact arithmetic; in floating point it carries the rounding of a
//! few matrix products per interval (relative ~1e-14), far below the widths it reports.

use nalgebra::{DMatrix, DVector};

use super::gramian::{balance, Lyapunov};
use super::interp::{abs_linear, hermite_abs};
use super::vanloan;
use crate::control::design;
use crate::error::{CoreError, Result};

/// Target relative width of the bracket (the achieved width is reported).
pub const DEFAULT_RTOL: f64 = 5e-7;

/// Limit on the number of intervals, a guard against pathological inputs.
const MAX_INTERVALS: usize = 2_000_000;

/// Deepest bisection of one interval.
const MAX_DEPTH: u32 = 30;

/// Step levels `τ₀2ᵐ` range over `m ∈ [−LEVEL_OFFSET, LEVEL_OFFSET)`.
const LEVEL_OFFSET: i32 = 64;

/// The bracket of an L1 norm.
#[derive(Debug, Clone, PartialEq)]
pub struct L1Bracket {
    /// Best estimate (the largest per-output mid-point).
    pub value: f64,
    /// `maxᵢ lowerᵢ ≤ ‖G‖_L1`.
    pub lower: f64,
    /// `‖G‖_L1 ≤ maxᵢ upperᵢ`.
    pub upper: f64,
    /// Per-output lower bounds (`p` entries).
    pub output_lower: Vec<f64>,
    /// Per-output upper bounds (`p` entries).
    pub output_upper: Vec<f64>,
    /// End of the integrated horizon in s (the tail beyond it is bounded).
    pub horizon: f64,
    /// Intervals integrated (after bisection).
    pub intervals: usize,
    /// Sign changes of the impulse responses located (final sub-intervals holding one).
    pub sign_changes: usize,
}

impl L1Bracket {
    /// `(upper − lower) / upper`, 0 for a zero norm.
    pub fn relative_width(&self) -> f64 {
        if self.upper > 0.0 {
            (self.upper - self.lower) / self.upper
        } else {
            0.0
        }
    }
}

/// Validates shapes and finiteness of `(A, B, C, D)`: `A` n×n, `B` n, `C` p×n, `D` p.
pub fn check_system(a: &DMatrix<f64>, b: &DVector<f64>, c: &DMatrix<f64>, d: &[f64]) -> Result<()> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(CoreError::shape(
            "A",
            "a square matrix",
            format!("{}x{}", n, a.ncols()),
        ));
    }
    if b.len() != n {
        return Err(CoreError::shape(
            "B",
            format!("{n} entries"),
            format!("{}", b.len()),
        ));
    }
    if c.ncols() != n || c.nrows() == 0 {
        return Err(CoreError::shape(
            "C",
            format!("p x {n} with p >= 1"),
            format!("{}x{}", c.nrows(), c.ncols()),
        ));
    }
    if d.len() != c.nrows() {
        return Err(CoreError::shape(
            "D",
            format!("{} entries", c.nrows()),
            format!("{}", d.len()),
        ));
    }
    for (field, v) in [
        ("A", a.as_slice()),
        ("B", b.as_slice()),
        ("C", c.as_slice()),
        ("D", d),
    ] {
        crate::error::check_all_finite(field, v)?;
    }
    Ok(())
}

/// The L1 norm bracket of `(A, B, C, D)` to the relative width `rtol` (try [`DEFAULT_RTOL`]).
///
/// Fails with `Design` (field `"A"`) unless `A` is Hurwitz: the norm of an unstable system
/// is not finite (unless the unstable part is hidden, which is not decided here).
pub fn l1_norm(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &DMatrix<f64>,
    d: &[f64],
    rtol: f64,
) -> Result<L1Bracket> {
    check_system(a, b, c, d)?;
    if a.nrows() > STACK || c.nrows() > STACK {
        return Err(CoreError::OutOfRange {
            field: "A".into(),
            value: a.nrows().max(c.nrows()) as f64,
            allowed: format!("at most {STACK} states and outputs"),
        });
    }
    let p = c.nrows();
    let feed: Vec<f64> = d.iter().map(|v| v.abs()).collect();
    if a.nrows() == 0 {
        return Ok(finish(vec![0.0; p], vec![0.0; p], &feed, 0.0, 0, 0));
    }
    let abscissa = design::eigenvalues(a)
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if !(abscissa < 0.0) {
        return Err(CoreError::design(
            "A",
            format!("the system is not stable (an eigenvalue has real part {abscissa:.6e} >= 0), so its L1 norm is infinite"),
        ));
    }
    let mut w = Walker::new(a, b, c, -0.5 * abscissa, rtol)?;
    w.run()?;
    let (lo, up) = (w.lower.clone(), w.upper.clone());
    Ok(finish(lo, up, &feed, w.t, w.intervals, w.sign_changes))
}

fn finish(
    lo: Vec<f64>,
    up: Vec<f64>,
    feed: &[f64],
    horizon: f64,
    intervals: usize,
    sign_changes: usize,
) -> L1Bracket {
    // A rounding allowance: each interval's products carry a few ulps.
    let round = 1e-13 + 8.0 * f64::EPSILON * intervals as f64;
    let lo: Vec<f64> = lo
        .iter()
        .zip(feed)
        .map(|(l, f)| (l + f) * (1.0 - round))
        .collect();
    let up: Vec<f64> = up
        .iter()
        .zip(feed)
        .map(|(u, f)| (u + f) * (1.0 + round))
        .collect();
    let lower = lo.iter().cloned().fold(0.0, f64::max);
    let upper = up.iter().cloned().fold(0.0, f64::max);
    let value = lo
        .iter()
        .zip(&up)
        .map(|(l, u)| 0.5 * (l + u))
        .fold(0.0, f64::max);
    L1Bracket {
        value: value.clamp(lower, upper),
        lower,
        upper,
        output_lower: lo,
        output_upper: up,
        horizon,
        intervals,
        sign_changes,
    }
}

/// Propagator and output integral of one step length `τ₀ 2ᵐ`.
struct Level {
    tau: f64,
    phi: DMatrix<f64>,
    c_psi: DMatrix<f64>,
}

/// The state of the interval walk (balanced coordinates).
struct Walker {
    a: DMatrix<f64>,
    a2: DMatrix<f64>,
    c: DMatrix<f64>,
    ca: DMatrix<f64>,
    p_mat: DMatrix<f64>,
    /// `‖Cᵢ‖_{P*}` per output.
    c_dual: Vec<f64>,
    /// Tail Gramians per output.
    grams: Vec<DMatrix<f64>>,
    alpha: f64,
    tau0: f64,
    rtol: f64,
    /// A lower bound of the norm known in advance (the DC gain), for absolute floors.
    scale0: f64,
    /// Step levels `m` stored at `m + LEVEL_OFFSET`.
    levels: Vec<Option<Level>>,
    /// Absolute gap allowed per second of horizon (a share of the norm's tolerance).
    floor: f64,
    z: Vec<f64>,
    t: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    intervals: usize,
    sign_changes: usize,
}

impl Walker {
    fn new(
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        c: &DMatrix<f64>,
        alpha: f64,
        rtol: f64,
    ) -> Result<Self> {
        let n = a.nrows();
        let p = c.nrows();
        let dg = balance(a);
        let a = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * dg[j] / dg[i]);
        let b = DVector::from_fn(n, |i, _| b[i] / dg[i]);
        let c = DMatrix::from_fn(p, n, |i, j| c[(i, j)] * dg[j]);
        let lyap = Lyapunov::new(&a, alpha);
        let p_mat = lyap.solve(&DMatrix::identity(n, n))?;
        let p_inv = p_mat
            .clone()
            .cholesky()
            .map(|ch| ch.inverse())
            .ok_or_else(|| {
                CoreError::design(
                    "A",
                    "the energy-norm matrix is not positive definite (ill-conditioned system)",
                )
            })?;
        let mut c_dual = Vec::with_capacity(p);
        let mut grams = Vec::with_capacity(p);
        for i in 0..p {
            let ci = c.row(i).transpose();
            c_dual.push((ci.transpose() * &p_inv * &ci)[(0, 0)].max(0.0).sqrt());
            grams.push(lyap.solve(&(&ci * ci.transpose()))?);
        }
        let rho = design::eigenvalues(&a)
            .iter()
            .map(|l| l.re.hypot(l.im))
            .fold(0.0, f64::max);
        let dc = a
            .clone()
            .lu()
            .solve(&b)
            .map(|x| (&c * x).amax())
            .unwrap_or(0.0);
        Ok(Walker {
            a2: &a * &a,
            ca: &c * &a,
            a,
            c,
            p_mat,
            c_dual,
            grams,
            alpha,
            tau0: 1.0 / rho.max(alpha),
            rtol,
            scale0: dc,
            levels: (0..2 * LEVEL_OFFSET).map(|_| None).collect(),
            floor: 0.0,
            z: b.as_slice().to_vec(),
            t: 0.0,
            lower: vec![0.0; p],
            upper: vec![0.0; p],
            intervals: 0,
            sign_changes: 0,
        })
    }

    fn level(&mut self, m: i32) -> Result<&Level> {
        let idx = (m + LEVEL_OFFSET).clamp(0, 2 * LEVEL_OFFSET - 1) as usize;
        if self.levels[idx].is_none() {
            let tau = self.tau0 * 2f64.powi(idx as i32 - LEVEL_OFFSET);
            let st = vanloan::step(&self.a, tau)?;
            let c_psi = &self.c * &st.psi;
            self.levels[idx] = Some(Level {
                tau,
                phi: st.phi,
                c_psi,
            });
        }
        Ok(self.levels[idx].as_ref().expect("level just built"))
    }

    fn energy(&self, v: &[f64]) -> f64 {
        quad(&self.p_mat, v).max(0.0).sqrt()
    }

    fn tails(&self) -> Vec<f64> {
        self.grams
            .iter()
            .map(|w| (quad(w, &self.z).max(0.0) / (2.0 * self.alpha)).sqrt())
            .collect()
    }

    /// Walks the time axis until every tail is negligible against the norm.
    fn run(&mut self) -> Result<()> {
        let mut m = 0i32;
        // Steps longer than a few decay times gain nothing and lose the bound's tightness.
        let m_max = ((4.0 / self.alpha / self.tau0).log2().floor() as i32).max(0);
        let mut calm = 0;
        let mut tails = self.tails();
        loop {
            // The tail test costs p quadratic forms; every fourth interval is often enough.
            if self.intervals % 4 == 0 {
                tails = self.tails();
            }
            let scale = self.lower.iter().cloned().fold(self.scale0, f64::max);
            let done = tails.iter().all(|&t| t <= 0.1 * self.rtol * scale);
            if done || self.intervals >= MAX_INTERVALS {
                for (u, t) in self.upper.iter_mut().zip(&tails) {
                    *u += t;
                }
                return Ok(());
            }
            let n = self.z.len();
            let mut z = [0.0; STACK];
            z[..n].copy_from_slice(&self.z);
            self.floor = 1e-2 * self.rtol * scale * self.alpha;
            let refined = self.interval(&z[..n], m, 0, None)?;
            let lv = self.level(m)?;
            let tau = lv.tau;
            let mut next = [0.0; STACK];
            mv(&lv.phi, &z[..n], &mut next[..n]);
            self.t += tau;
            self.z.copy_from_slice(&next[..n]);
            if refined {
                m -= 1;
                calm = 0;
            } else {
                calm += 1;
                if calm >= 2 && m < m_max {
                    m += 1;
                    calm = 0;
                }
            }
        }
    }
}

/// Largest system order (states) the bracket accepts; scratch lives on the stack.
pub const STACK: usize = 24;

/// `out = M x` for a column-major `M` (`out.len()` rows used).
#[inline]
fn mv(m: &DMatrix<f64>, x: &[f64], out: &mut [f64]) {
    let rows = m.nrows();
    out[..rows].iter_mut().for_each(|v| *v = 0.0);
    for (j, &xj) in x.iter().enumerate() {
        let col = &m.as_slice()[j * rows..(j + 1) * rows];
        for i in 0..rows {
            out[i] += col[i] * xj;
        }
    }
}

/// `xᵀ M x`.
#[inline]
fn quad(m: &DMatrix<f64>, x: &[f64]) -> f64 {
    let n = x.len();
    let mut s = 0.0;
    for j in 0..n {
        let col = &m.as_slice()[j * n..(j + 1) * n];
        let mut c = 0.0;
        for i in 0..n {
            c += col[i] * x[i];
        }
        s += c * x[j];
    }
    s
}

/// `(lower, upper)` bounds of `∫|h|` over one interval of length `tau` whose sign the
/// endpoint and monotonicity tests left open, from the end values and slopes
/// `[h(a), h(b), h′(a), h′(b)]`, `total = |∫h|`, `m2 ≥ sup|h⁽²⁾|`, `m4 ≥ sup|h⁽⁴⁾|`.
fn cubic_bounds(ends: [f64; 4], total: f64, m2: f64, m4: f64, tau: f64) -> (f64, f64) {
    let [ha, hb, da, db] = ends;
    let (herm, herm_min) = hermite_abs(ha, hb, da, db, tau);
    // |h − H| ≤ M₄ s²(τ − s)²/24: at most M₄τ⁴/384, in integral M₄τ⁵/720.
    let herm_slack = m4 * tau.powi(5) / 720.0;
    // Sign-definite by the cubic.
    let up = if herm_min > m4 * tau.powi(4) / 384.0 {
        total
    } else {
        let lin = abs_linear(ha, hb, tau) + m2 * tau.powi(3) / 12.0;
        lin.min(herm + herm_slack).max(total)
    };
    (total.max(herm - herm_slack).min(up), up)
}

impl Walker {
    /// Adds interval `[t, t + τ₀2ᵐ]` starting from `z` to the sums; returns whether it had
    /// to be bisected. `budget` is the gap each output may leave on this interval (`None`
    /// at the top level, where it is set from the interval's own lower bound).
    fn interval(&mut self, z: &[f64], m: i32, depth: u32, budget: Option<&[f64]>) -> Result<bool> {
        let n = self.a.nrows();
        let mut zb = [0.0; STACK];
        let mut buf = [0.0; STACK];
        let (mut integ, mut ha, mut hb, mut da) =
            ([0.0; STACK], [0.0; STACK], [0.0; STACK], [0.0; STACK]);
        let lv = self.level(m)?;
        let tau = lv.tau;
        mv(&lv.phi, z, &mut zb[..n]);
        mv(&lv.c_psi, z, &mut integ);
        mv(&self.c, z, &mut ha);
        mv(&self.c, &zb[..n], &mut hb);
        mv(&self.ca, z, &mut da);
        mv(&self.a2, z, &mut buf[..n]);
        let a2n = self.energy(&buf[..n]);
        // `‖A⁴z‖_P` and the end slopes are needed only where the endpoint and monotonicity
        // tests leave the sign open (the cubic's test): computed on first need.
        let mut a4n: Option<f64> = None;
        let mut db: Option<[f64; STACK]> = None;
        let p = self.c.nrows();
        // Per-output scratch on the stack: this runs once per interval, thousands of
        // times per norm, and heap traffic was a visible share of it.
        let mut own = [0.0; STACK];
        let mut bounds = [(0.0, 0.0, false); STACK];
        let mut split = false;
        for i in 0..p {
            let m2 = self.c_dual[i] * a2n;
            let total = integ[i].abs();
            let same = ha[i] * hb[i] > 0.0;
            // Sign-definite by the endpoint test or by monotonicity: then both bounds are
            // `total` exactly and the cubic is not needed (its roots were 14 % of a dense
            // grid's profile when always computed; docs/ANALYSIS.md §6).
            let cheap = (same && ha[i].abs().min(hb[i].abs()) > m2 * tau * tau / 8.0)
                || (da[i].abs() > m2 * tau && ha[i] * hb[i] >= 0.0);
            let (lo, up) = if cheap {
                (total, total)
            } else {
                let a4 = *a4n.get_or_insert_with(|| {
                    let mut a4z = [0.0; STACK];
                    mv(&self.a2, &buf[..n], &mut a4z[..n]);
                    self.energy(&a4z[..n])
                });
                let dbi = db.get_or_insert_with(|| {
                    let mut v = [0.0; STACK];
                    mv(&self.ca, &zb[..n], &mut v);
                    v
                })[i];
                let ends = [ha[i], hb[i], da[i], dbi];
                cubic_bounds(ends, total, m2, self.c_dual[i] * a4, tau)
            };
            own[i] = self.rtol * lo;
            let allowed = budget.map_or(own[i] + self.floor * tau, |b| b[i]);
            if up - lo > allowed {
                split = true;
            }
            bounds[i] = (lo, up, ha[i] * hb[i] < 0.0);
        }
        if split && depth < MAX_DEPTH {
            let mut half = [0.0; STACK];
            for i in 0..p {
                half[i] = match budget {
                    Some(b) => 0.5 * b[i],
                    None => 0.5 * (own[i] + self.floor * tau),
                };
            }
            let mut zm = [0.0; STACK];
            mv(&self.level(m - 1)?.phi, z, &mut zm[..n]);
            self.interval(z, m - 1, depth + 1, Some(&half[..p]))?;
            self.interval(&zm[..n], m - 1, depth + 1, Some(&half[..p]))?;
            return Ok(true);
        }
        self.intervals += 1;
        for (i, &(lo, up, change)) in bounds[..p].iter().enumerate() {
            self.lower[i] += lo;
            self.upper[i] += up;
            self.sign_changes += change as usize;
        }
        Ok(split)
    }
}
