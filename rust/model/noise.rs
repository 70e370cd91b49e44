//! Band-limited sensor noise (`sensor.noise`, docs/MODEL.md §1): additive noise `n(t)` on
//! the state the controller measures, `x_m = x + n(t)`; the plant itself is not touched.
//!
//! Per state `i`, white Gaussian samples `w_k` are held over `[k·T_h, (k+1)·T_h)` and passed
//! through the first-order filter `τ ṅ = −n + g w`, started in its stationary
//! distribution. Over one hold interval the filter's response is exact in closed form,
//! `n(t) = g w_k + (n_k − g w_k) e^{−(t − t_k)/τ}`, so `n` is a function of `t` and the
//! seed alone: the values `n_k` at the hold instants are computed once, when the model is
//! built, and every integrator reads the same function at its own evaluation points.
//!
//! Scaling: with `a = e^{−T_h/τ}` the values at the hold instants form the AR(1) sequence
//! `n_{k+1} = a n_k + (1 − a) g w_k`, of variance `g² (1 − a)/(1 + a)`; `g` is chosen so
//! that this is `std²`, and the autocorrelation at lag `m T_h` is `a^m = e^{−m T_h/τ}`.
//! The samples come from a counter-based generator (SplitMix64 finaliser of seed, state
//! and index, Box–Muller), so they do not depend on the order they are drawn in.

use crate::error::{check_all_finite, check_finite, CoreError, Result};
use crate::num::{trig, MAX_N};

/// Most hold intervals over the horizon (times the plant order, the table's size).
pub const MAX_NOISE_VALUES: usize = 20_000_000;

/// `sensor.noise` as given.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseSpec {
    /// Standard deviation per state (length n), ≥ 0, in the state's units.
    pub std: Vec<f64>,
    /// Hold period `T_h` of the white samples, s.
    pub noise_dt: f64,
    /// Filter bandwidth `1/τ`, rad/s (give this or `correlation_time`, not both).
    pub bandwidth: Option<f64>,
    /// Correlation time `τ`, s; with neither given, `τ = noise_dt`.
    pub correlation_time: Option<f64>,
    pub seed: u64,
}

/// The noise of one run, its hold-instant values tabulated.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorNoise {
    n: usize,
    noise_dt: f64,
    tau: f64,
    /// `n_k` for interval `k`, row-major `[k][i]`.
    start: Vec<f64>,
    /// The held filter input `g w_k`, row-major `[k][i]`.
    target: Vec<f64>,
    intervals: usize,
}

