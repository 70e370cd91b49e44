//! Many models in parallel: the evaluation behind Monte Carlo studies and robust tuning.
//!
//! [`super::batch`] runs one model under many gain schedules; here every run has its own
//! model (one per uncertainty draw). Runs are independent and read only immutable data,
//! so the outputs are bit-identical for any thread count, and each one equals a single
//! [`simulate`] call of its model.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::batch::MAX_ROWS;
use super::simulate::{simulate, SimOutcome};
use crate::error::{CoreError, Result};
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// One run per model in `models`, all under the schedule `gain`, in order.
///
/// With `record` each outcome carries its trajectory. A set `cancel` flag makes the whole
/// batch return [`crate::error::CoreError::Cancelled`] promptly.
pub fn simulate_models(
    models: &[&Model],
    gain: &GainSchedule,
    record: bool,
    cancel: &AtomicBool,
) -> Result<Vec<SimOutcome>> {
    models
        .par_iter()
        .with_max_len(1)
        .map(|m| simulate(m, gain, record, Some(cancel)))
        .collect()
}

/// Costs `J` of every (schedule, model) pair, row-major: entry `i * models.len() + j` is
/// schedule `gains[i]` on model `models[j]` (particles × draws of a robust fitness).
pub fn cost_matrix(
    models: &[&Model],
    gains: &[GainSchedule],
    cancel: &AtomicBool,
) -> Result<Vec<f64>> {
    let m = models.len();
    (0..gains.len() * m)
        .into_par_iter()
        .with_max_len(1)
        .map(|k| {
            simulate(models[k % m], &gains[k / m], false, Some(cancel)).map(|o| o.metrics.cost)
        })
        .collect()
}

/// Costs `J` of the runs `pairs[k] = (m, g)`: schedule `gains[g]` on model `models[m]`, in
/// order. A population of fuzzy systems in one call: every particle its own schedule, on
/// one shared model, on its own model (tuned scenario parameters), or on each of a set of
/// draws. An index out of range is an error naming the pair, before any run.
pub fn cost_pairs(
    models: &[&Model],
    gains: &[GainSchedule],
    pairs: &[(usize, usize)],
    cancel: &AtomicBool,
) -> Result<Vec<f64>> {
    if pairs.len() > MAX_ROWS {
        return Err(CoreError::OutOfRange {
            field: "pairs".into(),
            value: pairs.len() as f64,
            allowed: format!("at most {MAX_ROWS} pairs"),
        });
    }
    for (k, &(m, g)) in pairs.iter().enumerate() {
        if m >= models.len() || g >= gains.len() {
            return Err(CoreError::OutOfRange {
                field: format!("pairs[{k}]"),
                value: if m >= models.len() { m } else { g } as f64,
                allowed: format!(
                    "model index below {}, schedule index below {}",
                    models.len(),
                    gains.len()
                ),
            });
        }
    }
    pairs
        .par_iter()
        .with_max_len(1)
        .map(|&(m, g)| {
            if cancel.load(Ordering::Relaxed) {
                return Err(CoreError::Cancelled);
            }
            simulate(models[m], &gains[g], false, Some(cancel)).map(|o| o.metrics.cost)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelSpec;
    use crate::run::batch::{cost_batch, paper_schedules};

    fn short(case: u32) -> Model {
        let mut spec = ModelSpec::paper(case).unwrap();
        spec.t_end = 0.2;
        Model::new(&spec).unwrap()
    }

    #[test]
    fn each_run_equals_its_single_simulation() {
        let (a, b) = (short(1), short(2));
        let cancel = AtomicBool::new(false);
        let out = simulate_models(&[&a, &b, &a], &GainSchedule::Fixed, false, &cancel).unwrap();
        for (o, m) in out.iter().zip([&a, &b, &a]) {
            let single = simulate(m, &GainSchedule::Fixed, false, None).unwrap();
            assert_eq!(o.metrics.cost.to_bits(), single.metrics.cost.to_bits());
        }
    }

    #[test]
    fn cost_matrix_rows_are_cost_batch_columns() {
        let (a, b) = (short(1), short(2));
        let gains = paper_schedules(&[crate::fuzzy::PAPER_REFERENCE_PARAMS; 2]).unwrap();
        let cancel = AtomicBool::new(false);
        let mat = cost_matrix(&[&a, &b], &gains, &cancel).unwrap();
        let ca = cost_batch(&a, &gains, &cancel).unwrap();
        let cb = cost_batch(&b, &gains, &cancel).unwrap();
        for i in 0..2 {
            assert_eq!(mat[2 * i].to_bits(), ca[i].to_bits());
            assert_eq!(mat[2 * i + 1].to_bits(), cb[i].to_bits());
        }
    }

    #[test]
    fn cost_pairs_equal_their_single_runs_and_check_indices() {
        let (a, b) = (short(1), short(2));
        let gains = paper_schedules(&[crate::fuzzy::PAPER_REFERENCE_PARAMS; 2]).unwrap();
        let cancel = AtomicBool::new(false);
        let pairs = [(1, 0), (0, 1), (0, 0)];
        let costs = cost_pairs(&[&a, &b], &gains, &pairs, &cancel).unwrap();
        let ms = [&a, &b];
        for (c, &(m, g)) in costs.iter().zip(&pairs) {
            let single = simulate(ms[m], &gains[g], false, None).unwrap();
            assert_eq!(c.to_bits(), single.metrics.cost.to_bits());
        }
        let err = cost_pairs(&[&a], &gains, &[(0, 2)], &cancel).unwrap_err();
        assert!(matches!(err, CoreError::OutOfRange { ref field, .. } if field == "pairs[0]"));
    }
}
