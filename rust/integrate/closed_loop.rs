//! The state layout and right-hand side of the whole loop: plant, input channel, unmodeled
//! block, predictor, adaptive laws and control-law filter.
//!
//! State vector (only the parts a model has are present):
//! `[x (n) | ζ (unmodeled order) | ua (lag: 1) | x̂ (n) | ω̂ θ̂ σ̂ | ξ (filter order)]`.
//!
//! The first block (`x`, `ζ`, up to `slow_end`) is the *slow* plant; the rest is the
//! *fast* controller side, whose adaptation loop carries the stiff mode. The two halves
//! meet in two signals only: the plant state `x` (read by the controller) and the
//! coupling signal `c` (read by the plant): `ua` for a lag channel, `u_ad` otherwise.
//! [`ClosedLoop::eval`] is the two halves evaluated on one state.

use super::system::System;
use crate::control::lti::MAX_ORDER;
use crate::model::l1::adaptive_laws;
use crate::model::plant::InputChannel;
use crate::model::Model;
use crate::num::{dot, MAX_N};

/// Calls `self.$f::<N>(args)` with `N` the runtime plant order `$n` (1 to `MAX_N`).
macro_rules! by_order {
    ($n:expr, $f:ident, $self:ident, $($arg:expr),*) => {
        match $n {
            1 => $self.$f::<1>($($arg),*),
            2 => $self.$f::<2>($($arg),*),
            3 => $self.$f::<3>($($arg),*),
            4 => $self.$f::<4>($($arg),*),
            5 => $self.$f::<5>($($arg),*),
            6 => $self.$f::<6>($($arg),*),
            7 => $self.$f::<7>($($arg),*),
            _ => $self.$f::<8>($($arg),*),
        }
    };
}
pub(crate) use by_order;

/// Capacity of the fixed-size state buffer.
pub const MAX_STATE: usize = 2 * MAX_N + 1 + MAX_ORDER + 3 + MAX_ORDER;

/// The closed-loop state in a fixed-size buffer.
pub type State = [f64; MAX_STATE];

/// Offsets of each part of the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub n: usize,
    pub zeta: usize,
    pub zeta_len: usize,
    /// End of the slow block (`x`, `ζ`); the fast block is `slow_end..dim`.
    pub slow_end: usize,
    /// Offset of the input-lag state `ua`, if the channel is a lag.
    pub ua: Option<usize>,
    pub x_hat: usize,
    /// Offset of ω̂; θ̂ and σ̂ follow.
    pub est: usize,
    pub xi: usize,
    pub xi_len: usize,
    pub dim: usize,
}

impl Layout {
    /// The layout for `model`.
    pub fn of(model: &Model) -> Self {
        let n = model.plant.n;
        let zeta = n;
        let zeta_len = model
            .plant
            .unmodeled
            .as_ref()
            .map_or(0, |u| u.block.order());
        let slow_end = zeta + zeta_len;
        let mut next = slow_end;
        let ua = match model.plant.channel {
            InputChannel::Lag { .. } => {
                next += 1;
                Some(slow_end)
            }
            _ => None,
        };
        let x_hat = next;
        next += n;
        let est = next;
        next += 3;
        let xi = next;
        let xi_len = model.l1.filter.order();
        next += xi_len;
        Layout {
            n,
            zeta,
            zeta_len,
            slow_end,
            ua,
            x_hat,
            est,
            xi,
            xi_len,
            dim: next,
        }
    }
}

/// The closed loop with the feedback gain `k` currently held.
#[derive(Debug, Clone)]
pub struct ClosedLoop<'a> {
    pub model: &'a Model,
    pub layout: Layout,
    /// The filter gain `k` in force (zero-order hold between schedule updates).
    pub k: f64,
}

impl<'a> ClosedLoop<'a> {
    /// The loop for `model` with gain `k`.
    pub fn new(model: &'a Model, k: f64) -> Self {
        ClosedLoop {
            model,
            layout: Layout::of(model),
            k,
        }
    }

    /// The initial state: `x(0) = plant.x0`, `x̂(0) = l1.xhat0` (zeros by default),
    /// ω̂(0) = 1 (clamped into its set if the set excludes 1), everything else zero.
    pub fn initial_state(&self) -> State {
        let mut s = [0.0; MAX_STATE];
        let (n, sig) = (self.layout.n, &self.model.signals);
        s[..n].copy_from_slice(&sig.x0[..n]);
        s[self.layout.x_hat..self.layout.x_hat + n].copy_from_slice(&sig.xhat0[..n]);
        s[self.layout.est] = self.model.l1.omega_set.clamp(1.0).0;
        s
    }

