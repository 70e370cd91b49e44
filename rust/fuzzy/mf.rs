//! Membership functions and the linguistic variables built from them.

use fuzzy_l1_deploy::pwl::{Pwl, PwlTerm};

use super::shapes::Shape;
use crate::error::{check_all_finite, CoreError, Result};

/// The membership function of one fuzzy term, over a real universe.
///
/// Piecewise-linear shapes follow MATLAB's `trimf` / `trapmf`: zero outside the support,
/// one on the peak (plateau), linear in between. A side of zero width is vertical, so a
/// *shoulder* such as `Triangle { l: 0, c: 0, h: 0.08 }` is 1 at `x = 0`, and
/// `Triangle { l: 0.5, c: 1, h: 1 }` is 1 at `x = 1`.
///
/// Build one with [`MembershipFn::triangle`], [`MembershipFn::trapezoid`] or
/// [`MembershipFn::gaussian`] to have it validated; a value built directly from the
/// variants is validated when it is put into a [`Variable`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MembershipFn {
    /// Triangle with feet `l`, `h` and peak `c`; needs `l <= c <= h`, `l < h`.
    Triangle { l: f64, c: f64, h: f64 },
    /// Trapezoid with feet `a`, `d` and plateau `[b, c]`; needs `a <= b <= c <= d`, `a < d`.
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    /// `exp(-(x - mean)^2 / (2 sigma^2))`; needs `sigma > 0`.
    Gaussian { mean: f64, sigma: f64 },
    /// One of the other MATLAB / fuzzylite shapes ([`Shape`]).
    Other(Shape),
}

impl MembershipFn {
    /// A validated triangle `[l, c, h]`; errors name `field`.
    pub fn triangle(field: &str, l: f64, c: f64, h: f64) -> Result<Self> {
        let mf = MembershipFn::Triangle { l, c, h };
        mf.validate(field)?;
        Ok(mf)
    }

    /// A validated trapezoid `[a, b, c, d]`; errors name `field`.
    pub fn trapezoid(field: &str, a: f64, b: f64, c: f64, d: f64) -> Result<Self> {
        let mf = MembershipFn::Trapezoid { a, b, c, d };
        mf.validate(field)?;
        Ok(mf)
    }

    /// A validated Gaussian; errors name `field`.
    pub fn gaussian(field: &str, mean: f64, sigma: f64) -> Result<Self> {
        let mf = MembershipFn::Gaussian { mean, sigma };
        mf.validate(field)?;
        Ok(mf)
    }

    /// Checks the parameters: finite (a bad one is reported as `field[i]`, `i` its
    /// position in the parameter list), ordered, `sigma > 0`.
    pub fn validate(&self, field: &str) -> Result<()> {
        self.validate_with(field, false)
    }

    /// Like [`MembershipFn::validate`]; with `allow_singleton` a triangle `l = c = h`
    /// (a zero-width set, which adds no area to an aggregate) is accepted too.
    pub(crate) fn validate_with(&self, field: &str, allow_singleton: bool) -> Result<()> {
        match *self {
            MembershipFn::Triangle { l, c, h } => {
                check_all_finite(field, &[l, c, h])?;
                if !(l <= c && c <= h && (l < h || allow_singleton)) {
                    return Err(CoreError::invalid(
                        field,
                        format!("triangle [{l}, {c}, {h}] must satisfy l <= c <= h and l < h"),
                    ));
                }
            }
            MembershipFn::Trapezoid { a, b, c, d } => {
                check_all_finite(field, &[a, b, c, d])?;
                if !(a <= b && b <= c && c <= d && a < d) {
                    return Err(CoreError::invalid(
                        field,
                        format!(
                            "trapezoid [{a}, {b}, {c}, {d}] must satisfy a <= b <= c <= d and a < d"
                        ),
                    ));
                }
            }
            MembershipFn::Gaussian { mean, sigma } => {
                check_all_finite(field, &[mean, sigma])?;
                if sigma <= 0.0 {
                    return Err(CoreError::OutOfRange {
                        field: field.to_string(),
                        value: sigma,
                        allowed: "sigma > 0".to_string(),
                    });
                }
            }
            MembershipFn::Other(shape) => shape.validate(field)?,
        }
        Ok(())
    }

