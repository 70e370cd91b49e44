//! Unit tests of `fuzzy::engine`.
use crate::error::Result;
use crate::fuzzy::engine::*;
use crate::fuzzy::mf::{MembershipFn, Variable};
use crate::fuzzy::operators::{Aggregation, AndOp, Defuzzifier, Implication};
use crate::fuzzy::rules::Rule;

fn tri(l: f64, c: f64, h: f64) -> MembershipFn {
    MembershipFn::Triangle { l, c, h }
}

/// Two-input system on [0, 1]^2 with terms N/P, output on [0, 10] with L/M/H.
fn small(and: AndOp, imp: Implication, agg: Aggregation, dz: Defuzzifier) -> FuzzySystem {
    let np = || {
        vec![
            ("N".to_string(), tri(0.0, 0.0, 1.0)),
            ("P".to_string(), tri(0.0, 1.0, 1.0)),
        ]
    };
    let a = Variable::new("a", [0.0, 1.0], np()).unwrap();
    let b = Variable::new("b", [0.0, 1.0], np()).unwrap();
    let out = Variable::new(
        "u",
        [0.0, 10.0],
        vec![
            ("L".into(), tri(0.0, 2.0, 4.0)),
            ("M".into(), tri(3.0, 5.0, 7.0)),
            ("H".into(), tri(6.0, 8.0, 10.0)),
        ],
    )
    .unwrap();
    let rules = vec![
        Rule::new(&[0, 0], 0),
        Rule::new(&[0, 1], 1),
        Rule::new(&[1, 0], 1),
        Rule::new(&[1, 1], 2),
    ];
    FuzzySystem::new(
        vec![a, b],
        out,
        rules,
        and,
        imp,
        agg,
        dz,
        DEFAULT_RESOLUTION,
    )
    .unwrap()
}

fn mamdani() -> FuzzySystem {
    small(
        AndOp::Min,
        Implication::Min,
        Aggregation::Max,
        Defuzzifier::Centroid,
    )
}

/// Classic Mamdani operators.
fn build(
    inputs: Vec<Variable>,
    out: Variable,
    rules: Vec<Rule>,
    res: usize,
) -> Result<FuzzySystem> {
    let (a, i, g, d) = (
        AndOp::Min,
        Implication::Min,
        Aggregation::Max,
        Defuzzifier::Centroid,
    );
    FuzzySystem::new(inputs, out, rules, a, i, g, d, res)
}

#[test]
fn traits() {
    fn check<T: Send + Sync + Clone + std::fmt::Debug>() {}
    check::<FuzzySystem>();
    check::<Workspace>();
}

#[test]
fn firing_levels_and_strength() {
    let sys = mamdani();
    let mut ws = sys.workspace();
    let (y, total) = sys.evaluate_with_strength(&[0.25, 0.5], &mut ws);
    // a: N .75, P .25; b: N .5, P .5.
    assert_eq!(ws.memberships(), &[0.75, 0.25, 0.5, 0.5]);
    assert_eq!(ws.levels(), &[0.5, 0.5, 0.25]);
    assert!((total - (0.5 + 0.5 + 0.25 + 0.25)).abs() < 1e-15);
    let y = y.unwrap();
    assert!(y > 0.0 && y < 10.0);

    let prod = small(
        AndOp::Product,
        Implication::Min,
        Aggregation::Max,
        Defuzzifier::Centroid,
    );
    prod.evaluate(&[0.25, 0.5], &mut ws).unwrap();
    assert_eq!(ws.levels(), &[0.375, 0.375, 0.125]);
}

#[test]
fn single_rule_gives_the_terms_centroid() {
    let sys = mamdani();
    let mut ws = sys.workspace();
    // Only (N, N) fires, fully: the output is L's centroid.
    assert!((sys.evaluate(&[0.0, 0.0], &mut ws).unwrap() - 2.0).abs() < 1e-12);
    assert!((sys.evaluate(&[1.0, 1.0], &mut ws).unwrap() - 8.0).abs() < 1e-12);
    // Out-of-universe inputs clamp; infinities too.
    assert!((sys.evaluate(&[-3.0, f64::NEG_INFINITY], &mut ws).unwrap() - 2.0).abs() < 1e-12);
    assert!((sys.evaluate(&[7.0, f64::INFINITY], &mut ws).unwrap() - 8.0).abs() < 1e-12);
    // Symmetric inputs -> symmetric aggregate -> centre.
    assert!((sys.evaluate(&[0.5, 0.5], &mut ws).unwrap() - 5.0).abs() < 1e-12);
}