    /// The state the controller measures at time `t`: `x + n(t)` (`x` without noise), in
    /// the first `n` entries.
    #[inline]
    pub fn measured(&self, t: f64, s: &[f64]) -> [f64; MAX_N] {
        let mut x = [0.0; MAX_N];
        let n = self.layout.n;
        x[..n].copy_from_slice(&s[..n]);
        match &self.model.signals.noise {
            None => x,
            Some(nz) => {
                let mut v = [0.0; MAX_N];
                nz.value(t, &mut v);
                std::array::from_fn(|i| x[i] + v[i])
            }
        }
    }

    /// The control the plant is sent at time `t`, `u = u_ad − kmᵀ x_m` with the measured
    /// state `x_m` ([`ClosedLoop::measured`]).
    #[inline]
    pub fn control(&self, t: f64, s: &[f64]) -> f64 {
        if self.model.signals.noise.is_none() {
            return self.total_input(s);
        }
        let x = self.measured(t, s);
        self.model
            .plant
            .total_input(self.u_ad(s), &x[..self.layout.n])
    }

    /// `u_ad` read from the filter state.
    #[inline(always)]
    pub fn u_ad(&self, s: &[f64]) -> f64 {
        let l = &self.layout;
        self.model.l1.filter.output(&s[l.xi..l.xi + l.xi_len], 0.0)
    }

    /// Total plant input `u = u_ad − kmᵀx` at state `s`.
    #[inline]
    pub fn total_input(&self, s: &[f64]) -> f64 {
        self.model
            .plant
            .total_input(self.u_ad(s), &s[..self.layout.n])
    }

    /// The coupling signal the plant reads from the controller side: `ua` for a lag
    /// channel, `u_ad` otherwise.
    #[inline(always)]
    pub fn coupling(&self, s: &[f64]) -> f64 {
        match self.layout.ua {
            Some(i) => s[i],
            None => self.u_ad(s),
        }
    }

    /// Writes the slow derivative (`ẋ`, `ζ̇`) into `ds[..slow_end]`, with the coupling
    /// signal `c` (see [`ClosedLoop::coupling`]) supplied from outside.
    #[inline]
    pub fn slow_rhs(&self, t: f64, s: &[f64], c: f64, ds: &mut [f64]) {
        by_order!(self.layout.n, slow_rhs_n, self, t, s, c, ds)
    }

    #[inline(always)]
    fn slow_rhs_n<const N: usize>(&self, t: f64, s: &[f64], c: f64, ds: &mut [f64]) {
        let plant = &self.model.plant;
        let x: &[f64; N] = s[..N].try_into().expect("state holds x");
        // Without a lag the plant reads `u = u_ad − kmᵀx_m` directly, measured state
        // (noise included) and all.
        let w_in = match plant.channel {
            InputChannel::Lag { .. } => c,
            InputChannel::Identity => c - dot(&plant.km[..N], &self.model.signals.measured(t, x)),
            InputChannel::Gain(g) => {
                g * (c - dot(&plant.km[..N], &self.model.signals.measured(t, x)))
            }
        };
        self.driven_rhs_n::<N>(t, s, w_in, ds);
    }

    /// Writes the derivative of the plant alone (`ẋ`, `ζ̇` and, for a lag channel, `u̇a`)
    /// into `ds[..slow_end (+ 1)]` for the total input `u_in` held from outside: the
    /// sampled-data loop, where the controller runs in discrete time.
    #[inline]
    pub fn plant_rhs(&self, t: f64, s: &[f64], u_in: f64, ds: &mut [f64]) {
        by_order!(self.layout.n, plant_rhs_n, self, t, s, u_in, ds)
    }

    #[inline(always)]
    fn plant_rhs_n<const N: usize>(&self, t: f64, s: &[f64], u_in: f64, ds: &mut [f64]) {
        let w_in = match (self.model.plant.channel, self.layout.ua) {
            (InputChannel::Lag { omega_a }, Some(i)) => {
                ds[i] = omega_a * (u_in - s[i]);
                s[i]
            }
            (InputChannel::Gain(g), _) => g * u_in,
            _ => u_in,
        };
        self.driven_rhs_n::<N>(t, s, w_in, ds);
    }

    /// `ẋ` and `ζ̇` for the input `w_in = W{u}` the plant receives.
    #[inline(always)]
    fn driven_rhs_n<const N: usize>(&self, t: f64, s: &[f64], w_in: f64, ds: &mut [f64]) {
        let plant = &self.model.plant;
        let l = &self.layout;
        let x: &[f64; N] = s[..N].try_into().expect("state holds x");
        let z = match &plant.unmodeled {
            Some(um) => {
                let v = um.drive.eval(x, t);
                let zeta = &s[l.zeta..l.slow_end];
                um.block.derivative(zeta, v, &mut ds[l.zeta..l.slow_end]);
                um.block.output(zeta, v)
            }
            None => 0.0,
        };
        // `f` may read the input the plant actually receives, `w_in` = W{u} (its `u`).
        let drive = w_in + plant.nonlinearity.eval(x, z, t, w_in);
        for i in 0..N {
            ds[i] = dot(&plant.a[i][..N], x) + plant.b[i] * drive;
        }
        if let Some(d) = &self.model.signals.disturbance {
            d.add_to(t, &plant.b[..N], &mut ds[..N]);
        }
    }