    /// Membership degree of `x`, in `[0, 1]`; 0 for NaN.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            // The piecewise-linear shapes are the deployed controller's own code
            // (`fuzzy_l1_deploy::pwl`), so simulation and deployment agree bit for bit.
            MembershipFn::Triangle { l, c, h } => Pwl::Triangle { l, c, h }.eval(x),
            MembershipFn::Trapezoid { a, b, c, d } => Pwl::Trapezoid { a, b, c, d }.eval(x),
            MembershipFn::Gaussian { mean, sigma } => {
                if x.is_nan() {
                    0.0
                } else {
                    let z = (x - mean) / sigma;
                    (-0.5 * z * z).exp()
                }
            }
            MembershipFn::Other(shape) => {
                if x.is_nan() {
                    0.0
                } else {
                    shape.eval(x)
                }
            }
        }
    }

    /// Whether the function is piecewise linear (triangle or trapezoid), which is what
    /// makes exact defuzzification possible.
    pub fn is_piecewise_linear(&self) -> bool {
        match self {
            MembershipFn::Gaussian { .. } => false,
            MembershipFn::Other(shape) => matches!(shape, Shape::Constant { .. }),
            _ => true,
        }
    }

    /// The breakpoints of a piecewise-linear function in ascending order, as
    /// `(points, count)` with the first `count` entries used (3 for a triangle, 4 for a
    /// trapezoid); `None` for a Gaussian. Between consecutive breakpoints the function is
    /// linear; at a breakpoint it may jump (vertical side).
    pub fn breakpoints(&self) -> Option<([f64; 4], usize)> {
        match *self {
            MembershipFn::Triangle { l, c, h } => Some(([l, c, h, h], 3)),
            MembershipFn::Trapezoid { a, b, c, d } => Some(([a, b, c, d], 4)),
            MembershipFn::Other(Shape::Constant { .. }) => Some(([0.0; 4], 0)),
            MembershipFn::Gaussian { .. } | MembershipFn::Other(_) => None,
        }
    }

    /// Centre of the maximum: `c` for a triangle, `(b + c) / 2` for a trapezoid, `mean`
    /// for a Gaussian. Used by the weighted-average defuzzifier.
    pub fn peak(&self) -> f64 {
        match *self {
            MembershipFn::Triangle { c, .. } => c,
            MembershipFn::Trapezoid { b, c, .. } => 0.5 * (b + c),
            MembershipFn::Gaussian { mean, .. } => mean,
            MembershipFn::Other(shape) => shape.peak(),
        }
    }

    /// The closed support `[lo, hi]` outside which the function is zero; infinite for a
    /// Gaussian.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            MembershipFn::Triangle { l, h, .. } => (l, h),
            MembershipFn::Trapezoid { a, d, .. } => (a, d),
            MembershipFn::Gaussian { .. } | MembershipFn::Other(_) => {
                (f64::NEG_INFINITY, f64::INFINITY)
            }
        }
    }

    /// `(value, slope)` of the linear piece containing `x`, for an `x` strictly between
    /// two breakpoints. Evaluating at an interior point picks the right piece even next
    /// to a vertical side, where the value *at* the breakpoint belongs to one side only.
    /// Meaningless (value, zero slope) for a Gaussian.
    #[inline]
    pub(crate) fn linear_piece(&self, x: f64) -> (f64, f64) {
        match self.pwl() {
            Some(p) => p.linear_piece(x),
            None => (self.eval(x), 0.0),
        }
    }

    /// Points on the sloped sides where the function equals `level` (`0 < level < 1`),
    /// as `(points, count)`. These are where a min-clipped copy has a kink.
    #[inline]
    pub(crate) fn level_crossings(&self, level: f64) -> ([f64; 2], usize) {
        match self.pwl() {
            Some(p) => p.level_crossings(level),
            None => ([0.0; 2], 0),
        }
    }

    /// The triangle or trapezoid as the deployed controller's type; `None` for the other
    /// shapes.
    #[inline(always)]
    pub fn pwl(&self) -> Option<Pwl<f64>> {
        match *self {
            MembershipFn::Triangle { l, c, h } => Some(Pwl::Triangle { l, c, h }),
            MembershipFn::Trapezoid { a, b, c, d } => Some(Pwl::Trapezoid { a, b, c, d }),
            _ => None,
        }
    }
}

