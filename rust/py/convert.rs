//! Python dict → [`ModelSpec`]: the scenario crosses the boundary once per call as plain
//! numbers and lists (`Scenario.to_core()` on the Python side writes this layout).
//!
//! Missing keys and values of the wrong type become `CoreError`s naming the dotted field,
//! so they surface as the same typed exceptions as the core's own validation.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::design::Pole;
use crate::error::{CoreError, Result};
use crate::expr::{Context, Expr};
use crate::model::disturbance::{DisturbanceShape, DisturbanceSpec};
use crate::model::integrator::MultirateSettings;
use crate::model::noise::NoiseSpec;
use crate::model::nonlinearity::{Drive, Nonlinearity};
use crate::model::plant::InputChannel;
use crate::model::reference::{Interpolation, Reference, Sampled};
use crate::model::signals::SignalsSpec;
use crate::model::{
    Feedback, IntegratorSpec, L1Spec, ModelSpec, PlantSpec, ScheduleSpec, UnmodeledSpec,
};

/// A dict together with its dotted path, for error messages.
pub struct Section<'py> {
    dict: Bound<'py, PyDict>,
    path: String,
}

impl<'py> Section<'py> {
    fn field(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn any(&self, key: &str) -> Result<Bound<'py, PyAny>> {
        match self.dict.get_item(key) {
            Ok(Some(v)) => Ok(v),
            _ => Err(CoreError::invalid(self.field(key), "missing")),
        }
    }

    fn optional(&self, key: &str) -> Option<Bound<'py, PyAny>> {
        match self.dict.get_item(key) {
            Ok(Some(v)) if !v.is_none() => Some(v),
            _ => None,
        }
    }

    fn section(&self, key: &str) -> Result<Section<'py>> {
        let v = self.any(key)?;
        section_of(&v, self.field(key))
    }

    fn f64(&self, key: &str) -> Result<f64> {
        self.any(key)?
            .extract::<f64>()
            .map_err(|_| CoreError::invalid(self.field(key), "must be a real number"))
    }

    fn u32(&self, key: &str) -> Result<u32> {
        self.any(key)?
            .extract::<u32>()
            .map_err(|_| CoreError::invalid(self.field(key), "must be a non-negative integer"))
    }

    fn bool(&self, key: &str) -> Result<bool> {
        let v = self.any(key)?;
        // Only a real bool: 0/1 would hide a typo in a file.
        match v.cast::<pyo3::types::PyBool>() {
            Ok(b) => Ok(b.is_true()),
            Err(_) => Err(CoreError::invalid(self.field(key), "must be true or false")),
        }
    }

    fn str(&self, key: &str) -> Result<String> {
        self.any(key)?
            .extract::<String>()
            .map_err(|_| CoreError::invalid(self.field(key), "must be a string"))
    }

    fn vec(&self, key: &str) -> Result<Vec<f64>> {
        vector_of(&self.any(key)?, &self.field(key))
    }

    /// A square or rectangular matrix given as a list of rows, flattened row-major.
    fn matrix(&self, key: &str) -> Result<Vec<f64>> {
        let field = self.field(key);
        let rows: Vec<Vec<f64>> = self
            .any(key)?
            .extract()
            .map_err(|_| CoreError::shape(&field, "a 2-D array of numbers", "something else"))?;
        let width = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|r| r.len() != width) {
            return Err(CoreError::shape(
                &field,
                "rows of equal length",
                "ragged rows",
            ));
        }
        if rows.len() != width {
            return Err(CoreError::shape(
                &field,
                "a square matrix",
                format!("{}x{}", rows.len(), width),
            ));
        }
        Ok(rows.into_iter().flatten().collect())
    }
}

/// The dict `v` as a section at `path`.
///
/// Every number in it, and in every list of numbers, must be finite, whether or not the
/// chosen kind reads it (a `step` reference carries an `omega` too): a NaN kept where it
/// does nothing today is a wrong result as soon as the kind changes, and no value of an
/// ignored field can be meant as NaN.
pub fn section_of<'py>(v: &Bound<'py, PyAny>, path: String) -> Result<Section<'py>> {
    let dict = v
        .cast::<PyDict>()
        .map_err(|_| CoreError::invalid(&path, "must be a mapping"))?
        .clone();
    let s = Section { dict, path };
    for (key, value) in s.dict.iter() {
        let Ok(key) = key.extract::<String>() else {
            continue;
        };
        if let Ok(x) = value.extract::<f64>() {
            crate::error::check_finite(&s.field(&key), x)?;
        } else if let Ok(xs) = value.extract::<Vec<f64>>() {
            crate::error::check_all_finite(&s.field(&key), &xs)?;
        }
    }
    Ok(s)
}