    /// Writes the fast derivative (input lag, predictor, adaptive laws, filter) into
    /// `ds[slow_end..dim]`, reading the plant state from `x` (length n) rather than `s`
    /// and the reference value `r` from the caller (who may interpolate it).
    #[inline]
    pub fn fast_rhs(&self, s: &[f64], x: &[f64], r: f64, ds: &mut [f64]) {
        by_order!(self.layout.n, fast_rhs_n, self, s, x, r, ds)
    }

    // Monomorphised per plant order so the small loops unroll and lose their bounds
    // checks: this is the innermost function of the multirate scheme.
    #[inline(always)]
    pub(crate) fn fast_rhs_n<const N: usize>(&self, s: &[f64], x: &[f64], r: f64, ds: &mut [f64]) {
        let plant = &self.model.plant;
        let ctrl = &self.model.l1;
        let l = &self.layout;
        let x: &[f64; N] = x[..N].try_into().expect("x has n entries");

        let u_ad = self.u_ad(s);
        let u = u_ad - dot(&plant.km[..N], x);
        if let (Some(i), InputChannel::Lag { omega_a }) = (l.ua, plant.channel) {
            ds[i] = omega_a * (u - s[i]);
        }
        let x_hat: &[f64; N] = s[l.x_hat..l.x_hat + N]
            .try_into()
            .expect("state holds x_hat");
        let mut x_inf = 0.0f64;
        let mut xt_pb = 0.0;
        for i in 0..N {
            x_inf = x_inf.max(x[i].abs());
            xt_pb += (x_hat[i] - x[i]) * ctrl.pb[i];
        }
        let (w, th, sg) = (s[l.est], s[l.est + 1], s[l.est + 2]);
        let eta = w * u_ad + th * x_inf + sg;
        let dxh: &mut [f64; N] = (&mut ds[l.x_hat..l.x_hat + N])
            .try_into()
            .expect("derivative holds x_hat");
        for i in 0..N {
            dxh[i] = dot(&ctrl.am[i][..N], x_hat) + plant.b[i] * eta;
        }
        let rates = adaptive_laws(ctrl, [w, th, sg], xt_pb, u_ad, x_inf);
        ds[l.est..l.est + 3].copy_from_slice(&rates);

        ctrl.filter.derivative(
            &s[l.xi..l.xi + l.xi_len],
            -self.k * (eta - ctrl.kg * r),
            &mut ds[l.xi..l.xi + l.xi_len],
        );
    }

    /// Writes the derivative of the whole loop into `ds`: the two halves on one state.
    #[inline]
    pub fn eval(&self, t: f64, s: &[f64], ds: &mut [f64]) {
        let (r, _) = self.model.reference.eval(t);
        self.slow_rhs(t, s, self.coupling(s), ds);
        self.fast_rhs(s, &self.measured(t, s), r, ds);
    }

    /// The derivative of the whole loop with the plant's input `u_in` given (the delayed
    /// `u`) instead of read from `s`; the controller side still uses its own `u_ad`.
    #[inline]
    pub fn eval_with_input(&self, t: f64, s: &[f64], u_in: f64, ds: &mut [f64]) {
        let (r, _) = self.model.reference.eval(t);
        let n = self.layout.n;
        let xm = self.measured(t, s);
        // The coupling `c` for which `slow_rhs` forms `c − kmᵀx_m = u_in`.
        let c = match self.layout.ua {
            Some(i) => s[i],
            None => u_in + dot(&self.model.plant.km[..n], &xm[..n]),
        };
        self.slow_rhs(t, s, c, ds);
        self.fast_rhs(s, &xm, r, ds);
        if let (Some(i), InputChannel::Lag { omega_a }) = (self.layout.ua, self.model.plant.channel)
        {
            ds[i] = omega_a * (u_in - s[i]);
        }
    }

    /// Clamps the three estimates into their sets; returns how many moved.
    #[inline]
    pub fn clamp_estimates(&self, s: &mut [f64]) -> u32 {
        let e = self.layout.est;
        let sets = [
            &self.model.l1.omega_set,
            &self.model.l1.theta_set,
            &self.model.l1.sigma_set,
        ];
        let mut moved = 0;
        for (i, set) in sets.iter().enumerate() {
            let (v, hit) = set.clamp(s[e + i]);
            s[e + i] = v;
            moved += hit as u32;
        }
        moved
    }
}

impl System for ClosedLoop<'_> {
    fn dim(&self) -> usize {
        self.layout.dim
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.eval(t, y, dy);
    }
}
