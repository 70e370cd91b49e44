//! Rules: which input terms imply which output term, singly or from a table.

use super::mf::Variable;
use crate::error::{CoreError, Result};

/// One rule: `IF input_0 IS t_0 AND ... THEN output IS consequent`, with a weight.
///
/// `antecedents[i]` is a term index of input `i`, or `None` for "don't care" (the input
/// does not take part). A rule whose antecedents are all `None` always fires at `weight`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// One entry per input, in input order.
    pub antecedents: Vec<Option<usize>>,
    /// Index of the output term this rule implies.
    pub consequent: usize,
    /// Multiplies the firing strength; in `[0, 1]`.
    pub weight: f64,
}

impl Rule {
    /// A rule with weight 1 and every antecedent given.
    pub fn new(antecedents: &[usize], consequent: usize) -> Self {
        Rule {
            antecedents: antecedents.iter().map(|&t| Some(t)).collect(),
            consequent,
            weight: 1.0,
        }
    }

    /// The same rule with another weight.
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }
}

/// Rules of a two-input system from a table of term indices: `table[i][j]` is the output
/// term for "input 0 is term `i` AND input 1 is term `j`". The table must be
/// `n0 x n1` (terms of input 0 by terms of input 1); errors name `field`, `field[i]`
/// or `field[i][j]`. Rules come out row by row, each with weight 1.
pub fn rules_from_table<R: AsRef<[usize]>>(
    field: &str,
    inputs: &[Variable],
    output: &Variable,
    table: &[R],
) -> Result<Vec<Rule>> {
    let (n0, n1) = two_inputs(field, inputs)?;
    check_rows(field, &inputs[0], table.len(), n0)?;
    let mut rules = Vec::with_capacity(n0 * n1);
    for (i, row) in table.iter().enumerate() {
        let row = row.as_ref();
        check_cols(field, i, &inputs[1], row.len(), n1)?;
        for (j, &k) in row.iter().enumerate() {
            if k >= output.n_terms() {
                return Err(CoreError::invalid(
                    format!("{field}[{i}][{j}]"),
                    format!(
                        "output term index {k} out of range, output '{}' has {} terms",
                        output.name(),
                        output.n_terms()
                    ),
                ));
            }
            rules.push(Rule::new(&[i, j], k));
        }
    }
    Ok(rules)
}

/// Rules of a two-input system from a table of term labels, laid out as it is usually
/// printed: rows range over the terms of input `row_input` (0 or 1) listed in
/// `row_labels`, columns over the terms of the other input listed in `col_labels`, and
/// `cells[r][c]` is the output label. Labels may be listed in any order and need not
/// cover every term (missing combinations get no rule), but may not repeat.
///
/// Errors name `field.row_labels[r]`, `field.col_labels[c]`, `field[r]` (wrong row
/// length) or `field[r][c]` (unknown output label).
pub fn rules_from_labelled_table<S: AsRef<str>, R: AsRef<[S]>>(
    field: &str,
    inputs: &[Variable],
    output: &Variable,
    row_input: usize,
    row_labels: &[S],
    col_labels: &[S],
    cells: &[R],
) -> Result<Vec<Rule>> {
    two_inputs(field, inputs)?;
    if row_input > 1 {
        return Err(CoreError::invalid(
            format!("{field}.row_input"),
            format!("must be 0 or 1, got {row_input}"),
        ));
    }
    let row_var = &inputs[row_input];
    let col_var = &inputs[1 - row_input];
    let row_terms = resolve_labels(&format!("{field}.row_labels"), row_var, row_labels)?;
    let col_terms = resolve_labels(&format!("{field}.col_labels"), col_var, col_labels)?;
    if cells.len() != row_terms.len() {
        return Err(CoreError::shape(
            field,
            format!("{} rows (one per row label)", row_terms.len()),
            format!("{} rows", cells.len()),
        ));
    }
    let mut rules = Vec::with_capacity(row_terms.len() * col_terms.len());
    for (r, row) in cells.iter().enumerate() {
        let row = row.as_ref();
        if row.len() != col_terms.len() {
            return Err(CoreError::shape(
                format!("{field}[{r}]"),
                format!("{} columns (one per column label)", col_terms.len()),
                format!("{} columns", row.len()),
            ));
        }
        for (c, label) in row.iter().enumerate() {
            let label = label.as_ref();
            let k = output.term_index(label).ok_or_else(|| {
                CoreError::invalid(
                    format!("{field}[{r}][{c}]"),
                    format!(
                        "unknown term '{label}' of output '{}' (known: {})",
                        output.name(),
                        output.labels_list()
                    ),
                )
            })?;
            let mut ante = [0usize; 2];
            ante[row_input] = row_terms[r];
            ante[1 - row_input] = col_terms[c];
            rules.push(Rule::new(&ante, k));
        }
    }
    Ok(rules)
}

