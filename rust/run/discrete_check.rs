//! Stability of the sampled-data loop with the gain frozen (docs/DEPLOY.md, "check"):
//! the nominal plant (`A`, `b`, the input channel; no nonlinearity, no unmodeled block)
//! discretised exactly under the held input, closed by the deployed law at a fixed `k`,
//! with `d` samples of computation delay. The loop is linear; it is stable when the
//! spectral radius of its one-sample map is below 1.

use nalgebra::{DMatrix, DVector};

use super::discrete_design::DiscreteDesign;
use crate::analysis::expm::expm;
use crate::error::{CoreError, Result};
use crate::model::plant::InputChannel;
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// Most samples of delay the check models (each adds one state).
pub const MAX_CHECK_DELAY: u32 = 16;

/// `(P, Q)` of the plant `[x; ua]` under a held total input: `p⁺ = P p + Q u`.
fn plant_zoh(model: &Model, ts: f64) -> Result<(DMatrix<f64>, DVector<f64>)> {
    let pl = &model.plant;
    let n = pl.n;
    let lag = matches!(pl.channel, InputChannel::Lag { .. });
    let np = n + lag as usize;
    let mut m = DMatrix::<f64>::zeros(np + 1, np + 1);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = pl.a[i][j];
        }
    }
    match pl.channel {
        InputChannel::Lag { omega_a } => {
            for i in 0..n {
                m[(i, n)] = pl.b[i];
            }
            m[(n, n)] = -omega_a;
            m[(n, np)] = omega_a;
        }
        InputChannel::Identity => (0..n).for_each(|i| m[(i, np)] = pl.b[i]),
        InputChannel::Gain(g) => (0..n).for_each(|i| m[(i, np)] = g * pl.b[i]),
    }
    let e = expm("sample_time", &(m * ts))?;
    Ok((
        e.view((0, 0), (np, np)).into_owned(),
        e.view((0, np), (np, 1)).column(0).into_owned(),
    ))
}

/// The one-sample map of the frozen-`k` loop; state `[x, ua | x̂ | ξ | u delayed]`.
pub fn loop_matrix(model: &Model, ts: f64, k: f64, delay: u32) -> Result<DMatrix<f64>> {
    if delay > MAX_CHECK_DELAY {
        return Err(CoreError::OutOfRange {
            field: "delay_samples".into(),
            value: delay as f64,
            allowed: format!("0 to {MAX_CHECK_DELAY}"),
        });
    }
    let d = DiscreteDesign::new(model, &GainSchedule::Fixed, ts)?;
    let (p, q) = plant_zoh(model, ts)?;
    let n = d.n;
    let np = p.nrows();
    let f = d.filter.step_at(k, ts);
    let m = d.filter.order;
    let dl = delay as usize;
    let dim = np + n + m + dl;
    let mut out = DMatrix::<f64>::zeros(dim, dim);
    for col in 0..dim {
        let mut z = DVector::<f64>::zeros(dim);
        z[col] = 1.0;
        let z1 = apply(&d, &p, &q, &f, &z, [np, m, dl]);
        out.set_column(col, &z1);
    }
    Ok(out)
}

/// The loop's map applied to one state (the law of `fuzzy_l1_deploy::State::step` with
/// `r = 0`, in `f64` matrix form).
fn apply(
    d: &DiscreteDesign,
    p: &DMatrix<f64>,
    q: &DVector<f64>,
    f: &fuzzy_l1_deploy::FilterStep<f64>,
    z: &DVector<f64>,
    [np, m, dl]: [usize; 3],
) -> DVector<f64> {
    let n = d.n;
    let at = |v: &[f64], i: usize, j: usize| v[i * n + j];
    let x = z.rows(0, n);
    let x_hat = z.rows(np, n);
    let xi = z.rows(np + n, m);
    let xt: Vec<f64> = (0..n).map(|i| x_hat[i] - x[i]).collect();
    let sigma: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| at(&d.g, i, j) * xt[j]).sum())
        .collect();
    let w = -sigma[0];
    let xi1: Vec<f64> = (0..m)
        .map(|i| (0..m).map(|j| f.a[i][j] * xi[j]).sum::<f64>() + f.b[i] * w)
        .collect();
    let u_ad: f64 = (0..m).map(|i| f.c[i] * xi1[i]).sum();
    let u = u_ad - (0..n).map(|i| d.km[i] * x[i]).sum::<f64>();
    let mut v = sigma.clone();
    v[0] += u_ad;
    let mut z1 = DVector::<f64>::zeros(z.len());
    let u_in = if dl == 0 { u } else { z[np + n + m] };
    let p1 = p * z.rows(0, np) + q * u_in;
    z1.rows_mut(0, np).copy_from(&p1);
    for i in 0..n {
        z1[np + i] = (0..n)
            .map(|j| at(&d.e, i, j) * x_hat[j] + at(&d.h, i, j) * v[j])
            .sum();
    }
    for i in 0..m {
        z1[np + n + i] = xi1[i];
    }
    if dl > 0 {
        let b = np + n + m;
        for j in 0..dl - 1 {
            z1[b + j] = z[b + j + 1];
        }
        z1[b + dl - 1] = u;
    }
    z1
}

/// Spectral radius of the frozen-`k` loop at sample time `ts`.
pub fn spectral_radius(model: &Model, ts: f64, k: f64, delay: u32) -> Result<f64> {
    let m = loop_matrix(model, ts, k, delay)?;
    let r = m
        .complex_eigenvalues()
        .iter()
        .fold(0.0f64, |a, z| a.max(z.norm()));
    Ok(if r.is_finite() { r } else { f64::INFINITY })
}

/// The worst spectral radius over the gains `ks`.
pub fn worst_radius(model: &Model, ts: f64, ks: &[f64], delay: u32) -> Result<f64> {
    let mut worst = 0.0f64;
    for &k in ks {
        worst = worst.max(spectral_radius(model, ts, k, delay)?);
    }
    Ok(worst)
}

/// The largest `Ts` in `[lo, hi]` below which the loop is stable for every `k` of `ks`:
/// a geometric scan of `scan` points from `lo` up to the first unstable one, then 50
/// bisections. `None` when already `lo` is unstable; `hi` when nothing up to `hi` is.
pub fn largest_stable_ts(
    model: &Model,
    ks: &[f64],
    delay: u32,
    [lo, hi]: [f64; 2],
    scan: usize,
) -> Result<Option<f64>> {
    if !(lo > 0.0 && hi > lo) || scan < 2 {
        return Err(CoreError::invalid(
            "ts_range",
            "needs 0 < lo < hi and scan ≥ 2",
        ));
    }
    let stable = |ts: f64| -> Result<bool> {
        // A singular Φ at this Ts is no design at all: treated as unstable.
        match worst_radius(model, ts, ks, delay) {
            Ok(r) => Ok(r < 1.0),
            Err(CoreError::Design { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    };
    if !stable(lo)? {
        return Ok(None);
    }
    let ratio = (hi / lo).powf(1.0 / (scan - 1) as f64);
    let mut good = lo;
    let mut bad = None;
    for i in 1..scan {
        let ts = if i == scan - 1 {
            hi
        } else {
            lo * ratio.powi(i as i32)
        };
        if stable(ts)? {
            good = ts;
        } else {
            bad = Some(ts);
            break;
        }
    }
    let Some(mut bad) = bad else {
        return Ok(Some(hi));
    };
    for _ in 0..50 {
        let mid = 0.5 * (good + bad);
        if stable(mid)? {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Ok(Some(good))
}
