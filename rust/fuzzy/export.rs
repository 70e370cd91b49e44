//! A [`FuzzySystem`] as the deployed controller's fixed-capacity tables
//! (`fuzzy_l1_deploy::FlcTables`), or a typed error naming what it cannot hold.
//!
//! The deployed FLC evaluates exactly what the engine evaluates for the systems it holds:
//! two inputs, triangles and trapezoids only, at most `MAX_TERMS` terms per variable and
//! `MAX_RULES` rules, AND rules without negation, min or product AND and implication,
//! max or bounded-sum aggregation, centroid defuzzification.

use fuzzy_l1_deploy::flc::{AndOp as DAnd, FlcTables, MAX_RULES, MAX_TERMS, NO_TERM};
use fuzzy_l1_deploy::pwl::{Clip, Combine, Pwl};

use super::engine::FuzzySystem;
use super::logic::Connective;
use super::mf::{MembershipFn, Variable};
use super::operators::{Aggregation, AndOp, Defuzzifier, Implication};
use crate::error::{CoreError, Result};

fn unsupported(field: impl Into<String>, what: impl std::fmt::Display) -> CoreError {
    CoreError::invalid(field, format!("the deployed controller cannot hold {what}"))
}

fn shape_name(mf: &MembershipFn) -> &'static str {
    match mf {
        MembershipFn::Triangle { .. } => "triangle",
        MembershipFn::Trapezoid { .. } => "trapezoid",
        MembershipFn::Gaussian { .. } => "gaussian",
        MembershipFn::Other(s) => s.name(),
    }
}

/// The terms of `var` as fixed-capacity piecewise-linear functions; errors name
/// `{field}.{label}` and the shape.
fn terms(field: &str, var: &Variable) -> Result<([Pwl<f64>; MAX_TERMS], usize)> {
    let n = var.n_terms();
    if n > MAX_TERMS {
        return Err(CoreError::OutOfRange {
            field: format!("{field}.terms"),
            value: n as f64,
            allowed: format!("at most {MAX_TERMS} terms in the deployed controller"),
        });
    }
    let mut out = [Pwl::Triangle {
        l: 0.0,
        c: 0.0,
        h: 1.0,
    }; MAX_TERMS];
    for (k, (label, mf)) in var.terms().iter().enumerate() {
        out[k] = mf.pwl().ok_or_else(|| {
            unsupported(
                format!("{field}.{label}"),
                format!(
                    "the '{}' shape (only triangles and trapezoids)",
                    shape_name(mf)
                ),
            )
        })?;
    }
    Ok((out, n))
}

/// `sys` as the deployed controller's tables; errors name the part of `fuzzy.…` that it
/// cannot hold (a shape, an operator, a size).
pub fn flc_tables(sys: &FuzzySystem) -> Result<FlcTables<f64>> {
    let inputs = sys.inputs();
    if inputs.len() != 2 {
        return Err(CoreError::shape(
            "fuzzy.inputs",
            "2 inputs (e_n, ė_n)",
            inputs.len().to_string(),
        ));
    }
    let (t0, n0) = terms("fuzzy.inputs[0]", &inputs[0])?;
    let (t1, n1) = terms("fuzzy.inputs[1]", &inputs[1])?;
    let (out_terms, n_out) = terms("fuzzy.output", sys.output())?;
    let rules = sys.rules();
    if rules.len() > MAX_RULES {
        return Err(CoreError::OutOfRange {
            field: "fuzzy.rules".into(),
            value: rules.len() as f64,
            allowed: format!("at most {MAX_RULES} rules in the deployed controller"),
        });
    }
    for (r, l) in sys.logic().iter().enumerate() {
        if l.connective == Connective::Or || l.negated.contains(&true) {
            return Err(unsupported(
                format!("fuzzy.rules[{r}]"),
                "OR rules or negated terms",
            ));
        }
    }
    let combine = match sys.aggregation() {
        Aggregation::Max => Combine::Max,
        Aggregation::BoundedSum => Combine::BoundedSum,
        other => {
            return Err(unsupported(
                "fuzzy.aggregation",
                format!("{other:?} aggregation"),
            ));
        }
    };
    if sys.defuzzifier() != Defuzzifier::Centroid {
        return Err(unsupported(
            "fuzzy.defuzzifier",
            format!("the {:?} defuzzifier (only centroid)", sys.defuzzifier()),
        ));
    }
    let mut t = FlcTables {
        in_universe: [inputs[0].universe(), inputs[1].universe()],
        in_terms: [t0, t1],
        n_in_terms: [n0, n1],
        out_universe: sys.output().universe(),
        out_terms,
        n_out_terms: n_out,
        antecedents: [[NO_TERM; 2]; MAX_RULES],
        consequents: [0; MAX_RULES],
        weights: [0.0; MAX_RULES],
        n_rules: rules.len(),
        and: match sys.and_op() {
            AndOp::Min => DAnd::Min,
            AndOp::Product => DAnd::Product,
        },
        clip: match sys.implication() {
            Implication::Min => Clip::Min,
            Implication::Product => Clip::Product,
        },
        combine,
    };
    for (r, rule) in rules.iter().enumerate() {
        for i in 0..2 {
            t.antecedents[r][i] = rule.antecedents[i].map_or(NO_TERM, |k| k as u8);
        }
        t.consequents[r] = rule.consequent as u8;
        t.weights[r] = rule.weight;
    }
    Ok(t)
}
