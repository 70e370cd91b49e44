//! Design analysis of the L1 controller (docs/ANALYSIS.md): the LTI reference system at a
//! frozen filter gain, its L1 norm as a rigorous bracket, the L1 stability condition
//! `λ = L ‖T_f‖_L1 < 1`, and the margins of the loop opened at the plant input.
//!
//! Everything here is linear algebra on small dense matrices; an unstable loop is a
//! result (`hurwitz = false`), never an error.

pub mod batch;
pub mod expm;
pub mod gramian;
pub mod interp;
pub mod l1_norm;
pub mod lipschitz;
pub mod margins;
pub mod reference_loop;
pub mod vanloan;

#[cfg(test)]
mod tests;

pub use batch::{analyse_grid, analyse_point, Point, Settings};
pub use l1_norm::{l1_norm, L1Bracket, DEFAULT_RTOL};
pub use margins::{margins, Margins};
pub use reference_loop::{Form, ReferenceLoop};
