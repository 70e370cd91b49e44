//! How the closed loop is integrated: the scheme and the settings of the multirate
//! integrator (the integrator itself lives in `integrate::multirate`; the settings are part of
//! the model so that validation and the time grid can read them).

use crate::error::{check_finite, check_positive, CoreError, Result};

/// The integration scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorSpec {
    /// Classical RK4 with the fixed step `dt` (the reference).
    Rk4,
    /// The multirate scheme of `integrate::multirate`; `dt` is not used.
    Multirate(MultirateSettings),
}

/// Settings of the multirate integrator (times in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultirateSettings {
    /// Plant (slow) macro step after start-up.
    pub macro_step: f64,
    /// Controller sub-step target `h · ω_f` after start-up (RK4 is stable up to 2.8).
    pub ratio: f64,
    /// Corrector passes after start-up (≥ 1).
    pub correctors: u32,
    /// Macro step during start-up.
    pub startup_step: f64,
    /// `h · ω_f` during start-up.
    pub startup_ratio: f64,
    /// Corrector passes during start-up.
    pub startup_correctors: u32,
    /// Length of the careful phase; `None` = [`STARTUP_DECAYS`]` / |Re p|` of the slowest
    /// pole of `Am`.
    pub startup_time: Option<f64>,
    /// Integrate with RK4 at `dt` instead when the model's shape is outside what the
    /// scheme is shown accurate on ([`super::coverage`]).
    pub fallback: bool,
}

impl Default for MultirateSettings {
    fn default() -> Self {
        MultirateSettings {
            macro_step: 1e-3,
            ratio: 2.7,
            correctors: 1,
            startup_step: 2e-4,
            startup_ratio: 0.25,
            startup_correctors: 1,
            startup_time: None,
            fallback: true,
        }
    }
}

/// Default length of the careful phase in time constants `1/|Re p|` of the slowest pole
/// of `Am`. The fast mode decays at `≈ |Re p|` (the real part of its eigenvalues), so it
/// has fallen to `e⁻⁶ ≈ 0.25 %` of its start-up amplitude when the phase ends; on the
/// paper cases a longer phase changes `J` by less than 1e-7 (docs/PERFORMANCE.md).
pub const STARTUP_DECAYS: f64 = 6.0;

/// Checks every setting is in its allowed range; errors name `integrator.<field>`.
pub fn validate_multirate(m: &MultirateSettings) -> Result<()> {
    check_positive("integrator.macro_step", m.macro_step)?;
    check_positive("integrator.startup_step", m.startup_step)?;
    for (field, v) in [
        ("integrator.ratio", m.ratio),
        ("integrator.startup_ratio", m.startup_ratio),
    ] {
        check_positive(field, v)?;
        if v > 2.8 {
            return Err(CoreError::OutOfRange {
                field: field.into(),
                value: v,
                allowed: "(0, 2.8] (RK4 is unstable beyond on the imaginary axis)".into(),
            });
        }
    }
    for (field, v) in [
        ("integrator.correctors", m.correctors),
        ("integrator.startup_correctors", m.startup_correctors),
    ] {
        if !(1..=8).contains(&v) {
            return Err(CoreError::OutOfRange {
                field: field.into(),
                value: v as f64,
                allowed: "1 to 8".into(),
            });
        }
    }
    if let Some(ts) = m.startup_time {
        check_finite("integrator.startup_time", ts)?;
        if ts < 0.0 {
            return Err(CoreError::OutOfRange {
                field: "integrator.startup_time".into(),
                value: ts,
                allowed: ">= 0".into(),
            });
        }
    }
    Ok(())
}
