//! The compiled form: straight-line code for a small register machine over `f64`.
//!
//! Compilation hash-conses the tree into a DAG, so a subexpression written twice
//! (`sin(0.3*t)` in the paper's case 2) is computed once. Each operation becomes one
//! instruction `r[dst] = op(r[a], r[b])`; the inputs live in fixed registers (`x1..x8`,
//! `z`, `t`, `u`), constants are folded into the instruction (`x*2` is one `MulC`),
//! `a^2` becomes `a*a`, wholly constant subtrees are folded, and a temporary register is
//! reused as soon as its last reader has run. Every rewrite computes bit-for-bit what the
//! tree computes (IEEE `+` and `*` are commutative; folding does the same operations
//! earlier), so the code agrees exactly with a naive evaluation of the text.
//!
//! Evaluation touches one 32-entry array on the machine stack: no allocation, no
//! recursion, one `match` per operation, and register indices masked to the array size so
//! that no bounds check is left in the loop.

use std::collections::HashMap;

use super::parser::{BinOp, Func, Node};
use super::vars::Var;
use crate::num::trig;
use crate::num::MAX_N;

/// Largest register file (a power of two: indices are masked with `size − 1`). Each
/// tape runs on the smallest of 16, 32 or 64 registers that holds it, so the file that is
/// zeroed per evaluation stays small.
pub const REGS: usize = 64;

/// The operation of one instruction; the `…C` forms carry a constant operand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// `r[dst] = c` (a constant needed in a register).
    Const(f64),
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Min,
    Max,
    /// `a + c`, `a − c`, `c − a`, `a · c`, `a / c`, `c / a`, `a ^ c`.
    AddC(f64),
    SubC(f64),
    RSubC(f64),
    MulC(f64),
    DivC(f64),
    RDivC(f64),
    PowC(f64),
    Square,
    Func(Func),
    /// `r[dst] = sin a`, `r[b] = cos a` in one call (the argument of both is shared).
    SinCos,
}

/// `r[dst] = op(r[a], r[b])`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ins {
    pub op: Op,
    pub dst: u8,
    pub a: u8,
    pub b: u8,
}

/// The compiled code.
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    pub ops: Vec<Ins>,
    /// Register holding the value at the end.
    pub result: u8,
    /// Registers `0..n_x` hold `x1..`, then `z`, `t`, `u` (highest `x` index read + 1).
    pub n_x: usize,
    /// Temporary registers used (after the inputs).
    pub temps: usize,
    /// Size of the register file it runs on (16, 32 or 64).
    pub size: usize,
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

    /// Counts the readers of every node (the root has one: the result).
    fn count_uses(&mut self, root: usize) {
        self.uses[root] += 1;
        if self.uses[root] > 1 {
            return; // its own reads were counted on the first visit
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
    ops: Vec<Ins>,
    /// Register of each emitted node.
    reg: Vec<Option<u8>>,
    /// Readers of each node still to be emitted.
    left: Vec<u32>,
    free: Vec<u8>,
    temps: usize,
    /// Registers of `z`, `t`, `u` follow those of `x1..x{n_x}`; temporaries follow them.
    n_x: usize,
    overflow: bool,
}

impl Emitter<'_> {
    fn alloc(&mut self) -> u8 {
        if let Some(r) = self.free.pop() {
            return r;
        }
        let r = self.n_x + 3 + self.temps;
        self.temps += 1;
        if r >= REGS {
            self.overflow = true;
            return (REGS - 1) as u8;
        }
        r as u8
    }

    /// Marks one read of node `i` done; frees its temporary after the last.
    fn release(&mut self, i: usize) {
        self.left[i] -= 1;
        if self.left[i] == 0 {
            if let Some(r) = self.reg[i] {
                if r as usize >= self.n_x + 3 {
                    self.free.push(r);
                    // Lowest register first keeps the file compact.
                    self.free.sort_unstable_by(|a, b| b.cmp(a));
                }
            }
        }
    }

    fn input(&self, v: Var) -> u8 {
        match v {
            Var::X(k) => k as u8,
            Var::Z => self.n_x as u8,
            Var::T => self.n_x as u8 + 1,
            Var::U => self.n_x as u8 + 2,
        }
    }

    /// Emits node `i` (once) and returns its register.
    fn emit(&mut self, i: usize) -> u8 {
        if let Some(r) = self.reg[i] {
            return r;
        }
        let (op, a, b) = match self.dag.nodes[i] {
            D::Var(v) => {
                let r = self.input(v);
                self.reg[i] = Some(r);
                return r;
            }
            D::Const(bits) => (Op::Const(f64::from_bits(bits)), 0, 0),
            D::Neg(x) => {
                let r = self.emit(x);
                self.release(x);
                (Op::Neg, r, r)
            }
            D::Call(f @ (Func::Sin | Func::Cos), x) if self.partner(f, x).is_some() => {
                return self.sin_cos(i, f, x);
            }
            D::Call(f, x) => {
                let r = self.emit(x);
                self.release(x);
                (Op::Func(f), r, r)
            }
            D::Bin(op, x, y) => self.bin(op, x, y),
        };
        let dst = self.alloc();
        self.ops.push(Ins { op, dst, a, b });
        self.reg[i] = Some(dst);
        dst
    }

    /// The not yet emitted `cos x` of a `sin x` (or the other way round).
    fn partner(&self, f: Func, x: usize) -> Option<usize> {
        let other = if f == Func::Sin { Func::Cos } else { Func::Sin };
        let j = *self.dag.ids.get(&D::Call(other, x))?;
        self.reg[j].is_none().then_some(j)
    }

    /// `sin x` and `cos x` together: one libm `sincos` call, as the compiler does for the
    /// hand-written built-ins (the same values as separate calls).
    fn sin_cos(&mut self, i: usize, f: Func, x: usize) -> u8 {
        let j = self.partner(f, x).expect("checked by the caller");
        let r = self.emit(x);
        self.release(x);
        self.release(x);
        let (sin_node, cos_node) = if f == Func::Sin { (i, j) } else { (j, i) };
        let (rs, rc) = (self.alloc(), self.alloc());
        self.ops.push(Ins {
            op: Op::SinCos,
            dst: rs,
            a: r,
            b: rc,
        });
        self.reg[sin_node] = Some(rs);
        self.reg[cos_node] = Some(rc);
        self.reg[i].expect("just set")
    }

    fn bin(&mut self, op: BinOp, x: usize, y: usize) -> (Op, u8, u8) {
        let (cx, cy) = (self.dag.constant(x), self.dag.constant(y));
        let fused = match (op, cx, cy) {
            (BinOp::Pow, _, Some(2.0)) => Some((x, Op::Square)),
            (BinOp::Pow, _, Some(c)) => Some((x, Op::PowC(c))),
            (BinOp::Add, _, Some(c)) => Some((x, Op::AddC(c))),
            (BinOp::Add, Some(c), _) => Some((y, Op::AddC(c))),
            (BinOp::Sub, _, Some(c)) => Some((x, Op::SubC(c))),
            (BinOp::Sub, Some(c), _) => Some((y, Op::RSubC(c))),
            (BinOp::Mul, _, Some(c)) => Some((x, Op::MulC(c))),
            (BinOp::Mul, Some(c), _) => Some((y, Op::MulC(c))),
            (BinOp::Div, _, Some(c)) => Some((x, Op::DivC(c))),
            (BinOp::Div, Some(c), _) => Some((y, Op::RDivC(c))),
            _ => None,
        };
        if let Some((operand, fop)) = fused {
            let r = self.emit(operand);
            // The constant side was never emitted: count its read as done too.
            let other = if operand == x { y } else { x };
            if self.left[other] > 0 {
                self.release(other);
            }
            self.release(operand);
            return (fop, r, r);
        }
        let (a, b) = (self.emit(x), self.emit(y));
        self.release(x);
        self.release(y);
        let o = match op {
            BinOp::Add => Op::Add,
            BinOp::Sub => Op::Sub,
            BinOp::Mul => Op::Mul,
            BinOp::Div => Op::Div,
            BinOp::Pow => Op::Pow,
            BinOp::Min => Op::Min,
            BinOp::Max => Op::Max,
        };
        (o, a, b)
    }
}

