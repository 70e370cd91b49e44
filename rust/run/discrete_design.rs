//! The offline half of the discrete controller: a [`Model`] and its gain schedule turned
//! into the constants of `fuzzy_l1_deploy::Design` for a sample time `Ts`
//! (docs/DEPLOY.md, docs/MODEL.md §11).
//!
//! `E = e^{Am Ts}` and `Φ = ∫₀^Ts e^{Am τ} dτ` come from one Van Loan exponential;
//! `B̄ = [b, b⊥]` with `b⊥` an orthonormal basis of the complement of `b`;
//! `G = −B̄⁻¹ Φ⁻¹ E`, `H = Φ B̄`. Everything is computed in `f64` and rounded once to the
//! controller's float type.

use fuzzy_l1_deploy::filter::{FilterDesign, MAX_FILTER};
use fuzzy_l1_deploy::flc::Schedule;
use fuzzy_l1_deploy::{Design, Real};
use nalgebra::{DMatrix, DVector};

use crate::analysis::vanloan;
use crate::error::{check_finite, CoreError, Result};
use crate::fuzzy::flc_tables;
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// Relative tolerance of "`Ts` divides the period".
const DIVIDES_TOL: f64 = 1e-9;

/// The discrete design with the plant order known at run time; matrices row-major `n × n`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteDesign {
    pub n: usize,
    /// Sample time (s).
    pub ts: f64,
    /// Samples per gain update.
    pub gain_every: u32,
    pub am: Vec<f64>,
    pub e: Vec<f64>,
    pub phi: Vec<f64>,
    /// `B̄ = [b, b⊥]`, column 0 is `b`.
    pub bbar: Vec<f64>,
    pub h: Vec<f64>,
    pub g: Vec<f64>,
    pub km: Vec<f64>,
    pub c: Vec<f64>,
    pub kg: f64,
    pub c_am: Vec<f64>,
    pub c_bbar: Vec<f64>,
    pub filter: FilterDesign<f64>,
    pub schedule: Schedule<f64>,
}

/// `period / ts` as a positive integer, or an error on `sample_time` naming `what`.
pub fn samples_per(period: f64, ts: f64, what: &str) -> Result<u64> {
    let q = period / ts;
    let m = q.round();
    if !(m >= 1.0 && (q - m).abs() <= DIVIDES_TOL * q && m < u32::MAX as f64) {
        return Err(CoreError::invalid(
            "sample_time",
            format!("{ts} s must divide {what} = {period} s an integer number of times"),
        ));
    }
    Ok(m as u64)
}

fn mat(n: usize, m: &DMatrix<f64>) -> Vec<f64> {
    (0..n * n).map(|k| m[(k / n, k % n)]).collect()
}

/// An orthonormal basis of the complement of `b` (`n − 1` columns), by Gram–Schmidt of
/// the unit vectors against `b/|b|`, taking `e_j` in order and keeping those whose
/// remainder is not negligible.
fn complement(b: &DVector<f64>) -> Vec<DVector<f64>> {
    let n = b.len();
    let mut q: Vec<DVector<f64>> = vec![b / b.norm()];
    for j in 0..n {
        if q.len() == n {
            break;
        }
        let mut v = DVector::<f64>::zeros(n);
        v[j] = 1.0;
        for qi in &q {
            let p = qi.dot(&v);
            v -= qi * p;
        }
        let norm = v.norm();
        if norm > 1e-8 {
            q.push(v / norm);
        }
    }
    q.split_off(1)
}

