//! Exact symbolic differentiation with respect to `t` (for the reference rate `ṙ`).
//!
//! The constructors fold constants and drop the zeros and ones that the chain rule
//! produces, so `d/dt cos(0.5*t)` becomes `-sin(0.5*t)*0.5` rather than a tree full of
//! `0*x` terms. They are used only on derivatives: the user's own expression is compiled
//! as written, so that `0*x` keeps its IEEE meaning there.
//!
//! Non-smooth functions get their a.e. derivative: `abs' = sign`, `sign' = 0`, and
//! `min(a, b)' = (a' + b')/2 − sign(a − b)(a' − b')/2` (the average of both at a tie).

use super::parser::{BinOp, Func, Node};
use super::vars::Var;

fn num(v: f64) -> Node {
    Node::Num(v)
}

fn is(n: &Node, v: f64) -> bool {
    matches!(n, Node::Num(x) if *x == v)
}

fn neg(a: Node) -> Node {
    match a {
        Node::Num(v) => num(-v),
        Node::Neg(inner) => *inner,
        other => Node::Neg(Box::new(other)),
    }
}

fn bin(op: BinOp, a: Node, b: Node) -> Node {
    if let (Node::Num(x), Node::Num(y)) = (&a, &b) {
        let (x, y) = (*x, *y);
        let v = match op {
            BinOp::Add => x + y,
            BinOp::Sub => x - y,
            BinOp::Mul => x * y,
            BinOp::Div => x / y,
            BinOp::Pow => x.powf(y),
            BinOp::Min | BinOp::Max => return Node::Bin(op, Box::new(a), Box::new(b)),
        };
        return num(v);
    }
    Node::Bin(op, Box::new(a), Box::new(b))
}

fn add(a: Node, b: Node) -> Node {
    match (is(&a, 0.0), is(&b, 0.0)) {
        (true, _) => b,
        (_, true) => a,
        _ => match b {
            Node::Neg(inner) => bin(BinOp::Sub, a, *inner),
            b => bin(BinOp::Add, a, b),
        },
    }
}

fn sub(a: Node, b: Node) -> Node {
    if is(&b, 0.0) {
        return a;
    }
    if is(&a, 0.0) {
        return neg(b);
    }
    bin(BinOp::Sub, a, b)
}

fn mul(a: Node, b: Node) -> Node {
    if is(&a, 0.0) || is(&b, 0.0) {
        return num(0.0);
    }
    if is(&a, 1.0) {
        return b;
    }
    if is(&b, 1.0) {
        return a;
    }
    if is(&a, -1.0) {
        return neg(b);
    }
    if is(&b, -1.0) {
        return neg(a);
    }
    match (a, b) {
        (Node::Neg(x), y) => neg(mul(*x, y)),
        (x, Node::Neg(y)) => neg(mul(x, *y)),
        (x, y) => bin(BinOp::Mul, x, y),
    }
}

fn div(a: Node, b: Node) -> Node {
    if is(&a, 0.0) {
        return num(0.0);
    }
    if is(&b, 1.0) {
        return a;
    }
    bin(BinOp::Div, a, b)
}

fn call(f: Func, a: Node) -> Node {
    Node::Call(f, Box::new(a))
}

/// A cap on the nodes the differentiation may create (copies of subtrees included), so
/// that a derivative that cannot fit the limits is abandoned after bounded work.
pub struct Budget {
    left: usize,
}

/// The derivative would exceed its [`Budget`].
#[derive(Debug)]
pub struct OverBudget;

impl Budget {
    pub fn new(nodes: usize) -> Self {
        Budget { left: nodes }
    }

    fn spend(&mut self, n: usize) -> Result<(), OverBudget> {
        self.left = self.left.checked_sub(n).ok_or(OverBudget)?;
        Ok(())
    }

    /// A copy of `n`, paid for before it is made.
    fn copy(&mut self, n: &Node) -> Result<Node, OverBudget> {
        self.spend(n.size_and_depth().0)?;
        Ok(n.clone())
    }
}

