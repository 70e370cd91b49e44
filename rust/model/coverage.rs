//! Where the multirate integrator is shown accurate, and the switch to RK4 elsewhere.
//!
//! The multirate scheme (`integrate::multirate`) is checked against RK4 at a quarter of the
//! scenario's stable step on the paper cases, the third-order example and seeded random
//! scenarios (tests/simulation/test_multirate_default.py): `J` agrees within 1e-6 relative on the
//! shapes admitted here. Measured outside them: plant order 3 (random companion-form
//! plants: runs that disagree with RK4 on divergence), identity and gain input channels
//! (errors up to 4e-5), a reference jump after the start (up to 4e-5), a second-order
//! filter (2e-6) and first-order filters with a pole, `c/(s + a)` (1.4e-6), slow modes
//! near `|p|·H = 0.03` (1.7e-6), lags with `ω_a·H` above 0.09 (1.2e-6) or slower than
//! 45 rad/s, and start-up errors `|r(0)|` above 1.5 (divergence times 3–15 % off RK4's,
//! or a divergence RK4 does not show); benches/multirate_coverage.py measures it. Outside
//! them a run asking for the multirate scheme with `fallback` set integrates with RK4 at
//! `dt` instead, and the model says why.

use crate::control::design::Pole;

/// Largest plant order the multirate scheme is shown accurate on.
pub const MAX_ORDER: usize = 2;
/// Largest order of the control-law filter `D(s)` it is shown accurate on.
pub const MAX_FILTER_ORDER: usize = 1;
/// Largest `|p| · macro_step` over the poles `p` of `Am` and of the unmodeled block: the
/// plant predictor and corrector are RK4 steps of the slow block, accurate while its
/// fastest mode is resolved (paper: 0.021 for poles −21 at 1 ms, 0.017 for −84 at 0.2 ms).
/// Measured (benches/multirate_coverage.py, 200 random draws): J errors of 1.5e-6 and
/// 1.7e-6 at `|p|·H` = 0.028 and 0.026 under the earlier limit 0.03; none above 1e-6
/// below 0.025.
pub const MAX_SLOW_RATE_STEP: f64 = 0.025;
/// Largest start-up tracking error `|r(0)|` (the plant starts at rest, so `e(0) = r(0)`;
/// paper cases: 1). The start-up transient excites the fast mode in proportion to `e(0)`;
/// measured with `e(0)` in 1.5–2.5 (benches/multirate_coverage.py): 6 of 6 draws with the
/// paper-1 nonlinearity diverge, one of them under the multirate scheme only and the
/// others 3–15 % away from RK4's divergence time.
pub const MAX_START_ERROR: f64 = 1.5;
/// Largest `ω_a · macro_step` of the lag input channel: the plant reads `ua` extrapolated
/// quadratically over the macro step, and `ua` follows `u_ad`'s fast mode with bandwidth
/// `ω_a` (no lag at all, `ω_a → ∞`, errs up to 4e-5). Paper: 0.075 (75 rad/s at 1 ms).
/// Measured (benches/multirate_coverage.py, 200 draws each): J errors of 1.0e-6 and 1.2e-6
/// at 0.104 and 0.101, and 1.04e-6 at 0.0996; the largest at most 0.09 is 9.4e-7.
pub const MAX_LAG_RATE_STEP: f64 = 0.09;
/// Smallest lag rate `ω_a` (rad/s). Empirical: the random draws that diverge under the
/// multirate scheme while RK4 stays bounded have lags of 40–42 rad/s (with the paper-1
/// nonlinearity, `ω_a/(k·c)` ≈ 2, where draws with that ratio and faster lags agree);
/// no bound relative to `k·c` or to `|p|` separates them. Paper: 75.
pub const MIN_LAG_RATE: f64 = 45.0;

/// What the check reads of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// Plant order `n`.
    pub n: usize,
    /// Order of the filter `D(s)`.
    pub filter_order: usize,
    /// The filter is `c/s` (first order, pole at 0), the form it is shown accurate on.
    pub integrating_filter: bool,
    /// Largest modulus (rad/s) of the poles of `Am` and of the unmodeled block.
    pub slow_rate: f64,
    /// Macro step after start-up, s.
    pub macro_step: f64,
    /// The input channel is the lag `ω_a/(s + ω_a)`.
    pub lag_channel: bool,
    /// The first jump of the reference or the disturbance after `t = 0` within the
    /// horizon, s.
    pub late_jump: Option<f64>,
    /// Start-up tracking error `|r(0) − c x(0)|`.
    pub start_error: f64,
    /// Rate `ω_a` of the lag input channel, rad/s (0 for other channels).
    pub lag_rate: f64,
}

impl Shape {
    /// The largest modulus of `poles` (rad/s), 0 for none.
    pub fn fastest(poles: &[Pole]) -> f64 {
        poles.iter().map(|p| p.re.hypot(p.im)).fold(0.0, f64::max)
    }
}

