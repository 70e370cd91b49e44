//! fuzzy_l1: simulation core for fuzzy-gain L1 adaptive control.
//!
//! A pure-Rust crate (Python bindings behind the `python` feature): the uncertain plant and
//! L1 controller of Hashim, El-Ferik & Abido (2015), a Mamdani fuzzy engine that schedules
//! the filter gain online, and a parallel batch evaluator of the tuning objective.
//!
//! ```
//! use fuzzy_l1::{simulate, GainSchedule, Model, ModelSpec};
//! let mut spec = ModelSpec::paper(1).unwrap();
//! spec.t_end = 0.1;
//! let model = Model::new(&spec).unwrap();
//! let out = simulate(&model, &GainSchedule::Fixed, false, None).unwrap();
//! assert!(!out.diverged && out.metrics.cost.is_finite());
//! ```

// Validation is written as `!(x > bound)` on purpose: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Small fixed-size state vectors are updated index by index across several arrays.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod batch;
pub mod closed_loop;
pub mod design;
pub mod error;
pub mod expr;
mod fast_block;
pub mod fuzzy;
pub mod integrate;
pub mod l1;
pub mod lti;
pub mod model;
pub mod multirate;
pub mod nonlinearity;
pub mod plant;
pub mod projection;
pub mod reference;
pub mod schedule;
pub mod score;
pub mod simulate;
pub mod trig;

#[cfg(feature = "python")]
mod py;

pub use error::{CoreError, Result};
pub use model::{Model, ModelSpec};
pub use schedule::GainSchedule;
pub use simulate::{simulate, SimOutcome, Trajectory};