/// Checks a rule list against the variables: arity, index ranges, weights. Errors name
/// `fuzzy.rules`, `fuzzy.rules[k]`, `fuzzy.rules[k].antecedents[i]`,
/// `fuzzy.rules[k].consequent` or `fuzzy.rules[k].weight`.
pub(crate) fn validate_rules(rules: &[Rule], inputs: &[Variable], output: &Variable) -> Result<()> {
    if rules.is_empty() {
        return Err(CoreError::shape("fuzzy.rules", "at least one rule", "0"));
    }
    for (k, rule) in rules.iter().enumerate() {
        if rule.antecedents.len() != inputs.len() {
            return Err(CoreError::shape(
                format!("fuzzy.rules[{k}]"),
                format!("{} antecedents (one per input)", inputs.len()),
                format!("{}", rule.antecedents.len()),
            ));
        }
        for (i, (ante, var)) in rule.antecedents.iter().zip(inputs).enumerate() {
            if let Some(t) = *ante {
                if t >= var.n_terms() {
                    return Err(CoreError::invalid(
                        format!("fuzzy.rules[{k}].antecedents[{i}]"),
                        format!(
                            "term index {t} out of range, input '{}' has {} terms",
                            var.name(),
                            var.n_terms()
                        ),
                    ));
                }
            }
        }
        if rule.consequent >= output.n_terms() {
            return Err(CoreError::invalid(
                format!("fuzzy.rules[{k}].consequent"),
                format!(
                    "term index {} out of range, output '{}' has {} terms",
                    rule.consequent,
                    output.name(),
                    output.n_terms()
                ),
            ));
        }
        if !(0.0..=1.0).contains(&rule.weight) {
            let field = format!("fuzzy.rules[{k}].weight");
            if !rule.weight.is_finite() {
                return Err(CoreError::NonFinite { field });
            }
            return Err(CoreError::OutOfRange {
                field,
                value: rule.weight,
                allowed: "[0, 1]".to_string(),
            });
        }
    }
    Ok(())
}

fn two_inputs(field: &str, inputs: &[Variable]) -> Result<(usize, usize)> {
    if inputs.len() != 2 {
        return Err(CoreError::shape(
            field,
            "a rule table for exactly 2 inputs",
            format!("{} inputs", inputs.len()),
        ));
    }
    Ok((inputs[0].n_terms(), inputs[1].n_terms()))
}

fn check_rows(field: &str, var: &Variable, got: usize, want: usize) -> Result<()> {
    if got == want {
        return Ok(());
    }
    Err(CoreError::shape(
        field,
        format!("{want} rows (one per term of input '{}')", var.name()),
        format!("{got} rows"),
    ))
}

fn check_cols(field: &str, row: usize, var: &Variable, got: usize, want: usize) -> Result<()> {
    if got == want {
        return Ok(());
    }
    Err(CoreError::shape(
        format!("{field}[{row}]"),
        format!("{want} columns (one per term of input '{}')", var.name()),
        format!("{got} columns"),
    ))
}

