//! Unit tests of `fuzzy::defuzzify`.
use crate::fuzzy::defuzzify::*;
use crate::fuzzy::mf::MembershipFn;
use crate::fuzzy::operators::{Aggregation, Defuzzifier, Implication};

const ALL_OPS: [(Implication, Aggregation); 4] = [
    (Implication::Min, Aggregation::Max),
    (Implication::Min, Aggregation::BoundedSum),
    (Implication::Product, Aggregation::Max),
    (Implication::Product, Aggregation::BoundedSum),
];

fn tri(l: f64, c: f64, h: f64) -> MembershipFn {
    MembershipFn::Triangle { l, c, h }
}

fn run(
    terms: &[MembershipFn],
    levels: &[f64],
    universe: [f64; 2],
    ops: (Implication, Aggregation),
    method: Defuzzifier,
) -> Option<f64> {
    let set = AggregatedSet {
        terms,
        levels,
        universe,
        implication: ops.0,
        aggregation: ops.1,
    };
    defuzzify(&set, method, 1001, &mut Scratch::for_terms(terms.len()))
}

fn close(got: Option<f64>, want: f64, tol: f64) {
    let got = got.expect("expected a value");
    assert!((got - want).abs() < tol, "{got} vs {want}");
}

/// Midpoint rule on ~`n` cells split at every term breakpoint (so vertical edges fall
/// on cell edges); returns (centroid, bisector).
fn numeric(set: &AggregatedSet, n: usize) -> (f64, f64) {
    let [lo, hi] = set.universe;
    let mut cuts = vec![lo, hi];
    for mf in set.terms {
        let (pts, k) = mf.breakpoints().unwrap();
        cuts.extend(pts[..k].iter().filter(|&&x| x > lo && x < hi));
    }
    cuts.sort_by(f64::total_cmp);
    let mut cells = Vec::new();
    for w in cuts.windows(2) {
        let m = ((w[1] - w[0]) / (hi - lo) * n as f64).ceil() as usize;
        let h = (w[1] - w[0]) / m as f64;
        cells.extend((0..m).map(|j| (w[0] + j as f64 * h, h)));
    }
    let vals: Vec<f64> = cells
        .iter()
        .map(|&(x, h)| set.membership(x + 0.5 * h))
        .collect();
    let area: f64 = cells.iter().zip(&vals).map(|(c, v)| c.1 * v).sum();
    let moment: f64 = cells
        .iter()
        .zip(&vals)
        .map(|(c, v)| c.1 * v * (c.0 + 0.5 * c.1))
        .sum();
    let mut cum = 0.0;
    let mut bis = hi;
    for (&(x, h), &v) in cells.iter().zip(&vals) {
        if v > 0.0 && cum + v * h >= 0.5 * area {
            bis = x + (0.5 * area - cum) / v;
            break;
        }
        cum += v * h;
    }
    (moment / area, bis)
}

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A triangle or trapezoid within [-1, 11], a quarter of them with vertical sides.
    fn term(&mut self) -> MembershipFn {
        let mut p = [0.0; 4];
        p.iter_mut().for_each(|x| *x = -1.0 + 12.0 * self.next());
        p.sort_by(f64::total_cmp);
        if self.next() < 0.25 {
            p[1] = p[0];
        }
        if self.next() < 0.25 {
            p[2] = p[3];
        }
        if self.next() < 0.5 {
            MembershipFn::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            }
        } else {
            tri(p[0], p[1], p[3])
        }
    }

    fn level(&mut self) -> f64 {
        match (self.next() * 5.0) as u32 {
            0 => 0.0,
            1 => 1.0,
            _ => self.next(),
        }
    }
}

#[test]
fn right_triangle_by_hand() {
    let t = [tri(0.0, 0.0, 1.0)];
    let u = [0.0, 1.0];
    for ops in ALL_OPS {
        // Full level: every operator pair gives the triangle itself.
        close(
            run(&t, &[1.0], u, ops, Defuzzifier::Centroid),
            1.0 / 3.0,
            1e-14,
        );
        close(
            run(&t, &[1.0], u, ops, Defuzzifier::Bisector),
            1.0 - 0.5f64.sqrt(),
            1e-14,
        );
        close(
            run(&t, &[1.0], u, ops, Defuzzifier::MeanOfMaximum),
            0.0,
            1e-14,
        );
    }
    for agg in [Aggregation::Max, Aggregation::BoundedSum] {
        // Clipped at 0.5: min(0.5, 1 - y), area 3/8.
        let ops = (Implication::Min, agg);
        close(
            run(&t, &[0.5], u, ops, Defuzzifier::Centroid),
            7.0 / 18.0,
            1e-14,
        );
        close(run(&t, &[0.5], u, ops, Defuzzifier::Bisector), 0.375, 1e-14);
        close(
            run(&t, &[0.5], u, ops, Defuzzifier::MeanOfMaximum),
            0.25,
            1e-14,
        );
        // Scaled: same shape as the full triangle.
        let ops = (Implication::Product, agg);
        close(
            run(&t, &[0.5], u, ops, Defuzzifier::Centroid),
            1.0 / 3.0,
            1e-14,
        );
        close(
            run(&t, &[0.5], u, ops, Defuzzifier::Bisector),
            1.0 - 0.5f64.sqrt(),
            1e-14,
        );
        close(
            run(&t, &[0.5], u, ops, Defuzzifier::MeanOfMaximum),
            0.0,
            1e-14,
        );
    }
}

