//! From per-term activation levels to one crisp output: implication, aggregation and
//! defuzzification.
//!
//! When every active output term is piecewise linear, the aggregated set is piecewise
//! linear too and everything here is exact (closed form, up to rounding): the output
//! universe is cut at every breakpoint of every active term and, for min implication, at
//! the points where a term crosses its clip level; inside each such interval each implied
//! set is one straight line. Max aggregation then takes the upper envelope of those lines
//! (cut again where lines cross); bounded sum adds them and cuts where the sum crosses 1.
//! Each final piece is integrated exactly. When an active term is Gaussian the set is
//! sampled on `resolution` evenly spaced points over the universe instead (see
//! [`Defuzzifier`]).

use super::mf::MembershipFn;
use super::operators::{Aggregation, Defuzzifier, Implication};
use super::quadrature::area_and_moment;

/// The aggregated output set of one evaluation: each output term implied at its level,
/// combined pointwise, restricted to the universe.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AggregatedSet<'a> {
    pub terms: &'a [MembershipFn],
    /// Activation of each term in `[0, 1]`, same length as `terms`.
    pub levels: &'a [f64],
    pub universe: [f64; 2],
    pub implication: Implication,
    pub aggregation: Aggregation,
}

impl AggregatedSet<'_> {
    /// `mu(y)`, evaluated pointwise (0 outside the universe).
    pub fn membership(&self, y: f64) -> f64 {
        let [lo, hi] = self.universe;
        if !(y >= lo && y <= hi) {
            return 0.0;
        }
        let mut acc = 0.0f64;
        for (mf, &level) in self.terms.iter().zip(self.levels) {
            if level > 0.0 {
                let v = self.implication.apply(level, mf.eval(y));
                acc = match self.aggregation {
                    Aggregation::Max => acc.max(v),
                    Aggregation::BoundedSum | Aggregation::Sum => acc + v,
                    Aggregation::ProbOr => acc + v - acc * v,
                };
            }
        }
        // Only the bounded sum caps; max and probor stay in [0, 1] by themselves.
        match self.aggregation {
            Aggregation::Sum => acc,
            _ => acc.min(1.0),
        }
    }
}

/// Preallocated buffers for the exact path, sized for a given number of output terms.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    active: Vec<usize>,
    bps: Vec<f64>,
    lines: Vec<(f64, f64)>,
}

impl Scratch {
    pub fn for_terms(n_terms: usize) -> Self {
        Scratch {
            active: Vec::with_capacity(n_terms),
            // Per term: up to 4 breakpoints and 2 clip-level crossings; plus lo and hi.
            bps: Vec::with_capacity(6 * n_terms + 2),
            lines: Vec::with_capacity(n_terms),
        }
    }

    #[cfg(test)]
    pub fn capacities(&self) -> [usize; 3] {
        [
            self.active.capacity(),
            self.bps.capacity(),
            self.lines.capacity(),
        ]
    }
}

/// One linear piece of the aggregated set: `v0` at `x0` to `v1` at `x1` (limits from the
/// inside, so vertical edges are respected).
#[derive(Debug, Clone, Copy)]
struct Piece {
    x0: f64,
    x1: f64,
    v0: f64,
    v1: f64,
}

