//! The discrete-time controller: the piecewise-constant adaptation law stepped once per
//! sample, state in a struct the caller owns.

use crate::design::Design;
use crate::filter::{FilterStep, MAX_FILTER};
use crate::real::Real;

/// What the controller holds between samples, readable for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Telemetry<F, const N: usize> {
    /// The filter gain in force.
    pub k: F,
    /// `[σ̂_m; σ̂_um]` of the last step: `sigma[0]` matched, `sigma[1..]` unmatched.
    pub sigma: [F; N],
    /// The filter state (for a first-order `D` this is `u_ad`).
    pub xi: [F; MAX_FILTER],
    /// `u_ad` of the last step.
    pub u_ad: F,
    /// The predictor state `x̂` for the next sample.
    pub x_hat: [F; N],
    /// Samples stepped since the last reset.
    pub steps: u32,
    /// Gain updates at which the fuzzy system fired no rule.
    pub no_rule: u32,
}

impl<F: Real, const N: usize> Telemetry<F, N> {
    /// `σ̂_m`.
    pub fn sigma_m(&self) -> F {
        self.sigma[0]
    }

    /// `σ̂_um` (`N − 1` entries).
    pub fn sigma_um(&self) -> &[F] {
        &self.sigma[1..]
    }
}

/// The controller of one [`Design`]; `N` is the plant order. The design is borrowed
/// (it may live in flash); the state is the [`State`] inside.
#[derive(Debug, Clone)]
pub struct Controller<'d, F, const N: usize> {
    design: &'d Design<F, N>,
    state: State<F, N>,
}

impl<'d, F: Real, const N: usize> Controller<'d, F, N> {
    /// A controller at rest (`x̂ = 0`, `ξ = 0`, `k = k_fixed`).
    pub fn new(design: &'d Design<F, N>) -> Self {
        Controller {
            design,
            state: State::new(design),
        }
    }

    /// Back to the state of [`Controller::new`].
    pub fn reset(&mut self) {
        self.state = State::new(self.design);
    }

    /// The design this controller runs.
    pub fn design(&self) -> &'d Design<F, N> {
        self.design
    }

    /// The state after the last step.
    pub fn telemetry(&self) -> &Telemetry<F, N> {
        &self.state.t
    }

    /// One sample: see [`State::step`].
    #[inline]
    pub fn step(&mut self, x: &[F; N], r: F, r_dot: F) -> F {
        self.state.step(self.design, x, r, r_dot)
    }
}

/// The controller's state apart from its design, for owners that keep the two side by
/// side (the simulator, bindings).
#[derive(Debug, Clone, PartialEq)]
pub struct State<F, const N: usize> {
    filter: FilterStep<F>,
    until_gain: u32,
    t: Telemetry<F, N>,
}

impl<F: Real, const N: usize> State<F, N> {
    /// At rest for `design`: `x̂ = 0`, `ξ = 0`, `k = k_fixed`, a gain update due.
    pub fn new(design: &Design<F, N>) -> Self {
        let k = design.schedule.k_fixed;
        State {
            filter: design.filter.step_at(k, design.ts),
            until_gain: 0,
            t: Telemetry {
                k,
                sigma: [F::ZERO; N],
                xi: [F::ZERO; MAX_FILTER],
                u_ad: F::ZERO,
                x_hat: [F::ZERO; N],
                steps: 0,
                no_rule: 0,
            },
        }
    }

    /// The state after the last step.
    pub fn telemetry(&self) -> &Telemetry<F, N> {
        &self.t
    }

    /// Starts the predictor at `x_hat` instead of 0 (a plant that does not start at rest:
    /// typically the first measured state); call after `new` or a reset, before the first
    /// step.
    pub fn start_predictor(&mut self, x_hat: &[F; N]) {
        self.t.x_hat = *x_hat;
    }

    /// The filter's discrete update at the gain in force.
    pub fn filter_step(&self) -> &FilterStep<F> {
        &self.filter
    }

