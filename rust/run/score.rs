//! The objective `J` and the metrics of docs/MODEL.md §5, accumulated sample by sample so that a
//! batch evaluation never has to store a trajectory.

/// The smallest cost of a diverged run (the penalty of one that diverged at `t_end`).
pub const PENALTY_FLOOR: f64 = 1e12;

/// Cost of a run that diverged at `t_div` over horizon `t_end`: finite, and larger the
/// earlier the run blew up.
pub fn divergence_penalty(t_div: f64, t_end: f64) -> f64 {
    PENALTY_FLOOR * (2.0 - (t_div / t_end).clamp(0.0, 1.0))
}

/// Whether a bounded run's cost reaches the penalties of diverged runs, so that it would
/// rank behind some of them (docs/MODEL.md §5.3): such a run is flagged, its `J` is kept.
pub fn above_penalty(cost: f64, diverged: bool) -> bool {
    !diverged && cost >= PENALTY_FLOOR
}

/// Summary of one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Metrics {
    /// `J = Σ γ₁ e(t_k)² + γ₂ u(t_k)²` over the samples, or the divergence penalty.
    pub cost: f64,
    /// `Σ e² · sample_dt` (rectangle rule), in units²·s.
    pub ise: f64,
    /// `Σ |e| · sample_dt`.
    pub iae: f64,
    /// Root mean square of the sampled error.
    pub rms_e: f64,
    /// Largest sampled |e|.
    pub max_abs_e: f64,
    /// Largest sampled |u|.
    pub max_abs_u: f64,
    /// Largest |u| over every integration step.
    pub peak_abs_u: f64,
    /// Total variation `Σ |u_{k+1} − u_k|` of the sampled control.
    pub tv_u: f64,
    /// Range of the gain `k` at the samples.
    pub k_min: f64,
    pub k_max: f64,
    /// Times an estimate had to be clamped back into its set.
    pub clamp_count: u64,
    /// Gain updates at which the fuzzy system fired no rule.
    pub no_rule_count: u64,
    /// Number of gain-schedule updates performed.
    pub gain_updates: u64,
    /// Number of samples taken.
    pub n_samples: u64,
    /// Integration steps taken (macro steps for the multirate scheme).
    pub steps: u64,
    /// Controller sub-steps of the multirate scheme (0 for RK4).
    pub substeps: u64,
    /// Root mean square of the sensor noise on the measured output, `cᵀn(t_k)`, at the
    /// samples (0 without noise): the noise level the controller sees in `e`.
    pub noise_rms: f64,
}

/// Online accumulator of [`Metrics`].
#[derive(Debug, Clone)]
pub struct Scorer {
    gamma1: f64,
    gamma2: f64,
    sample_dt: f64,
    j: f64,
    sum_e2: f64,
    sum_abs_e: f64,
    sum_noise2: f64,
    prev_u: Option<f64>,
    m: Metrics,
}

impl Scorer {
    /// A scorer with weights `γ₁, γ₂` and sampling period `sample_dt` (s).
    pub fn new(gamma1: f64, gamma2: f64, sample_dt: f64) -> Self {
        Scorer {
            gamma1,
            gamma2,
            sample_dt,
            j: 0.0,
            sum_e2: 0.0,
            sum_abs_e: 0.0,
            sum_noise2: 0.0,
            prev_u: None,
            m: Metrics {
                k_min: f64::INFINITY,
                k_max: f64::NEG_INFINITY,
                ..Metrics::default()
            },
        }
    }

    /// Adds one sample of error `e`, control `u` and gain `k`.
    #[inline]
    pub fn sample(&mut self, e: f64, u: f64, k: f64) {
        let e2 = e * e;
        self.j += self.gamma1 * e2 + self.gamma2 * u * u;
        self.sum_e2 += e2;
        self.sum_abs_e += e.abs();
        self.m.max_abs_e = self.m.max_abs_e.max(e.abs());
        self.m.max_abs_u = self.m.max_abs_u.max(u.abs());
        if let Some(p) = self.prev_u {
            self.m.tv_u += (u - p).abs();
        }
        self.prev_u = Some(u);
        self.m.k_min = self.m.k_min.min(k);
        self.m.k_max = self.m.k_max.max(k);
        self.m.n_samples += 1;
    }

    /// Adds the noise `cᵀn` on the measured output at the sample just taken.
    #[inline]
    pub fn sample_noise(&mut self, v: f64) {
        self.sum_noise2 += v * v;
    }

    /// Whether the running cost is still finite.
    #[inline]
    pub fn cost_is_finite(&self) -> bool {
        self.j.is_finite()
    }

    /// Notes |u| at an integration step (for the step-level peak).
    #[inline]
    pub fn step_peak(&mut self, u_abs: f64) {
        if u_abs > self.m.peak_abs_u {
            self.m.peak_abs_u = u_abs;
        }
    }

    /// The metrics; `penalty` replaces the cost of a diverged run.
    pub fn finish(
        mut self,
        penalty: Option<f64>,
        clamps: u64,
        no_rule: u64,
        updates: u64,
        steps: u64,
        substeps: u64,
    ) -> Metrics {
        let ns = self.m.n_samples.max(1) as f64;
        self.m.cost = penalty.unwrap_or(self.j);
        self.m.ise = self.sum_e2 * self.sample_dt;
        self.m.iae = self.sum_abs_e * self.sample_dt;
        self.m.rms_e = (self.sum_e2 / ns).sqrt();
        self.m.noise_rms = (self.sum_noise2 / ns).sqrt();
        self.m.peak_abs_u = self.m.peak_abs_u.max(self.m.max_abs_u);
        if self.m.n_samples == 0 {
            self.m.k_min = 0.0;
            self.m.k_max = 0.0;
        }
        self.m.clamp_count = clamps;
        self.m.no_rule_count = no_rule;
        self.m.gain_updates = updates;
        self.m.steps = steps;
        self.m.substeps = substeps;
        self.m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cost_and_metrics_by_hand() {
        let mut s = Scorer::new(1.0, 1e-3, 0.01);
        s.sample(1.0, 10.0, 20.0);
        s.sample(-0.5, -20.0, 5.0);
        let m = s.finish(None, 0, 0, 0, 0, 0);
        assert!((m.cost - (1.0 + 0.1 + 0.25 + 0.4)).abs() < 1e-15);
        assert!((m.ise - 1.25 * 0.01).abs() < 1e-15);
        assert!((m.iae - 1.5 * 0.01).abs() < 1e-15);
        assert!((m.rms_e - (1.25f64 / 2.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.tv_u, 30.0);
        assert_eq!((m.k_min, m.k_max), (5.0, 20.0));
        assert_eq!(m.max_abs_u, 20.0);
    }

    #[test]
    fn penalty_is_finite_and_ordered() {
        let early = divergence_penalty(0.1, 8.0);
        let late = divergence_penalty(7.0, 8.0);
        assert!(early.is_finite() && late.is_finite() && early > late && late > 1e12);
    }
}