/// Defuzzifies `set` with `Centroid`, `Bisector` or `MeanOfMaximum`; `None` when the set
/// has zero area (or zero height). `WeightedAverage` is handled by [`weighted_average`];
/// here it falls back to the centroid.
pub(crate) fn defuzzify(
    set: &AggregatedSet,
    method: Defuzzifier,
    resolution: usize,
    scratch: &mut Scratch,
) -> Option<f64> {
    scratch.active.clear();
    // Probor of two lines is a parabola: not piecewise linear.
    let mut exact = set.aggregation != Aggregation::ProbOr;
    for (k, (&level, mf)) in set.levels.iter().zip(set.terms).enumerate() {
        if level > 0.0 {
            scratch.active.push(k);
            exact &= mf.is_piecewise_linear();
        }
    }
    if scratch.active.is_empty() {
        return None;
    }
    let y = match method {
        Defuzzifier::Centroid | Defuzzifier::WeightedAverage => {
            if exact {
                let mut area = 0.0;
                let mut moment = 0.0;
                for_each_exact_piece(set, scratch, |p| {
                    let w = p.x1 - p.x0;
                    let vm = 0.5 * (p.v0 + p.v1);
                    area += w * vm;
                    moment += w * vm * 0.5 * (p.x0 + p.x1) + (p.v1 - p.v0) * w * w / 12.0;
                });
                ratio(moment, area)?
            } else {
                simpson_centroid(set, resolution)?
            }
        }
        Defuzzifier::Bisector => {
            if exact {
                let total = area_of(|f| for_each_exact_piece(set, scratch, f));
                bisect(total, |f| for_each_exact_piece(set, scratch, f))?
            } else {
                let total = area_of(|f| for_each_sampled_piece(set, resolution, f));
                bisect(total, |f| for_each_sampled_piece(set, resolution, f))?
            }
        }
        Defuzzifier::MeanOfMaximum => {
            if exact {
                mean_of_maximum(EXACT_TOL, |f| for_each_exact_piece(set, scratch, f))?
            } else {
                mean_of_maximum(0.0, |f| for_each_sampled_piece(set, resolution, f))?
            }
        }
        Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => {
            let largest = method == Defuzzifier::LargestOfMaximum;
            if exact {
                extreme_of_maximum(largest, EXACT_TOL, |f| {
                    for_each_exact_piece(set, scratch, f)
                })?
            } else {
                extreme_of_maximum(largest, 0.0, |f| for_each_sampled_piece(set, resolution, f))?
            }
        }
    };
    finish(y, set.universe)
}

/// `Σ sums[k] peak_k / Σ sums[k]`, where `sums[k]` is the total firing strength of the
/// rules with consequent `k`; `None` when nothing fired.
pub(crate) fn weighted_average(
    terms: &[MembershipFn],
    sums: &[f64],
    universe: [f64; 2],
) -> Option<f64> {
    let mut num = 0.0;
    let mut den = 0.0;
    for (mf, &w) in terms.iter().zip(sums) {
        if w > 0.0 {
            num += w * mf.peak().clamp(universe[0], universe[1]);
            den += w;
        }
    }
    finish(ratio(num, den)?, universe)
}

#[inline]
fn ratio(num: f64, den: f64) -> Option<f64> {
    if den > 0.0 && den.is_finite() {
        Some(num / den)
    } else {
        None
    }
}

/// Rounding may push a result a hair outside the universe; a non-finite one means
/// "no answer".
#[inline]
fn finish(y: f64, universe: [f64; 2]) -> Option<f64> {
    y.is_finite().then(|| y.clamp(universe[0], universe[1]))
}

fn area_of(walk: impl FnOnce(&mut dyn FnMut(Piece))) -> f64 {
    let mut area = 0.0;
    walk(&mut |p: Piece| area += 0.5 * (p.x1 - p.x0) * (p.v0 + p.v1));
    area
}

/// The first point where the running area reaches `total / 2`, solving the quadratic in
/// the piece where that happens. `walk` must replay the pieces `area_of` saw, in order.
fn bisect(total: f64, walk: impl FnOnce(&mut dyn FnMut(Piece))) -> Option<f64> {
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let target = 0.5 * total;
    let mut cum = 0.0;
    let mut found: Option<f64> = None;
    let mut last = f64::NAN;
    walk(&mut |p: Piece| {
        if found.is_some() {
            return;
        }
        let w = p.x1 - p.x0;
        let a = 0.5 * w * (p.v0 + p.v1);
        if a <= 0.0 {
            return;
        }
        last = p.x1;
        if cum + a >= target {
            // Area from x0 to x0 + u is v0 u + s u^2 / 2 = r; this root form stays accurate
            // for s -> 0 and never divides by zero when r > 0.
            let r = (target - cum).max(0.0);
            let s = (p.v1 - p.v0) / w;
            let disc = (p.v0 * p.v0 + 2.0 * s * r).max(0.0);
            let den = p.v0 + disc.sqrt();
            let u = if den > 0.0 { 2.0 * r / den } else { 0.0 };
            found = Some(p.x0 + u.clamp(0.0, w));
        } else {
            cum += a;
        }
    });
    // Only rounding can leave the target unreached; the end of the last piece is then the
    // right answer.
    found.or((!last.is_nan()).then_some(last))
}