    /// One sample: from the measured state `x`, the reference `r` and its rate `r_dot`,
    /// the plant input `u` to hold until the next sample.
    ///
    /// Order of operations (each sum over the inner index ascending, from 0):
    /// 1. `x̃ = x̂ − x`; `σ = G x̃`.
    /// 2. On a gain sample (every `gain_every`, the first at step 0): `e = r − c·x`; the
    ///    schedule's `k`, with `ė = ṙ − (c_am·x + c_bbar·v)`, `v = [u_ad + σ₀; σ₁ …]` at
    ///    the `u_ad` still in force; a new `k` recomputes the filter step.
    /// 3. `w = kg·r − σ₀`; `ξ ← A ξ + B w` (each row `Σ_j A_ij ξ_j` then `+ B_i·w`);
    ///    `u_ad = C·ξ`.
    /// 4. `u = u_ad − km·x`.
    /// 5. `v = [u_ad + σ₀; σ₁ …]`; `x̂ ← E x̂ + H v` (each row `Σ_j E_ij x̂_j` then
    ///    `+ Σ_j H_ij v_j`).
    pub fn step(&mut self, d: &Design<F, N>, x: &[F; N], r: F, r_dot: F) -> F {
        let mut xt = [F::ZERO; N];
        for i in 0..N {
            xt[i] = self.t.x_hat[i] - x[i];
        }
        let sigma = mat_vec(&d.g, &xt);
        self.t.sigma = sigma;
        if self.until_gain == 0 {
            self.until_gain = d.gain_every;
            self.update_gain(d, x, r, r_dot);
        }
        self.until_gain -= 1;

        let w = d.kg * r - sigma[0];
        let m = d.filter.order;
        let mut xi = [F::ZERO; MAX_FILTER];
        for i in 0..m {
            let mut acc = F::ZERO;
            for j in 0..m {
                acc += self.filter.a[i][j] * self.t.xi[j];
            }
            xi[i] = acc + self.filter.b[i] * w;
        }
        let mut u_ad = F::ZERO;
        for i in 0..m {
            u_ad += self.filter.c[i] * xi[i];
        }
        self.t.xi = xi;
        self.t.u_ad = u_ad;
        let u = u_ad - dot(&d.km, x);

        let v = lumped(u_ad, &sigma);
        let ex = mat_vec(&d.e, &self.t.x_hat);
        let hv = mat_vec(&d.h, &v);
        for i in 0..N {
            self.t.x_hat[i] = ex[i] + hv[i];
        }
        self.t.steps = self.t.steps.wrapping_add(1);
        u
    }

    fn update_gain(&mut self, d: &Design<F, N>, x: &[F; N], r: F, r_dot: F) {
        let e = r - dot(&d.c, x);
        let (u_ad, sigma) = (self.t.u_ad, self.t.sigma);
        let dec = d.schedule.gain(e, || {
            let v = lumped(u_ad, &sigma);
            r_dot - (dot(&d.c_am, x) + dot(&d.c_bbar, &v))
        });
        self.t.no_rule += dec.no_rule as u32;
        if dec.k != self.t.k {
            self.t.k = dec.k;
            self.filter = d.filter.step_at(dec.k, d.ts);
        }
    }
}

/// `[u_ad + σ₀; σ₁ …]`: the input of `B̄` in the predictor.
#[inline(always)]
fn lumped<F: Real, const N: usize>(u_ad: F, sigma: &[F; N]) -> [F; N] {
    let mut v = *sigma;
    v[0] = u_ad + sigma[0];
    v
}

#[inline(always)]
fn dot<F: Real, const N: usize>(a: &[F; N], b: &[F; N]) -> F {
    let mut acc = F::ZERO;
    for i in 0..N {
        acc += a[i] * b[i];
    }
    acc
}

#[inline(always)]
fn mat_vec<F: Real, const N: usize>(m: &[[F; N]; N], v: &[F; N]) -> [F; N] {
    let mut out = [F::ZERO; N];
    for i in 0..N {
        out[i] = dot(&m[i], v);
    }
    out
}
