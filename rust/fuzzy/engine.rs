//! The fuzzy system: validated once, then evaluated many times without allocating.

use super::defuzzify::{defuzzify, weighted_average, AggregatedSet, Scratch};
use super::mf::{MembershipFn, Variable};
use super::rules::{validate_rules, Rule};
use super::{Aggregation, AndOp, Defuzzifier, Implication};
use crate::error::{CoreError, Result};

/// Default number of sample points for numerical defuzzification (used only when an
/// active output term is Gaussian).
pub const DEFAULT_RESOLUTION: usize = 1001;

/// Marks a "don't care" antecedent in the flattened rule table.
const DONT_CARE: usize = usize::MAX;

/// A validated Mamdani fuzzy inference system with any number of inputs and one output.
///
/// Cheap to share between threads (`Send + Sync`); each thread evaluates with its own
/// [`Workspace`].
#[derive(Debug, Clone)]
pub struct FuzzySystem {
    inputs: Vec<Variable>,
    output: Variable,
    rules: Vec<Rule>,
    and: AndOp,
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    resolution: usize,
    /// `offsets[i]`: position of input `i`'s first term in the flat membership buffer.
    offsets: Vec<usize>,
    n_memberships: usize,
    /// `n_rules * n_inputs` flat-buffer positions (or `DONT_CARE`), row per rule.
    antecedents: Vec<usize>,
    consequents: Vec<usize>,
    weights: Vec<f64>,
    out_terms: Vec<MembershipFn>,
}

/// Buffers for one evaluation at a time, made by [`FuzzySystem::workspace`].
///
/// After an evaluation it holds that evaluation's intermediate values, readable through
/// the accessors (for diagnostics and plots).
#[derive(Debug, Clone)]
pub struct Workspace {
    memberships: Vec<f64>,
    levels: Vec<f64>,
    sums: Vec<f64>,
    scratch: Scratch,
}

impl Workspace {
    /// Membership of each input in each of its terms, inputs one after another in term
    /// order, from the last evaluation.
    pub fn memberships(&self) -> &[f64] {
        &self.memberships
    }

    /// Activation level of each output term (in `[0, 1]`) from the last evaluation.
    pub fn levels(&self) -> &[f64] {
        &self.levels
    }
}

