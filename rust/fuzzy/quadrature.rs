//! Adaptive Simpson quadrature of `∫ mu` and `∫ y mu` for output sets that are not
//! piecewise linear (smooth shapes, probabilistic-OR aggregation).
//!
//! The universe is first cut into the `(n - 1) / 2` Simpson panels of the sampling grid
//! (`n` = the system's resolution, made odd); each panel is halved until the two halves'
//! Simpson sums agree with the whole panel's to `15 * eps`, `eps` the panel's share of
//! [`TOL`] (halved at each split), then Richardson-corrected. For an integrand with a
//! continuous fourth derivative on the panel this makes the error of each accepted panel
//! at most about `eps`, so the total error of `∫ mu` is at most about
//! `TOL * (hi - lo)` and that of `∫ y mu` about `TOL * (hi - lo) * max(|lo|, |hi|, 1)`;
//! kinks and jumps (clipping, vertical sides) are isolated by the splitting down to
//! panels of width `2^-MAX_DEPTH` of a grid panel, where the bound degrades to that
//! panel's width times the jump.

/// Target absolute error per unit length of the universe.
pub(crate) const TOL: f64 = 1e-12;

/// Deepest halving of one grid panel.
const MAX_DEPTH: u32 = 40;

/// `(∫ f, ∫ y f)` over `[lo, hi]` starting from `n` (odd, >= 3) grid points.
pub(crate) fn area_and_moment(lo: f64, hi: f64, n: usize, f: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let h = (hi - lo) / (n - 1) as f64;
    let at = |k: usize| if k == n - 1 { hi } else { lo + k as f64 * h };
    let (mut area, mut moment) = (0.0, 0.0);
    let mut fa = f(lo);
    for j in 0..(n - 1) / 2 {
        let (a, m, b) = (at(2 * j), at(2 * j + 1), at(2 * j + 2));
        let (fm, fb) = (f(m), f(b));
        let whole = simpson(a, b, fa, fm, fb);
        let eps = TOL * (b - a);
        let (s, mo) = refine(a, b, fa, fm, fb, whole, eps, MAX_DEPTH, f);
        area += s;
        moment += mo;
        fa = fb;
    }
    (area, moment)
}

/// Simpson sums of `f` and `y f` on `[a, b]` from the values at `a`, the middle and `b`.
#[inline]
fn simpson(a: f64, b: f64, fa: f64, fm: f64, fb: f64) -> (f64, f64) {
    let m = 0.5 * (a + b);
    let w = (b - a) / 6.0;
    (
        w * (fa + 4.0 * fm + fb),
        w * (a * fa + 4.0 * m * fm + b * fb),
    )
}

#[allow(clippy::too_many_arguments)]
fn refine(
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: (f64, f64),
    eps: f64,
    depth: u32,
    f: &dyn Fn(f64) -> f64,
) -> (f64, f64) {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = simpson(a, m, fa, flm, fm);
    let right = simpson(m, b, fm, frm, fb);
    let d_area = left.0 + right.0 - whole.0;
    let d_moment = left.1 + right.1 - whole.1;
    let scale = a.abs().max(b.abs()).max(1.0);
    if depth == 0 || (d_area.abs() <= 15.0 * eps && d_moment.abs() <= 15.0 * eps * scale) {
        return (
            left.0 + right.0 + d_area / 15.0,
            left.1 + right.1 + d_moment / 15.0,
        );
    }
    let l = refine(a, m, fa, flm, fm, left, 0.5 * eps, depth - 1, f);
    let r = refine(m, b, fm, frm, fb, right, 0.5 * eps, depth - 1, f);
    (l.0 + r.0, l.1 + r.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_integrands_meet_the_tolerance() {
        // exp(-(y-3)^2 / 0.5) on [-7, 13]: the tails beyond are below 1e-80, so the
        // area is s sqrt(pi) with s^2 = 0.5 and the moment 3 times that.
        let f = |y: f64| (-(y - 3.0) * (y - 3.0) / 0.5).exp();
        let (area, moment) = area_and_moment(-7.0, 13.0, 11, &f);
        let want = (0.5 * std::f64::consts::PI).sqrt();
        assert!((area - want).abs() < 20.0 * TOL, "{area} vs {want}");
        assert!((moment - 3.0 * want).abs() < 20.0 * 13.0 * TOL, "{moment}");
    }

    #[test]
    fn kinks_and_jumps_are_isolated() {
        // min(0.5, tri) has kinks at 0.5 and 1.5; a jump at 1.7 (0 beyond).
        let f = |y: f64| {
            if y > 1.7 {
                0.0
            } else {
                (1.0 - (y - 1.0).abs()).clamp(0.0, 0.5)
            }
        };
        let (area, _) = area_and_moment(0.0, 3.0, 5, &f);
        // Exact: 0.125 + 0.5 * 1.0 + area of the ramp 1.5..1.7 from 0.5 to 0.3.
        let want = 0.125 + 0.5 + 0.2 * 0.4;
        assert!((area - want).abs() < 1e-9, "{area} vs {want}");
    }
}
