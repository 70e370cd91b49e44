//! The multirate scheme's a posteriori check: one macro step compared against RK4.
//!
//! The scheme is accurate where the plant, read through its Hermite interpolant and the
//! extrapolated coupling, moves the way the full loop would. Whether it does is a
//! property of the run (the plant, the gains, the size of `u_ad`), not only of the model's
//! shape, so the run checks itself: on a schedule, the macro step just taken is repeated
//! from the same start state by classical RK4 on the whole loop, at a step that resolves
//! the fast mode (`h · ω_f ≤` [`REFERENCE_RATIO`], the regime where RK4 agrees with a stiff
//! solver to a few 1e-8 in `J`, docs/MODEL.md §6.3), and the two plant states are
//! compared. The reference integration is local (one macro step), so its cost is a fixed
//! share of the run.

use crate::integrate::closed_loop::{ClosedLoop, State, MAX_STATE};
use crate::integrate::stiffness::{AmRate, Stiffness};
use crate::integrate::Rk4;

/// `h · ω_f` of the reference RK4 steps (paper case 1 at `dt = 1e-5` s: 0.49).
pub const REFERENCE_RATIO: f64 = 0.5;

/// Most reference steps in one check; a step needing more is left to the divergence
/// check and the confirmation of divergences.
const MAX_REFERENCE_STEPS: u64 = 1 << 14;

/// Plant-state scale below which the deviation is measured absolutely: a plant at rest
/// has no relative error to speak of.
const SCALE_FLOOR: f64 = 1e-3;

/// What one check found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// `max |x_multirate − x_rk4| / max(‖x_rk4‖∞, 1e-3)` over the slow states (plant and
    /// unmodeled block) at the end of the macro step.
    pub relative: f64,
    /// Step of the reference RK4 integration, s.
    pub reference_dt: f64,
}

/// Reference integrator state, reused across checks so a check allocates nothing.
#[derive(Debug, Clone)]
pub struct StepCheck {
    rk: Box<Rk4<MAX_STATE>>,
    stiffness: Stiffness,
}

impl StepCheck {
    /// A checker for `cl`'s model.
    pub fn new(cl: &ClosedLoop<'_>) -> Self {
        StepCheck {
            rk: Box::default(),
            stiffness: Stiffness::new(cl, AmRate::Spectral),
        }
    }

    /// Repeats the macro step `[t, t + h]` from `start` with RK4 (estimates clamped after
    /// each step, as the RK4 integrator does) and measures how far the multirate end
    /// state `got` is from it.
    pub fn deviation(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        h: f64,
        start: &State,
        got: &State,
    ) -> Deviation {
        let wanted = h * self.stiffness.rate(cl, start) / REFERENCE_RATIO;
        let steps = if wanted.is_finite() {
            (wanted.ceil() as u64).clamp(1, MAX_REFERENCE_STEPS)
        } else {
            1
        };
        let dt = h / steps as f64;
        let mut s = *start;
        for j in 0..steps {
            self.rk.step(cl, t + j as f64 * dt, dt, &mut s);
            cl.clamp_estimates(&mut s);
        }
        let se = cl.layout.slow_end;
        let scale = s[..se].iter().fold(SCALE_FLOOR, |a, v| a.max(v.abs()));
        let off = (0..se).fold(0.0f64, |a, i| a.max((s[i] - got[i]).abs()));
        Deviation {
            relative: off / scale,
            reference_dt: dt,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::multirate::{MacroStep, Multirate};
    use crate::model::{Model, ModelSpec};

    /// On paper case 1 the first long macro step after start-up (the one-off switch from
    /// the careful settings) is within 1e-7 of RK4 and the next one within 1e-9, and a
    /// deliberately wrong step (the plant state perturbed by 1e-4 of its size) is seen
    /// as such.
    #[test]
    fn paper_step_passes_and_a_wrong_one_fails() {
        let model = Model::new(&ModelSpec::paper(1).unwrap()).unwrap();
        let cl = ClosedLoop::new(&model, 20.0);
        let mut mr = Multirate::new(&cl);
        let mut s = cl.initial_state();
        let careful = MacroStep {
            h: 2e-4,
            ratio: 0.25,
            correctors: 1,
        };
        for i in 0..2000 {
            mr.step(&cl, i as f64 * 2e-4, careful, &mut s);
            cl.clamp_estimates(&mut s);
        }
        let t = 0.4;
        let start = s;
        let step = MacroStep {
            h: 1e-3,
            ratio: 2.7,
            correctors: 1,
        };
        mr.step(&cl, t, step, &mut s);
        cl.clamp_estimates(&mut s);
        let mut check = StepCheck::new(&cl);
        let d = check.deviation(&cl, t, 1e-3, &start, &s);
        assert!(d.relative < 1e-7, "{d:?}");
        let (t2, start2) = (t + 1e-3, s);
        let mut s2 = s;
        mr.step(&cl, t2, step, &mut s2);
        cl.clamp_estimates(&mut s2);
        let d2 = check.deviation(&cl, t2, 1e-3, &start2, &s2);
        assert!(d2.relative < 1e-9, "{d2:?}");
        assert!(d.reference_dt <= 1.1e-5 && d.reference_dt > 5e-6, "{d:?}");
        let mut wrong = s;
        wrong[0] *= 1.0 + 1e-4;
        let bad = check.deviation(&cl, t, 1e-3, &start, &wrong);
        assert!(bad.relative > 5e-5, "{bad:?}");
    }
}