fn vector_of(v: &Bound<'_, PyAny>, field: &str) -> Result<Vec<f64>> {
    v.extract::<Vec<f64>>()
        .map_err(|_| CoreError::shape(field, "a 1-D array of numbers", "something else"))
}

fn unknown(field: String, kind: &str, allowed: &str) -> CoreError {
    CoreError::invalid(field, format!("unknown kind {kind:?}, allowed: {allowed}"))
}

/// Compiles the string at `key` in `context`; the error names `field` (the signal, as the
/// user knows it) and the position in the text.
fn expression(s: &Section<'_>, key: &str, context: Context, field: &str) -> Result<Box<Expr>> {
    let src = s.str(key)?;
    Expr::parse(&src, context)
        .map(Box::new)
        .map_err(|e| e.into_core(field))
}

fn nonlinearity(s: &Section<'_>) -> Result<Nonlinearity> {
    let kind = s.str("kind")?;
    Ok(match kind.as_str() {
        "zero" => Nonlinearity::Zero,
        "paper1" => Nonlinearity::Paper1,
        "paper2" => Nonlinearity::Paper2,
        "linear" => Nonlinearity::Linear(s.vec("weights")?),
        "expr" => Nonlinearity::Expr(expression(s, "expr", Context::Plant, &s.path)?),
        _ => {
            return Err(unknown(
                s.field("kind"),
                &kind,
                "zero, paper1, paper2, linear, expr",
            ))
        }
    })
}

fn drive(s: &Section<'_>) -> Result<Drive> {
    let kind = s.str("kind")?;
    Ok(match kind.as_str() {
        "paper2" => Drive::Paper2,
        "linear" => Drive::Linear(s.vec("weights")?),
        "expr" => Drive::Expr(expression(s, "expr", Context::Drive, &s.path)?),
        _ => return Err(unknown(s.field("kind"), &kind, "paper2, linear, expr")),
    })
}

fn channel(s: &Section<'_>) -> Result<InputChannel> {
    let kind = s.str("kind")?;
    Ok(match kind.as_str() {
        "identity" => InputChannel::Identity,
        "lag" => InputChannel::Lag {
            omega_a: s.f64("omega_a")?,
        },
        "gain" => InputChannel::Gain(s.f64("gain")?),
        _ => return Err(unknown(s.field("kind"), &kind, "identity, lag, gain")),
    })
}

fn plant(s: &Section<'_>) -> Result<PlantSpec> {
    let feedback = match (s.optional("poles"), s.optional("km")) {
        (Some(p), None) => {
            let field = s.field("poles");
            let pairs: Vec<[f64; 2]> = p.extract().map_err(|_| {
                CoreError::shape(&field, "a list of [re, im] pairs", "something else")
            })?;
            Feedback::Poles(pairs.into_iter().map(|[re, im]| Pole { re, im }).collect())
        }
        (None, Some(k)) => Feedback::Gains(vector_of(&k, &s.field("km"))?),
        _ => {
            return Err(CoreError::invalid(
                s.field("poles"),
                "give exactly one of poles or km",
            ))
        }
    };
    let unmodeled = match s.optional("unmodeled") {
        None => None,
        Some(u) => {
            let u = section_of(&u, s.field("unmodeled"))?;
            Some(UnmodeledSpec {
                num: u.vec("num")?,
                den: u.vec("den")?,
                drive: drive(&u.section("drive")?)?,
            })
        }
    };
    Ok(PlantSpec {
        a: s.matrix("A")?,
        b: s.vec("b")?,
        c: s.vec("c")?,
        feedback,
        channel: channel(&s.section("input_channel")?)?,
        unmodeled,
        nonlinearity: nonlinearity(&s.section("nonlinearity")?)?,
        input_delay: match s.optional("input_delay") {
            None => 0.0,
            Some(_) => s.f64("input_delay")?,
        },
    })
}

fn l1(s: &Section<'_>) -> Result<L1Spec> {
    let bounds = s.vec("omega_bounds")?;
    if bounds.len() != 2 {
        return Err(CoreError::shape(
            s.field("omega_bounds"),
            "[lower, upper]",
            format!("{} numbers", bounds.len()),
        ));
    }
    Ok(L1Spec {
        gamma: s.f64("gamma")?,
        q: s.matrix("Q")?,
        omega_bounds: [bounds[0], bounds[1]],
        theta_bound: s.f64("theta_bound")?,
        sigma_bound: s.f64("sigma_bound")?,
        eps: s.f64("eps")?,
        filter_num: s.vec("filter_num")?,
        filter_den: s.vec("filter_den")?,
    })
}

