//! The transport delay at the plant input (`plant.input_delay`, docs/MODEL.md §1): a history
//! of the controller's output `u` and its rate on the RK4 step grid, read back at `t − τ`
//! by cubic Hermite interpolation.
//!
//! Why Hermite: RK4 reads the delayed input at the stage times `t`, `t + h/2`, `t + h`,
//! minus `τ`; the half steps always fall between grid points (and every stage does when
//! `τ` is not a multiple of `h`). A cubic through the values and slopes at the two neighbouring grid
//! points is accurate to `O(h⁴)`, the order of RK4 itself, so the delayed run keeps the
//! integrator's order. Slopes come from the loop's own right-hand side at each grid point
//! (`u̇ = u̇_ad − kmᵀẋ`), not from differences. Before `t = 0` the input is 0.

use super::closed_loop::{ClosedLoop, MAX_STATE};
use super::system::System;
use crate::num::{dot, MAX_N};

/// The history of `u` and `u̇` on the grid `t_j = j·h`, kept for the last `τ/h + 3` points.
#[derive(Debug, Clone)]
pub struct DelayLine {
    tau: f64,
    h: f64,
    u: Vec<f64>,
    du: Vec<f64>,
    /// Grid index of the newest entry plus one (0: empty).
    len: u64,
}

impl DelayLine {
    /// An empty history for delay `tau ≥ h` (s) on steps of `h` (s).
    pub fn new(tau: f64, h: f64) -> Self {
        let cap = (tau / h).ceil() as usize + 3;
        DelayLine {
            tau,
            h,
            u: vec![0.0; cap],
            du: vec![0.0; cap],
            len: 0,
        }
    }

    fn slot(&self, j: u64) -> usize {
        (j % self.u.len() as u64) as usize
    }

    /// Appends `u` and `u̇` at grid index `j` (must be the next index).
    pub fn push(&mut self, j: u64, u: f64, du: f64) {
        debug_assert_eq!(j, self.len, "history is filled in grid order");
        let k = self.slot(j);
        self.u[k] = u;
        self.du[k] = du;
        self.len = j + 1;
    }

    /// The input the plant receives at time `t`: `u(t − τ)`, 0 before the start.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let q = (t - self.tau) / self.h;
        if !(q > 0.0) || self.len == 0 {
            return 0.0;
        }
        let last = self.len - 1;
        let j = q.floor() as u64;
        if j >= last {
            // Only rounding puts q past the newest point (τ ≥ h keeps stages behind it).
            return self.u[self.slot(last)];
        }
        let th = q - j as f64;
        let (a, b) = (self.slot(j), self.slot(j + 1));
        let (t2, t3) = (th * th, th * th * th);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + th;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * self.u[a] + h01 * self.u[b] + self.h * (h10 * self.du[a] + h11 * self.du[b])
    }

    /// Records `u` and `u̇` of state `s` at grid index `j` (time `t`), using the loop's
    /// right-hand side (with the delayed input already in the history) for the rate.
    pub fn record(&mut self, cl: &ClosedLoop<'_>, j: u64, t: f64, s: &[f64]) {
        let mut ds = [0.0; MAX_STATE];
        cl.eval_with_input(t, s, self.at(t), &mut ds);
        let l = &cl.layout;
        let n = l.n;
        let km = &cl.model.plant.km[..n];
        let du_ad = cl.model.l1.filter.output(&ds[l.xi..l.xi + l.xi_len], 0.0);
        let u = cl.control(t, s);
        let mut du = du_ad - dot(km, &ds[..n]);
        if let Some(nz) = &cl.model.signals.noise {
            // The controller differentiates the measured state: ẋ + ṅ.
            let (mut v, mut rate) = ([0.0; MAX_N], [0.0; MAX_N]);
            nz.value_rate(t, &mut v, &mut rate);
            du -= dot(km, &rate[..n]);
        }
        self.push(j, u, du);
    }

    /// The coupling signal [`ClosedLoop::slow_rhs`] reads at time `t` when the input is
    /// delayed: the lag state for a lag channel, else `u(t − τ) + kmᵀx`.
    pub fn coupling(&self, cl: &ClosedLoop<'_>, t: f64, s: &[f64]) -> f64 {
        match cl.layout.ua {
            Some(i) => s[i],
            None => {
                let x = cl.measured(t, s);
                self.at(t) + dot(&cl.model.plant.km[..cl.layout.n], &x[..cl.layout.n])
            }
        }
    }
}

/// The closed loop whose plant reads its input from a [`DelayLine`].
pub struct DelayedLoop<'a, 'b> {
    pub cl: &'b ClosedLoop<'a>,
    pub line: &'b DelayLine,
}

impl System for DelayedLoop<'_, '_> {
    fn dim(&self) -> usize {
        self.cl.layout.dim
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.cl.eval_with_input(t, y, self.line.at(t), dy);
    }
}

#[cfg(test)]
mod tests {
    use super::DelayLine;

    /// The interpolant reproduces a cubic exactly and is 0 before the start.
    #[test]
    fn hermite_is_exact_on_cubics() {
        let p = |t: f64| 1.0 + t - 2.0 * t * t + 0.5 * t * t * t;
        let dp = |t: f64| 1.0 - 4.0 * t + 1.5 * t * t;
        let (h, tau) = (0.1, 0.25);
        let mut line = DelayLine::new(tau, h);
        assert_eq!(line.at(1.0), 0.0);
        line.push(0, p(0.0), dp(0.0));
        assert_eq!(line.at(0.2), 0.0);
        for j in 1..40u64 {
            let t = j as f64 * h;
            line.push(j, p(t), dp(t));
            // What an RK4 step from t reads: stages at t, t + h/2, t + h, minus τ.
            for frac in [0.0, 0.5, 1.0] {
                let q = t + frac * h;
                if q - tau > 0.0 {
                    let got = line.at(q);
                    assert!((got - p(q - tau)).abs() < 1e-12, "t = {q}: {got}");
                }
            }
        }
    }
}