fn max_x(n: &Node) -> usize {
    match n {
        Node::Var(Var::X(k)) => k + 1,
        Node::Var(_) | Node::Num(_) => 0,
        Node::Neg(a) | Node::Call(_, a) => max_x(a),
        Node::Bin(_, a, b) => max_x(a).max(max_x(b)),
    }
}

/// Compiles `root`; `Err(n)` if it needs more than the available temporary registers.
pub fn compile(root: &Node) -> Result<Tape, usize> {
    debug_assert!(max_x(root) <= MAX_N);
    let mut dag = Dag::default();
    let r = dag.add(root);
    dag.count_uses(r);
    let n = dag.nodes.len();
    let mut em = Emitter {
        dag: &dag,
        ops: Vec::new(),
        reg: vec![None; n],
        left: dag.uses.clone(),
        free: Vec::new(),
        temps: 0,
        n_x: max_x(root),
        overflow: false,
    };
    let result = em.emit(r);
    if em.overflow {
        return Err(em.temps);
    }
    let used = em.n_x + 3 + em.temps;
    Ok(Tape {
        ops: em.ops,
        result,
        n_x: em.n_x,
        temps: em.temps,
        size: [16, 32, 64]
            .into_iter()
            .find(|&s| used <= s)
            .unwrap_or(REGS),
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
        Func::Sin => trig::sin(x),
        Func::Cos => trig::cos(x),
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
    /// Runs the code. `x` must hold at least [`Tape::n_x`] states (checked when the model
    /// is built).
    #[inline]
    pub fn eval(&self, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
        match self.size {
            16 => self.run::<16>(x, z, t, u),
            32 => self.run::<32>(x, z, t, u),
            _ => self.run::<64>(x, z, t, u),
        }
    }

    #[inline(always)]
    fn run<const R: usize>(&self, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
        let mask = R - 1;
        let mut r = [0.0f64; R];
        let n = self.n_x;
        r[..n].copy_from_slice(&x[..n]);
        r[n] = z;
        r[n + 1] = t;
        r[n + 2] = u;
        for ins in &self.ops {
            let a = r[ins.a as usize & mask];
            let b = r[ins.b as usize & mask];
            r[ins.dst as usize & mask] = match ins.op {
                Op::Const(c) => c,
                Op::Neg => -a,
                Op::Add => a + b,
                Op::Sub => a - b,
                Op::Mul => a * b,
                Op::Div => a / b,
                Op::Pow => apply_bin(BinOp::Pow, a, b),
                Op::Min => min_nan(a, b),
                Op::Max => max_nan(a, b),
                Op::AddC(c) => a + c,
                Op::SubC(c) => a - c,
                Op::RSubC(c) => c - a,
                Op::MulC(c) => a * c,
                Op::DivC(c) => a / c,
                Op::RDivC(c) => c / a,
                Op::PowC(c) => a.powf(c),
                Op::Square => a * a,
                Op::Func(f) => apply_func(f, a),
                Op::SinCos => {
                    let (sin, cos) = trig::sin_cos(a);
                    r[ins.b as usize & mask] = cos;
                    sin
                }
            };
        }
        r[self.result as usize & mask]
    }
}
