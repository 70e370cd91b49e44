//! Piecewise-linear membership functions and the exact centroid of their Mamdani
//! aggregate: the one implementation that both the simulator's fuzzy engine (for `f64`)
//! and the deployed controller (for `f32` and `f64`) run.
//!
//! The aggregated set of piecewise-linear terms under min or product implication and
//! max, bounded-sum or sum aggregation is piecewise linear. The universe is cut at every
//! breakpoint of every active term and, for min implication, where a term crosses its
//! clip level; inside each interval every implied set is one straight line, evaluated at
//! the interval's midpoint. Max takes the upper envelope of those lines (cut again where
//! lines cross), a sum adds them (cut where the bounded sum reaches 1), and each final
//! piece is integrated in closed form. Nothing samples the universe.

use crate::real::Real;

/// A piecewise-linear membership function in MATLAB's `trimf` / `trapmf` convention:
/// 0 outside the support, 1 on the peak or plateau, linear in between; a side of zero
/// width is vertical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pwl<F> {
    /// Feet `l`, `h`, peak `c`, with `l ≤ c ≤ h`, `l < h`.
    Triangle { l: F, c: F, h: F },
    /// Feet `a`, `d`, plateau `[b, c]`, with `a ≤ b ≤ c ≤ d`, `a < d`.
    Trapezoid { a: F, b: F, c: F, d: F },
}

/// What the exact piece walk needs to know of a term (implemented by [`Pwl`] and by the
/// simulator's own membership type, which also holds shapes this crate does not).
pub trait PwlTerm<F: Real> {
    /// Breakpoints in ascending order, `(points, count)`.
    fn breakpoints(&self) -> ([F; 4], usize);
    /// Points on the sloped sides where the function equals `level` (`0 < level < 1`).
    fn level_crossings(&self, level: F) -> ([F; 2], usize);
    /// `(value, slope)` of the linear piece containing `x`, for `x` strictly between two
    /// breakpoints.
    fn linear_piece(&self, x: F) -> (F, F);
}

impl<F: Real> Pwl<F> {
    /// The rising and falling sides as `(foot, top)` pairs.
    #[inline(always)]
    fn sides(&self) -> ((F, F), (F, F)) {
        match *self {
            Pwl::Triangle { l, c, h } => ((l, c), (c, h)),
            Pwl::Trapezoid { a, b, c, d } => ((a, b), (c, d)),
        }
    }

    /// Membership degree of `x` in `[0, 1]`; 0 for NaN (it fails the support test).
    #[inline]
    pub fn eval(&self, x: F) -> F {
        let ((a, b), (c, d)) = self.sides();
        if !(x >= a && x <= d) {
            F::ZERO
        } else if x < b {
            (x - a) / (b - a)
        } else if x > c {
            (d - x) / (d - c)
        } else {
            F::ONE
        }
    }

    /// Centre of the maximum: `c` for a triangle, `(b + c) / 2` for a trapezoid.
    pub fn peak(&self) -> F {
        match *self {
            Pwl::Triangle { c, .. } => c,
            Pwl::Trapezoid { b, c, .. } => F::from_f64(0.5) * (b + c),
        }
    }
}

impl<F: Real> PwlTerm<F> for Pwl<F> {
    #[inline]
    fn breakpoints(&self) -> ([F; 4], usize) {
        match *self {
            Pwl::Triangle { l, c, h } => ([l, c, h, h], 3),
            Pwl::Trapezoid { a, b, c, d } => ([a, b, c, d], 4),
        }
    }

    #[inline]
    fn level_crossings(&self, level: F) -> ([F; 2], usize) {
        let (rise, fall) = self.sides();
        let mut out = [F::ZERO; 2];
        let mut n = 0;
        if rise.1 > rise.0 {
            out[n] = rise.0 + level * (rise.1 - rise.0);
            n += 1;
        }
        if fall.1 > fall.0 {
            out[n] = fall.1 - level * (fall.1 - fall.0);
            n += 1;
        }
        (out, n)
    }

    #[inline]
    fn linear_piece(&self, x: F) -> (F, F) {
        let ((a, b), (c, d)) = self.sides();
        if x <= a || x >= d {
            (F::ZERO, F::ZERO)
        } else if x < b {
            side((x - a) / (b - a), b - a)
        } else if x > c {
            side((d - x) / (d - c), -(d - c))
        } else {
            (F::ONE, F::ZERO)
        }
    }
}