/// Relative tolerance on the height for the exact path, where plateaus reached through
/// different lines can differ in the last bits. The sampled path uses none: a smooth
/// set with a flat top (a bell with a large slope) would otherwise have a wide "maximum".
const EXACT_TOL: f64 = 1e-9;

fn mean_of_maximum(tol: f64, mut walk: impl FnMut(&mut dyn FnMut(Piece))) -> Option<f64> {
    let mut height = 0.0f64;
    walk(&mut |p: Piece| height = height.max(p.v0).max(p.v1));
    if height <= 0.0 {
        return None;
    }
    let top = height - tol * height;
    let (mut len, mut moment) = (0.0, 0.0);
    let (mut pts_sum, mut pts_n, mut last_pt) = (0.0, 0usize, f64::NAN);
    walk(&mut |p: Piece| {
        if p.v0 >= top && p.v1 >= top {
            let w = p.x1 - p.x0;
            len += w;
            moment += w * 0.5 * (p.x0 + p.x1);
        } else {
            for (x, v) in [(p.x0, p.v0), (p.x1, p.v1)] {
                // Adjacent pieces share endpoints; count each point once.
                if v >= top && x != last_pt {
                    pts_sum += x;
                    pts_n += 1;
                    last_pt = x;
                }
            }
        }
    });
    if len > 0.0 {
        ratio(moment, len)
    } else {
        ratio(pts_sum, pts_n as f64)
    }
}

/// The smallest (or, with `largest`, the largest) point where the set reaches its
/// height, to the same relative tolerance as [`mean_of_maximum`].
fn extreme_of_maximum(
    largest: bool,
    tol: f64,
    mut walk: impl FnMut(&mut dyn FnMut(Piece)),
) -> Option<f64> {
    let mut height = 0.0f64;
    walk(&mut |p: Piece| height = height.max(p.v0).max(p.v1));
    if height <= 0.0 {
        return None;
    }
    let top = height - tol * height;
    let mut found: Option<f64> = None;
    walk(&mut |p: Piece| {
        for (x, v) in [(p.x0, p.v0), (p.x1, p.v1)] {
            if v >= top && (largest || found.is_none()) {
                found = Some(x);
            }
        }
    });
    found
}

/// Calls `f` with the linear pieces of the aggregated set, left to right. Gaps where the
/// set is zero produce no pieces. Needs `scratch.active` filled with the active terms.
fn for_each_exact_piece(set: &AggregatedSet, scratch: &mut Scratch, mut f: impl FnMut(Piece)) {
    let [lo, hi] = set.universe;
    let Scratch { active, bps, lines } = scratch;
    bps.clear();
    bps.push(lo);
    bps.push(hi);
    let mut push_inside = |x: f64| {
        if x > lo && x < hi {
            bps.push(x);
        }
    };
    for &k in active.iter() {
        let mf = &set.terms[k];
        if let Some((pts, n)) = mf.breakpoints() {
            pts[..n].iter().for_each(|&x| push_inside(x));
        }
        let level = set.levels[k];
        if set.implication == Implication::Min && level < 1.0 {
            let (xs, n) = mf.level_crossings(level);
            xs[..n].iter().for_each(|&x| push_inside(x));
        }
    }
    insertion_sort(bps);

    for w in bps.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let m = 0.5 * (a + b);
        lines.clear();
        for &k in active.iter() {
            let (v, s) = set.terms[k].linear_piece(m);
            let level = set.levels[k];
            let line = match set.implication {
                // The clip crossing is a breakpoint, so the term is wholly above or below
                // the clip level on this interval.
                Implication::Min if v > level => (level, 0.0),
                Implication::Min => (v, s),
                Implication::Product => (level * v, level * s),
            };
            if line.0 != 0.0 || line.1 != 0.0 {
                lines.push(line);
            }
        }
        if lines.is_empty() {
            continue;
        }
        match set.aggregation {
            Aggregation::Max => upper_envelope(a, b, m, lines, &mut f),
            Aggregation::BoundedSum => bounded_sum(a, b, m, lines, true, &mut f),
            // Unreachable for ProbOr (not piecewise linear, sampled instead).
            Aggregation::Sum | Aggregation::ProbOr => bounded_sum(a, b, m, lines, false, &mut f),
        }
    }
}