fn resolve_labels<S: AsRef<str>>(field: &str, var: &Variable, labels: &[S]) -> Result<Vec<usize>> {
    let mut out = Vec::with_capacity(labels.len());
    for (i, label) in labels.iter().enumerate() {
        let label = label.as_ref();
        let t = var.term_index(label).ok_or_else(|| {
            CoreError::invalid(
                format!("{field}[{i}]"),
                format!(
                    "unknown term '{label}' of input '{}' (known: {})",
                    var.name(),
                    var.labels_list()
                ),
            )
        })?;
        if out.contains(&t) {
            return Err(CoreError::invalid(
                format!("{field}[{i}]"),
                format!("term '{label}' listed twice"),
            ));
        }
        out.push(t);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::mf::MembershipFn;
    use super::*;

    fn var(name: &str, labels: &[&str]) -> Variable {
        let n = labels.len() as f64;
        let terms = labels
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let c = i as f64 / (n - 1.0);
                let w = 1.0 / (n - 1.0);
                let mf = MembershipFn::Triangle {
                    l: (c - w).max(0.0),
                    c,
                    h: (c + w).min(1.0),
                };
                (l.to_string(), mf)
            })
            .collect();
        Variable::new(name, [0.0, 1.0], terms).unwrap()
    }

    #[test]
    fn index_table() {
        let a = var("a", &["N", "P"]);
        let b = var("b", &["N", "Z", "P"]);
        let out = var("u", &["L", "M", "H"]);
        let inputs = vec![a, b];
        let rules = rules_from_table("t", &inputs, &out, &[[0, 1, 2], [1, 2, 2]]).unwrap();
        assert_eq!(rules.len(), 6);
        assert_eq!(rules[4], Rule::new(&[1, 1], 2));
        assert_eq!(rules[2].antecedents, vec![Some(0), Some(2)]);

        let e = rules_from_table("t", &inputs, &out, &[[0, 1, 2]]).unwrap_err();
        assert_eq!(e.field(), Some("t"));
        assert!(matches!(e, CoreError::Shape { .. }));
        let e = rules_from_table("t", &inputs, &out, &[vec![0, 1, 2], vec![1, 2]]).unwrap_err();
        assert_eq!(e.field(), Some("t[1]"));
        let e = rules_from_table("t", &inputs, &out, &[[0, 1, 2], [1, 3, 2]]).unwrap_err();
        assert_eq!(e.field(), Some("t[1][1]"));
        let e = rules_from_table("t", &inputs[..1], &out, &[[0, 1, 2]]).unwrap_err();
        assert_eq!(e.field(), Some("t"));
    }

    #[test]
    fn labelled_table_with_rows_on_input_1() {
        let a = var("a", &["N", "P"]);
        let b = var("b", &["N", "Z", "P"]);
        let out = var("u", &["L", "M", "H"]);
        let inputs = vec![a, b];
        // Rows range over b (input 1), listed in reverse order; columns over a.
        let cells = [["H", "M"], ["M", "L"], ["L", "L"]];
        let rules =
            rules_from_labelled_table("t", &inputs, &out, 1, &["P", "Z", "N"], &["P", "N"], &cells)
                .unwrap();
        assert_eq!(rules.len(), 6);
        // Row "P" of b, column "N" of a -> M: antecedents are (a = N, b = P).
        assert_eq!(rules[1], Rule::new(&[0, 2], 1));
        assert_eq!(rules[4], Rule::new(&[1, 0], 0));

        let rl = ["P", "Z", "N"];
        let cl = ["P", "N"];
        let e = rules_from_labelled_table("t", &inputs, &out, 1, &rl, &cl, &cells[..2]);
        assert_eq!(e.unwrap_err().field(), Some("t"));
        let short = [vec!["H", "M"], vec!["M"], vec!["L", "L"]];
        let e = rules_from_labelled_table("t", &inputs, &out, 1, &rl, &cl, &short);
        assert_eq!(e.unwrap_err().field(), Some("t[1]"));
        let unknown = [["H", "M"], ["M", "XL"], ["L", "L"]];
        let e = rules_from_labelled_table("t", &inputs, &out, 1, &rl, &cl, &unknown).unwrap_err();
        assert_eq!(e.field(), Some("t[1][1]"));
        assert!(e.to_string().contains("XL"));
        let e = rules_from_labelled_table("t", &inputs, &out, 1, &["P", "Q", "N"], &cl, &cells);
        assert_eq!(e.unwrap_err().field(), Some("t.row_labels[1]"));
        let e = rules_from_labelled_table("t", &inputs, &out, 1, &rl, &["P", "P"], &cells);
        assert_eq!(e.unwrap_err().field(), Some("t.col_labels[1]"));
        let e = rules_from_labelled_table("t", &inputs, &out, 2, &rl, &cl, &cells);
        assert_eq!(e.unwrap_err().field(), Some("t.row_input"));
    }

    #[test]
    fn rule_validation() {
        let a = var("a", &["N", "P"]);
        let out = var("u", &["L", "H"]);
        let inputs = vec![a];
        assert!(validate_rules(&[Rule::new(&[1], 1)], &inputs, &out).is_ok());
        let dc = Rule {
            antecedents: vec![None],
            consequent: 0,
            weight: 0.0,
        };
        assert!(validate_rules(&[dc], &inputs, &out).is_ok());
        let e = validate_rules(&[], &inputs, &out).unwrap_err();
        assert_eq!(e.field(), Some("fuzzy.rules"));
        let e = validate_rules(&[Rule::new(&[0], 0), Rule::new(&[0, 1], 0)], &inputs, &out);
        assert_eq!(e.unwrap_err().field(), Some("fuzzy.rules[1]"));
        let e = validate_rules(&[Rule::new(&[2], 0)], &inputs, &out);
        assert_eq!(
            e.unwrap_err().field(),
            Some("fuzzy.rules[0].antecedents[0]")
        );
        let e = validate_rules(&[Rule::new(&[0], 2)], &inputs, &out);
        assert_eq!(e.unwrap_err().field(), Some("fuzzy.rules[0].consequent"));
        let e = validate_rules(&[Rule::new(&[0], 0).with_weight(1.5)], &inputs, &out);
        assert!(matches!(e, Err(CoreError::OutOfRange { .. })));
        let e = validate_rules(&[Rule::new(&[0], 0).with_weight(f64::NAN)], &inputs, &out);
        assert_eq!(
            e.unwrap_err(),
            CoreError::NonFinite {
                field: "fuzzy.rules[0].weight".into()
            }
        );
    }
}
