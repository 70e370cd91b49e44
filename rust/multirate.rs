//! A multirate integrator built for the stiffness of this loop.
//!
//! The step limit of plain RK4 comes from one fast, lightly damped mode of the adaptation
//! loop (x̃ with ω̂, θ̂, σ̂), at `ω_f ≈ √(Γ bᵀPb (u_ad² + ‖x‖∞² + 1))` rad/s — about
//! 48 000 rad/s in the paper cases for the whole run. That mode lives entirely in the
//! cheap controller half of the state; the expensive plant half (trigonometric
//! nonlinearity, unmodeled block) is slow. So each macro step `H`:
//!
//! 1. **predict** the plant over `H` with RK4, the coupling signal `c` (`ua` or `u_ad`)
//!    extrapolated from the previous macro step;
//! 2. **sub-step** the controller with RK4 at `h ≈ ratio/ω_f`, reading the plant state
//!    from the cubic Hermite interpolant of the predicted plant trajectory;
//! 3. **correct** the plant over `H` with RK4, now feeding it `c` at `0, H/2, H` from the
//!    sub-stepped controller; optionally repeat 2–3.
//!
//! The start-up transient excites the fast mode hard, and how much the integrator damps
//! it there moves the cost; so the first `startup_time` seconds (and the same span after
//! a step of the reference) use a small macro step, a small `ratio` and an extra corrector
//! pass. Afterwards heavy numerical damping of that mode costs next to nothing in `J`.
//! Within a macro step the reference is read from its cubic Hermite interpolant between
//! `r(t)` and the left limit `r(t + H⁻)`, so a jump of `r` takes effect exactly at the
//! step boundary it falls on.

use crate::closed_loop::{ClosedLoop, State, MAX_STATE};
use crate::plant::{dot, MAX_N};

/// Settings of the multirate integrator (times in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultirateSettings {
    /// Plant (slow) macro step after start-up.
    pub macro_step: f64,
    /// Controller sub-step target `h · ω_f` after start-up (RK4 is stable up to 2.8).
    pub ratio: f64,
    /// Corrector passes after start-up (≥ 1).
    pub correctors: u32,
    /// Macro step during start-up.
    pub startup_step: f64,
    /// `h · ω_f` during start-up.
    pub startup_ratio: f64,
    /// Corrector passes during start-up.
    pub startup_correctors: u32,
    /// Length of the careful phase; `None` = `10 / |Re p|` of the slowest pole of `Am`.
    pub startup_time: Option<f64>,
}

impl Default for MultirateSettings {
    fn default() -> Self {
        MultirateSettings {
            macro_step: 1e-3,
            ratio: 2.5,
            correctors: 1,
            startup_step: 1e-4,
            startup_ratio: 0.25,
            startup_correctors: 1,
            startup_time: None,
        }
    }
}

/// Most controller sub-steps in one macro step; a run needing more is far outside any
/// sensible regime and is left to the divergence check.
const MAX_SUBSTEPS: u64 = 1 << 16;

/// Sub-step budget and coupling constants precomputed from the model.
#[derive(Debug, Clone)]
pub struct Multirate {
    /// `Γ · bᵀPb`.
    gamma_bpb: f64,
    /// A bound on the other fast rates (spectral radius of `Am`, filter and lag poles).
    base_rate: f64,
    /// Coupling values at `−H, −H/2, 0` of the previous macro step of length `prev_h`.
    history: Option<(f64, [f64; 3])>,
    k: [State; 4],
    tmp: State,
    slow_start: State,
    slow_rate_start: State,
    slow_rate_end: State,
}

/// Per-step options chosen by the caller (careful phase or not).
#[derive(Debug, Clone, Copy)]
pub struct MacroStep {
    pub h: f64,
    pub ratio: f64,
    pub correctors: u32,
}

/// What a macro step reports back.
#[derive(Debug, Clone, Copy, Default)]
pub struct MacroOutcome {
    /// Controller sub-steps taken (all passes).
    pub substeps: u64,
    /// Largest |u| seen at the sub-step ends of the last pass.
    pub peak_u: f64,
}

impl Multirate {
    /// Prepares the integrator for `cl`'s model.
    pub fn new(cl: &ClosedLoop<'_>) -> Self {
        let m = cl.model;
        let n = m.plant.n;
        let bpb = dot(&m.plant.b[..n], &m.l1.pb[..n]);
        let mut am_norm = 0.0f64;
        for i in 0..n {
            let row: f64 = m.l1.am[i][..n].iter().map(|v| v.abs()).sum();
            am_norm = am_norm.max(row);
        }
        let lag = match m.plant.channel {
            crate::plant::InputChannel::Lag { omega_a } => omega_a,
            _ => 0.0,
        };
        Multirate {
            gamma_bpb: m.l1.gamma * bpb.abs(),
            base_rate: am_norm + lag,
            history: None,
            k: [[0.0; MAX_STATE]; 4],
            tmp: [0.0; MAX_STATE],
            slow_start: [0.0; MAX_STATE],
            slow_rate_start: [0.0; MAX_STATE],
            slow_rate_end: [0.0; MAX_STATE],
        }
    }

