//! Exact absolute integrals of the interpolants that bound the impulse response on one
//! interval of the L1-norm walk: the linear one (endpoint values) and the cubic Hermite one
//! (values and slopes at both ends).

/// The cubic Hermite interpolant `H` of `h` on `[0, τ]` from values and slopes at both
/// ends: returns `(∫₀^τ |H|, min |H|)`, exactly (roots of the cubic found by bisection on
/// its monotone pieces).
pub fn hermite_abs(ha: f64, hb: f64, da: f64, db: f64, tau: f64) -> (f64, f64) {
    // H(t τ) = c0 + c1 t + c2 t² + c3 t³ on t ∈ [0, 1].
    let (c0, c1) = (ha, tau * da);
    let c2 = -3.0 * ha - 2.0 * tau * da + 3.0 * hb - tau * db;
    let c3 = 2.0 * ha + tau * da - 2.0 * hb + tau * db;
    let poly = |t: f64| c0 + t * (c1 + t * (c2 + t * c3));
    let prim = |t: f64| t * (c0 + t * (c1 / 2.0 + t * (c2 / 3.0 + t * c3 / 4.0)));
    // Critical points (roots of 3c3 t² + 2c2 t + c1) split [0, 1] into monotone pieces.
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut nc = 1;
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
    let mut crit = |t: f64| {
        if t > 0.0 && t < 1.0 {
            cuts[nc] = t;
            nc += 1;
        }
    };
    if qa.abs() > 1e-300 {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let r = disc.sqrt();
            crit((-qb - r) / (2.0 * qa));
            crit((-qb + r) / (2.0 * qa));
        }
    } else if qb != 0.0 {
        crit(-qc / qb);
    }
    cuts[nc] = 1.0;
    let pts = &mut cuts[..=nc];
    pts.sort_by(f64::total_cmp);
    let mut min_abs = f64::INFINITY;
    let mut total = 0.0;
    for w in pts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (fl, fh) = (poly(lo), poly(hi));
        min_abs = min_abs.min(fl.abs()).min(fh.abs());
        if fl * fh < 0.0 {
            min_abs = 0.0;
            let (a0, b0) = (lo, hi);
            // Illinois regula falsi on a monotone piece: superlinear, always bracketing.
            let (mut f_lo, mut f_hi) = (fl, fh);
            let mut side = 0;
            for _ in 0..60 {
                if hi - lo <= 1e-13 {
                    break;
                }
                let mut c = hi - f_hi * (hi - lo) / (f_hi - f_lo);
                if !(c > lo && c < hi) {
                    c = 0.5 * (lo + hi);
                }
                let fc = poly(c);
                if fc == 0.0 {
                    lo = c;
                    hi = c;
                    break;
                }
                if (fc > 0.0) == (f_lo > 0.0) {
                    lo = c;
                    f_lo = fc;
                    if side == 1 {
                        f_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    hi = c;
                    f_hi = fc;
                    if side == -1 {
                        f_lo *= 0.5;
                    }
                    side = -1;
                }
                if f_lo.abs().min(f_hi.abs()) <= 1e-15 * (fl.abs() + fh.abs()) {
                    break;
                }
            }
            let r = if hi - lo <= 1e-13 || poly(lo).abs() == poly(hi).abs() {
                0.5 * (lo + hi)
            } else if poly(lo).abs() < poly(hi).abs() {
                lo
            } else {
                hi
            };
            total += (prim(r) - prim(a0)).abs() + (prim(b0) - prim(r)).abs();
        } else {
            total += (prim(w[1]) - prim(w[0])).abs();
        }
    }
    (tau * total, min_abs)
}

/// `∫₀^τ |ℓ|` of the linear interpolant `ℓ` from `ha` to `hb`.
pub fn abs_linear(ha: f64, hb: f64, tau: f64) -> f64 {
    if ha * hb >= 0.0 {
        0.5 * tau * (ha.abs() + hb.abs())
    } else {
        0.5 * tau * (ha * ha + hb * hb) / (ha.abs() + hb.abs())
    }
}
