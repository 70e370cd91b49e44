//! The run layer: one simulation on the tick grid ([`simulate`]), its objective and metrics
//! ([`score`]) and the parallel evaluation of many parameter rows ([`batch`]).

pub mod batch;
pub mod batch_models;
pub mod discrete_check;
pub mod discrete_controller;
pub mod discrete_design;
pub mod guarded;
pub mod sampled;
pub mod score;
pub mod simulate;
pub mod stepping;

#[cfg(test)]
mod discrete_tests;
#[cfg(test)]
mod limits_tests;
#[cfg(test)]
mod tests;