/// Deepest nesting of sums in a reference (a sum of sums of …); reading is recursive.
pub const MAX_SUM_NESTING: usize = 16;

/// Most terms of a sum, over all its levels together.
pub const MAX_SUM_TERMS: usize = 1_000;

/// Reads a reference (also each term of a sum); public for `_core.reference_eval`.
pub fn reference(s: &Section<'_>) -> Result<Reference> {
    reference_at(s, 0, &mut 0)
}

fn reference_at(s: &Section<'_>, nesting: usize, terms_seen: &mut usize) -> Result<Reference> {
    let kind = s.str("kind")?;
    let sinusoid = || -> Result<[f64; 4]> {
        Ok([
            s.f64("amplitude")?,
            s.f64("omega")?,
            s.f64("phase")?,
            s.f64("offset")?,
        ])
    };
    Ok(match kind.as_str() {
        "cosine" => {
            let [amplitude, omega, phase, offset] = sinusoid()?;
            Reference::Cosine {
                amplitude,
                omega,
                phase,
                offset,
            }
        }
        "sine" => {
            let [amplitude, omega, phase, offset] = sinusoid()?;
            Reference::Sine {
                amplitude,
                omega,
                phase,
                offset,
            }
        }
        "step" => Reference::Step {
            value: s.f64("value")?,
            start: s.f64("start")?,
        },
        "square" => Reference::Square {
            amplitude: s.f64("amplitude")?,
            period: s.f64("period")?,
            rise: s.f64("rise")?,
            offset: s.f64("offset")?,
        },
        "sum" => {
            let field = s.field("terms");
            let list = s
                .any("terms")?
                .extract::<Vec<Bound<'_, PyAny>>>()
                .map_err(|_| CoreError::invalid(&field, "must be a list of references"))?;
            if nesting >= MAX_SUM_NESTING {
                return Err(CoreError::OutOfRange {
                    field,
                    value: (nesting + 1) as f64,
                    allowed: format!("sums nested at most {MAX_SUM_NESTING} deep"),
                });
            }
            *terms_seen += list.len();
            if *terms_seen > MAX_SUM_TERMS {
                return Err(CoreError::OutOfRange {
                    field,
                    value: *terms_seen as f64,
                    allowed: format!("at most {MAX_SUM_TERMS} terms in all"),
                });
            }
            let terms = list
                .iter()
                .enumerate()
                .map(|(i, t)| {
                    let term = section_of(t, format!("{field}[{i}]"))?;
                    reference_at(&term, nesting + 1, terms_seen)
                })
                .collect::<Result<Vec<_>>>()?;
            Reference::Sum(terms)
        }
        "expr" => {
            let r = expression(s, "expr", Context::Reference, &s.field("expr"))?;
            let dr = match s.optional("rate_expr") {
                Some(_) => expression(s, "rate_expr", Context::Reference, &s.field("rate_expr"))?,
                None => Box::new(
                    r.derivative_t()
                        .map_err(|e| e.into_core(&s.field("expr")))?,
                ),
            };
            Reference::Expr { r, dr }
        }
        "sampled" => {
            let kind = s.str("interpolation")?;
            let interpolation = match kind.as_str() {
                "linear" => Interpolation::Linear,
                "pchip" => Interpolation::Pchip,
                _ => return Err(unknown(s.field("interpolation"), &kind, "linear, pchip")),
            };
            let sampled = Sampled::new(&s.path, s.vec("times")?, s.vec("values")?, interpolation)?;
            Reference::Sampled(Box::new(sampled))
        }
        _ => {
            return Err(unknown(
                s.field("kind"),
                &kind,
                "cosine, sine, step, square, sum, expr, sampled",
            ))
        }
    })
}

fn integrator(s: &Section<'_>) -> Result<IntegratorSpec> {
    let kind = s.str("kind")?;
    Ok(match kind.as_str() {
        "rk4" => IntegratorSpec::Rk4,
        "multirate" => IntegratorSpec::Multirate(MultirateSettings {
            macro_step: s.f64("macro_step")?,
            ratio: s.f64("ratio")?,
            correctors: s.u32("correctors")?,
            startup_step: s.f64("startup_step")?,
            startup_ratio: s.f64("startup_ratio")?,
            startup_correctors: s.u32("startup_correctors")?,
            startup_time: match s.optional("startup_time") {
                None => None,
                Some(_) => Some(s.f64("startup_time")?),
            },
            fallback: match s.optional("fallback") {
                None => true,
                Some(_) => s.bool("fallback")?,
            },
        }),
        _ => return Err(unknown(s.field("kind"), &kind, "rk4, multirate")),
    })
}