impl FuzzySystem {
    /// Validates and builds a system.
    ///
    /// * `inputs`: at least one variable; a rule's `antecedents[i]` refers to `inputs[i]`.
    /// * `rules`: at least one; arity, term indices and weights (`[0, 1]`) are checked.
    /// * `resolution`: sample points for numerical defuzzification of Gaussian output
    ///   terms, at least 3 (even values are bumped to the next odd); unused otherwise.
    ///
    /// Errors name `fuzzy.inputs`, `fuzzy.rules...` or `fuzzy.resolution`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        inputs: Vec<Variable>,
        output: Variable,
        rules: Vec<Rule>,
        and: AndOp,
        implication: Implication,
        aggregation: Aggregation,
        defuzzifier: Defuzzifier,
        resolution: usize,
    ) -> Result<Self> {
        if inputs.is_empty() {
            return Err(CoreError::shape("fuzzy.inputs", "at least one input", "0"));
        }
        validate_rules(&rules, &inputs, &output)?;
        if resolution < 3 {
            return Err(CoreError::OutOfRange {
                field: "fuzzy.resolution".to_string(),
                value: resolution as f64,
                allowed: ">= 3".to_string(),
            });
        }
        let mut offsets = Vec::with_capacity(inputs.len());
        let mut n_memberships = 0;
        for var in &inputs {
            offsets.push(n_memberships);
            n_memberships += var.n_terms();
        }
        let mut antecedents = Vec::with_capacity(rules.len() * inputs.len());
        for rule in &rules {
            for (ante, &off) in rule.antecedents.iter().zip(&offsets) {
                antecedents.push(ante.map_or(DONT_CARE, |t| off + t));
            }
        }
        Ok(FuzzySystem {
            consequents: rules.iter().map(|r| r.consequent).collect(),
            weights: rules.iter().map(|r| r.weight).collect(),
            out_terms: output.terms().iter().map(|(_, mf)| *mf).collect(),
            inputs,
            output,
            rules,
            and,
            implication,
            aggregation,
            defuzzifier,
            resolution,
            offsets,
            n_memberships,
            antecedents,
        })
    }

    /// Fresh buffers sized for this system.
    pub fn workspace(&self) -> Workspace {
        let n_out = self.out_terms.len();
        Workspace {
            memberships: vec![0.0; self.n_memberships],
            levels: vec![0.0; n_out],
            sums: vec![0.0; n_out],
            scratch: Scratch::for_terms(n_out),
        }
    }

    /// Crisp output for `inputs` (one value per input variable, each clamped to its
    /// universe), or `None` when no rule fired or the aggregated set has zero area, when
    /// an input is NaN, or when `inputs` has the wrong length. Never NaN; allocates
    /// nothing with a workspace from [`FuzzySystem::workspace`].
    #[inline]
    pub fn evaluate(&self, inputs: &[f64], ws: &mut Workspace) -> Option<f64> {
        self.evaluate_with_strength(inputs, ws).0
    }

    /// Like [`FuzzySystem::evaluate`], also returning the total firing strength
    /// `Σ_r weight_r * AND_r` (0 when nothing fired or the inputs were rejected).
    pub fn evaluate_with_strength(&self, inputs: &[f64], ws: &mut Workspace) -> (Option<f64>, f64) {
        if inputs.len() != self.inputs.len() || inputs.iter().any(|x| x.is_nan()) {
            return (None, 0.0);
        }
        self.fit(ws);
        let total = self.fire(inputs, ws);
        if total <= 0.0 {
            return (None, 0.0);
        }
        let universe = self.output.universe();
        let y = match self.defuzzifier {
            Defuzzifier::WeightedAverage => weighted_average(&self.out_terms, &ws.sums, universe),
            method => {
                let set = self.aggregated_set(&ws.levels);
                defuzzify(&set, method, self.resolution, &mut ws.scratch)
                    // Rules fired but the implied sets have (numerically) no area, e.g.
                    // a zero-width term: answer the limit of the centroid as the sets
                    // shrink, the level-weighted mean of their peaks.
                    .or_else(|| peak_mean(&self.out_terms, &ws.levels, universe))
            }
        };
        (y, total)
    }

    /// The aggregated output set `mu(y)` of the last evaluation made with `ws`
    /// (0 outside the output universe), evaluated pointwise; for plots and checks.
    pub fn output_membership(&self, ws: &Workspace, y: f64) -> f64 {
        if ws.levels.len() != self.out_terms.len() {
            return 0.0;
        }
        self.aggregated_set(&ws.levels).membership(y)
    }

    /// Input variables, in the order `evaluate` expects their values.
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }

    /// Output variable.
    pub fn output(&self) -> &Variable {
        &self.output
    }

    /// Rules as given.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// AND operator.
    pub fn and_op(&self) -> AndOp {
        self.and
    }

    /// Implication operator.
    pub fn implication(&self) -> Implication {
        self.implication
    }

    /// Aggregation operator.
    pub fn aggregation(&self) -> Aggregation {
        self.aggregation
    }

    /// Defuzzification method.
    pub fn defuzzifier(&self) -> Defuzzifier {
        self.defuzzifier
    }

    /// Sample points for numerical defuzzification.
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    fn aggregated_set<'a>(&'a self, levels: &'a [f64]) -> AggregatedSet<'a> {
        AggregatedSet {
            terms: &self.out_terms,
            levels,
            universe: self.output.universe(),
            implication: self.implication,
            aggregation: self.aggregation,
        }
    }

    /// A workspace from another system would index out of bounds; resizing it (which
    /// allocates, once) is kinder than a panic or a silently wrong answer.
    fn fit(&self, ws: &mut Workspace) {
        let n_out = self.out_terms.len();
        if ws.memberships.len() != self.n_memberships || ws.levels.len() != n_out {
            *ws = self.workspace();
        }
    }

    /// Fuzzifies, fires every rule and fills `levels` / `sums`; returns the total
    /// firing strength. `inputs` must have the right length and no NaN.
    fn fire(&self, inputs: &[f64], ws: &mut Workspace) -> f64 {
        for ((var, &x), &off) in self.inputs.iter().zip(inputs).zip(&self.offsets) {
            let [lo, hi] = var.universe();
            let x = x.clamp(lo, hi);
            for (k, (_, mf)) in var.terms().iter().enumerate() {
                ws.memberships[off + k] = mf.eval(x);
            }
        }
        ws.levels.fill(0.0);
        ws.sums.fill(0.0);
        let memb = &ws.memberships;
        let n_in = self.inputs.len();
        let mut total = 0.0;
        for ((ante, &k), &weight) in self
            .antecedents
            .chunks_exact(n_in)
            .zip(&self.consequents)
            .zip(&self.weights)
        {
            let mut degree = 1.0f64;
            for &idx in ante {
                if idx != DONT_CARE {
                    degree = self.and.apply(degree, memb[idx]);
                }
            }
            let strength = weight * degree;
            if strength > 0.0 {
                total += strength;
                ws.sums[k] += strength;
                ws.levels[k] = match self.aggregation {
                    Aggregation::Max => ws.levels[k].max(strength),
                    Aggregation::BoundedSum => ws.levels[k] + strength,
                };
            }
        }
        if self.aggregation == Aggregation::BoundedSum {
            ws.levels.iter_mut().for_each(|l| *l = l.min(1.0));
        }
        total
    }
}

/// Level-weighted mean of the peaks of the fired terms whose peak lies in the universe;
/// `None` if there is none.
fn peak_mean(terms: &[MembershipFn], levels: &[f64], universe: [f64; 2]) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for (mf, &w) in terms.iter().zip(levels) {
        let p = mf.peak();
        if w > 0.0 && p >= universe[0] && p <= universe[1] {
            num += w * p;
            den += w;
        }
    }
    (den > 0.0).then(|| num / den)
}

#[cfg(test)]
mod tests {
    use super::*;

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
            let out =
                Variable::new("u", [0.0, 1.0], vec![("X".into(), tri(0.0, 0.5, 1.0))]).unwrap();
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
}
