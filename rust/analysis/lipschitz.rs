//! The Lipschitz premise of the certificate, checked by sampling: the local slope of the
//! nonlinearity in `x` along a trajectory, `‖∇ₓ f‖₁` (the Lipschitz constant for the
//! `‖·‖∞` norm the L1 condition uses), by central differences with `z`, `t`, `u` held.
//!
//! A sample can only refute the premise, never prove it: the slope between samples and
//! off the trajectory is not seen.

use crate::error::{CoreError, Result};
use crate::model::Model;

/// Local slopes at each sample. `t` (s), `x` row-major `(len(t), n)`, `u` the plant input
/// per sample. The unmodeled output `z` is rebuilt by integrating its block along the
/// linearly interpolated samples (RK4, four sub-steps per sample interval).
pub fn local_slopes(model: &Model, t: &[f64], x: &[f64], u: &[f64]) -> Result<Vec<f64>> {
    let n = model.plant.n;
    let ns = t.len();
    if x.len() != ns * n || u.len() != ns {
        return Err(CoreError::shape(
            "trajectory",
            format!("x of {ns} x {n}, u of {ns}"),
            format!("x of {}, u of {}", x.len(), u.len()),
        ));
    }
    crate::error::check_all_finite("trajectory.x", x)?;
    let z = unmodeled_output(model, t, x)?;
    let f = &model.plant.nonlinearity;
    let mut out = Vec::with_capacity(ns);
    let mut xp = vec![0.0; n];
    for s in 0..ns {
        let xs = &x[s * n..(s + 1) * n];
        let mut slope = 0.0;
        for i in 0..n {
            let h = 1e-6 * xs[i].abs().max(1e-3);
            xp.copy_from_slice(xs);
            xp[i] = xs[i] + h;
            let fp = f.eval(&xp, z[s], t[s], u[s]);
            xp[i] = xs[i] - h;
            let fm = f.eval(&xp, z[s], t[s], u[s]);
            slope += ((fp - fm) / (2.0 * h)).abs();
        }
        out.push(slope);
    }
    Ok(out)
}

fn unmodeled_output(model: &Model, t: &[f64], x: &[f64]) -> Result<Vec<f64>> {
    let n = model.plant.n;
    let ns = t.len();
    let Some(um) = &model.plant.unmodeled else {
        return Ok(vec![0.0; ns]);
    };
    let m = um.block.order();
    let mut zeta = vec![0.0; m];
    let mut z = Vec::with_capacity(ns);
    let drive = |s: usize, frac: f64, tt: f64| {
        let xs: Vec<f64> = (0..n)
            .map(|i| {
                let a = x[s * n + i];
                let b = if s + 1 < ns { x[(s + 1) * n + i] } else { a };
                a + frac * (b - a)
            })
            .collect();
        um.drive.eval(&xs, tt)
    };
    let mut k = [vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]];
    for s in 0..ns {
        z.push(um.block.output(&zeta, drive(s, 0.0, t[s])));
        if s + 1 == ns {
            break;
        }
        let span = t[s + 1] - t[s];
        let h = span / 4.0;
        for sub in 0..4 {
            let f0 = sub as f64 / 4.0;
            let t0 = t[s] + f0 * span;
            let mut tmp = vec![0.0; m];
            let stages = [(0.0, 0usize), (0.5, 0), (0.5, 1), (1.0, 2)];
            for (j, &(c, prev)) in stages.iter().enumerate() {
                for q in 0..m {
                    tmp[q] = zeta[q] + if j == 0 { 0.0 } else { c * h * k[prev][q] };
                }
                let v = drive(s, f0 + c / 4.0, t0 + c * h);
                let (head, tail) = k.split_at_mut(j);
                let _ = head;
                um.block.derivative(&tmp, v, &mut tail[0]);
            }
            for q in 0..m {
                zeta[q] += h / 6.0 * (k[0][q] + 2.0 * k[1][q] + 2.0 * k[2][q] + k[3][q]);
            }
        }
    }
    Ok(z)
}
