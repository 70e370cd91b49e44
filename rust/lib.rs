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

// Layers, lowest first; a module uses only its own layer or lower ones (checked by
// `layer_rules`): L0 `error`, `num`; L1 `expr`, `fuzzy`, `control`; L2 `model`;
// L3 `integrate`, `analysis`; L4 `run`; L5 `py`.
pub mod analysis;
pub mod control;
pub mod error;
pub mod expr;
pub mod fuzzy;
pub mod integrate;
pub mod model;
pub mod num;
pub mod run;

#[cfg(feature = "python")]
mod py;

#[cfg(test)]
mod layer_rules;

pub use error::{CoreError, Result};
pub use model::schedule::GainSchedule;
pub use model::{IntegratorSpec, Model, ModelSpec, MultirateSettings};
pub use run::batch::{cost_batch, paper_cost_batch, paper_schedules};
pub use run::simulate::{simulate, SimOutcome, Trajectory};
