//! The feedback-gain schedule of docs/MODEL.md §3: a fixed gain, or a fuzzy system evaluated on the
//! normalised |e| and |ė| at every gain update and held in between.

use super::spec::ScheduleSpec;
use crate::fuzzy::{FuzzySystem, Workspace};

/// Where the filter gain `k` comes from.
#[derive(Debug, Clone)]
pub enum GainSchedule {
    /// The model's fixed gain `schedule.k_fixed` throughout.
    Fixed,
    /// A two-input fuzzy system on `(e_n, ė_n)` whose output is the gain itself.
    Fuzzy(Box<FuzzySystem>),
}

/// What one schedule update decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainDecision {
    pub k: f64,
    /// True when the fuzzy system fired no rule and the fixed gain stood in.
    pub no_rule: bool,
}

/// A schedule with its evaluation buffers, owned by one simulation.
#[derive(Debug)]
pub struct Scheduler<'a> {
    schedule: &'a GainSchedule,
    spec: &'a ScheduleSpec,
    workspace: Option<Workspace>,
}

impl<'a> Scheduler<'a> {
    /// Prepares `schedule` under the constants of `spec`.
    pub fn new(schedule: &'a GainSchedule, spec: &'a ScheduleSpec) -> Self {
        let workspace = match schedule {
            GainSchedule::Fixed => None,
            GainSchedule::Fuzzy(sys) => Some(sys.workspace()),
        };
        Scheduler {
            schedule,
            spec,
            workspace,
        }
    }

    /// Whether the gain can change during a run.
    pub fn is_fixed(&self) -> bool {
        matches!(self.schedule, GainSchedule::Fixed)
    }

    /// The gain for tracking error `e` and its rate, computed by `de` only when the
    /// fuzzy system is consulted (`|e| > ke`): it costs a plant evaluation.
    pub fn gain(&mut self, e: f64, de: impl FnOnce() -> f64) -> GainDecision {
        let fixed = GainDecision {
            k: self.spec.k_fixed,
            no_rule: false,
        };
        let (sys, ws) = match (self.schedule, self.workspace.as_mut()) {
            (GainSchedule::Fuzzy(sys), Some(ws)) => (sys, ws),
            _ => return fixed,
        };
        if !(e.abs() > self.spec.ke) {
            return fixed;
        }
        let e_n = (self.spec.kp * e.abs()).min(1.0);
        let de_n = (self.spec.kd * de().abs()).min(1.0);
        match sys.evaluate(&[e_n, de_n], ws) {
            Some(k) => GainDecision { k, no_rule: false },
            None => GainDecision {
                k: self.spec.k_fixed,
                no_rule: true,
            },
        }
    }
}
