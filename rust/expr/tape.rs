//! The compiled form: a flat instruction tape for a stack machine over `f64`.
//!
//! Compilation hash-conses the tree into a DAG, so a subexpression written twice
//! (`sin(0.3*t)` in the paper's case 2) is computed once, kept in a slot, and reloaded.
//! Constant operands are fused into the instruction (`x*2` is one `MulC`), `a^2` becomes
//! `a*a`, and wholly constant subtrees are folded. Every rewrite computes bit-for-bit what
//! the tree computes (IEEE `+` and `*` are commutative; folding does the same operations
//! earlier), so the tape agrees exactly with a naive evaluation of the text.
//!
//! Evaluation touches only two small arrays on the machine stack: no allocation, no
//! recursion, one `match` per instruction with the top of the stack kept in a register.

use std::collections::HashMap;

use super::parser::{BinOp, Func, Node, Var};

/// Deepest operand stack a tape may need (checked at compile time).
pub const STACK: usize = 32;
/// Common subexpressions kept in slots; beyond this they are simply recomputed.
pub const SLOTS: usize = 16;

/// One instruction. Operands are popped from the stack, the result pushed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    Const(f64),
    X(usize),
    Z,
    T,
    U,
    /// Push a stored common subexpression.
    Load(usize),
    /// Store the top of the stack in a slot (and keep it).
    Tee(usize),
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Min,
    Max,
    /// `top + c`, `top − c`, `c − top`, `top · c`, `top / c`, `c / top`.
    AddC(f64),
    SubC(f64),
    RSubC(f64),
    MulC(f64),
    DivC(f64),
    RDivC(f64),
    PowC(f64),
    Square,
    Func(Func),
}

/// The compiled tape.
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    pub ops: Vec<Op>,
    pub stack_depth: usize,
}

/// A DAG node: children are indices into the node list.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum D {
    Const(u64),
    Var(Var),
    Neg(usize),
    Bin(BinOp, usize, usize),
    Call(Func, usize),
}

#[derive(Default)]
struct Dag {
    nodes: Vec<D>,
    ids: HashMap<D, usize>,
    uses: Vec<u32>,
}

impl Dag {
    fn intern(&mut self, d: D) -> usize {
        if let Some(&i) = self.ids.get(&d) {
            return i;
        }
        self.nodes.push(d);
        self.uses.push(0);
        let i = self.nodes.len() - 1;
        self.ids.insert(d, i);
        i
    }

    fn constant(&self, i: usize) -> Option<f64> {
        match self.nodes[i] {
            D::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }

    fn add(&mut self, n: &Node) -> usize {
        let d = match n {
            Node::Num(v) => D::Const(v.to_bits()),
            Node::Var(v) => D::Var(*v),
            Node::Neg(a) => {
                let a = self.add(a);
                match self.constant(a) {
                    Some(c) => D::Const((-c).to_bits()),
                    None => D::Neg(a),
                }
            }
            Node::Call(f, a) => {
                let a = self.add(a);
                match self.constant(a) {
                    Some(c) => D::Const(apply_func(*f, c).to_bits()),
                    None => D::Call(*f, a),
                }
            }
            Node::Bin(op, a, b) => {
                let (a, b) = (self.add(a), self.add(b));
                match (self.constant(a), self.constant(b)) {
                    (Some(x), Some(y)) => D::Const(apply_bin(*op, x, y).to_bits()),
                    _ => D::Bin(*op, a, b),
                }
            }
        };
        self.intern(d)
    }

    fn count_uses(&mut self, root: usize) {
        self.uses[root] += 1;
        if self.uses[root] > 1 {
            return; // children were counted on the first visit
        }
        match self.nodes[root] {
            D::Neg(a) | D::Call(_, a) => self.count_uses(a),
            D::Bin(_, a, b) => {
                self.count_uses(a);
                self.count_uses(b);
            }
            _ => {}
        }
    }
}

struct Emitter<'a> {
    dag: &'a Dag,
    ops: Vec<Op>,
    slot_of: Vec<Option<usize>>,
    slots: usize,
    depth: usize,
    max_depth: usize,
}