/// `None` when the multirate scheme is shown accurate on `shape`, else the reason it is
/// not (a sentence naming the quantity and its limit).
pub fn uncovered(shape: &Shape) -> Option<String> {
    if shape.n > MAX_ORDER {
        return Some(format!(
            "plant order {} is above {MAX_ORDER}, the largest the multirate integrator is \
             checked on",
            shape.n
        ));
    }
    if shape.filter_order > MAX_FILTER_ORDER {
        return Some(format!(
            "filter order {} is above {MAX_FILTER_ORDER}, the largest the multirate \
             integrator is checked on",
            shape.filter_order
        ));
    }
    if !shape.lag_channel {
        // Without the lag the plant reads u_ad, fast mode included, and the macro step
        // samples it: measured errors in J up to 4e-5 (identity and gain channels).
        return Some(
            "the input channel is not a lag (the plant would read u_ad's fast mode \
             unfiltered), which the multirate integrator is not checked accurate on"
                .into(),
        );
    }
    if let Some(t) = shape.late_jump {
        return Some(format!(
            "the reference or the disturbance jumps at t = {t} s after the start, which the multirate \
             integrator is not checked accurate on"
        ));
    }
    if !shape.integrating_filter {
        return Some(
            "the filter is not of the form c/s, which the multirate integrator is checked \
             accurate on"
                .into(),
        );
    }
    let lag = shape.lag_rate * shape.macro_step;
    if !(lag <= MAX_LAG_RATE_STEP) {
        return Some(format!(
            "ω_a·macro_step = {:.1} rad/s · {} s = {lag:.3} is above {MAX_LAG_RATE_STEP} \
             (the lag passes u_ad's fast mode to the plant's macro step; a macro step of at \
             most {:.3e} s would do)",
            shape.lag_rate,
            shape.macro_step,
            MAX_LAG_RATE_STEP / shape.lag_rate
        ));
    }
    if shape.lag_channel && !(shape.lag_rate >= MIN_LAG_RATE) {
        return Some(format!(
            "the lag rate ω_a = {:.1} rad/s is below {MIN_LAG_RATE} rad/s, the slowest lag \
             the multirate integrator is checked accurate on",
            shape.lag_rate
        ));
    }
    if !(shape.start_error <= MAX_START_ERROR) {
        return Some(format!(
            "the start-up error |r(0)| = {:.3} is above {MAX_START_ERROR}, the largest the \
             multirate integrator is checked accurate on",
            shape.start_error
        ));
    }
    let product = shape.slow_rate * shape.macro_step;
    if !(product <= MAX_SLOW_RATE_STEP) {
        return Some(format!(
            "|p|·macro_step = {:.1} rad/s · {} s = {product:.3} is above \
             {MAX_SLOW_RATE_STEP} (fastest plant pole not resolved; a macro step of at most \
             {:.3e} s would be)",
            shape.slow_rate,
            shape.macro_step,
            MAX_SLOW_RATE_STEP / shape.slow_rate
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(re: f64, h: f64) -> Shape {
        Shape {
            n: 2,
            filter_order: 1,
            integrating_filter: true,
            slow_rate: Shape::fastest(&[Pole { re, im: 0.743 }, Pole { re: -2.0, im: 0.0 }]),
            macro_step: h,
            lag_channel: true,
            late_jump: None,
            start_error: 1.0,
            lag_rate: 75.0,
        }
    }

    #[test]
    fn paper_cases_are_covered() {
        assert_eq!(uncovered(&paper(-21.0, 1e-3)), None);
        assert_eq!(uncovered(&paper(-84.0, 2e-4)), None);
    }

    #[test]
    fn each_limit_gives_its_reason() {
        let fast = uncovered(&paper(-84.0, 1e-3)).expect("case 3 at 1 ms is not covered");
        assert!(
            fast.contains("macro_step") && fast.contains("2.976e-4"),
            "{fast}"
        );
        let order = uncovered(&Shape {
            n: 3,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(order.contains("plant order 3"), "{order}");
        let filter = uncovered(&Shape {
            filter_order: 2,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(filter.contains("filter order 2"), "{filter}");
        let pole = uncovered(&Shape {
            integrating_filter: false,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(pole.contains("c/s"), "{pole}");
        let gain = uncovered(&Shape {
            lag_channel: false,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(gain.contains("input channel is not a lag"), "{gain}");
        let jump = uncovered(&Shape {
            late_jump: Some(2.0),
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(jump.contains("t = 2 s"), "{jump}");
        let start = uncovered(&Shape {
            start_error: 2.0,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(start.contains("|r(0)| = 2.000"), "{start}");
        let lag = uncovered(&Shape {
            lag_rate: 200.0,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(
            lag.contains("ω_a·macro_step") && lag.contains("4.500e-4"),
            "{lag}"
        );
        let slow = uncovered(&Shape {
            lag_rate: 40.0,
            ..paper(-21.0, 1e-3)
        })
        .unwrap();
        assert!(slow.contains("ω_a = 40.0 rad/s"), "{slow}");
        let nan = Shape {
            slow_rate: f64::NAN,
            ..paper(-21.0, 1e-3)
        };
        assert!(uncovered(&nan).is_some());
    }
}
