//! OR rules, NOT terms, the per-rule aggregations and som / lom, against hand-computed
//! values.

use crate::fuzzy::engine::FuzzySystem;
use crate::fuzzy::logic::*;
use crate::fuzzy::mf::{MembershipFn, Variable};
use crate::fuzzy::operators::{Aggregation, AndOp, Defuzzifier, Implication};
use crate::fuzzy::rules::Rule;
use crate::fuzzy::shapes::Shape;

fn tri(l: f64, c: f64, h: f64) -> MembershipFn {
    MembershipFn::Triangle { l, c, h }
}

fn two_input(agg: Aggregation, defuzz: Defuzzifier, imp: Implication) -> FuzzySystem {
    let v = |n: &str| {
        Variable::new(
            n,
            [0.0, 1.0],
            vec![
                ("L".into(), tri(0.0, 0.0, 1.0)),
                ("H".into(), tri(0.0, 1.0, 1.0)),
            ],
        )
        .unwrap()
    };
    let out = Variable::new(
        "y",
        [0.0, 10.0],
        vec![
            ("A".into(), tri(0.0, 2.0, 6.0)),
            ("B".into(), tri(4.0, 8.0, 10.0)),
        ],
    )
    .unwrap();
    let rules = vec![
        Rule::new(&[0, 0], 0),
        Rule::new(&[1, 1], 1),
        Rule::new(&[0, 1], 0).with_weight(0.5),
    ];
    FuzzySystem::new(
        vec![v("a"), v("b")],
        out,
        rules,
        AndOp::Min,
        imp,
        agg,
        defuzz,
        20001,
    )
    .unwrap()
}

#[test]
fn or_and_not_fire_as_defined() {
    let sys = two_input(Aggregation::Max, Defuzzifier::Centroid, Implication::Min);
    let logic = vec![
        RuleLogic {
            connective: Connective::Or,
            negated: vec![],
        },
        RuleLogic {
            connective: Connective::And,
            negated: vec![true, false],
        },
        RuleLogic::default(),
    ];
    let sys = sys.with_logic(OrOp::ProbOr, logic).unwrap();
    let mut ws = sys.workspace();
    let (a, b) = (0.3, 0.6);
    sys.evaluate(&[a, b], &mut ws).unwrap();
    // Rule 0: probor(1-a, 1-b); rule 1: min(1 - a, b); rule 2: 0.5 min(1-a, b).
    let r0 = (1.0 - a) + (1.0 - b) - (1.0 - a) * (1.0 - b);
    let r1 = f64::min(1.0 - a, b);
    let r2 = 0.5 * f64::min(1.0 - a, b);
    let levels = ws.levels();
    assert!((levels[0] - r0.max(r2)).abs() < 1e-15);
    assert!((levels[1] - r1).abs() < 1e-15);
    assert_eq!(OrOp::Max.apply(0.2, 0.7), 0.7);
    assert!(sys.clone().with_logic(OrOp::Max, vec![]).is_err());
    let e = sys
        .with_logic(
            OrOp::Max,
            vec![
                RuleLogic {
                    connective: Connective::And,
                    negated: vec![true]
                };
                3
            ],
        )
        .unwrap_err();
    assert_eq!(e.field(), Some("fuzzy.rules[0].negated"));
}

/// Centroid by a fine midpoint sum of the pointwise definition.
fn brute_centroid(
    sys: &FuzzySystem,
    x: &[f64],
    strengths: &[(usize, f64)],
    agg: fn(f64, f64) -> f64,
) -> f64 {
    let terms = sys.output().terms();
    let n = 200_000;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..n {
        let y = 10.0 * (i as f64 + 0.5) / n as f64;
        let mut acc = 0.0;
        for &(k, w) in strengths {
            acc = agg(acc, w.min(terms[k].1.eval(y)));
        }
        num += y * acc;
        den += acc;
    }
    let _ = x;
    num / den
}

#[test]
fn per_rule_aggregations_match_the_pointwise_definition() {
    let (a, b) = (0.3, 0.6);
    let strengths = [(0, 0.4), (1, 0.3), (0, 0.5 * 0.6_f64.min(0.7))];
    let sum = two_input(Aggregation::Sum, Defuzzifier::Centroid, Implication::Min);
    let mut ws = sum.workspace();
    let y = sum.evaluate(&[a, b], &mut ws).unwrap();
    let want = brute_centroid(&sum, &[a, b], &strengths, |s, v| s + v);
    assert!((y - want).abs() < 1e-8, "{y} vs {want}");
    let pr = two_input(Aggregation::ProbOr, Defuzzifier::Centroid, Implication::Min);
    let y = pr.evaluate(&[a, b], &mut ws).unwrap();
    let want = brute_centroid(&pr, &[a, b], &strengths, |s, v| s + v - s * v);
    // Sampled on 20001 points: Simpson with kinks, O(h^2).
    assert!((y - want).abs() < 1e-6, "{y} vs {want}");
}

#[test]
fn smallest_and_largest_of_maximum() {
    // At (0.3, 0.6) the top level 0.4 belongs to term A = tri(0, 2, 6): clipped
    // plateau from 0.8 to 4.4.
    let som = two_input(
        Aggregation::Max,
        Defuzzifier::SmallestOfMaximum,
        Implication::Min,
    );
    let lom = two_input(
        Aggregation::Max,
        Defuzzifier::LargestOfMaximum,
        Implication::Min,
    );
    let mut ws = som.workspace();
    let s = som.evaluate(&[0.3, 0.6], &mut ws).unwrap();
    let l = lom.evaluate(&[0.3, 0.6], &mut ws).unwrap();
    assert!((s - 0.8).abs() < 1e-12, "{s}");
    assert!((l - 4.4).abs() < 1e-12, "{l}");
}

#[test]
fn smooth_output_terms_are_sampled() {
    let v = Variable::new("a", [0.0, 1.0], vec![("P".into(), tri(0.0, 1.0, 1.0))]).unwrap();
    let shape = MembershipFn::Other(Shape::Bell {
        a: 2.0,
        b: 1.5,
        c: 5.0,
    });
    let out = Variable::new("y", [0.0, 10.0], vec![("B".into(), shape)]).unwrap();
    let sys = FuzzySystem::new(
        vec![v],
        out,
        vec![Rule::new(&[0], 0)],
        AndOp::Min,
        Implication::Product,
        Aggregation::Max,
        Defuzzifier::Centroid,
        1001,
    )
    .unwrap();
    let mut ws = sys.workspace();
    // Symmetric about 5 on [0, 10]: the centroid is 5 for any level.
    let y = sys.evaluate(&[0.7], &mut ws).unwrap();
    assert!((y - 5.0).abs() < 1e-12, "{y}");
    // A constant term is flat: centroid of the universe, exactly.
    let c = MembershipFn::Other(Shape::Constant { value: 0.5 });
    assert!(c.is_piecewise_linear());
}