impl Emitter<'_> {
    fn push(&mut self, op: Op, delta: isize) {
        self.ops.push(op);
        self.depth = (self.depth as isize + delta) as usize;
        self.max_depth = self.max_depth.max(self.depth);
    }

    fn leaf(&self, i: usize) -> Option<Op> {
        match self.dag.nodes[i] {
            D::Const(b) => Some(Op::Const(f64::from_bits(b))),
            D::Var(Var::X(k)) => Some(Op::X(k)),
            D::Var(Var::Z) => Some(Op::Z),
            D::Var(Var::T) => Some(Op::T),
            D::Var(Var::U) => Some(Op::U),
            _ => None,
        }
    }

    fn emit(&mut self, i: usize) {
        if let Some(s) = self.slot_of[i] {
            self.push(Op::Load(s), 1);
            return;
        }
        if let Some(op) = self.leaf(i) {
            self.push(op, 1);
            return;
        }
        match self.dag.nodes[i] {
            D::Neg(a) => {
                self.emit(a);
                self.push(Op::Neg, 0);
            }
            D::Call(f, a) => {
                self.emit(a);
                self.push(Op::Func(f), 0);
            }
            D::Bin(op, a, b) => self.emit_bin(op, a, b),
            _ => unreachable!("leaves handled above"),
        }
        if self.dag.uses[i] > 1 && self.slots < SLOTS {
            self.slot_of[i] = Some(self.slots);
            self.push(Op::Tee(self.slots), 0);
            self.slots += 1;
        }
    }

    fn emit_bin(&mut self, op: BinOp, a: usize, b: usize) {
        let (ca, cb) = (self.dag.constant(a), self.dag.constant(b));
        let fused = match (op, ca, cb) {
            (BinOp::Pow, _, Some(c)) if c == 2.0 => Some((a, Op::Square)),
            (BinOp::Pow, _, Some(c)) => Some((a, Op::PowC(c))),
            (BinOp::Add, _, Some(c)) => Some((a, Op::AddC(c))),
            (BinOp::Add, Some(c), _) => Some((b, Op::AddC(c))),
            (BinOp::Sub, _, Some(c)) => Some((a, Op::SubC(c))),
            (BinOp::Sub, Some(c), _) => Some((b, Op::RSubC(c))),
            (BinOp::Mul, _, Some(c)) => Some((a, Op::MulC(c))),
            (BinOp::Mul, Some(c), _) => Some((b, Op::MulC(c))),
            (BinOp::Div, _, Some(c)) => Some((a, Op::DivC(c))),
            (BinOp::Div, Some(c), _) => Some((b, Op::RDivC(c))),
            _ => None,
        };
        if let Some((operand, fop)) = fused {
            self.emit(operand);
            self.push(fop, 0);
            return;
        }
        self.emit(a);
        self.emit(b);
        let o = match op {
            BinOp::Add => Op::Add,
            BinOp::Sub => Op::Sub,
            BinOp::Mul => Op::Mul,
            BinOp::Div => Op::Div,
            BinOp::Pow => Op::Pow,
            BinOp::Min => Op::Min,
            BinOp::Max => Op::Max,
        };
        self.push(o, -1);
    }
}

/// Compiles `root`; `Err(depth)` if it needs a deeper stack than [`STACK`].
pub fn compile(root: &Node) -> Result<Tape, usize> {
    let mut dag = Dag::default();
    let r = dag.add(root);
    dag.count_uses(r);
    let n = dag.nodes.len();
    let mut em = Emitter {
        dag: &dag,
        ops: Vec::new(),
        slot_of: vec![None; n],
        slots: 0,
        depth: 0,
        max_depth: 0,
    };
    em.emit(r);
    if em.max_depth > STACK {
        return Err(em.max_depth);
    }
    Ok(Tape {
        ops: em.ops,
        stack_depth: em.max_depth,
    })
}

/// `sign(x)`: −1, 0 or 1, and NaN for NaN (unlike `f64::signum`, which gives ±1 at ±0).
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

/// `min`/`max` that propagate NaN (so a NaN reaches the divergence check), unlike
/// `f64::min`, which drops it.
#[inline]
fn min_nan(a: f64, b: f64) -> f64 {
    if a <= b {
        a
    } else if b < a {
        b
    } else {
        f64::NAN
    }
}

#[inline]
fn max_nan(a: f64, b: f64) -> f64 {
    if a >= b {
        a
    } else if b > a {
        b
    } else {
        f64::NAN
    }
}

#[inline]
pub fn apply_func(f: Func, x: f64) -> f64 {
    match f {
        Func::Sin => x.sin(),
        Func::Cos => x.cos(),
        Func::Tan => x.tan(),
        Func::Exp => x.exp(),
        Func::Log => x.ln(),
        Func::Sqrt => x.sqrt(),
        Func::Abs => x.abs(),
        Func::Tanh => x.tanh(),
        Func::Sign => sign(x),
    }
}

#[inline]
pub fn apply_bin(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow if b == 2.0 => a * a,
        BinOp::Pow => a.powf(b),
        BinOp::Min => min_nan(a, b),
        BinOp::Max => max_nan(a, b),
    }
}

impl Tape {
    /// Runs the tape. `x` must hold every state the expression reads (checked when the
    /// model is built).
    #[inline]
    pub fn eval(&self, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
        let mut stack = [0.0f64; STACK];
        let mut slots = [0.0f64; SLOTS];
        // `top` caches stack[sp]; stack[..sp] holds the rest.
        let mut top = 0.0f64;
        let mut sp = 0usize;
        macro_rules! push {
            ($v:expr) => {{
                let v = $v;
                stack[sp] = top;
                sp += 1;
                top = v;
            }};
        }
        macro_rules! pop2 {
            ($f:expr) => {{
                sp -= 1;
                let a = stack[sp];
                top = $f(a, top);
            }};
        }
        for op in &self.ops {
            match *op {
                Op::Const(c) => push!(c),
                Op::X(i) => push!(x[i]),
                Op::Z => push!(z),
                Op::T => push!(t),
                Op::U => push!(u),
                Op::Load(s) => push!(slots[s]),
                Op::Tee(s) => slots[s] = top,
                Op::Neg => top = -top,
                Op::Add => pop2!(|a, b| a + b),
                Op::Sub => pop2!(|a, b| a - b),
                Op::Mul => pop2!(|a, b| a * b),
                Op::Div => pop2!(|a, b| a / b),
                Op::Pow => pop2!(|a: f64, b: f64| if b == 2.0 { a * a } else { a.powf(b) }),
                Op::Min => pop2!(min_nan),
                Op::Max => pop2!(max_nan),
                Op::AddC(c) => top += c,
                Op::SubC(c) => top -= c,
                Op::RSubC(c) => top = c - top,
                Op::MulC(c) => top *= c,
                Op::DivC(c) => top /= c,
                Op::RDivC(c) => top = c / top,
                Op::PowC(c) => top = top.powf(c),
                Op::Square => top *= top,
                Op::Func(f) => top = apply_func(f, top),
            }
        }
        top
    }
}
