//! The Pomet–Praly projection operator for one scalar parameter (docs/MODEL.md §2).
//!
//! For a parameter constrained to `|p − m| ≤ R` the convex function
//! `g(p) = ((p − m)² − r²)/(ε r²)` with `r² = R²/(1 + ε)` is ≤ 0 on the inner set
//! `|p − m| ≤ r` and reaches 1 exactly on the outer boundary `|p − m| = R`. Scaling an
//! outward-pointing update by `1 − g` makes it vanish on that boundary, so the estimate
//! cannot leave the set in exact arithmetic, while inside the inner set the adaptive law
//! is untouched.

/// A scalar parameter set `[centre − R, centre + R]` with its projection tolerance `ε`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectionSet {
    lower: f64,
    upper: f64,
    centre: f64,
    /// `r² = R²/(1+ε)`.
    inner_sq: f64,
    /// `1/(ε r²)`.
    inv_eps_inner_sq: f64,
}

impl ProjectionSet {
    /// The set `[lower, upper]` with tolerance `eps > 0`. The caller validates the inputs.
    pub fn new(lower: f64, upper: f64, eps: f64) -> Self {
        let centre = 0.5 * (lower + upper);
        let half_width = 0.5 * (upper - lower);
        let inner_sq = half_width * half_width / (1.0 + eps);
        ProjectionSet {
            lower,
            upper,
            centre,
            inner_sq,
            inv_eps_inner_sq: 1.0 / (eps * inner_sq),
        }
    }

    /// The symmetric set `[−bound, bound]`.
    pub fn symmetric(bound: f64, eps: f64) -> Self {
        ProjectionSet::new(-bound, bound, eps)
    }

    /// Lower edge of the set.
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// Upper edge of the set.
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// `g(p)`, negative inside the inner set, 1 on the outer boundary.
    #[inline]
    pub fn g(&self, p: f64) -> f64 {
        let d = p - self.centre;
        (d * d - self.inner_sq) * self.inv_eps_inner_sq
    }

    /// `Proj(p, y)`: `y (1 − g(p))` when `g(p) > 0` and `y` points outward, else `y`.
    #[inline]
    pub fn project(&self, p: f64, y: f64) -> f64 {
        let g = self.g(p);
        if g > 0.0 && y * (p - self.centre) > 0.0 {
            y * (1.0 - g)
        } else {
            y
        }
    }

    /// Clamps `p` into the set; returns the clamped value and whether it moved.
    ///
    /// A numerical safety net only: the projection keeps exact trajectories inside, but a
    /// finite integration step can overshoot the boundary by a rounding-sized amount.
    #[inline]
    pub fn clamp(&self, p: f64) -> (f64, bool) {
        let (lo, hi) = (self.lower, self.upper);
        if p < lo {
            (lo, true)
        } else if p > hi {
            (hi, true)
        } else {
            (p, false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inner_set_is_free() {
        let s = ProjectionSet::new(0.1, 10.0, 0.1);
        let r = (s.inner_sq).sqrt();
        for &p in &[5.05, 5.05 + 0.999 * r, 5.05 - 0.999 * r] {
            for &y in &[-3.0, 0.0, 7.5] {
                assert_eq!(s.project(p, y), y);
            }
        }
    }

    #[test]
    fn boundary_update_vanishes_outward() {
        let s = ProjectionSet::symmetric(10.0, 0.1);
        assert!((s.g(10.0) - 1.0).abs() < 1e-12);
        assert!(s.project(10.0, 5.0).abs() < 1e-12);
        assert!(s.project(-10.0, -5.0).abs() < 1e-12);
        // Inward updates pass unchanged.
        assert_eq!(s.project(10.0, -5.0), -5.0);
        assert_eq!(s.project(-10.0, 5.0), 5.0);
    }

    #[test]
    fn between_sets_outward_update_is_scaled_down() {
        let s = ProjectionSet::symmetric(1.0, 0.1);
        let p = 0.97;
        let y = 2.0;
        let out = s.project(p, y);
        assert!(out > 0.0 && out < y);
        assert!((out - y * (1.0 - s.g(p))).abs() < 1e-15);
    }

    #[test]
    fn clamp_reports_moves() {
        let s = ProjectionSet::new(0.1, 10.0, 0.1);
        assert_eq!(s.clamp(11.0), (10.0, true));
        assert_eq!(s.clamp(0.0), (0.1, true));
        assert_eq!(s.clamp(3.0), (3.0, false));
    }
}
