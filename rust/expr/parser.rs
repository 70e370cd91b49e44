//! The syntax tree and a precedence-climbing parser.
//!
//! Grammar (lowest precedence first; `^` is right-associative and binds tighter than a
//! leading minus, as in ordinary notation: `-x^2 = -(x^2)`, `2^-1 = 0.5`):
//!
//! ```text
//! sum     := product (('+' | '-') product)*
//! product := unary (('*' | '/') unary)*
//! unary   := ('-' | '+') unary | power
//! power   := primary ('^' unary)?
//! primary := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'
//! ```

use std::fmt;

use super::error::ExprError;
use super::lexer::{Tok, Token};
use super::limits::{MAX_DEPTH, MAX_NESTING, MAX_NODES};
use super::vars::{Context, Var};

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Min,
    Max,
}

/// Functions of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Log,
    Sqrt,
    Abs,
    Tanh,
    Sign,
}

/// The function names of the language, with their arity (`None` = two or more).
pub const FUNCTIONS: &str = "sin cos tan exp log sqrt abs tanh sign min max";

impl Func {
    fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "exp" => Func::Exp,
            "log" => Func::Log,
            "sqrt" => Func::Sqrt,
            "abs" => Func::Abs,
            "tanh" => Func::Tanh,
            "sign" => Func::Sign,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Log => "log",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
            Func::Tanh => "tanh",
            Func::Sign => "sign",
        }
    }
}

/// A node of the syntax tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    Num(f64),
    Var(Var),
    Neg(Box<Node>),
    Bin(BinOp, Box<Node>, Box<Node>),
    Call(Func, Box<Node>),
}

/// Where each `xi` occurs: `(index, byte offset)`, for the order check at model build.
pub type XUses = Vec<(usize, usize)>;

struct Parser<'a> {
    src: &'a str,
    toks: &'a [Token],
    at: usize,
    ctx: Context,
    /// Current nesting of the recursive descent.
    depth: usize,
    /// Nodes built so far.
    nodes: usize,
    x_uses: XUses,
}

/// A subtree with its depth (longest path to a leaf, in nodes), tracked while parsing so
/// that a chain can be refused before it is deep enough to hurt any recursive pass.
struct Sub {
    node: Node,
    depth: usize,
}

impl Sub {
    fn leaf(node: Node) -> Sub {
        Sub { node, depth: 1 }
    }
}