#[test]
fn rejected_inputs() {
    let sys = mamdani();
    let mut ws = sys.workspace();
    assert_eq!(sys.evaluate(&[f64::NAN, 0.5], &mut ws), None);
    assert_eq!(
        sys.evaluate_with_strength(&[0.5, f64::NAN], &mut ws),
        (None, 0.0)
    );
    assert_eq!(sys.evaluate(&[0.5], &mut ws), None);
    assert_eq!(sys.evaluate(&[0.5, 0.5, 0.5], &mut ws), None);
}

#[test]
fn no_rule_fired_is_none() {
    let a = Variable::new(
        "a",
        [0.0, 1.0],
        vec![
            ("N".into(), tri(0.0, 0.0, 0.5)),
            ("P".into(), tri(0.5, 1.0, 1.0)),
        ],
    )
    .unwrap();
    let out = Variable::new("u", [0.0, 1.0], vec![("X".into(), tri(0.0, 0.5, 1.0))]).unwrap();
    let rules = vec![Rule::new(&[0], 0), Rule::new(&[1], 0)];
    let sys = build(vec![a.clone()], out, rules, 101).unwrap();
    let mut ws = sys.workspace();
    assert_eq!(sys.evaluate_with_strength(&[0.5], &mut ws), (None, 0.0));
    assert!(sys.evaluate(&[0.4], &mut ws).is_some());

    // A rule fires but its term lies outside the output universe: zero area.
    let out = Variable::new("u", [0.0, 1.0], vec![("X".into(), tri(2.0, 3.0, 4.0))]).unwrap();
    let sys = build(vec![a], out, vec![Rule::new(&[0], 0)], 101).unwrap();
    let (y, total) = sys.evaluate_with_strength(&[0.0], &mut ws);
    assert_eq!(y, None);
    assert_eq!(total, 1.0);
}