    /// Forgets the coupling history (after a jump in the inputs).
    pub fn reset(&mut self) {
        self.history = None;
    }

    /// The fast rate estimate `ω_f` (rad/s) at state `s`.
    fn fast_rate(&self, cl: &ClosedLoop<'_>, s: &State) -> f64 {
        let n = cl.layout.n;
        let u_ad = cl.u_ad(s);
        let x_inf = s[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // The filter pole k·ω̂ grows with the gain; count it too.
        let filter = cl.k * cl.model.l1.omega_set.upper();
        (self.gamma_bpb * (u_ad * u_ad + x_inf * x_inf + 1.0)).sqrt() + self.base_rate + filter
    }

    /// Advances the whole loop state `s` from `t` by `step.h`.
    pub fn step(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        step: MacroStep,
        s: &mut State,
    ) -> MacroOutcome {
        let h = step.h;
        let l = cl.layout;
        let n = l.n;
        let (se, dim) = (l.slow_end, l.dim);

        let c0 = cl.coupling(s);
        // The reference is smooth on the macro step: interpolate it like the plant.
        let (ra, dra) = cl.model.reference.eval(t);
        let (rb, drb) = cl.model.reference.eval_left(t + h);
        let r_ends = [ra, dra, rb, drb];
        self.slow_start[..se].copy_from_slice(&s[..se]);
        cl.slow_rhs(t, s, c0, &mut self.slow_rate_start);

        // Extrapolate the coupling over the new step from the last one (quadratic through
        // its values at −H, −H/2, 0), or hold it when there is no usable history.
        let mut coupling = match self.history {
            Some((ph, [a, b, _])) if ph == h => {
                [c0, a - 3.0 * b + 3.0 * c0, 3.0 * a - 8.0 * b + 6.0 * c0]
            }
            _ => [c0, c0, c0],
        };

        let fast_start: State = *s;
        let mut substeps = (h * self.fast_rate(cl, s) / step.ratio).ceil() as u64;
        substeps = substeps.clamp(2, MAX_SUBSTEPS);
        substeps += substeps % 2;
        let hf = h / substeps as f64;

        let mut out = MacroOutcome::default();
        // Plant predictor.
        self.slow_rk4(cl, t, h, coupling, s);
        for _ in 0..step.correctors.max(1) {
            cl.slow_rhs(t + h, s, coupling[2], &mut self.slow_rate_end);
            // Controller sub-steps over the plant's Hermite interpolant.
            let slow_end_state: State = *s;
            s[se..dim].copy_from_slice(&fast_start[se..dim]);
            let mut peak = 0.0f64;
            let mut x_prev = self.hermite(n, 0.0, h, &slow_end_state);
            let mut r_prev = r_ends[0];
            let mid = substeps / 2;
            for j in 0..substeps {
                let tm = (j as f64 + 0.5) * hf / h;
                let t1 = (j + 1) as f64 * hf / h;
                let xm = self.hermite(n, tm, h, &slow_end_state);
                let x1 = self.hermite(n, t1, h, &slow_end_state);
                let rm = interpolate(tm, h, r_ends);
                let r1 = interpolate(t1, h, r_ends);
                self.fast_rk4(
                    cl,
                    hf,
                    [&x_prev[..n], &xm[..n], &x1[..n]],
                    [r_prev, rm, r1],
                    s,
                );
                peak = peak.max((cl.u_ad(s) - dot(&cl.model.plant.km[..n], &x1[..n])).abs());
                if j + 1 == mid {
                    coupling[1] = cl.coupling(s);
                }
                x_prev = x1;
                r_prev = r1;
            }
            coupling[2] = cl.coupling(s);
            out.substeps += substeps;
            out.peak_u = peak;
            // Plant corrector with the sub-stepped coupling (it touches only the slow block,
            // so the controller state just computed stays in place).
            s[..se].copy_from_slice(&self.slow_start[..se]);
            self.slow_rk4(cl, t, h, coupling, s);
        }
        self.history = Some((h, coupling));
        out
    }

    /// Classical RK4 on the slow block with the coupling given at `t, t+h/2, t+h`;
    /// `s[..slow_end]` holds the start state and receives the result. The first stage is
    /// the start rate, computed once per macro step.
    fn slow_rk4(&mut self, cl: &ClosedLoop<'_>, t: f64, h: f64, c: [f64; 3], s: &mut State) {
        let se = cl.layout.slow_end;
        let half = 0.5 * h;
        let [_, k2, k3, k4] = &mut self.k;
        let k1 = &self.slow_rate_start;
        let tmp = &mut self.tmp;
        for i in 0..se {
            tmp[i] = s[i] + half * k1[i];
        }
        cl.slow_rhs(t + half, tmp, c[1], k2);
        for i in 0..se {
            tmp[i] = s[i] + half * k2[i];
        }
        cl.slow_rhs(t + half, tmp, c[1], k3);
        for i in 0..se {
            tmp[i] = s[i] + h * k3[i];
        }
        cl.slow_rhs(t + h, tmp, c[2], k4);
        let sixth = h / 6.0;
        for i in 0..se {
            s[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }

    /// The plant state at `θ = τ/H ∈ [0, 1]` of the macro step from the cubic Hermite
    /// interpolant of its end values and rates.
    #[inline]
    fn hermite(&self, n: usize, theta: f64, h: f64, end: &State) -> [f64; MAX_N] {
        let w = hermite_weights(theta, h);
        let mut x = [0.0; MAX_N];
        for i in 0..n {
            x[i] = w[0] * self.slow_start[i]
                + w[1] * self.slow_rate_start[i]
                + w[2] * end[i]
                + w[3] * self.slow_rate_end[i];
        }
        x
    }

    /// One RK4 sub-step of the fast block by `hf`, with the plant state and reference
    /// given at the start, middle and end of the sub-step.
    #[inline]
    fn fast_rk4(
        &mut self,
        cl: &ClosedLoop<'_>,
        hf: f64,
        x: [&[f64]; 3],
        r: [f64; 3],
        s: &mut State,
    ) {
        let (se, dim) = (cl.layout.slow_end, cl.layout.dim);
        let half = 0.5 * hf;
        let [k1, k2, k3, k4] = &mut self.k;
        let tmp = &mut self.tmp;
        cl.fast_rhs(s, x[0], r[0], k1);
        for i in se..dim {
            tmp[i] = s[i] + half * k1[i];
        }
        cl.fast_rhs(tmp, x[1], r[1], k2);
        for i in se..dim {
            tmp[i] = s[i] + half * k2[i];
        }
        cl.fast_rhs(tmp, x[1], r[1], k3);
        for i in se..dim {
            tmp[i] = s[i] + hf * k3[i];
        }
        cl.fast_rhs(tmp, x[2], r[2], k4);
        let sixth = hf / 6.0;
        for i in se..dim {
            s[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

/// The cubic Hermite interpolant of `[y₀, ẏ₀, y₁, ẏ₁]` at `θ` on an interval of length `h`.
#[inline]
fn interpolate(theta: f64, h: f64, ends: [f64; 4]) -> f64 {
    let w = hermite_weights(theta, h);
    w[0] * ends[0] + w[1] * ends[1] + w[2] * ends[2] + w[3] * ends[3]
}

/// Cubic Hermite basis at `θ` for an interval of length `h`, as weights of
/// `(y₀, ẏ₀, y₁, ẏ₁)`.
#[inline]
fn hermite_weights(theta: f64, h: f64) -> [f64; 4] {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        (t3 - 2.0 * t2 + theta) * h,
        -2.0 * t3 + 3.0 * t2,
        (t3 - t2) * h,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::{paper_system, PAPER_REFERENCE_PARAMS};
    use crate::model::{IntegratorSpec, Model, ModelSpec};
    use crate::schedule::GainSchedule;
    use crate::simulate::simulate;

    fn cost(case: u32, t_end: f64, integrator: IntegratorSpec, dt: f64, g: &GainSchedule) -> f64 {
        let mut spec = ModelSpec::paper(case).unwrap();
        spec.t_end = t_end;
        spec.dt = dt;
        spec.integrator = integrator;
        simulate(&Model::new(&spec).unwrap(), g, false, None)
            .unwrap()
            .metrics
            .cost
    }

    /// Default settings with the start-up sub-step ratio scaled by `scale`: the start-up
    /// transient is where the scheme's error in `J` comes from.
    fn settings(scale: f64) -> IntegratorSpec {
        let d = MultirateSettings::default();
        IntegratorSpec::Multirate(MultirateSettings {
            startup_ratio: d.startup_ratio * scale,
            ..d
        })
    }

    #[test]
    fn agrees_with_fine_rk4_and_converges() {
        let fuzzy = GainSchedule::Fuzzy(Box::new(paper_system(&PAPER_REFERENCE_PARAMS).unwrap()));
        for (case, g) in [
            (1, &GainSchedule::Fixed),
            (2, &GainSchedule::Fixed),
            (1, &fuzzy),
        ] {
            let reference = cost(case, 1.0, IntegratorSpec::Rk4, 2.5e-6, g);
            let errs: Vec<f64> = [4.0, 2.0, 1.0]
                .iter()
                .map(|&k| ((cost(case, 1.0, settings(k), 1e-5, g) - reference) / reference).abs())
                .collect();
            assert!(errs[2] < 1e-7, "case {case}: default error {:e}", errs[2]);
            assert!(
                errs[1] < errs[0] && errs[2] < errs[1],
                "case {case}: no convergence {errs:?}"
            );
        }
    }

    #[test]
    fn flags_case3_fixed_gain_as_diverging() {
        let mut spec = ModelSpec::paper(3).unwrap();
        spec.integrator = settings(0.2);
        let out = simulate(
            &Model::new(&spec).unwrap(),
            &GainSchedule::Fixed,
            false,
            None,
        )
        .unwrap();
        let t = out.t_diverged.expect("diverges");
        assert!(out.diverged && t > 0.05 && t < 0.2, "t_div = {t}");
        assert!(out.metrics.cost.is_finite());
    }
}