/// `(value, slope)` on a sloped side of signed run `w`: the slope is `1/w`, unless `|w|`
/// is so small that `1/w` overflows; such a side (area below 1e-300) is taken as flat at
/// its value, so every later sum stays finite.
#[inline]
fn side<F: Real>(value: F, w: F) -> (F, F) {
    let slope = F::ONE / w;
    if slope.is_finite() {
        (value, slope)
    } else {
        let v = if value.is_finite() {
            value.clamp(F::ZERO, F::ONE)
        } else {
            F::from_f64(0.5)
        };
        (v, F::ZERO)
    }
}

/// How a rule's strength shapes its output term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clip {
    /// `min(level, μ)` (Mamdani).
    Min,
    /// `level · μ` (Larsen).
    Product,
}

/// How the implied sets combine pointwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// `max`.
    Max,
    /// `min(1, Σ)`.
    BoundedSum,
    /// `Σ`, unbounded.
    Sum,
}

/// The aggregated set: each active term implied at its level, combined, restricted to
/// the universe.
#[derive(Debug, Clone, Copy)]
pub struct PieceSet<'a, F, T> {
    /// Every term; only those listed in `active` take part.
    pub terms: &'a [T],
    /// Level of each term (same length as `terms`).
    pub levels: &'a [F],
    /// Indices of the terms with a positive level, ascending.
    pub active: &'a [usize],
    /// `[lo, hi]` of the output.
    pub universe: [F; 2],
    pub clip: Clip,
    pub combine: Combine,
}

/// One linear piece of the aggregated set: `v0` at `x0` to `v1` at `x1` (limits from the
/// inside, so vertical edges are respected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece<F> {
    pub x0: F,
    pub x1: F,
    pub v0: F,
    pub v1: F,
}

/// Breakpoint buffer length that [`for_each_piece`] needs for `n_active` terms.
pub const fn breakpoint_capacity(n_active: usize) -> usize {
    6 * n_active + 2
}

/// Calls `f` with the linear pieces of `set`, left to right; gaps where the set is zero
/// give no pieces. `bps` needs [`breakpoint_capacity`]`(active.len())` entries and
/// `lines` `active.len()` entries (scratch, overwritten).
pub fn for_each_piece<F: Real, T: PwlTerm<F>>(
    set: &PieceSet<'_, F, T>,
    bps: &mut [F],
    lines: &mut [(F, F)],
    mut f: impl FnMut(Piece<F>),
) {
    let [lo, hi] = set.universe;
    bps[0] = lo;
    bps[1] = hi;
    let mut nb = 2;
    let mut push_inside = |x: F, nb: &mut usize| {
        if x > lo && x < hi {
            bps[*nb] = x;
            *nb += 1;
        }
    };
    for &k in set.active {
        let mf = &set.terms[k];
        let (pts, n) = mf.breakpoints();
        pts[..n].iter().for_each(|&x| push_inside(x, &mut nb));
        let level = set.levels[k];
        if set.clip == Clip::Min && level < F::ONE {
            let (xs, n) = mf.level_crossings(level);
            xs[..n].iter().for_each(|&x| push_inside(x, &mut nb));
        }
    }
    let bps = &mut bps[..nb];
    insertion_sort(bps);

    let half = F::from_f64(0.5);
    for w in bps.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let m = half * (a + b);
        let mut nl = 0;
        for &k in set.active {
            let (v, s) = set.terms[k].linear_piece(m);
            let level = set.levels[k];
            let line = match set.clip {
                // The clip crossing is a breakpoint, so the term is wholly above or below
                // the clip level on this interval.
                Clip::Min if v > level => (level, F::ZERO),
                Clip::Min => (v, s),
                Clip::Product => (level * v, level * s),
            };
            if line.0 != F::ZERO || line.1 != F::ZERO {
                lines[nl] = line;
                nl += 1;
            }
        }
        if nl == 0 {
            continue;
        }
        let lines = &lines[..nl];
        match set.combine {
            Combine::Max => upper_envelope(a, b, m, lines, &mut f),
            Combine::BoundedSum => bounded_sum(a, b, m, lines, true, &mut f),
            Combine::Sum => bounded_sum(a, b, m, lines, false, &mut f),
        }
    }
}