/// `d node / dt`, simplified. Derivatives of `x`, `z`, `u` are taken as zero: only a
/// reference (a function of `t` alone) is differentiated.
pub fn d_dt(node: &Node, budget: &mut Budget) -> Result<Node, OverBudget> {
    budget.spend(1)?;
    Ok(match node {
        Node::Num(_) => num(0.0),
        Node::Var(Var::T) => num(1.0),
        Node::Var(_) => num(0.0),
        Node::Neg(a) => neg(d_dt(a, budget)?),
        Node::Bin(op, a, b) => {
            let (da, db) = (d_dt(a, budget)?, d_dt(b, budget)?);
            d_bin(*op, a, b, da, db, budget)?
        }
        Node::Call(f, a) => {
            let da = d_dt(a, budget)?;
            if is(&da, 0.0) {
                return Ok(num(0.0));
            }
            let a = budget.copy(a)?;
            let outer = match f {
                Func::Sin => call(Func::Cos, a),
                Func::Cos => neg(call(Func::Sin, a)),
                // tan' = 1 + tan²
                Func::Tan => {
                    let t = call(Func::Tan, a);
                    add(num(1.0), mul(budget.copy(&t)?, t))
                }
                Func::Exp => call(Func::Exp, a),
                Func::Log => div(num(1.0), a),
                Func::Sqrt => div(num(0.5), call(Func::Sqrt, a)),
                Func::Abs => call(Func::Sign, a),
                Func::Tanh => {
                    let t = call(Func::Tanh, a);
                    sub(num(1.0), mul(budget.copy(&t)?, t))
                }
                Func::Sign => return Ok(num(0.0)),
            };
            mul(outer, da)
        }
    })
}

/// The derivative of `a op b` from those of its operands.
fn d_bin(
    op: BinOp,
    a: &Node,
    b: &Node,
    da: Node,
    db: Node,
    budget: &mut Budget,
) -> Result<Node, OverBudget> {
    Ok(match op {
        BinOp::Add => add(da, db),
        BinOp::Sub => sub(da, db),
        BinOp::Mul => add(mul(da, budget.copy(b)?), mul(budget.copy(a)?, db)),
        BinOp::Div => {
            // (a/b)' = a'/b − a b'/b²
            let first = div(da, budget.copy(b)?);
            let b2 = mul(budget.copy(b)?, budget.copy(b)?);
            let second = div(mul(budget.copy(a)?, db), b2);
            sub(first, second)
        }
        BinOp::Pow => match (b, is(&db, 0.0)) {
            (Node::Num(c), true) => {
                // (a^c)' = c a^(c−1) a'
                let c = *c;
                let power = if c - 1.0 == 1.0 {
                    budget.copy(a)?
                } else {
                    bin(BinOp::Pow, budget.copy(a)?, num(c - 1.0))
                };
                mul(mul(num(c), power), da)
            }
            _ => {
                // (a^b)' = a^b (b' log a + b a'/a)
                let whole = bin(BinOp::Pow, budget.copy(a)?, budget.copy(b)?);
                let log_a = call(Func::Log, budget.copy(a)?);
                let inner = add(
                    mul(db, log_a),
                    mul(budget.copy(b)?, div(da, budget.copy(a)?)),
                );
                mul(whole, inner)
            }
        },
        BinOp::Min | BinOp::Max => {
            if is(&da, 0.0) && is(&db, 0.0) {
                return Ok(num(0.0));
            }
            let mean = mul(num(0.5), add(budget.copy(&da)?, budget.copy(&db)?));
            let diff = bin(BinOp::Sub, budget.copy(a)?, budget.copy(b)?);
            let half = mul(mul(num(0.5), call(Func::Sign, diff)), sub(da, db));
            if op == BinOp::Min {
                sub(mean, half)
            } else {
                add(mean, half)
            }
        }
    })
}