/// The exact piece walk of `fuzzy_l1_deploy::pwl` over this crate's terms: triangles and
/// trapezoids through [`Pwl`], a constant as a flat line without breakpoints.
impl PwlTerm<f64> for MembershipFn {
    #[inline]
    fn breakpoints(&self) -> ([f64; 4], usize) {
        MembershipFn::breakpoints(self).unwrap_or(([0.0; 4], 0))
    }

    #[inline]
    fn level_crossings(&self, level: f64) -> ([f64; 2], usize) {
        MembershipFn::level_crossings(self, level)
    }

    #[inline]
    fn linear_piece(&self, x: f64) -> (f64, f64) {
        MembershipFn::linear_piece(self, x)
    }
}

/// A linguistic variable: a name, a universe `[lo, hi]` and named terms.
///
/// Inputs are clamped to the universe before fuzzification; an output's aggregated set is
/// restricted to it before defuzzification.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    name: String,
    universe: [f64; 2],
    terms: Vec<(String, MembershipFn)>,
}

impl Variable {
    /// Builds and validates a variable; errors are reported against `name` used as a
    /// field prefix (`"{name}.universe"`, `"{name}.{label}"`).
    pub fn new(
        name: impl Into<String>,
        universe: [f64; 2],
        terms: Vec<(String, MembershipFn)>,
    ) -> Result<Self> {
        let name = name.into();
        let field = name.clone();
        Self::new_in(&field, name, universe, terms)
    }

    /// Like [`Variable::new`], but errors name `field` (a dotted path into the caller's
    /// configuration such as `"fuzzy.output"`, giving `"fuzzy.output.VL"`) instead of the
    /// variable's display name.
    pub fn new_in(
        field: &str,
        name: impl Into<String>,
        universe: [f64; 2],
        terms: Vec<(String, MembershipFn)>,
    ) -> Result<Self> {
        Self::build(field, name, universe, terms, false)
    }

    /// Like [`Variable::new_in`], also accepting zero-width triangles `l = c = h`: the
    /// paper's box of output parameters contains the corner `VL_l = VL_c = 8`.
    pub(crate) fn new_in_allowing_singletons(
        field: &str,
        name: impl Into<String>,
        universe: [f64; 2],
        terms: Vec<(String, MembershipFn)>,
    ) -> Result<Self> {
        Self::build(field, name, universe, terms, true)
    }

    fn build(
        field: &str,
        name: impl Into<String>,
        universe: [f64; 2],
        terms: Vec<(String, MembershipFn)>,
        allow_singletons: bool,
    ) -> Result<Self> {
        let ufield = format!("{field}.universe");
        check_all_finite(&ufield, &universe)?;
        if universe[0] >= universe[1] {
            return Err(CoreError::invalid(
                ufield,
                format!("[{}, {}] must have lo < hi", universe[0], universe[1]),
            ));
        }
        if terms.is_empty() {
            return Err(CoreError::shape(
                format!("{field}.terms"),
                "at least one term",
                "0",
            ));
        }
        for (i, (label, mf)) in terms.iter().enumerate() {
            if label.is_empty() {
                return Err(CoreError::invalid(
                    format!("{field}.terms[{i}]"),
                    "term label must not be empty",
                ));
            }
            if terms[..i].iter().any(|(other, _)| other == label) {
                return Err(CoreError::invalid(
                    format!("{field}.{label}"),
                    format!("duplicate term label '{label}'"),
                ));
            }
            mf.validate_with(&format!("{field}.{label}"), allow_singletons)?;
        }
        Ok(Variable {
            name: name.into(),
            universe,
            terms,
        })
    }