#[test]
fn dont_care_and_weights() {
    let a = Variable::new("a", [0.0, 1.0], vec![("A".into(), tri(0.0, 0.0, 1.0))]).unwrap();
    let out = Variable::new(
        "u",
        [0.0, 4.0],
        vec![
            ("L".into(), tri(0.0, 1.0, 2.0)),
            ("H".into(), tri(2.0, 3.0, 4.0)),
        ],
    )
    .unwrap();
    let rules = vec![
        Rule {
            antecedents: vec![None],
            consequent: 0,
            weight: 0.5,
        },
        Rule::new(&[0], 1).with_weight(0.5),
    ];
    let sys = build(vec![a], out, rules, 101).unwrap();
    let mut ws = sys.workspace();
    // At a = 0 both rules fire at 0.5: two equal clipped triangles -> centre 2.
    let (y, total) = sys.evaluate_with_strength(&[0.0], &mut ws);
    assert!((y.unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(total, 1.0);
    // At a = 1 only the don't-care rule fires.
    assert!((sys.evaluate(&[1.0], &mut ws).unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn weighted_average_by_hand() {
    let sys = small(
        AndOp::Min,
        Implication::Min,
        Aggregation::Max,
        Defuzzifier::WeightedAverage,
    );
    let mut ws = sys.workspace();
    // Strengths: L .5, M .5 + .25, H .25 -> (0.5*2 + 0.75*5 + 0.25*8) / 1.5.
    let y = sys.evaluate(&[0.25, 0.5], &mut ws).unwrap();
    assert!((y - (1.0 + 3.75 + 2.0) / 1.5).abs() < 1e-12);
}

#[test]
fn operator_combinations_by_hand() {
    // One rule firing at 0.5 on L = [0, 2, 4]: every combination is symmetric about 2.
    for imp in [Implication::Min, Implication::Product] {
        for agg in [Aggregation::Max, Aggregation::BoundedSum] {
            for dz in [
                Defuzzifier::Centroid,
                Defuzzifier::Bisector,
                Defuzzifier::MeanOfMaximum,
                Defuzzifier::WeightedAverage,
            ] {
                let sys = small(AndOp::Product, imp, agg, dz);
                let mut ws = sys.workspace();
                // a = 0 (N = 1), b = 0.5: (N,N) -> L at .5, (N,P) -> M at .5.
                let y = sys.evaluate(&[0.0, 0.5], &mut ws).unwrap();
                assert!((y - 3.5).abs() < 1e-12, "{imp:?} {agg:?} {dz:?}: {y}");
            }
        }
    }
}

#[test]
fn no_allocation_growth() {
    let sys = mamdani();
    let mut ws = sys.workspace();
    let caps = |ws: &Workspace| {
        (
            ws.memberships.capacity(),
            ws.levels.capacity(),
            ws.sums.capacity(),
            ws.scratch.capacities(),
        )
    };
    let before = caps(&ws);
    let ptr = ws.memberships.as_ptr();
    for i in 0..200 {
        let x = i as f64 / 199.0;
        sys.evaluate(&[x, 1.0 - x * x], &mut ws);
    }
    assert_eq!(caps(&ws), before);
    assert_eq!(ws.memberships.as_ptr(), ptr);

    // A workspace from another system is refitted rather than misused.
    let other = {
        let a = Variable::new("a", [0.0, 1.0], vec![("A".into(), tri(0.0, 0.0, 1.0))]).unwrap();
        let out = Variable::new("u", [0.0, 1.0], vec![("X".into(), tri(0.0, 0.5, 1.0))]).unwrap();
        build(vec![a], out, vec![Rule::new(&[0], 0)], 101).unwrap()
    };
    let mut wrong = other.workspace();
    assert!((sys.evaluate(&[0.0, 0.0], &mut wrong).unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn validation_errors() {
    let sys = mamdani();
    let (i, o) = (sys.inputs().to_vec(), sys.output().clone());
    let e = build(vec![], o.clone(), vec![], 101).unwrap_err();
    assert_eq!(e.field(), Some("fuzzy.inputs"));
    let e = build(i.clone(), o.clone(), vec![], 101);
    assert_eq!(e.unwrap_err().field(), Some("fuzzy.rules"));
    let r = vec![Rule::new(&[0], 0)];
    let e = build(i.clone(), o.clone(), r, 101);
    assert_eq!(e.unwrap_err().field(), Some("fuzzy.rules[0]"));
    let r = vec![Rule::new(&[0, 0], 0)];
    let e = build(i, o, r, 2);
    assert_eq!(e.unwrap_err().field(), Some("fuzzy.resolution"));
}

#[test]
fn gaussian_output_uses_numerical_path() {
    let a = Variable::new("a", [0.0, 1.0], vec![("A".into(), tri(0.0, 0.0, 1.0))]).unwrap();
    let g = MembershipFn::Gaussian {
        mean: 3.0,
        sigma: 0.5,
    };
    let out = Variable::new("u", [0.0, 10.0], vec![("G".into(), g)]).unwrap();
    for (dz, want) in [
        (Defuzzifier::Centroid, 3.0),
        (Defuzzifier::Bisector, 3.0),
        (Defuzzifier::MeanOfMaximum, 3.0),
    ] {
        for imp in [Implication::Min, Implication::Product] {
            let rules = vec![Rule::new(&[0], 0)];
            let sys = FuzzySystem::new(
                vec![a.clone()],
                out.clone(),
                rules,
                AndOp::Min,
                imp,
                Aggregation::Max,
                dz,
                DEFAULT_RESOLUTION,
            )
            .unwrap();
            let mut ws = sys.workspace();
            let y = sys.evaluate(&[0.3], &mut ws).unwrap();
            assert!((y - want).abs() < 1e-6, "{dz:?} {imp:?}: {y}");
        }
    }
    // Gaussian cut by the universe edge: centroid of the half on [3, 10].
    let half = Variable::new("u", [3.0, 10.0], vec![("G".into(), g)]).unwrap();
    let sys = build(vec![a], half, vec![Rule::new(&[0], 0)], 2001).unwrap();
    let mut ws = sys.workspace();
    let y = sys.evaluate(&[0.0], &mut ws).unwrap();
    let want = 3.0 + 0.5 * (2.0 / std::f64::consts::PI).sqrt();
    assert!((y - want).abs() < 1e-6, "{y} vs {want}");
}
