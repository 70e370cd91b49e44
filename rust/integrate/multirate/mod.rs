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
//!
//! The settings (`H`, `ratio`, correctors, start-up) are part of the model:
//! [`crate::model::MultirateSettings`].

pub mod check;
mod fast_block;
mod history;
#[cfg(test)]
mod tests;

use fast_block::{Compact, FastBlock, Inputs};
use history::InputHistory;

use crate::integrate::closed_loop::{by_order, ClosedLoop, State, MAX_STATE};
use crate::integrate::stiffness::{AmRate, Stiffness};
use crate::num::MAX_N;

/// Most controller sub-steps in one macro step; a run needing more is far outside any
/// sensible regime and is left to the divergence check.
const MAX_SUBSTEPS: u64 = 1 << 16;

/// Sub-step budget and coupling constants precomputed from the model.
#[derive(Debug, Clone)]
pub struct Multirate {
    /// The estimate `ω_f` of the fast mode's rate (docs/MODEL.md §6.3).
    stiffness: Stiffness,
    /// Coupling values at `−H, −H/2, 0` of the previous macro step of length `prev_h`.
    history: Option<(f64, [f64; 3])>,
    k: [State; 4],
    tmp: State,
    slow_start: State,
    slow_rate_start: State,
    slow_rate_end: State,
    /// The control's history when the plant input is delayed (`plant.input_delay > 0`).
    delay: Option<InputHistory>,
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
        Multirate {
            stiffness: Stiffness::new(cl, AmRate::RowSum),
            history: None,
            k: [[0.0; MAX_STATE]; 4],
            tmp: [0.0; MAX_STATE],
            slow_start: [0.0; MAX_STATE],
            slow_rate_start: [0.0; MAX_STATE],
            slow_rate_end: [0.0; MAX_STATE],
            delay: (cl.model.plant.input_delay > 0.0)
                .then(|| InputHistory::new(cl.model.plant.input_delay)),
        }
    }

    /// Forgets the coupling history (after a jump in the inputs).
    pub fn reset(&mut self) {
        self.history = None;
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
        let wanted = h * self.stiffness.rate(cl, s) / step.ratio;
        // Rounded up without a call to `ceil` (not an instruction on baseline x86-64). A
        // non-finite rate (a diverging state) gets the minimum; the divergence check after
        // the step ends the run.
        let mut substeps = if wanted.is_finite() {
            let w = wanted.min(MAX_SUBSTEPS as f64);
            let whole = w as u64;
            whole + u64::from((whole as f64) < w)
        } else {
            0
        };
        if let Some(hist) = self.delay.as_mut() {
            // Sub-steps of at most τ/2, so that every delayed value a stage reads is
            // already recorded; and the start of the record.
            let per_tau = 2.0 * h / hist.tau();
            substeps = substeps.max(per_tau as u64 + u64::from((per_tau as u64 as f64) < per_tau));
            if hist.is_empty() {
                hist.push(t, cl.control(t, s));
            }
        }
        substeps = substeps.clamp(2, MAX_SUBSTEPS);
        substeps += substeps % 2;

        let mut out = MacroOutcome::default();
        // Plant predictor.
        self.slow_rk4(cl, t, h, coupling, s);
        for _ in 0..step.correctors.max(1) {
            cl.slow_rhs(t + h, s, coupling[2], &mut self.slow_rate_end);
            // Controller sub-steps over the plant's Hermite interpolant.
            s[se..dim].copy_from_slice(&fast_start[se..dim]);
            if let Some(hist) = self.delay.as_mut() {
                hist.rewind(t);
            }
            let (peak, c_mid) = self.pass(cl, t, h, substeps, r_ends, s);
            coupling[1] = c_mid;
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

    /// Power-basis coefficients in `θ ∈ [0, 1]` of the plant's cubic Hermite interpolant
    /// over a macro step of length `h`, from `slow_start` and its rate to `end[..N]` and
    /// `slow_rate_end`. Evaluated by Horner's rule, cheaper than the Hermite basis at the
    /// two new points of every sub-step.
    fn plant_coefficients<const N: usize>(&self, h: f64, end: &State) -> [[f64; 4]; N] {
        std::array::from_fn(|i| {
            hermite_coefficients(
                [
                    self.slow_start[i],
                    self.slow_rate_start[i],
                    end[i],
                    self.slow_rate_end[i],
                ],
                h,
            )
        })
    }

    /// Sub-steps the controller over one macro step (see [`Multirate::fast_pass`]), on the
    /// compact block of `fast_block` when the model has its shape.
    fn pass(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        h: f64,
        substeps: u64,
        r_ends: [f64; 4],
        s: &mut State,
    ) -> (f64, f64) {
        let compact = match (cl.layout.n, cl.layout.ua.is_some()) {
            (1, true) => self.compact_any::<1, true, 6>(cl, t, h, substeps, r_ends, s),
            (2, true) => self.compact_any::<2, true, 7>(cl, t, h, substeps, r_ends, s),
            (3, true) => self.compact_any::<3, true, 8>(cl, t, h, substeps, r_ends, s),
            (4, true) => self.compact_any::<4, true, 9>(cl, t, h, substeps, r_ends, s),
            (1, false) => self.compact_any::<1, false, 5>(cl, t, h, substeps, r_ends, s),
            (2, false) => self.compact_any::<2, false, 6>(cl, t, h, substeps, r_ends, s),
            (3, false) => self.compact_any::<3, false, 7>(cl, t, h, substeps, r_ends, s),
            (4, false) => self.compact_any::<4, false, 8>(cl, t, h, substeps, r_ends, s),
            _ => None,
        };
        compact.unwrap_or_else(|| {
            by_order!(cl.layout.n, fast_pass, self, cl, t, h, substeps, r_ends, s)
        })
    }

    /// [`Multirate::compact_pass`] in canonical form if the model has it, else general.
    fn compact_any<const N: usize, const LAG: bool, const F: usize>(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        h: f64,
        substeps: u64,
        r_ends: [f64; 4],
        s: &mut State,
    ) -> Option<(f64, f64)> {
        self.compact_pass::<N, LAG, true, F>(cl, t, h, substeps, r_ends, s)
            .or_else(|| self.compact_pass::<N, LAG, false, F>(cl, t, h, substeps, r_ends, s))
    }

    /// [`Multirate::fast_pass`] on the compact block, or `None` (nothing touched) when the
    /// model does not have its shape.
    fn compact_pass<const N: usize, const LAG: bool, const CANON: bool, const F: usize>(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        h: f64,
        substeps: u64,
        r_ends: [f64; 4],
        s: &mut State,
    ) -> Option<(f64, f64)> {
        let block = FastBlock::<N, LAG, CANON, F>::new(cl)?;
        let se = cl.layout.slow_end;
        let xc = self.plant_coefficients::<N>(h, s);
        let rc = hermite_coefficients(r_ends, h);
        let (km, pb, kg) = (&cl.model.plant.km, &cl.model.l1.pb, cl.model.l1.kg);
        let mut hist = self.delay.take();
        // The block reads the measured state: the plant's interpolant plus the noise. A
        // macro step never crosses a hold instant of the noise, so over it the noise is
        // `g + off·e^{−θh/τ}`; the decay is carried along the half-sub-step grid by one
        // multiplication per point (equal to the closed form to rounding).
        let (mut ng, mut noff) = ([0.0; MAX_N], [0.0; MAX_N]);
        let noise = cl.model.signals.noise.as_ref().map(|nz| {
            let tau = nz.segment(t, &mut ng, &mut noff);
            (-0.5 * h / (substeps as f64 * tau)).exp()
        });
        let at = |theta: f64, decay: f64, hist: &Option<InputHistory>| {
            let mut x: [f64; N] = std::array::from_fn(|i| horner(&xc[i], theta));
            if noise.is_some() {
                for i in 0..N {
                    x[i] += ng[i] + noff[i] * decay;
                }
            }
            let (mut km_x, mut pb_x, mut x_inf) = (0.0, 0.0, 0.0f64);
            for i in 0..N {
                km_x += km[i] * x[i];
                pb_x += pb[i] * x[i];
                x_inf = x_inf.max(x[i].abs());
            }
            Inputs {
                km_x,
                pb_x,
                x_inf,
                kg_r: kg * horner(&rc, theta),
                u_in: hist.as_ref().map_or(0.0, |hs| hs.at(t + theta * h)),
            }
        };
        let mut f: Compact<F> = s[se..se + F].try_into().expect("F fast states");
        let inv = 1.0 / substeps as f64;
        let hf = h * inv;
        let mid = substeps / 2;
        let (mut peak, mut c_mid) = (0.0f64, 0.0);
        let q = noise.unwrap_or(1.0);
        let mut decay = 1.0;
        let mut p_prev = at(0.0, decay, &hist);
        let mut j = 0.0f64;
        for step in 1..=substeps {
            let dm = decay * q;
            decay = dm * q;
            let pm = at((j + 0.5) * inv, dm, &hist);
            let p1 = at((j + 1.0) * inv, decay, &hist);
            block.rk4(hf, [&p_prev, &pm, &p1], &mut f);
            let u = block.u_ad(&f) - p1.km_x;
            peak = peak.max(u.abs());
            if let Some(hs) = hist.as_mut() {
                hs.push(t + (j + 1.0) * inv * h, u);
            }
            if step == mid {
                c_mid = block.coupling(&f);
            }
            p_prev = p1;
            j += 1.0;
        }
        self.delay = hist;
        s[se..se + F].copy_from_slice(&f);
        Some((peak, c_mid))
    }

    /// Sub-steps the controller over one macro step of length `h`, reading the plant
    /// from the cubic Hermite interpolant of `slow_start` (with its rate) and `s[..n]`
    /// (with `slow_rate_end`); `s[slow_end..]` holds the controller start state and
    /// receives its end state. Returns the largest |u| at the sub-step ends and the
    /// coupling signal at the middle of the step.
    ///
    /// Monomorphised per plant order: this loop is where the scheme spends its time.
    fn fast_pass<const N: usize>(
        &mut self,
        cl: &ClosedLoop<'_>,
        t: f64,
        h: f64,
        substeps: u64,
        r_ends: [f64; 4],
        s: &mut State,
    ) -> (f64, f64) {
        let xc = self.plant_coefficients::<N>(h, s);
        let rc = hermite_coefficients(r_ends, h);
        let km: [f64; N] = cl.model.plant.km[..N].try_into().expect("km has n entries");
        let inv = 1.0 / substeps as f64;
        let mid = substeps / 2;
        let (mut peak, mut c_mid) = (0.0f64, 0.0);
        let signals = &cl.model.signals;
        // The measured state at `θ`: the plant's interpolant plus the noise.
        let at = |theta: f64| {
            let x: [f64; N] = std::array::from_fn(|i| horner(&xc[i], theta));
            signals.measured(t + theta * h, &x)
        };
        let mut x_prev: [f64; N] = at(0.0);
        let mut r_prev = rc[0];
        let mut j = 0.0f64;
        let mut hist = self.delay.take();
        let delayed = |hist: &Option<InputHistory>, theta: f64| {
            hist.as_ref().map(|hs: &InputHistory| hs.at(t + theta * h))
        };
        let mut u_prev = delayed(&hist, 0.0);
        for step in 1..=substeps {
            let tm = (j + 0.5) * inv;
            let t1 = (j + 1.0) * inv;
            let xm = at(tm);
            let x1 = at(t1);
            let rm = horner(&rc, tm);
            let r1 = horner(&rc, t1);
            let (um, u1) = (delayed(&hist, tm), delayed(&hist, t1));
            let u_in = u_prev.map(|a| [a, um.unwrap_or(0.0), u1.unwrap_or(0.0)]);
            self.fast_rk4::<N>(cl, h * inv, [&x_prev, &xm, &x1], [r_prev, rm, r1], u_in, s);
            let mut u = cl.u_ad(s);
            for i in 0..N {
                u -= km[i] * x1[i];
            }
            peak = peak.max(u.abs());
            if let Some(hs) = hist.as_mut() {
                hs.push(t + t1 * h, u);
            }
            u_prev = u1;
            if step == mid {
                c_mid = cl.coupling(s);
            }
            x_prev = x1;
            r_prev = r1;
            j += 1.0;
        }
        self.delay = hist;
        (peak, c_mid)
    }

    /// One RK4 sub-step of the fast block by `hf`, with the plant state and reference
    /// given at the start, middle and end of the sub-step; `u_in`, when given, is the
    /// delayed plant input there, which drives the lag state instead of `u`.
    #[inline(always)]
    fn fast_rk4<const N: usize>(
        &mut self,
        cl: &ClosedLoop<'_>,
        hf: f64,
        x: [&[f64; N]; 3],
        r: [f64; 3],
        u_in: Option<[f64; 3]>,
        s: &mut State,
    ) {
        let (se, dim) = (cl.layout.slow_end, cl.layout.dim);
        let half = 0.5 * hf;
        let [k1, k2, k3, k4] = &mut self.k;
        let tmp = &mut self.tmp;
        let lag = match (cl.layout.ua, cl.model.plant.channel) {
            (Some(i), crate::model::plant::InputChannel::Lag { omega_a }) => Some((i, omega_a)),
            _ => None,
        };
        let delayed = |k: &mut State, st: &State, stage: usize| {
            if let (Some(u), Some((i, w))) = (u_in, lag) {
                k[i] = w * (u[stage] - st[i]);
            }
        };
        cl.fast_rhs_n::<N>(s, x[0], r[0], k1);
        delayed(k1, s, 0);
        for i in se..dim {
            tmp[i] = s[i] + half * k1[i];
        }
        cl.fast_rhs_n::<N>(tmp, x[1], r[1], k2);
        delayed(k2, tmp, 1);
        for i in se..dim {
            tmp[i] = s[i] + half * k2[i];
        }
        cl.fast_rhs_n::<N>(tmp, x[1], r[1], k3);
        delayed(k3, tmp, 1);
        for i in se..dim {
            tmp[i] = s[i] + hf * k3[i];
        }
        cl.fast_rhs_n::<N>(tmp, x[2], r[2], k4);
        delayed(k4, tmp, 2);
        let sixth = hf / 6.0;
        for i in se..dim {
            s[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

/// Power-basis coefficients `[c₀, c₁, c₂, c₃]` in `θ = τ/h ∈ [0, 1]` of the cubic Hermite
/// interpolant of `[y₀, ẏ₀, y₁, ẏ₁]` on an interval of length `h`.
#[inline]
fn hermite_coefficients(ends: [f64; 4], h: f64) -> [f64; 4] {
    let [y0, d0, y1, d1] = ends;
    let (d0, d1) = (d0 * h, d1 * h);
    let dy = y1 - y0;
    [y0, d0, 3.0 * dy - 2.0 * d0 - d1, -2.0 * dy + d0 + d1]
}

/// `c₀ + θ(c₁ + θ(c₂ + θ c₃))`.
#[inline(always)]
fn horner(c: &[f64; 4], theta: f64) -> f64 {
    c[0] + theta * (c[1] + theta * (c[2] + theta * c[3]))
}
