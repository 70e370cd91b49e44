//! The input delay on the multirate scheme: the history of the control `u` at the
//! controller's sub-step ends, read back at `t − τ`.
//!
//! With a lag channel the delayed input enters only the lag state `ua`, which lives in the
//! controller half; so the history is recorded where `u` is computed, at the end of every
//! sub-step of the last pass of a macro step (a step that is passed again first forgets
//! what its earlier pass recorded). The sub-steps are not uniform across macro steps, so
//! the delayed value is the cubic Lagrange interpolant through the four recorded points
//! around `t − τ`: accurate to `O(h_f⁴)` on sub-steps `h_f` ≤ τ/2 (the step asks for
//! that many), the order of the sub-step RK4 and of RK4's Hermite delay line
//! (`integrate::delay`). Before `t = 0` the input is 0.

use std::collections::VecDeque;

/// Recorded `(t, u)` pairs, oldest first, pruned to what `t − τ` can still reach.
#[derive(Debug, Clone)]
pub struct InputHistory {
    tau: f64,
    t: VecDeque<f64>,
    u: VecDeque<f64>,
}

impl InputHistory {
    /// An empty history for delay `tau > 0` (s).
    pub fn new(tau: f64) -> Self {
        InputHistory {
            tau,
            t: VecDeque::new(),
            u: VecDeque::new(),
        }
    }

    /// The delay τ, s.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Whether nothing has been recorded yet.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Appends `u` at time `t` (after every recorded time).
    #[inline]
    pub fn push(&mut self, t: f64, u: f64) {
        self.t.push_back(t);
        self.u.push_back(u);
    }

    /// Forgets the points after `t0` (a pass being repeated), then the points that no
    /// query from `t0` on can reach (keeping three before `t0 − τ`).
    pub fn rewind(&mut self, t0: f64) {
        while self.t.back().is_some_and(|&t| t > t0) {
            self.t.pop_back();
            self.u.pop_back();
        }
        let keep_from = self.t.partition_point(|&t| t < t0 - self.tau);
        for _ in 0..keep_from.saturating_sub(3) {
            self.t.pop_front();
            self.u.pop_front();
        }
    }

    /// `u(t − τ)`: 0 before the start, the cubic through the four points around it
    /// otherwise (fewer at the ends of the record).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let s = t - self.tau;
        let len = self.t.len();
        if !(s >= 0.0) || len == 0 {
            return 0.0;
        }
        // First point after s; the cubic uses two on each side where there are.
        let after = self.t.partition_point(|&ti| ti <= s);
        let width = len.min(4);
        let lo = after.saturating_sub(2).min(len - width);
        let mut v = 0.0;
        for a in lo..lo + width {
            let mut w = 1.0;
            for b in lo..lo + width {
                if a != b {
                    w *= (s - self.t[b]) / (self.t[a] - self.t[b]);
                }
            }
            v += w * self.u[a];
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::InputHistory;

    /// On a non-uniform record the interpolant is exact for cubics, 0 before the start,
    /// and a rewound pass reads only what it recorded again.
    #[test]
    fn exact_on_cubics_over_uneven_steps() {
        let p = |t: f64| 0.3 - t + 2.0 * t * t - 0.7 * t * t * t;
        let tau = 0.05;
        let mut h = InputHistory::new(tau);
        assert_eq!(h.at(1.0), 0.0);
        let mut t = 0.0;
        let mut k = 0;
        while t < 1.0 {
            h.push(t, p(t));
            t += if k % 3 == 0 { 0.004 } else { 0.0013 };
            k += 1;
            if t > 0.06 {
                for q in [t - 0.001, t, t + 0.0005] {
                    assert!((h.at(q) - p(q - tau)).abs() < 1e-13, "t = {q}");
                }
            }
        }
        assert_eq!(h.at(0.04), 0.0);
        h.rewind(0.5);
        h.push(0.5005, 100.0);
        assert!((h.at(0.5005 + tau) - 100.0).abs() < 1e-9);
        assert!((h.at(0.45 + tau) - p(0.45)).abs() < 1e-13);
    }
}
