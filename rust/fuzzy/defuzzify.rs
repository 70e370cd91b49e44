//! From per-term activation levels to one crisp output: implication, aggregation and
//! defuzzification.
//!
//! When every active output term is piecewise linear, the aggregated set is piecewise
//! linear too and everything here is exact (closed form, up to rounding): the output
//! universe is cut at every breakpoint of every active term and, for min implication, at
//! the points where a term crosses its clip level; inside each such interval each implied
//! set is one straight line. Max aggregation then takes the upper envelope of those lines
//! (cut again where lines cross); bounded sum adds them and cuts where the sum crosses 1.
//! Each final piece is integrated exactly. The piece walk and the centroid are the
//! deployed controller's own code (`fuzzy_l1_deploy::pwl`), run here for `f64`. When an active term is Gaussian the set is
//! sampled on `resolution` evenly spaced points over the universe instead (see
//! [`Defuzzifier`]).

use fuzzy_l1_deploy::pwl::{
    exact_centroid, finish, for_each_piece, ratio, Clip, Combine, Piece, PieceSet,
};

use super::mf::MembershipFn;
use super::operators::{Aggregation, Defuzzifier, Implication};
use super::quadrature::area_and_moment;

#[cfg(test)]
pub(super) use fuzzy_l1_deploy::pwl::insertion_sort;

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
            bps: vec![0.0; fuzzy_l1_deploy::pwl::breakpoint_capacity(n_terms)],
            lines: vec![(0.0, 0.0); n_terms],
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
                let Scratch { active, bps, lines } = scratch;
                exact_centroid(&piece_set(set, active), bps, lines)?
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

fn area_of(walk: impl FnOnce(&mut dyn FnMut(Piece<f64>))) -> f64 {
    let mut area = 0.0;
    walk(&mut |p: Piece<f64>| area += 0.5 * (p.x1 - p.x0) * (p.v0 + p.v1));
    area
}

/// The first point where the running area reaches `total / 2`, solving the quadratic in
/// the piece where that happens. `walk` must replay the pieces `area_of` saw, in order.
fn bisect(total: f64, walk: impl FnOnce(&mut dyn FnMut(Piece<f64>))) -> Option<f64> {
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let target = 0.5 * total;
    let mut cum = 0.0;
    let mut found: Option<f64> = None;
    let mut last = f64::NAN;
    walk(&mut |p: Piece<f64>| {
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

fn mean_of_maximum(tol: f64, mut walk: impl FnMut(&mut dyn FnMut(Piece<f64>))) -> Option<f64> {
    let mut height = 0.0f64;
    walk(&mut |p: Piece<f64>| height = height.max(p.v0).max(p.v1));
    if height <= 0.0 {
        return None;
    }
    let top = height - tol * height;
    let (mut len, mut moment) = (0.0, 0.0);
    let (mut pts_sum, mut pts_n, mut last_pt) = (0.0, 0usize, f64::NAN);
    walk(&mut |p: Piece<f64>| {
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
    mut walk: impl FnMut(&mut dyn FnMut(Piece<f64>)),
) -> Option<f64> {
    let mut height = 0.0f64;
    walk(&mut |p: Piece<f64>| height = height.max(p.v0).max(p.v1));
    if height <= 0.0 {
        return None;
    }
    let top = height - tol * height;
    let mut found: Option<f64> = None;
    walk(&mut |p: Piece<f64>| {
        for (x, v) in [(p.x0, p.v0), (p.x1, p.v1)] {
            if v >= top && (largest || found.is_none()) {
                found = Some(x);
            }
        }
    });
    found
}

/// The aggregated set as the deployed crate's piece set over the active terms.
fn piece_set<'a>(set: &AggregatedSet<'a>, active: &'a [usize]) -> PieceSet<'a, f64, MembershipFn> {
    PieceSet {
        terms: set.terms,
        levels: set.levels,
        active,
        universe: set.universe,
        clip: match set.implication {
            Implication::Min => Clip::Min,
            Implication::Product => Clip::Product,
        },
        // ProbOr is not piecewise linear and never takes the exact path.
        combine: match set.aggregation {
            Aggregation::Max => Combine::Max,
            Aggregation::BoundedSum => Combine::BoundedSum,
            Aggregation::Sum | Aggregation::ProbOr => Combine::Sum,
        },
    }
}

/// Calls `f` with the linear pieces of the aggregated set, left to right. Gaps where the
/// set is zero produce no pieces. Needs `scratch.active` filled with the active terms.
fn for_each_exact_piece(set: &AggregatedSet, scratch: &mut Scratch, f: impl FnMut(Piece<f64>)) {
    let Scratch { active, bps, lines } = scratch;
    for_each_piece(&piece_set(set, active), bps, lines, f);
}

/// Pieces of the linear interpolant of `mu` sampled on the odd-sized grid.
fn for_each_sampled_piece(set: &AggregatedSet, resolution: usize, mut f: impl FnMut(Piece<f64>)) {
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
