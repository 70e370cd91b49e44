//! The fuzzy system: validated once, then evaluated many times without allocating.

use super::defuzzify::{defuzzify, weighted_average, AggregatedSet, Scratch};
use super::logic::{validate_logic, Connective, OrOp, RuleLogic};
use super::mf::{MembershipFn, Variable};
use super::operators::{Aggregation, AndOp, Defuzzifier, Implication};
use super::rules::{validate_rules, Rule};
use crate::error::{CoreError, Result};

/// Default number of sample points for numerical defuzzification (used only when an
/// active output term is Gaussian).
pub const DEFAULT_RESOLUTION: usize = 1001;

/// Marks a "don't care" antecedent in the flattened rule table.
const DONT_CARE: usize = usize::MAX;

/// A validated Mamdani fuzzy inference system with any number of inputs and one output.
///
/// A system with several outputs is one `FuzzySystem` per output over the same inputs
/// and rules: Mamdani outputs do not interact.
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
    or_op: OrOp,
    /// Per rule; empty while every rule is a plain AND (the original fast path).
    logic: Vec<RuleLogic>,
    /// `n_rules * n_inputs` negation flags, row per rule; empty when `logic` is.
    negated: Vec<bool>,
    /// The consequent term of each rule, for per-rule aggregation.
    rule_terms: Vec<MembershipFn>,
}

/// Buffers for one evaluation at a time, made by [`FuzzySystem::workspace`].
///
/// After an evaluation it holds that evaluation's intermediate values, readable through
/// the accessors (for diagnostics and plots).
#[derive(Debug, Clone)]
pub struct Workspace {
    pub(super) memberships: Vec<f64>,
    pub(super) levels: Vec<f64>,
    pub(super) sums: Vec<f64>,
    /// Firing strength per rule (filled for per-rule aggregation only).
    pub(super) strengths: Vec<f64>,
    pub(super) scratch: Scratch,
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
            rule_terms: rules
                .iter()
                .map(|r| output.terms()[r.consequent].1)
                .collect(),
            or_op: OrOp::Max,
            logic: Vec::new(),
            negated: Vec::new(),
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

    /// The same system with OR rules and negated terms: `or_op` joins the antecedents
    /// of the rules whose `logic[k].connective` is OR; `logic` has one entry per rule.
    /// Errors name `fuzzy.logic` or `fuzzy.rules[k].negated`.
    pub fn with_logic(mut self, or_op: OrOp, logic: Vec<RuleLogic>) -> Result<Self> {
        let n_in = self.inputs.len();
        validate_logic(&logic, self.rules.len(), n_in)?;
        self.or_op = or_op;
        let plain = logic
            .iter()
            .all(|l| l.connective == Connective::And && !l.negated.contains(&true));
        if plain {
            self.logic.clear();
            self.negated.clear();
            return Ok(self);
        }
        self.negated = logic
            .iter()
            .flat_map(|l| {
                let row = if l.negated.is_empty() {
                    vec![false; n_in]
                } else {
                    l.negated.clone()
                };
                row.into_iter()
            })
            .collect();
        self.logic = logic;
        Ok(self)
    }

    /// OR operator (used by OR rules only).
    pub fn or_op(&self) -> OrOp {
        self.or_op
    }

    /// Per-rule connective and negations: one `RuleLogic` per rule (all plain AND
    /// unless set with [`FuzzySystem::with_logic`]).
    pub fn logic(&self) -> Vec<RuleLogic> {
        if self.logic.is_empty() {
            vec![RuleLogic::default(); self.rules.len()]
        } else {
            self.logic.clone()
        }
    }

    /// Fresh buffers sized for this system.
    pub fn workspace(&self) -> Workspace {
        let n_out = self.out_terms.len();
        let n_sets = if self.aggregation.per_rule() {
            self.rules.len()
        } else {
            n_out
        };
        Workspace {
            memberships: vec![0.0; self.n_memberships],
            levels: vec![0.0; n_out],
            sums: vec![0.0; n_out],
            strengths: vec![0.0; self.rules.len()],
            scratch: Scratch::for_terms(n_sets),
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
                let set = self.aggregated_set(&ws.levels, &ws.strengths);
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
        if ws.levels.len() != self.out_terms.len() || ws.strengths.len() != self.rules.len() {
            return 0.0;
        }
        self.aggregated_set(&ws.levels, &ws.strengths).membership(y)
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

    fn aggregated_set<'a>(&'a self, levels: &'a [f64], strengths: &'a [f64]) -> AggregatedSet<'a> {
        // Per-rule aggregation keeps one implied set per rule; otherwise rules sharing a
        // consequent merge into one level per term (the same set, fewer pieces).
        let (terms, levels) = if self.aggregation.per_rule() {
            (&self.rule_terms[..], strengths)
        } else {
            (&self.out_terms[..], levels)
        };
        AggregatedSet {
            terms,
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
        if ws.memberships.len() != self.n_memberships
            || ws.levels.len() != n_out
            || ws.strengths.len() != self.rules.len()
        {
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
        for (r, ((ante, &k), &weight)) in self
            .antecedents
            .chunks_exact(n_in)
            .zip(&self.consequents)
            .zip(&self.weights)
            .enumerate()
        {
            let degree = if self.logic.is_empty() {
                let mut degree = 1.0f64;
                for &idx in ante {
                    if idx != DONT_CARE {
                        degree = self.and.apply(degree, memb[idx]);
                    }
                }
                degree
            } else {
                self.general_degree(r, ante, memb)
            };
            let strength = weight * degree;
            ws.strengths[r] = strength.max(0.0);
            if strength > 0.0 {
                total += strength;
                ws.sums[k] += strength;
                ws.levels[k] = match self.aggregation {
                    Aggregation::Max => ws.levels[k].max(strength),
                    Aggregation::BoundedSum => ws.levels[k] + strength,
                    Aggregation::Sum => ws.levels[k] + strength,
                    Aggregation::ProbOr => ws.levels[k] + strength - ws.levels[k] * strength,
                };
            }
        }
        if self.aggregation == Aggregation::BoundedSum {
            ws.levels.iter_mut().for_each(|l| *l = l.min(1.0));
        }
        total
    }
}

impl FuzzySystem {
    /// Degree of rule `r` with its connective and negations; "don't care" inputs are
    /// skipped (the identity of either operator).
    fn general_degree(&self, r: usize, ante: &[usize], memb: &[f64]) -> f64 {
        let n_in = self.inputs.len();
        let neg = &self.negated[r * n_in..(r + 1) * n_in];
        let or = self.logic[r].connective == Connective::Or;
        let mut degree = if or { 0.0f64 } else { 1.0 };
        for (&idx, &not) in ante.iter().zip(neg) {
            if idx != DONT_CARE {
                let mu = if not { 1.0 - memb[idx] } else { memb[idx] };
                degree = if or {
                    self.or_op.apply(degree, mu)
                } else {
                    self.and.apply(degree, mu)
                };
            }
        }
        degree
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