    /// Display name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `[lo, hi]`, with `lo < hi`.
    pub fn universe(&self) -> [f64; 2] {
        self.universe
    }

    /// `(label, membership function)` pairs in declaration order; rules refer to terms
    /// by their position here.
    pub fn terms(&self) -> &[(String, MembershipFn)] {
        &self.terms
    }

    /// Number of terms.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// Position of the term labelled `label`.
    pub fn term_index(&self, label: &str) -> Option<usize> {
        self.terms.iter().position(|(l, _)| l == label)
    }

    /// Labels joined with `", "`, for error messages.
    pub(crate) fn labels_list(&self) -> String {
        let labels: Vec<&str> = self.terms.iter().map(|(l, _)| l.as_str()).collect();
        labels.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(l: f64, c: f64, h: f64) -> MembershipFn {
        MembershipFn::triangle("t", l, c, h).unwrap()
    }

    #[test]
    fn triangle_values() {
        let t = tri(0.0, 1.0, 3.0);
        assert_eq!(t.eval(-0.1), 0.0);
        assert_eq!(t.eval(0.0), 0.0);
        assert_eq!(t.eval(0.5), 0.5);
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(2.0), 0.5);
        assert_eq!(t.eval(3.0), 0.0);
        assert_eq!(t.eval(3.1), 0.0);
        assert_eq!(t.eval(f64::NAN), 0.0);
        assert_eq!(t.peak(), 1.0);
        assert_eq!(t.support(), (0.0, 3.0));
    }

    #[test]
    fn shoulders_are_one_at_their_edge() {
        let left = tri(0.0, 0.0, 0.08);
        assert_eq!(left.eval(0.0), 1.0);
        assert!((left.eval(0.04) - 0.5).abs() < 1e-15);
        assert_eq!(left.eval(0.08), 0.0);
        assert_eq!(left.eval(-1e-12), 0.0);
        let right = tri(0.5, 1.0, 1.0);
        assert_eq!(right.eval(1.0), 1.0);
        assert_eq!(right.eval(0.75), 0.5);
        assert_eq!(right.eval(0.5), 0.0);
        assert_eq!(right.eval(1.0 + 1e-12), 0.0);
        // The pieces either side of the vertical edge are told apart by interior points.
        assert_eq!(left.linear_piece(0.04), (0.5, -12.5));
        assert_eq!(right.linear_piece(0.75), (0.5, 2.0));
        assert_eq!(right.linear_piece(1.5), (0.0, 0.0));
    }