/// Pieces of `max_i (v_i + s_i (x − m))` on `[a, b]`, walking left to right and switching
/// to the steeper line that overtakes the current one first (at most `lines.len()`
/// pieces: slopes strictly increase at each switch).
fn upper_envelope<F: Real>(a: F, b: F, m: F, lines: &[(F, F)], f: &mut impl FnMut(Piece<F>)) {
    let val = |i: usize, x: F| lines[i].0 + lines[i].1 * (x - m);
    let mut cur = 0;
    let mut best = val(0, a);
    for i in 1..lines.len() {
        let v = val(i, a);
        if v > best || (v == best && lines[i].1 > lines[cur].1) {
            cur = i;
            best = v;
        }
    }
    let mut x = a;
    loop {
        let (vc, sc) = (val(cur, x), lines[cur].1);
        let mut next_x = b;
        let mut next = usize::MAX;
        for (j, &(_, sj)) in lines.iter().enumerate() {
            if sj <= sc {
                continue;
            }
            // A line already above the current one (rounding) takes over at once.
            let xc = (x + (vc - val(j, x)) / (sj - sc)).max(x);
            if xc < next_x || (xc == next_x && next != usize::MAX && sj > lines[next].1) {
                next_x = xc;
                next = j;
            }
        }
        if next_x > x {
            f(Piece {
                x0: x,
                x1: next_x,
                v0: vc.max(F::ZERO),
                v1: val(cur, next_x).max(F::ZERO),
            });
        }
        if next == usize::MAX {
            break;
        }
        x = next_x;
        cur = next;
    }
}

/// Pieces of `min(1, Σ_i (v_i + s_i (x − m)))` on `[a, b]`, or of the plain sum when
/// `cap` is false.
fn bounded_sum<F: Real>(
    a: F,
    b: F,
    m: F,
    lines: &[(F, F)],
    cap: bool,
    f: &mut impl FnMut(Piece<F>),
) {
    let (v, s) = lines
        .iter()
        .fold((F::ZERO, F::ZERO), |(v, s), &(vi, si)| (v + vi, s + si));
    let top = if cap { F::ONE } else { F::INFINITY };
    let val = |x: F| (v + s * (x - m)).clamp(F::ZERO, top);
    let mut emit = |x0: F, x1: F| {
        f(Piece {
            x0,
            x1,
            v0: val(x0),
            v1: val(x1),
        })
    };
    if cap && s != F::ZERO {
        let xc = m + (F::ONE - v) / s;
        if xc > a && xc < b {
            emit(a, xc);
            emit(xc, b);
            return;
        }
    }
    emit(a, b);
}

/// The exact centroid of `set`: `∫ y μ / ∫ μ` summed piece by piece in closed form
/// (`area += w·v̄`, `moment += w·v̄·x̄ + (v₁ − v₀)·w²/12`); `None` for zero area.
pub fn exact_centroid<F: Real, T: PwlTerm<F>>(
    set: &PieceSet<'_, F, T>,
    bps: &mut [F],
    lines: &mut [(F, F)],
) -> Option<F> {
    let half = F::from_f64(0.5);
    let twelve = F::from_f64(12.0);
    let mut area = F::ZERO;
    let mut moment = F::ZERO;
    for_each_piece(set, bps, lines, |p| {
        let w = p.x1 - p.x0;
        let vm = half * (p.v0 + p.v1);
        area += w * vm;
        moment += w * vm * half * (p.x0 + p.x1) + (p.v1 - p.v0) * w * w / twelve;
    });
    ratio(moment, area)
}

/// `num / den`, or `None` unless `den` is positive and finite.
#[inline]
pub fn ratio<F: Real>(num: F, den: F) -> Option<F> {
    if den > F::ZERO && den.is_finite() {
        Some(num / den)
    } else {
        None
    }
}

/// A defuzzified value clamped into the universe (rounding may push it a hair outside);
/// `None` for a non-finite one.
#[inline]
pub fn finish<F: Real>(y: F, universe: [F; 2]) -> Option<F> {
    y.is_finite().then(|| y.clamp(universe[0], universe[1]))
}

/// In-place ascending sort for the few dozen breakpoints of one evaluation: no
/// allocation, and faster than a general sort at this size.
pub fn insertion_sort<F: Real>(v: &mut [F]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}