impl DiscreteDesign {
    /// The design of `model` under `gain` at sample time `ts` (s). Errors name
    /// `sample_time` (not positive, not finite, not dividing the gain period of a fuzzy
    /// schedule, `Φ` singular), `l1.filter` (order above the controller's capacity) or the
    /// part of `fuzzy` the controller cannot hold.
    pub fn new(model: &Model, gain: &GainSchedule, ts: f64) -> Result<Self> {
        check_finite("sample_time", ts)?;
        if !(ts > 0.0) {
            return Err(CoreError::OutOfRange {
                field: "sample_time".into(),
                value: ts,
                allowed: "> 0".into(),
            });
        }
        let n = model.plant.n;
        let am = DMatrix::from_fn(n, n, |i, j| model.l1.am[i][j]);
        let b = DVector::from_fn(n, |i, _| model.plant.b[i]);
        let step = vanloan::step(&am, ts)?;
        let (e, phi) = (step.phi, step.psi);
        let mut bbar = DMatrix::<f64>::zeros(n, n);
        bbar.set_column(0, &b);
        for (k, v) in complement(&b).iter().enumerate() {
            bbar.set_column(k + 1, v);
        }
        let phi_inv = phi
            .clone()
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()));
        let bbar_inv = bbar.clone().try_inverse();
        let (Some(phi_inv), Some(bbar_inv)) = (phi_inv, bbar_inv) else {
            return Err(CoreError::design(
                "sample_time",
                format!("Φ(Ts) = ∫ e^(Am τ) dτ over Ts = {ts} s is singular"),
            ));
        };
        let g = -(&bbar_inv * &phi_inv * &e);
        let h = &phi * &bbar;
        let c = DVector::from_fn(n, |i, _| model.plant.c[i]);
        let c_am = am.transpose() * &c;
        let c_bbar = bbar.transpose() * &c;
        if !g.iter().chain(h.iter()).all(|v| v.is_finite()) {
            return Err(CoreError::design(
                "sample_time",
                "the discretisation is not finite",
            ));
        }
        let gain_every = match gain {
            GainSchedule::Fuzzy(_) => {
                samples_per(model.schedule.gain_period, ts, "schedule.gain_period")? as u32
            }
            GainSchedule::Fixed => 1,
        };
        Ok(DiscreteDesign {
            n,
            ts,
            gain_every,
            am: mat(n, &am),
            e: mat(n, &e),
            phi: mat(n, &phi),
            bbar: mat(n, &bbar),
            h: mat(n, &h),
            g: mat(n, &g),
            km: model.plant.km[..n].to_vec(),
            c: c.iter().copied().collect(),
            kg: model.l1.kg,
            c_am: c_am.iter().copied().collect(),
            c_bbar: c_bbar.iter().copied().collect(),
            filter: filter_design(model)?,
            schedule: schedule(model, gain)?,
        })
    }

    /// The constants as the controller's `Design` for order `N == self.n` in float `F`.
    pub fn to_fixed<F: Real, const N: usize>(&self) -> Design<F, N> {
        assert_eq!(N, self.n, "design order");
        let f = |v: f64| F::from_f64(v);
        let m = |v: &[f64]| core::array::from_fn(|i| core::array::from_fn(|j| f(v[i * N + j])));
        let vec = |v: &[f64]| core::array::from_fn(|i| f(v[i]));
        Design {
            ts: f(self.ts),
            gain_every: self.gain_every,
            e: m(&self.e),
            h: m(&self.h),
            g: m(&self.g),
            km: vec(&self.km),
            c: vec(&self.c),
            kg: f(self.kg),
            c_am: vec(&self.c_am),
            c_bbar: vec(&self.c_bbar),
            filter: FilterDesign {
                order: self.filter.order,
                den: self.filter.den.map(f),
                num: self.filter.num.map(f),
            },
            schedule: self.schedule.cast(),
        }
    }
}

fn filter_design(model: &Model) -> Result<FilterDesign<f64>> {
    let (den, num, d) = model.l1.filter.coefficients();
    let m = den.len();
    if m > MAX_FILTER || d != 0.0 {
        return Err(CoreError::OutOfRange {
            field: "l1.filter".into(),
            value: m as f64,
            allowed: format!("a strictly proper D(s) of order ≤ {MAX_FILTER}"),
        });
    }
    let mut f = FilterDesign {
        order: m,
        den: [0.0; MAX_FILTER],
        num: [0.0; MAX_FILTER],
    };
    f.den[..m].copy_from_slice(den);
    f.num[..m].copy_from_slice(num);
    Ok(f)
}

fn schedule(model: &Model, gain: &GainSchedule) -> Result<Schedule<f64>> {
    let s = &model.schedule;
    Ok(Schedule {
        k_fixed: s.k_fixed,
        kp: s.kp,
        kd: s.kd,
        ke: s.ke,
        flc: match gain {
            GainSchedule::Fixed => None,
            GainSchedule::Fuzzy(sys) => Some(flc_tables(sys)?),
        },
    })
}