const FIELD: &str = "sensor.noise";

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in `(0, 1)` for counter `(seed, stream, k)`.
fn uniform(seed: u64, stream: u64, k: u64) -> f64 {
    let h = mix(seed ^ mix(stream.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ mix(k)));
    ((h >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number for counter `(seed, state, k)` (Box–Muller, cosine branch).
pub fn standard_normal(seed: u64, state: usize, k: u64) -> f64 {
    let u1 = uniform(seed, 2 * state as u64, k);
    let u2 = uniform(seed, 2 * state as u64 + 1, k);
    (-2.0 * u1.ln()).sqrt() * trig::cos(std::f64::consts::TAU * u2)
}

fn positive(name: &str, v: f64) -> Result<f64> {
    let field = format!("{FIELD}.{name}");
    check_finite(&field, v)?;
    if !(v > 0.0) {
        return Err(CoreError::OutOfRange {
            field,
            value: v,
            allowed: "> 0".into(),
        });
    }
    Ok(v)
}

impl NoiseSpec {
    /// The correlation time `τ` (s) the spec resolves to.
    fn tau(&self) -> Result<f64> {
        match (self.bandwidth, self.correlation_time) {
            (Some(_), Some(_)) => Err(CoreError::invalid(
                format!("{FIELD}.bandwidth"),
                "give bandwidth or correlation_time, not both",
            )),
            (Some(w), None) => Ok(1.0 / positive("bandwidth", w)?),
            (None, Some(tau)) => positive("correlation_time", tau),
            (None, None) => Ok(self.noise_dt),
        }
    }

    /// Validates the spec for a plant of order `n` over `t_end` s and tabulates the noise.
    pub fn build(&self, n: usize, t_end: f64) -> Result<SensorNoise> {
        let std_field = format!("{FIELD}.std");
        if self.std.len() != n {
            return Err(CoreError::shape(
                &std_field,
                format!("{n} entries (one per state)"),
                format!("{}", self.std.len()),
            ));
        }
        check_all_finite(&std_field, &self.std)?;
        if let Some(i) = self.std.iter().position(|&s| s < 0.0) {
            return Err(CoreError::OutOfRange {
                field: format!("{std_field}[{i}]"),
                value: self.std[i],
                allowed: ">= 0".into(),
            });
        }
        let noise_dt = positive("noise_dt", self.noise_dt)?;
        let tau = self.tau()?;
        // Two intervals past the horizon, so that every time an integrator reads lies in
        // the table.
        let wanted = t_end / noise_dt + 2.0;
        if !(wanted * n as f64 <= MAX_NOISE_VALUES as f64) {
            return Err(CoreError::OutOfRange {
                field: format!("{FIELD}.noise_dt"),
                value: noise_dt,
                allowed: format!("at most {MAX_NOISE_VALUES} held values over t_end, all states"),
            });
        }
        let intervals = wanted as usize;
        let a = (-noise_dt / tau).exp();
        // g (1 − a) without cancellation: (1 − a) = −expm1(−T_h/τ).
        let one_minus_a = -(-noise_dt / tau).exp_m1();
        let g = ((1.0 + a) / one_minus_a).sqrt();
        let mut start = vec![0.0; intervals * n];
        let mut target = vec![0.0; intervals * n];
        for i in 0..n {
            let sd = self.std[i];
            // Stationary start: n_0 ~ N(0, std²), from its own counter.
            let mut value = sd * standard_normal(self.seed, i, u64::MAX);
            for k in 0..intervals {
                let held = sd * g * standard_normal(self.seed, i, k as u64);
                start[k * n + i] = value;
                target[k * n + i] = held;
                value = held + (value - held) * a;
            }
        }
        Ok(SensorNoise {
            n,
            noise_dt,
            tau,
            start,
            target,
            intervals,
        })
    }
}

impl SensorNoise {
    /// Hold period `T_h`, s.
    pub fn noise_dt(&self) -> f64 {
        self.noise_dt
    }

    /// The hold interval of `t` and the filter's decay `e^{−(t − t_k)/τ}` since its start.
    /// A time within 1e-9 of an interval's length of a hold instant is taken as that
    /// instant, so that times computed on different grids (`i·dt`) read the same value.
    #[inline]
    fn locate(&self, t: f64) -> (usize, f64) {
        let q = t / self.noise_dt;
        if !(q > 0.0) {
            return (0, 1.0);
        }
        let mut k = q.floor();
        let mut frac = q - k;
        if frac > 1.0 - 1e-9 {
            k += 1.0;
            frac = 0.0;
        }
        let last = (self.intervals - 1) as f64;
        if k >= last {
            return (self.intervals - 1, 1.0);
        }
        let decay = if frac < 1e-9 {
            1.0
        } else {
            (-frac * self.noise_dt / self.tau).exp()
        };
        (k as usize, decay)
    }

    /// `n(t)` into `out[..n]`.
    #[inline]
    pub fn value(&self, t: f64, out: &mut [f64; MAX_N]) {
        let (k, e) = self.locate(t);
        let row = k * self.n;
        for i in 0..self.n {
            let g = self.target[row + i];
            out[i] = g + (self.start[row + i] - g) * e;
        }
    }

    /// The noise from `t` on, within its hold interval, as `n(t + s) = g + off·e^{−s/τ}`:
    /// writes `g` and `off` and returns `τ` (s). For a caller that steps through one
    /// interval and multiplies the decay along instead of evaluating `exp` each time.
    #[inline]
    pub fn segment(&self, t: f64, g: &mut [f64; MAX_N], off: &mut [f64; MAX_N]) -> f64 {
        let (k, e) = self.locate(t);
        let row = k * self.n;
        for i in 0..self.n {
            g[i] = self.target[row + i];
            off[i] = (self.start[row + i] - g[i]) * e;
        }
        self.tau
    }

    /// `n(t)` and its rate `ṅ(t)` (the right-hand rate at a hold instant).
    #[inline]
    pub fn value_rate(&self, t: f64, out: &mut [f64; MAX_N], rate: &mut [f64; MAX_N]) {
        let (k, e) = self.locate(t);
        let row = k * self.n;
        for i in 0..self.n {
            let g = self.target[row + i];
            let off = (self.start[row + i] - g) * e;
            out[i] = g + off;
            rate[i] = -off / self.tau;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(std: Vec<f64>, tau: Option<f64>) -> NoiseSpec {
        NoiseSpec {
            std,
            noise_dt: 1e-3,
            bandwidth: None,
            correlation_time: tau,
            seed: 7,
        }
    }

    /// Between hold instants `n` is the filter's exact response: the ODE residual of
    /// `τ ṅ = −n + g w` vanishes, and `n` is continuous across hold instants.
    #[test]
    fn is_the_filter_response() {
        let nz = spec(vec![0.3, 1.0], Some(4e-3)).build(2, 1.0).unwrap();
        let (mut a, mut b, mut r) = ([0.0; MAX_N], [0.0; MAX_N], [0.0; MAX_N]);
        for t in [0.0123, 0.5004, 0.9003] {
            let h = 1e-7;
            nz.value(t - h, &mut a);
            nz.value(t + h, &mut b);
            nz.value_rate(t, &mut [0.0; MAX_N], &mut r);
            for i in 0..2 {
                assert!(((b[i] - a[i]) / (2.0 * h) - r[i]).abs() < 1e-5 * r[i].abs().max(1.0));
            }
        }
        nz.value(0.2 - 1e-12, &mut a);
        nz.value(0.2 + 1e-12, &mut b);
        assert!((a[1] - b[1]).abs() < 1e-9);
    }

    /// The sample variance and lag-1, lag-3 autocorrelations of the values at the hold
    /// instants against `std²` and `e^{−m T_h/τ}`, within 3 standard errors (AR(1):
    /// `se(s²) = std² √(2(1 + a²)/(N(1 − a²)))`, Bartlett's `se(r_m)²` =
    /// `((1 + a²)(1 − a^{2m})/(1 − a²) − 2m a^{2m})/N`).
    #[test]
    fn variance_and_autocorrelation_as_stated() {
        let (sd, tau, t_end) = (0.4, 3e-3, 400.0);
        let nz = spec(vec![sd], Some(tau)).build(1, t_end).unwrap();
        let n = nz.intervals - 2;
        let v: Vec<f64> = (0..n)
            .map(|k| {
                let mut o = [0.0; MAX_N];
                nz.value(k as f64 * 1e-3, &mut o);
                o[0]
            })
            .collect();
        let nf = n as f64;
        let mean = v.iter().sum::<f64>() / nf;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (nf - 1.0);
        let a = (-1e-3f64 / tau).exp();
        let se_var = sd * sd * (2.0 * (1.0 + a * a) / (nf * (1.0 - a * a))).sqrt();
        assert!((var - sd * sd).abs() < 3.0 * se_var, "{var} vs {}", sd * sd);
        for m in [1usize, 3] {
            let c: f64 = (0..n - m).map(|k| (v[k] - mean) * (v[k + m] - mean)).sum();
            let r = c / (nf - 1.0) / var;
            let (a2, a2m) = (a * a, a.powi(2 * m as i32));
            let se = (((1.0 + a2) * (1.0 - a2m) / (1.0 - a2) - 2.0 * m as f64 * a2m) / nf).sqrt();
            assert!((r - a.powi(m as i32)).abs() < 3.0 * se, "lag {m}: {r}");
        }
    }

    #[test]
    fn bad_values_name_their_key() {
        let e = spec(vec![0.1, -0.1], None).build(2, 1.0).unwrap_err();
        assert_eq!(e.field(), Some("sensor.noise.std[1]"));
        let e = spec(vec![0.1, 0.1], Some(0.0)).build(2, 1.0).unwrap_err();
        assert_eq!(e.field(), Some("sensor.noise.correlation_time"));
        let e = spec(vec![0.1], None).build(2, 1.0).unwrap_err();
        assert_eq!(e.field(), Some("sensor.noise.std"));
    }
}