#[test]
fn vertical_edge_inside_the_universe() {
    // [2, 5, 5] clipped at 0.5 on [0, 10]: ramp to 3.5, flat to 5, then a drop.
    let t = [tri(2.0, 5.0, 5.0)];
    let ops = (Implication::Min, Aggregation::Max);
    close(
        run(&t, &[0.5], [0.0, 10.0], ops, Defuzzifier::Centroid),
        23.0 / 6.0,
        1e-13,
    );
    close(
        run(&t, &[0.5], [0.0, 10.0], ops, Defuzzifier::MeanOfMaximum),
        4.25,
        1e-13,
    );
}

#[test]
fn max_and_bounded_sum_of_two_ramps_by_hand() {
    // 1 - y/2 at level 1 and y/2 scaled by 0.5 on [0, 2].
    let t = [tri(0.0, 0.0, 2.0), tri(0.0, 2.0, 2.0)];
    let u = [0.0, 2.0];
    let (imp, c) = (Implication::Product, Defuzzifier::Centroid);
    close(
        run(&t, &[1.0, 0.5], u, (imp, Aggregation::BoundedSum), c),
        8.0 / 9.0,
        1e-14,
    );
    close(
        run(&t, &[1.0, 0.5], u, (imp, Aggregation::Max), c),
        52.0 / 63.0,
        1e-14,
    );
    // Three sets summing past 1 saturate to a flat top on [0, 2].
    let t3 = [t[0], t[1], tri(0.0, 1.0, 2.0)];
    let ops = (Implication::Min, Aggregation::BoundedSum);
    for m in [
        Defuzzifier::Centroid,
        Defuzzifier::Bisector,
        Defuzzifier::MeanOfMaximum,
    ] {
        close(run(&t3, &[1.0; 3], u, ops, m), 1.0, 1e-14);
    }
}

#[test]
fn symmetric_sets_defuzzify_to_the_centre() {
    let t = [
        tri(1.0, 2.0, 3.0),
        MembershipFn::Trapezoid {
            a: 4.0,
            b: 4.5,
            c: 5.5,
            d: 6.0,
        },
        tri(7.0, 8.0, 9.0),
    ];
    for ops in ALL_OPS {
        for m in [Defuzzifier::Centroid, Defuzzifier::MeanOfMaximum] {
            close(run(&t, &[0.7, 0.2, 0.7], [0.0, 10.0], ops, m), 5.0, 1e-12);
            close(run(&t[..1], &[0.3], [0.0, 10.0], ops, m), 2.0, 1e-12);
        }
        close(
            run(
                &t,
                &[0.7, 0.2, 0.7],
                [0.0, 10.0],
                ops,
                Defuzzifier::Bisector,
            ),
            5.0,
            1e-12,
        );
        // With a gap at the half-way mark the bisector is its left end. The area
        // function is flat there (quadratic in the distance), so rounding in the half
        // area moves the answer by ~sqrt(eps).
        let gap = run(
            &[t[0], t[2]],
            &[0.7, 0.7],
            [0.0, 10.0],
            ops,
            Defuzzifier::Bisector,
        );
        close(gap, 3.0, 1e-6);
    }
}

#[test]
fn restricted_to_the_universe() {
    // [-1, 0, 1] on [0, 2] is the ramp 1 - y, cut vertically at 0.
    let t = [tri(-1.0, 0.0, 1.0)];
    let ops = (Implication::Min, Aggregation::Max);
    close(
        run(&t, &[1.0], [0.0, 2.0], ops, Defuzzifier::Centroid),
        1.0 / 3.0,
        1e-14,
    );
    // Entirely outside, or nothing active: no answer.
    assert_eq!(
        run(&t, &[1.0], [2.0, 3.0], ops, Defuzzifier::Centroid),
        None
    );
    assert_eq!(
        run(&t, &[1.0], [2.0, 3.0], ops, Defuzzifier::Bisector),
        None
    );
    assert_eq!(
        run(&t, &[1.0], [2.0, 3.0], ops, Defuzzifier::MeanOfMaximum),
        None
    );
    assert_eq!(
        run(&t, &[0.0], [0.0, 2.0], ops, Defuzzifier::Centroid),
        None
    );
    assert_eq!(weighted_average(&t, &[0.0], [0.0, 2.0]), None);
}

