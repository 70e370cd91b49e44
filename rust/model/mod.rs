//! The model layer: what one experiment is, as plain data ([`spec`]) and validated and
//! designed ([`validated`], on the tick grid of [`timing`]), with the pieces it is built
//! from: the plant ([`plant`], [`nonlinearity`]), the reference
//! ([`reference`](mod@reference)), the L1 controller ([`l1`]), the gain schedule ([`schedule`]), the signals that perturb the loop
//! ([`signals`]: [`disturbance`], [`noise`], initial states), the integrator settings
//! ([`integrator`]) and where the multirate scheme is checked accurate ([`coverage`]).
//!
//! This file only declares and re-exports; files inside `model/` name each other by their
//! own paths (`super::spec::…`), so the re-exports below are for users of the layer.

pub mod coverage;
pub mod disturbance;
pub mod integrator;
pub mod l1;
pub mod noise;
pub mod nonlinearity;
pub mod plant;
pub mod reference;
pub mod schedule;
pub mod signals;
pub mod spec;
pub mod timing;
pub mod validated;

pub use integrator::{IntegratorSpec, MultirateSettings, STARTUP_DECAYS};
pub use spec::{Feedback, L1Spec, ModelSpec, PlantSpec, ScheduleSpec, UnmodeledSpec};
pub use timing::{Timing, MAX_SAMPLES, MAX_TICKS};
pub use validated::Model;