/// Parses `toks` (from `src`) into a tree, checking names against `ctx`.
pub fn parse(src: &str, toks: &[Token], ctx: Context) -> Result<(Node, XUses), ExprError> {
    let mut p = Parser {
        src,
        toks,
        at: 0,
        ctx,
        depth: 0,
        nodes: 0,
        x_uses: Vec::new(),
    };
    if matches!(p.peek(), Tok::End) {
        return Err(p.err(0, "empty expression".into()));
    }
    let node = p.sum()?.node;
    if !matches!(p.peek(), Tok::End) {
        let what = match p.peek() {
            Tok::RParen => "unmatched ')'".to_string(),
            _ => "expected an operator (+ - * / ^) here".to_string(),
        };
        return Err(p.err(p.pos(), what));
    }
    Ok((node, p.x_uses))
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.toks[self.at].tok
    }

    fn pos(&self) -> usize {
        self.toks[self.at].pos
    }

    fn bump(&mut self) -> Token {
        let t = self.toks[self.at].clone();
        if !matches!(t.tok, Tok::End) {
            self.at += 1;
        }
        t
    }

    fn err(&self, pos: usize, msg: String) -> ExprError {
        ExprError::new(self.src, pos, msg)
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.err(
                self.pos(),
                format!("nested deeper than {MAX_NESTING} levels"),
            ));
        }
        Ok(())
    }

    /// Counts one more node built at `pos`, refusing a tree beyond [`MAX_NODES`].
    fn count(&mut self, pos: usize) -> Result<(), ExprError> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(self.err(
                pos,
                format!("more than {MAX_NODES} terms, operators and calls: split it"),
            ));
        }
        Ok(())
    }

    /// A node over `kids`, refusing a tree deeper than [`MAX_DEPTH`].
    fn join(&mut self, pos: usize, kids: &[usize], node: Node) -> Result<Sub, ExprError> {
        self.count(pos)?;
        let depth = 1 + kids.iter().copied().max().unwrap_or(0);
        if depth > MAX_DEPTH {
            return Err(self.err(
                pos,
                format!(
                    "a chain of more than {MAX_DEPTH} operations (each operator of a \
                     sum or product counts): split it"
                ),
            ));
        }
        Ok(Sub { node, depth })
    }

    fn bin(&mut self, pos: usize, op: BinOp, a: Sub, b: Sub) -> Result<Sub, ExprError> {
        let node = Node::Bin(op, Box::new(a.node), Box::new(b.node));
        self.join(pos, &[a.depth, b.depth], node)
    }

    fn sum(&mut self) -> Result<Sub, ExprError> {
        self.enter()?;
        let mut lhs = self.product()?;
        loop {
            let op = match self.peek() {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => break,
            };
            let pos = self.bump().pos;
            let rhs = self.product()?;
            lhs = self.bin(pos, op, lhs, rhs)?;
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn product(&mut self) -> Result<Sub, ExprError> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek() {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => break,
            };
            let pos = self.bump().pos;
            let rhs = self.unary()?;
            lhs = self.bin(pos, op, lhs, rhs)?;
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Sub, ExprError> {
        self.enter()?;
        let out = match self.peek() {
            Tok::Minus => {
                let pos = self.bump().pos;
                let a = self.unary()?;
                self.join(pos, &[a.depth], Node::Neg(Box::new(a.node)))?
            }
            Tok::Plus => {
                self.bump();
                self.unary()?
            }
            _ => self.power()?,
        };
        self.depth -= 1;
        Ok(out)
    }

    fn power(&mut self) -> Result<Sub, ExprError> {
        let base = self.primary()?;
        if matches!(self.peek(), Tok::Caret) {
            let pos = self.bump().pos;
            let exp = self.unary()?;
            return self.bin(pos, BinOp::Pow, base, exp);
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Sub, ExprError> {
        let Token { tok, pos } = self.bump();
        match tok {
            Tok::Num(v) => {
                self.count(pos)?;
                Ok(Sub::leaf(Node::Num(v)))
            }
            Tok::LParen => {
                let inner = self.sum()?;
                self.expect_close(pos)?;
                Ok(inner)
            }
            Tok::Ident(name) => {
                if matches!(self.peek(), Tok::LParen) {
                    self.bump();
                    return self.call(&name, pos);
                }
                self.count(pos)?;
                self.variable(&name, pos).map(Sub::leaf)
            }
            Tok::End => Err(self.err(pos, "unexpected end of expression".into())),
            other => Err(self.err(
                pos,
                format!(
                    "expected a number, a name or '(' but found {}",
                    describe(&other)
                ),
            )),
        }
    }

    fn expect_close(&mut self, open: usize) -> Result<(), ExprError> {
        match self.peek() {
            Tok::RParen => {
                self.bump();
                Ok(())
            }
            Tok::End => Err(self.err(open, "'(' is never closed".into())),
            other => Err(self.err(
                self.pos(),
                format!("expected ')' or an operator but found {}", describe(other)),
            )),
        }
    }

    fn call(&mut self, name: &str, pos: usize) -> Result<Sub, ExprError> {
        let mut args = vec![self.sum()?];
        while matches!(self.peek(), Tok::Comma) {
            self.bump();
            args.push(self.sum()?);
        }
        self.expect_close(pos)?;
        if let Some(op) = match name {
            "min" => Some(BinOp::Min),
            "max" => Some(BinOp::Max),
            _ => None,
        } {
            if args.len() < 2 {
                return Err(self.err(pos, format!("{name}() needs at least 2 arguments")));
            }
            let mut it = args.into_iter();
            let mut acc = it.next().expect("two or more");
            for b in it {
                acc = self.bin(pos, op, acc, b)?;
            }
            return Ok(acc);
        }
        let f = Func::from_name(name).ok_or_else(|| {
            self.err(
                pos,
                format!("unknown function {name:?} (allowed: {FUNCTIONS})"),
            )
        })?;
        if args.len() != 1 {
            return Err(self.err(
                pos,
                format!("{name}() takes 1 argument, got {}", args.len()),
            ));
        }
        let a = args.pop().expect("one");
        self.join(pos, &[a.depth], Node::Call(f, Box::new(a.node)))
    }

    fn variable(&mut self, name: &str, pos: usize) -> Result<Node, ExprError> {
        if name == "pi" {
            return Ok(Node::Num(std::f64::consts::PI));
        }
        if Func::from_name(name).is_some() || name == "min" || name == "max" {
            return Err(self.err(pos, format!("{name} is a function: write {name}(...)")));
        }
        let var = match name {
            "t" => Some(Var::T),
            "u" => Some(Var::U),
            "z" | "z1" => Some(Var::Z),
            _ => match name.strip_prefix('x').map(str::parse::<usize>) {
                Some(Ok(0)) => {
                    return Err(self.err(pos, "states are numbered from x1".into()));
                }
                Some(Ok(i)) if name[1..].starts_with('0') => {
                    return Err(self.err(pos, format!("write x{i}, without leading zeros")))
                }
                Some(Ok(i)) if i > crate::num::MAX_N => {
                    return Err(self.err(
                        pos,
                        format!(
                            "x{i} is beyond the largest supported plant order {}",
                            crate::num::MAX_N
                        ),
                    ))
                }
                Some(Ok(i)) => Some(Var::X(i - 1)),
                _ => None,
            },
        };
        match var {
            Some(v) if self.ctx.allows(v) => {
                if let Var::X(i) = v {
                    self.x_uses.push((i, pos));
                }
                Ok(Node::Var(v))
            }
            Some(_) => Err(self.err(
                pos,
                format!(
                    "{name} cannot be used in {} (allowed: {})",
                    self.ctx.what(),
                    self.ctx.allowed()
                ),
            )),
            None => {
                let hint = if name.starts_with('z') {
                    " (there is one unmodeled output: z or z1)"
                } else {
                    ""
                };
                Err(self.err(
                    pos,
                    format!(
                        "unknown variable {name:?}{hint} (allowed: {}, pi)",
                        self.ctx.allowed()
                    ),
                ))
            }
        }
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("the number {v}"),
        Tok::Ident(s) => format!("{s:?}"),
        Tok::Plus => "'+'".into(),
        Tok::Minus => "'-'".into(),
        Tok::Star => "'*'".into(),
        Tok::Slash => "'/'".into(),
        Tok::Caret => "'^'".into(),
        Tok::LParen => "'('".into(),
        Tok::RParen => "')'".into(),
        Tok::Comma => "','".into(),
        Tok::End => "the end".into(),
    }
}

impl BinOp {
    /// Binding strength for printing (higher binds tighter).
    fn prec(self) -> u8 {
        match self {
            BinOp::Add | BinOp::Sub => 1,
            BinOp::Mul | BinOp::Div => 2,
            BinOp::Pow => 4,
            BinOp::Min | BinOp::Max => 9,
        }
    }
}

impl Node {
    /// Node count and depth (longest root-to-leaf path, in nodes), walked with an
    /// explicit stack so that it is safe on any tree.
    pub fn size_and_depth(&self) -> (usize, usize) {
        let (mut nodes, mut depth) = (0usize, 0usize);
        let mut todo: Vec<(&Node, usize)> = vec![(self, 1)];
        while let Some((n, d)) = todo.pop() {
            nodes += 1;
            depth = depth.max(d);
            match n {
                Node::Num(_) | Node::Var(_) => {}
                Node::Neg(a) | Node::Call(_, a) => todo.push((a, d + 1)),
                Node::Bin(_, a, b) => {
                    todo.push((a, d + 1));
                    todo.push((b, d + 1));
                }
            }
        }
        (nodes, depth)
    }

    fn prec(&self) -> u8 {
        match self {
            Node::Bin(op, ..) => op.prec(),
            Node::Neg(_) => 3,
            Node::Num(v) if *v < 0.0 || v.is_sign_negative() => 3,
            _ => 9,
        }
    }

    fn write(&self, f: &mut fmt::Formatter<'_>, min_prec: u8) -> fmt::Result {
        let paren = self.prec() < min_prec;
        if paren {
            f.write_str("(")?;
        }
        match self {
            Node::Num(v) => write!(f, "{v:?}")?,
            Node::Var(Var::X(i)) => write!(f, "x{}", i + 1)?,
            Node::Var(Var::Z) => f.write_str("z")?,
            Node::Var(Var::T) => f.write_str("t")?,
            Node::Var(Var::U) => f.write_str("u")?,
            Node::Neg(a) => {
                f.write_str("-")?;
                a.write(f, 4)?;
            }
            Node::Call(func, a) => {
                write!(f, "{}(", func.name())?;
                a.write(f, 0)?;
                f.write_str(")")?;
            }
            Node::Bin(op @ (BinOp::Min | BinOp::Max), a, b) => {
                f.write_str(if *op == BinOp::Min { "min(" } else { "max(" })?;
                a.write(f, 0)?;
                f.write_str(", ")?;
                b.write(f, 0)?;
                f.write_str(")")?;
            }
            Node::Bin(op, a, b) => {
                let p = op.prec();
                let sym = match op {
                    BinOp::Add => " + ",
                    BinOp::Sub => " - ",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    _ => "^",
                };
                // Left-associative operators need brackets on a right operand of equal
                // precedence (a - (b - c)); `^` is right-associative, the other way round.
                let (lp, rp) = if *op == BinOp::Pow {
                    (p + 1, p)
                } else {
                    (p, p + 1)
                };
                a.write(f, lp)?;
                f.write_str(sym)?;
                b.write(f, rp)?;
            }
        }
        if paren {
            f.write_str(")")?;
        }
        Ok(())
    }
}

/// Prints the tree in the language's own syntax; parsing the text gives the same tree.
impl fmt::Display for Node {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write(f, 0)
    }
}
