//! Expression-defined signals: `f(x, z, t, u)`, the unmodeled drive `v(x, t)` and the
//! reference `r(t)`, written in ordinary math syntax and compiled once to a flat tape.
//!
//! ```
//! use fuzzy_l1::expr::{Context, Expr};
//! let f = Expr::parse("2*x1^2 + 2*x2^2 + x1*sin(x1^2) + x2*cos(x2^2)", Context::Plant).unwrap();
//! f.check_order(2, "plant.nonlinearity").unwrap();
//! let v = f.eval(&[0.5, -1.0], 0.0, 0.0, 0.0);
//! assert!((v - (0.5 + 2.0 + 0.5 * 0.25f64.sin() - 1f64.cos())).abs() < 1e-15);
//! let r = Expr::parse("cos(0.5*t)", Context::Reference).unwrap();
//! assert_eq!(r.derivative_t().unwrap().source(), "-(sin(0.5*t)*0.5)");
//! ```
//!
//! Language: `+ - * / ^` (also `**`), unary minus, parentheses, numbers (`2`, `.5`,
//! `1e-3`), the constant `pi`, the variables `x1 … xn`, `z` (alias `z1`), `t`, `u` as the
//! [`Context`] allows, and `sin cos tan exp log sqrt abs tanh sign` (one argument),
//! `min max` (two or more). See docs/EXPRESSIONS.md for semantics and the design choice.

mod diff;
mod error;
mod lexer;
mod limits;
mod parser;
mod tape;
mod vars;

pub use error::ExprError;
pub use limits::{MAX_DEPTH, MAX_NESTING, MAX_NODES, MAX_SOURCE_BYTES};
pub use parser::{BinOp, Func, Node};
pub use tape::{Ins, Op, Tape};
pub use vars::{Context, Var};

/// A compiled expression. Cheap to evaluate, immutable, `Send + Sync`.
#[derive(Debug, Clone)]
pub struct Expr {
    source: String,
    context: Context,
    tree: Node,
    tape: Tape,
    /// Each `xi` read, as (0-based index, byte offset), for [`Expr::check_order`].
    x_uses: Vec<(usize, usize)>,
}

/// Two expressions are equal when they were compiled from the same text in the same
/// context (the tape is a function of both).
impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        self.source == other.source && self.context == other.context
    }
}

fn reads(node: &Node, want: Var) -> bool {
    match node {
        Node::Var(v) => *v == want,
        Node::Num(_) => false,
        Node::Neg(a) | Node::Call(_, a) => reads(a, want),
        Node::Bin(_, a, b) => reads(a, want) || reads(b, want),
    }
}

impl Expr {
    /// Parses and compiles `source` for `context`. Errors carry the position.
    pub fn parse(source: &str, context: Context) -> Result<Expr, ExprError> {
        if source.len() > MAX_SOURCE_BYTES {
            // Refused before tokenising: the token list alone would be several times
            // the text's size.
            return Err(ExprError::new(
                "",
                0,
                format!(
                    "the expression is {} bytes long (at most {MAX_SOURCE_BYTES})",
                    source.len()
                ),
            ));
        }
        let toks = lexer::tokenize(source)?;
        let (tree, x_uses) = parser::parse(source, &toks, context)?;
        Self::from_tree(source.to_string(), context, tree, x_uses)
    }

    fn from_tree(
        source: String,
        context: Context,
        tree: Node,
        x_uses: Vec<(usize, usize)>,
    ) -> Result<Expr, ExprError> {
        let tape = tape::compile(&tree).map_err(|temps| {
            ExprError::new(
                &source,
                0,
                format!(
                    "needs {temps} intermediate values at once (at most {}): split it into \
                     simpler terms",
                    tape::REGS - crate::num::MAX_N - 3
                ),
            )
        })?;
        Ok(Expr {
            source,
            context,
            tree,
            tape,
            x_uses,
        })
    }

    /// The text it was compiled from.
    pub fn source(&self) -> &str {
        &self.source
    }

    pub fn context(&self) -> Context {
        self.context
    }

    /// The syntax tree.
    pub fn tree(&self) -> &Node {
        &self.tree
    }

    /// The compiled tape (for inspection and benchmarks).
    pub fn tape(&self) -> &Tape {
        &self.tape
    }

    /// Whether the expression reads `z`.
    pub fn uses_z(&self) -> bool {
        reads(&self.tree, Var::Z)
    }

    /// Whether the expression reads `u`.
    pub fn uses_u(&self) -> bool {
        reads(&self.tree, Var::U)
    }

    /// Highest state index read, 1-based (0 if none).
    pub fn max_state(&self) -> usize {
        self.x_uses.iter().map(|&(i, _)| i + 1).max().unwrap_or(0)
    }

    /// Checks every `xi` is within the plant order `n`; the error points at the first
    /// offending occurrence.
    pub fn check_order(&self, n: usize, field: &str) -> crate::error::Result<()> {
        match self.x_uses.iter().find(|&&(i, _)| i >= n) {
            None => Ok(()),
            Some(&(i, pos)) => Err(ExprError::new(
                &self.source,
                pos,
                format!(
                    "x{} is beyond the plant order n = {n} (allowed: x1..x{n})",
                    i + 1
                ),
            )
            .into_core(field)),
        }
    }

    /// The exact derivative with respect to `t`, compiled (its source is the simplified
    /// derivative printed in the same syntax).
    ///
    /// The derivative must fit the same limits as a written expression ([`MAX_NODES`],
    /// [`MAX_DEPTH`]); the product rule can make it quadratically larger (a product of
    /// `k` factors of `t` has `k` terms of `k` factors), and the work stops as soon as
    /// it is known not to fit.
    pub fn derivative_t(&self) -> Result<Expr, ExprError> {
        let too_big = |what: String| {
            ExprError::new(
                &self.source,
                0,
                format!(
                    "its exact rate would have {what}: give the rate as an expression \
                     of its own (rate_expr)"
                ),
            )
        };
        let d = diff::d_dt(&self.tree, &mut diff::Budget::new(4 * MAX_NODES))
            .map_err(|_| too_big(format!("more than {MAX_NODES} nodes")))?;
        let (nodes, depth) = d.size_and_depth();
        if nodes > MAX_NODES {
            return Err(too_big(format!("{nodes} nodes (at most {MAX_NODES})")));
        }
        if depth > MAX_DEPTH {
            return Err(too_big(format!("depth {depth} (at most {MAX_DEPTH})")));
        }
        Self::from_tree(d.to_string(), self.context, d, Vec::new())
    }

    /// Evaluates at `(x, z, t, u)`. `x` must hold at least [`Expr::max_state`] entries.
    #[inline]
    pub fn eval(&self, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
        self.tape.eval(x, z, t, u)
    }

    /// Evaluates an expression of `t` alone.
    #[inline]
    pub fn eval_t(&self, t: f64) -> f64 {
        self.tape.eval(&[], 0.0, t, 0.0)
    }
}

#[cfg(test)]
mod tests;