#[test]
fn weighted_average_clamps_peaks() {
    let t = [tri(0.0, 1.0, 2.0), tri(2.0, 3.0, 4.0), tri(4.0, 20.0, 30.0)];
    let y = weighted_average(&t, &[1.0, 3.0, 0.0], [0.0, 10.0]).unwrap();
    assert!((y - 2.5).abs() < 1e-15);
    let y = weighted_average(&t, &[0.0, 1.0, 1.0], [0.0, 10.0]).unwrap();
    assert!((y - 6.5).abs() < 1e-15);
}

#[test]
fn exact_matches_numerical_for_random_sets() {
    let mut rng = XorShift(0xDEAD_BEEF_1234_5678);
    let mut scratch = Scratch::for_terms(6);
    let caps = scratch.capacities();
    for case in 0..48 {
        let n = 1 + case % 6;
        let terms: Vec<MembershipFn> = (0..n).map(|_| rng.term()).collect();
        let mut levels: Vec<f64> = (0..n).map(|_| rng.level()).collect();
        levels[0] = levels[0].max(0.05);
        let ops = ALL_OPS[case % 4];
        let set = AggregatedSet {
            terms: &terms,
            levels: &levels,
            universe: [0.0, 10.0],
            implication: ops.0,
            aggregation: ops.1,
        };
        let Some(c) = defuzzify(&set, Defuzzifier::Centroid, 0, &mut scratch) else {
            // Only possible when every active term lies outside the universe.
            assert!(terms
                .iter()
                .zip(&levels)
                .all(|(t, &l)| l == 0.0 || t.support().1 <= 0.0 || t.support().0 >= 10.0));
            continue;
        };
        let b = defuzzify(&set, Defuzzifier::Bisector, 0, &mut scratch).unwrap();
        let (nc, nb) = numeric(&set, 200_000);
        assert!(
            (c - nc).abs() < 1e-6,
            "case {case} {ops:?}: centroid {c} vs {nc}"
        );
        assert!(
            (b - nb).abs() < 1e-6,
            "case {case} {ops:?}: bisector {b} vs {nb}"
        );
        let mom = defuzzify(&set, Defuzzifier::MeanOfMaximum, 0, &mut scratch).unwrap();
        let height = (0..=100_000)
            .map(|k| set.membership(k as f64 * 1e-4))
            .fold(0.0, f64::max);
        assert!(
            set.membership(mom) > 0.0 || height < 1e-3,
            "case {case}: MOM {mom}"
        );
    }
    assert_eq!(scratch.capacities(), caps, "buffers must not grow");
}

#[test]
fn insertion_sort_sorts() {
    let mut v = [3.0, -1.0, 2.0, 2.0, 10.0, 0.0];
    insertion_sort(&mut v);
    assert_eq!(v, [-1.0, 0.0, 2.0, 2.0, 3.0, 10.0]);
}

#[test]
fn subnormal_edges_act_as_vertical_edges() {
    // A side narrower than 1/f64::MAX has a slope that overflows; the set must still
    // defuzzify as if that side were vertical (the side's own area is below 1e-300).
    let u = [-1.0, 1.0];
    for &tiny in &[5e-324, 1e-310, 2.2e-308] {
        for ops in ALL_OPS {
            for method in [
                Defuzzifier::Centroid,
                Defuzzifier::Bisector,
                Defuzzifier::MeanOfMaximum,
            ] {
                for (thin, vertical) in [
                    (tri(0.0, tiny, 1.0), tri(0.0, 0.0, 1.0)),
                    (tri(-0.5, -tiny, 0.0), tri(-0.5, 0.0, 0.0)),
                    (tri(-tiny, 0.0, 0.7), tri(0.0, 0.0, 0.7)),
                    (tri(-0.3, 0.0, tiny), tri(-0.3, 0.0, 0.0)),
                ] {
                    for level in [1.0, 0.7] {
                        let want = run(&[vertical], &[level], u, ops, method).unwrap();
                        close(run(&[thin], &[level], u, ops, method), want, 1e-12);
                    }
                }
            }
        }
    }
}