/// `plant.disturbance`: `kind` (`step`, `sine`, `chirp`, `expr`, `table`) and the keys that
/// kind reads, with an optional `direction`.
fn disturbance(s: &Section<'_>) -> Result<DisturbanceSpec> {
    let kind = s.str("kind")?;
    let shape = match kind.as_str() {
        "step" => DisturbanceShape::Step {
            amplitude: s.f64("amplitude")?,
            start: s.f64("start")?,
        },
        "sine" => DisturbanceShape::Sine {
            amplitude: s.f64("amplitude")?,
            frequency: s.f64("frequency")?,
            phase: s.f64("phase")?,
        },
        "chirp" => DisturbanceShape::Chirp {
            amplitude: s.f64("amplitude")?,
            frequency: s.f64("frequency")?,
            frequency_end: s.f64("frequency_end")?,
            duration: s.f64("duration")?,
        },
        "expr" => DisturbanceShape::Expr(expression(
            s,
            "expr",
            Context::Disturbance,
            &s.field("expr"),
        )?),
        "table" => DisturbanceShape::Table(Box::new(Sampled::new(
            &s.path,
            s.vec("times")?,
            s.vec("values")?,
            Interpolation::Linear,
        )?)),
        _ => {
            return Err(unknown(
                s.field("kind"),
                &kind,
                "step, sine, chirp, expr, table",
            ))
        }
    };
    Ok(DisturbanceSpec {
        shape,
        direction: match s.optional("direction") {
            None => None,
            Some(_) => Some(s.vec("direction")?),
        },
    })
}

/// `sensor.noise`.
fn noise(s: &Section<'_>) -> Result<NoiseSpec> {
    let opt =
        |key: &str| -> Result<Option<f64>> { s.optional(key).map(|_| s.f64(key)).transpose() };
    Ok(NoiseSpec {
        std: s.vec("std")?,
        noise_dt: s.f64("noise_dt")?,
        bandwidth: opt("bandwidth")?,
        correlation_time: opt("correlation_time")?,
        seed: s
            .any("seed")?
            .extract::<u64>()
            .map_err(|_| CoreError::invalid(s.field("seed"), "must be an integer in [0, 2^64)"))?,
    })
}

/// The signals of `plant.x0`, `plant.disturbance`, `l1.xhat0` and `sensor.noise`; each
/// absent key is the default (rest, no disturbance, no noise).
fn signals(top: &Section<'_>) -> Result<SignalsSpec> {
    let plant = top.section("plant")?;
    let l1 = top.section("l1")?;
    let noise = match top.optional("sensor") {
        None => None,
        Some(v) => {
            let sensor = section_of(&v, top.field("sensor"))?;
            match sensor.optional("noise") {
                None => None,
                Some(n) => Some(noise(&section_of(&n, sensor.field("noise"))?)?),
            }
        }
    };
    Ok(SignalsSpec {
        x0: match plant.optional("x0") {
            None => Vec::new(),
            Some(_) => plant.vec("x0")?,
        },
        xhat0: l1.optional("xhat0").map(|_| l1.vec("xhat0")).transpose()?,
        disturbance: match plant.optional("disturbance") {
            None => None,
            Some(d) => Some(disturbance(&section_of(&d, plant.field("disturbance"))?)?),
        },
        noise,
    })
}

/// Reads a full model spec from the dict written by `Scenario.to_core()`.
pub fn model_spec(obj: &Bound<'_, PyAny>) -> Result<ModelSpec> {
    let s = section_of(obj, String::new())?;
    let sched = s.section("schedule")?;
    Ok(ModelSpec {
        plant: plant(&s.section("plant")?)?,
        l1: l1(&s.section("l1")?)?,
        schedule: ScheduleSpec {
            k_fixed: sched.f64("k_fixed")?,
            kp: sched.f64("kp")?,
            kd: sched.f64("kd")?,
            ke: sched.f64("ke")?,
            gain_period: sched.f64("gain_period")?,
        },
        reference: reference(&s.section("reference")?)?,
        t_end: s.f64("t_end")?,
        dt: s.f64("dt")?,
        integrator: match s.optional("integrator") {
            None => IntegratorSpec::Rk4,
            Some(_) => integrator(&s.section("integrator")?)?,
        },
        sample_dt: s.f64("sample_dt")?,
        gamma1: s.f64("gamma1")?,
        gamma2: s.f64("gamma2")?,
        signals: signals(&s)?,
    })
}
