//! fuzzy_l1_deploy: the fuzzy-gain L1 adaptive controller as a discrete-time controller
//! for a microcontroller: `#![no_std]`, no allocation, no libm, generic over `f32`/`f64`
//! ([`Real`]) and over the plant order `N` (1 to 8).
//!
//! The law (piecewise-constant adaptation, docs/DEPLOY.md): per sample, from the measured
//! `x`, `r`, `ṙ`, `x̃ = x̂ − x`, `[σ̂_m; σ̂_um] = G x̃`; on a gain sample the schedule's `k`;
//! the filter, discretised exactly by zero-order hold at that `k`, `ξ ← A ξ + B(kg r −
//! σ̂_m)`; `u = u_ad − kmᵀ x`, held until the next sample; `x̂ ← E x̂ + H [u_ad + σ̂_m;
//! σ̂_um]`.
//!
//! * [`real`]: the float trait; [`exp`](mod@exp): the one transcendental function.
//! * [`pwl`]: piecewise-linear membership functions and the exact Mamdani centroid, the
//!   code the simulator's fuzzy engine runs too.
//! * [`flc`]: the fuzzy schedule in fixed capacity; [`filter`]: the ZOH filter;
//!   [`design`]: the constants; [`controller`]: the state and `step`.
//!
//! Every step is a fixed sequence of IEEE operations (documented on each function), with
//! no fused multiply-add, so a C transcription built with `-ffp-contract=off` gives the
//! same bits.

#![no_std]
// Validation is written as `!(x > bound)` on purpose: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// The split ln 2 constants are written with fdlibm's digits, as published.
#![allow(clippy::excessive_precision)]
// The small fixed-size loops index several arrays at once.
#![allow(clippy::needless_range_loop)]

pub mod controller;
pub mod design;
pub mod exp;
pub mod filter;
pub mod flc;
pub mod pwl;
pub mod real;
#[cfg(test)]
mod tests;

pub use controller::{Controller, State, Telemetry};
pub use design::Design;
pub use filter::{FilterDesign, FilterStep, MAX_FILTER};
pub use flc::{AndOp, Decision, FlcTables, Schedule, MAX_RULES, MAX_TERMS, NO_TERM};
pub use pwl::{Clip, Combine, Piece, PieceSet, Pwl, PwlTerm};
pub use real::Real;