/// Pieces of `max_i (v_i + s_i (x - m))` on `[a, b]`. Walks left to right, switching to
/// the steeper line that overtakes the current one first; slopes strictly increase at
/// each switch, so there are at most `lines.len()` pieces.
fn upper_envelope(a: f64, b: f64, m: f64, lines: &[(f64, f64)], f: &mut impl FnMut(Piece)) {
    let val = |i: usize, x: f64| lines[i].0 + lines[i].1 * (x - m);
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
                v0: vc.max(0.0),
                v1: val(cur, next_x).max(0.0),
            });
        }
        if next == usize::MAX {
            break;
        }
        x = next_x;
        cur = next;
    }
}

/// Pieces of `min(1, Σ_i (v_i + s_i (x - m)))` on `[a, b]`, or of the plain sum when
/// `cap` is false.
fn bounded_sum(a: f64, b: f64, m: f64, lines: &[(f64, f64)], cap: bool, f: &mut impl FnMut(Piece)) {
    let (v, s) = lines
        .iter()
        .fold((0.0, 0.0), |(v, s), &(vi, si)| (v + vi, s + si));
    let top = if cap { 1.0 } else { f64::INFINITY };
    let val = |x: f64| (v + s * (x - m)).clamp(0.0, top);
    let mut emit = |x0: f64, x1: f64| {
        f(Piece {
            x0,
            x1,
            v0: val(x0),
            v1: val(x1),
        })
    };
    if cap && s != 0.0 {
        let xc = m + (1.0 - v) / s;
        if xc > a && xc < b {
            emit(a, xc);
            emit(xc, b);
            return;
        }
    }
    emit(a, b);
}

/// Pieces of the linear interpolant of `mu` sampled on the odd-sized grid.
fn for_each_sampled_piece(set: &AggregatedSet, resolution: usize, mut f: impl FnMut(Piece)) {
    let (n, h) = grid(set.universe, resolution);
    let [lo, hi] = set.universe;
    let mut x0 = lo;
    let mut v0 = set.membership(lo);
    for k in 1..n {
        let x1 = if k == n - 1 { hi } else { lo + k as f64 * h };
        let v1 = set.membership(x1);
        if v0 > 0.0 || v1 > 0.0 {
            f(Piece { x0, x1, v0, v1 });
        }
        x0 = x1;
        v0 = v1;
    }
}

fn simpson_centroid(set: &AggregatedSet, resolution: usize) -> Option<f64> {
    let (n, _) = grid(set.universe, resolution);
    let [lo, hi] = set.universe;
    let (area, moment) = area_and_moment(lo, hi, n, &|y| set.membership(y));
    ratio(moment, area)
}

/// Odd point count (at least 3) and spacing of the sampling grid.
fn grid(universe: [f64; 2], resolution: usize) -> (usize, f64) {
    let n = resolution.max(3) | 1;
    (n, (universe[1] - universe[0]) / (n - 1) as f64)
}

/// In-place ascending sort for the few dozen breakpoints of one evaluation; no
/// allocation, and faster than the general sort at this size.
pub(super) fn insertion_sort(v: &mut [f64]) {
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
