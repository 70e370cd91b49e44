//! Rule logic beyond plain AND: the OR connective, negated antecedents, and the per-rule
//! settings that carry them (MATLAB's "connection" column and negative term indices,
//! fuzzylite's `or` and `not`).

use crate::error::{CoreError, Result};

/// How the memberships of an OR rule's antecedents combine (fuzzy OR, an s-norm).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum OrOp {
    /// `max(a, b)`.
    #[default]
    Max,
    /// Probabilistic OR `a + b - a b`.
    ProbOr,
}

impl OrOp {
    /// Combines two degrees in `[0, 1]`.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            OrOp::Max => a.max(b),
            OrOp::ProbOr => a + b - a * b,
        }
    }

    /// Parses `"max"` or `"probor"` (also `"algebraic_sum"`); errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "max" => Ok(OrOp::Max),
            "probor" | "algebraic_sum" | "algebraicsum" => Ok(OrOp::ProbOr),
            _ => Err(CoreError::invalid(
                field,
                format!("unknown OR operator '{name}', expected 'max' or 'probor'"),
            )),
        }
    }
}

/// Which operator joins a rule's antecedents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Connective {
    /// The system's AND operator; a "don't care" input counts as 1.
    #[default]
    And,
    /// The system's OR operator; a "don't care" input counts as 0.
    Or,
}

impl Connective {
    /// Parses `"and"` or `"or"`; errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "and" => Ok(Connective::And),
            "or" => Ok(Connective::Or),
            _ => Err(CoreError::invalid(
                field,
                format!("unknown connective '{name}', expected 'and' or 'or'"),
            )),
        }
    }
}

/// The logic of one rule: its connective and, per input, whether the term is negated
/// (`NOT t`, membership `1 - mu_t`). `negated` is empty or has one entry per input.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RuleLogic {
    /// AND or OR.
    pub connective: Connective,
    /// `negated[i]`: input `i`'s term is taken as `NOT term`; ignored for "don't care".
    pub negated: Vec<bool>,
}

/// Checks `logic` against the rule count and arity; errors name `fuzzy.rules[k].negated`
/// or `fuzzy.logic`.
pub(crate) fn validate_logic(logic: &[RuleLogic], n_rules: usize, n_inputs: usize) -> Result<()> {
    if logic.len() != n_rules {
        return Err(CoreError::shape(
            "fuzzy.logic",
            format!("{n_rules} entries (one per rule)"),
            format!("{}", logic.len()),
        ));
    }
    for (k, l) in logic.iter().enumerate() {
        if !l.negated.is_empty() && l.negated.len() != n_inputs {
            return Err(CoreError::shape(
                format!("fuzzy.rules[{k}].negated"),
                format!("0 or {n_inputs} entries (one per input)"),
                format!("{}", l.negated.len()),
            ));
        }
    }
    Ok(())
}