    #[test]
    fn trapezoid_values() {
        let t = MembershipFn::trapezoid("t", 0.0, 1.0, 2.0, 4.0).unwrap();
        assert_eq!(t.eval(0.0), 0.0);
        assert_eq!(t.eval(0.25), 0.25);
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(1.5), 1.0);
        assert_eq!(t.eval(2.0), 1.0);
        assert_eq!(t.eval(3.0), 0.5);
        assert_eq!(t.eval(4.0), 0.0);
        assert_eq!(t.peak(), 1.5);
        assert_eq!(t.breakpoints(), Some(([0.0, 1.0, 2.0, 4.0], 4)));
        let sh = MembershipFn::trapezoid("t", 0.0, 0.0, 1.0, 2.0).unwrap();
        assert_eq!(sh.eval(0.0), 1.0);
        assert_eq!(sh.eval(1.5), 0.5);
        let rect = MembershipFn::trapezoid("t", 1.0, 1.0, 2.0, 2.0).unwrap();
        assert_eq!(rect.eval(1.0), 1.0);
        assert_eq!(rect.eval(2.0), 1.0);
        assert_eq!(rect.eval(2.0001), 0.0);
        assert_eq!(rect.level_crossings(0.5).1, 0);
        assert_eq!(t.level_crossings(0.5), ([0.5, 3.0], 2));
    }

    #[test]
    fn gaussian_values() {
        let g = MembershipFn::gaussian("g", 2.0, 0.5).unwrap();
        assert_eq!(g.eval(2.0), 1.0);
        assert!((g.eval(2.5) - (-0.5f64).exp()).abs() < 1e-15);
        assert!((g.eval(1.0) - (-2.0f64).exp()).abs() < 1e-15);
        assert_eq!(g.eval(f64::NAN), 0.0);
        assert!(!g.is_piecewise_linear());
        assert_eq!(g.breakpoints(), None);
        assert_eq!(g.peak(), 2.0);
    }

    #[test]
    fn validation_names_the_field() {
        let e = MembershipFn::triangle("fuzzy.output.VL", 1.0, 0.5, 2.0).unwrap_err();
        assert_eq!(e.field(), Some("fuzzy.output.VL"));
        assert!(matches!(e, CoreError::Invalid { .. }));
        let e = MembershipFn::triangle("fuzzy.output.VL", 1.0, 1.0, 1.0).unwrap_err();
        assert_eq!(e.field(), Some("fuzzy.output.VL"));
        let e = MembershipFn::triangle("x", 0.0, f64::NAN, 1.0).unwrap_err();
        assert_eq!(
            e,
            CoreError::NonFinite {
                field: "x[1]".into()
            }
        );
        let e = MembershipFn::trapezoid("x", 0.0, 2.0, 1.0, 3.0).unwrap_err();
        assert_eq!(e.field(), Some("x"));
        let e = MembershipFn::trapezoid("x", 0.0, 0.0, f64::INFINITY, 3.0).unwrap_err();
        assert_eq!(e.field(), Some("x[2]"));
        let e = MembershipFn::gaussian("g", 0.0, 0.0).unwrap_err();
        assert!(matches!(e, CoreError::OutOfRange { .. }));
        assert_eq!(e.field(), Some("g"));
        assert!(MembershipFn::gaussian("g", 0.0, -1.0).is_err());
        assert!(MembershipFn::triangle("t", 0.0, 0.0, 1.0).is_ok());
    }

    #[test]
    fn variable_validation() {
        let ok = Variable::new(
            "e",
            [0.0, 1.0],
            vec![
                ("A".into(), tri(0.0, 0.0, 1.0)),
                ("B".into(), tri(0.0, 1.0, 1.0)),
            ],
        )
        .unwrap();
        assert_eq!(ok.term_index("B"), Some(1));
        assert_eq!(ok.term_index("C"), None);
        assert_eq!(ok.labels_list(), "A, B");

        let e = Variable::new("e", [1.0, 1.0], vec![("A".into(), tri(0.0, 0.0, 1.0))]);
        assert_eq!(e.unwrap_err().field(), Some("e.universe"));
        let e = Variable::new("e", [0.0, f64::NAN], vec![("A".into(), tri(0.0, 0.0, 1.0))]);
        assert_eq!(e.unwrap_err().field(), Some("e.universe[1]"));
        let e = Variable::new("e", [0.0, 1.0], vec![]);
        assert_eq!(e.unwrap_err().field(), Some("e.terms"));
        let e = Variable::new(
            "e",
            [0.0, 1.0],
            vec![
                ("A".into(), tri(0.0, 0.0, 1.0)),
                ("A".into(), tri(0.0, 1.0, 1.0)),
            ],
        );
        assert_eq!(e.unwrap_err().field(), Some("e.A"));
        let bad = MembershipFn::Triangle {
            l: 0.0,
            c: 2.0,
            h: 1.0,
        };
        let e = Variable::new_in("fuzzy.output", "u", [0.0, 1.0], vec![("VL".into(), bad)]);
        assert_eq!(e.unwrap_err().field(), Some("fuzzy.output.VL"));
    }
}
