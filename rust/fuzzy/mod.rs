//! A general Mamdani fuzzy inference engine, exact and allocation-free at evaluation.
//!
//! * [`mf`]: membership functions ([`MembershipFn`]) and linguistic variables
//!   ([`Variable`]).
//! * [`rules`]: [`Rule`]s and rule tables.
//! * [`engine`]: the [`FuzzySystem`] (validated at construction) and its reusable
//!   [`Workspace`].
//! * [`operators`]: the operator choices ([`AndOp`], [`Implication`], [`Aggregation`],
//!   [`Defuzzifier`]).
//! * `defuzzify` (internal): implication, aggregation and the exact (closed-form)
//!   defuzzifiers.
//! * [`paper`]: the paper's two-input controller, parametrised by a 9-vector.
//!
//! Evaluation, for inputs `x` (each clamped to its universe):
//! 1. fuzzify each input against its terms;
//! 2. fire each rule: `weight * AND(antecedent memberships)`;
//! 3. per output term, combine the strengths of the rules that imply it with the
//!    aggregation operator (its *level*);
//! 4. imply each output term at its level, aggregate the implied sets pointwise over the
//!    output universe and defuzzify.
//!
//! The operator choices are plain `Copy` enums; `Default` gives classic Mamdani
//! (min, min, max, centroid).

mod defuzzify;
pub mod engine;
pub mod export;
pub mod logic;
pub mod mf;
pub mod operators;
pub mod paper;
mod quadrature;
pub mod rules;
pub mod shapes;
#[cfg(test)]
mod tests;

pub use engine::{FuzzySystem, Workspace, DEFAULT_RESOLUTION};
pub use export::flc_tables;
pub use logic::{Connective, OrOp, RuleLogic};
pub use mf::{MembershipFn, Variable};
pub use operators::{Aggregation, AndOp, Defuzzifier, Implication};
pub use paper::{
    paper_output_mfs, paper_params_from_slice, paper_system, paper_system_with_outputs,
    PAPER_BOUNDS, PAPER_PARAM_NAMES, PAPER_REFERENCE_PARAMS,
};
pub use rules::{rules_from_labelled_table, rules_from_table, Rule};
pub use shapes::Shape;
