//! The operator choices of a Mamdani system: fuzzy AND, implication, aggregation and
//! defuzzification, each a plain `Copy` enum whose `Default` is classic Mamdani.

use crate::error::{CoreError, Result};

/// How the memberships of a rule's antecedents combine into one degree (fuzzy AND).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AndOp {
    /// `min(a, b)` (Mamdani).
    #[default]
    Min,
    /// `a * b`.
    Product,
}

impl AndOp {
    /// Combines two degrees in `[0, 1]`.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            AndOp::Min => a.min(b),
            AndOp::Product => a * b,
        }
    }

    /// Parses `"min"` or `"product"` (also `"prod"`); errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "min" => Ok(AndOp::Min),
            "product" | "prod" => Ok(AndOp::Product),
            _ => Err(CoreError::invalid(
                field,
                format!("unknown AND operator '{name}', expected 'min' or 'product'"),
            )),
        }
    }
}

/// How a rule's firing strength shapes its output term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Implication {
    /// Clip the term at the firing strength: `min(w, mu(y))` (Mamdani).
    #[default]
    Min,
    /// Scale the term: `w * mu(y)` (Larsen).
    Product,
}

impl Implication {
    /// The implied membership at one point, for firing strength `level` and term
    /// membership `mu`.
    #[inline]
    pub fn apply(self, level: f64, mu: f64) -> f64 {
        match self {
            Implication::Min => level.min(mu),
            Implication::Product => level * mu,
        }
    }

    /// Parses `"min"` or `"product"` (also `"prod"`); errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "min" => Ok(Implication::Min),
            "product" | "prod" => Ok(Implication::Product),
            _ => Err(CoreError::invalid(
                field,
                format!("unknown implication '{name}', expected 'min' or 'product'"),
            )),
        }
    }
}

/// How implied sets combine, both across rules sharing a consequent (applied to the
/// firing strengths) and across output terms (applied pointwise to the implied sets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Aggregation {
    /// `max` (Mamdani).
    #[default]
    Max,
    /// `min(1, sum)`.
    BoundedSum,
    /// The plain sum of the implied sets of every rule (MATLAB's and Octave's `sum`,
    /// fuzzylite's `UnboundedSum`); may exceed 1.
    Sum,
    /// Probabilistic OR `a + b - a b` of the implied sets of every rule (MATLAB's
    /// `probor`, fuzzylite's `AlgebraicSum`).
    ProbOr,
}

impl Aggregation {
    /// Parses `"max"`, `"bounded_sum"` (also `"sum"`, `"bsum"`, kept for existing
    /// configurations), `"unbounded_sum"` or `"probor"`; errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "max" => Ok(Aggregation::Max),
            "bounded_sum" | "boundedsum" | "bsum" | "sum" => Ok(Aggregation::BoundedSum),
            "unbounded_sum" | "unboundedsum" => Ok(Aggregation::Sum),
            "probor" | "algebraic_sum" | "algebraicsum" => Ok(Aggregation::ProbOr),
            _ => Err(CoreError::invalid(
                field,
                format!(
                    "unknown aggregation '{name}', expected 'max', 'bounded_sum', \
                     'unbounded_sum' or 'probor'"
                ),
            )),
        }
    }

    /// Whether the implied set of every rule is kept apart (needed when the operator
    /// is not idempotent, so rules sharing a consequent must not be merged first).
    pub(crate) fn per_rule(self) -> bool {
        matches!(self, Aggregation::Sum | Aggregation::ProbOr)
    }
}

/// How the aggregated output set becomes one number.
///
/// For piecewise-linear output sets (under max, sum or bounded-sum aggregation) every
/// method is exact. Otherwise (smooth shapes, probor aggregation) `Centroid` integrates
/// by adaptive Simpson quadrature started on the `resolution`-point grid (`n`, bumped to
/// the next odd number), to an absolute error of about `1e-12 (hi - lo)` in the area
/// (see `quadrature.rs` for the bound and its conditions); `Bisector` and the maximum
/// methods use the piecewise-linear interpolant of the samples on that grid (error up to
/// `h = (hi - lo) / (n - 1)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Defuzzifier {
    /// `∫ y mu(y) dy / ∫ mu(y) dy` over the output universe.
    #[default]
    Centroid,
    /// The smallest `y` splitting the area under `mu` into two equal halves.
    Bisector,
    /// The mean of the set where `mu` attains its maximum: the centroid of its flat top
    /// when that has positive length, else the mean of the isolated points of maximum.
    MeanOfMaximum,
    /// `Σ w_r peak_r / Σ w_r` over rules, `w_r` the firing strength and `peak_r` the
    /// centre of the consequent's maximum (clamped to the universe). Ignores the
    /// implication and aggregation operators.
    WeightedAverage,
    /// The smallest `y` where `mu` attains its maximum.
    SmallestOfMaximum,
    /// The largest `y` where `mu` attains its maximum.
    LargestOfMaximum,
}

impl Defuzzifier {
    /// Parses `"centroid"`, `"bisector"`, `"mom"` (`"mean_of_maximum"`) or
    /// `"weighted_average"` (`"wtaver"`); errors name `field`.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "centroid" => Ok(Defuzzifier::Centroid),
            "bisector" => Ok(Defuzzifier::Bisector),
            "mom" | "mean_of_maximum" | "meanofmaximum" => Ok(Defuzzifier::MeanOfMaximum),
            "weighted_average" | "weightedaverage" | "wtaver" => Ok(Defuzzifier::WeightedAverage),
            "som" | "smallest_of_maximum" => Ok(Defuzzifier::SmallestOfMaximum),
            "lom" | "largest_of_maximum" => Ok(Defuzzifier::LargestOfMaximum),
            _ => Err(CoreError::invalid(
                field,
                format!(
                    "unknown defuzzifier '{name}', expected 'centroid', 'bisector', 'mom', \
                     'som', 'lom' or 'weighted_average'"
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operators_apply() {
        assert_eq!(AndOp::Min.apply(0.3, 0.7), 0.3);
        assert!((AndOp::Product.apply(0.5, 0.4) - 0.2).abs() < 1e-15);
        assert_eq!(Implication::Min.apply(0.3, 0.7), 0.3);
        assert!((Implication::Product.apply(0.5, 0.4) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn operators_parse() {
        assert_eq!(AndOp::from_name("f", "MIN").unwrap(), AndOp::Min);
        assert_eq!(AndOp::from_name("f", "prod").unwrap(), AndOp::Product);
        assert_eq!(AndOp::from_name("f", "max").unwrap_err().field(), Some("f"));
        assert_eq!(
            Implication::from_name("f", "product").unwrap(),
            Implication::Product
        );
        assert!(Implication::from_name("f", "max").is_err());
        assert_eq!(
            Aggregation::from_name("f", "bounded_sum").unwrap(),
            Aggregation::BoundedSum
        );
        assert_eq!(
            Aggregation::from_name("f", "Max").unwrap(),
            Aggregation::Max
        );
        assert!(Aggregation::from_name("f", "min").is_err());
        assert_eq!(
            Defuzzifier::from_name("f", "mom").unwrap(),
            Defuzzifier::MeanOfMaximum
        );
        assert_eq!(
            Defuzzifier::from_name("f", "wtaver").unwrap(),
            Defuzzifier::WeightedAverage
        );
        assert_eq!(
            Defuzzifier::from_name("f", "median").unwrap_err().field(),
            Some("f")
        );
        assert_eq!(Defuzzifier::default(), Defuzzifier::Centroid);
        assert_eq!(AndOp::default(), AndOp::Min);
    }
}
