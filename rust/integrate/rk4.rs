//! The classical fourth-order Runge–Kutta method with a fixed step (docs/MODEL.md §6's reference).

use super::system::System;

/// Stage buffers for RK4 on states of up to `N` entries; reused across steps so stepping
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct Rk4<const N: usize> {
    k1: [f64; N],
    k2: [f64; N],
    k3: [f64; N],
    k4: [f64; N],
    tmp: [f64; N],
}

impl<const N: usize> Default for Rk4<N> {
    fn default() -> Self {
        Rk4 {
            k1: [0.0; N],
            k2: [0.0; N],
            k3: [0.0; N],
            k4: [0.0; N],
            tmp: [0.0; N],
        }
    }
}

impl<const N: usize> Rk4<N> {
    /// Advances `y` from `t` to `t + h` in place. `sys.dim()` must be ≤ `N`.
    #[inline]
    pub fn step<S: System>(&mut self, sys: &S, t: f64, h: f64, y: &mut [f64; N]) {
        let d = sys.dim();
        let half = 0.5 * h;
        sys.rhs(t, y, &mut self.k1);
        for i in 0..d {
            self.tmp[i] = y[i] + half * self.k1[i];
        }
        sys.rhs(t + half, &self.tmp, &mut self.k2);
        for i in 0..d {
            self.tmp[i] = y[i] + half * self.k2[i];
        }
        sys.rhs(t + half, &self.tmp, &mut self.k3);
        for i in 0..d {
            self.tmp[i] = y[i] + h * self.k3[i];
        }
        sys.rhs(t + h, &self.tmp, &mut self.k4);
        let sixth = h / 6.0;
        for i in 0..d {
            y[i] += sixth * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Damped oscillator ẏ₁ = y₂, ẏ₂ = −ω² y₁ − 2ζω y₂ with a closed-form solution.
    struct Oscillator {
        w: f64,
        z: f64,
    }

    impl System for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -self.w * self.w * y[0] - 2.0 * self.z * self.w * y[1];
        }
    }

    fn exact(o: &Oscillator, t: f64) -> f64 {
        // y(0) = 1, ẏ(0) = 0, underdamped.
        let wd = o.w * (1.0 - o.z * o.z).sqrt();
        let s = o.z * o.w;
        (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin())
    }

    fn error(o: &Oscillator, h: f64, t_end: f64) -> f64 {
        let mut rk = Rk4::<2>::default();
        let mut y = [1.0, 0.0];
        let n = (t_end / h).round() as usize;
        for i in 0..n {
            rk.step(o, i as f64 * h, h, &mut y);
        }
        (y[0] - exact(o, t_end)).abs()
    }

    #[test]
    fn fourth_order_convergence() {
        let o = Oscillator { w: 3.0, z: 0.2 };
        let e1 = error(&o, 0.02, 2.0);
        let e2 = error(&o, 0.01, 2.0);
        let e3 = error(&o, 0.005, 2.0);
        let r1 = e1 / e2;
        let r2 = e2 / e3;
        assert!((r1 - 16.0).abs() < 1.0, "ratio {r1}");
        assert!((r2 - 16.0).abs() < 0.6, "ratio {r2}");
    }

    /// A time-dependent right-hand side checks the stage times: ẏ = cos t, y = sin t.
    struct Forced;
    impl System for Forced {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = t.cos();
        }
    }

    #[test]
    fn stage_times_are_right() {
        let mut rk = Rk4::<1>::default();
        let mut y = [0.0];
        let h = 0.05;
        for i in 0..40 {
            rk.step(&Forced, i as f64 * h, h, &mut y);
        }
        assert!((y[0] - 2.0f64.sin()).abs() < 1e-7);
    }
}
