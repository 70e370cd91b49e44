//! The variables an expression may read, and the contexts that decide which.

/// A variable the expression reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Var {
    /// `x1 … xn`, stored 0-based.
    X(usize),
    /// The unmodeled block's output `z` (also written `z1`).
    Z,
    T,
    U,
}

/// Which signal an expression defines, and so which variables it may read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// The plant nonlinearity `f(x, z, t, u)`.
    Plant,
    /// The unmodeled block's input `v(x, t)`.
    Drive,
    /// The reference `r(t)` (or its rate).
    Reference,
    /// The external disturbance `d(t)` at the plant.
    Disturbance,
}

impl Context {
    pub(crate) fn allows(self, v: Var) -> bool {
        match self {
            Context::Plant => true,
            Context::Drive => matches!(v, Var::X(_) | Var::T),
            Context::Reference | Context::Disturbance => matches!(v, Var::T),
        }
    }

    pub(crate) fn allowed(self) -> &'static str {
        match self {
            Context::Plant => "x1..xn, z, t, u",
            Context::Drive => "x1..xn, t",
            Context::Reference | Context::Disturbance => "t",
        }
    }

    pub(crate) fn what(self) -> &'static str {
        match self {
            Context::Plant => "the nonlinearity f(x, z, t, u)",
            Context::Drive => "the drive v(x, t)",
            Context::Reference => "a reference r(t)",
            Context::Disturbance => "the disturbance d(t)",
        }
    }
}
