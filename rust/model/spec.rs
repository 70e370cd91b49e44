//! `ModelSpec`: plain data describing one experiment, as a user writes it; nothing here is
//! checked (that is [`super::validated::Model::new`]'s job).

use super::integrator::{IntegratorSpec, MultirateSettings};
use super::nonlinearity::{Drive, Nonlinearity};
use super::plant::InputChannel;
use super::reference::Reference;
use super::signals::SignalsSpec;
use crate::control::design::Pole;
use crate::error::{CoreError, Result};

/// How the nominal feedback `km` is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Feedback {
    /// Desired poles of `Am = A − b kmᵀ`; `km` by Ackermann's formula.
    Poles(Vec<Pole>),
    /// `km` directly (`km = 0` with a Hurwitz `A` is the "A = Am" form).
    Gains(Vec<f64>),
}

/// Unmodeled dynamics as a transfer function (coefficients highest power first).
#[derive(Debug, Clone, PartialEq)]
pub struct UnmodeledSpec {
    pub num: Vec<f64>,
    pub den: Vec<f64>,
    pub drive: Drive,
}

/// The plant as given (docs/MODEL.md §1). `a` is `n × n` row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantSpec {
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub feedback: Feedback,
    pub channel: InputChannel,
    pub unmodeled: Option<UnmodeledSpec>,
    pub nonlinearity: Nonlinearity,
    /// Transport delay `τ ≥ 0` (s) of the input `u` before the input channel: the plant
    /// receives `W{u(t − τ)}`, with `u = 0` before `t = 0` (docs/MODEL.md §1).
    pub input_delay: f64,
}

/// L1 settings (docs/MODEL.md §2). `q` is `n × n` row-major; the filter `D(s)` as coefficient lists.
#[derive(Debug, Clone, PartialEq)]
pub struct L1Spec {
    pub gamma: f64,
    pub q: Vec<f64>,
    pub omega_bounds: [f64; 2],
    pub theta_bound: f64,
    pub sigma_bound: f64,
    pub eps: f64,
    pub filter_num: Vec<f64>,
    pub filter_den: Vec<f64>,
}

/// Gain-schedule settings (docs/MODEL.md §3): the fixed gain and the fuzzy schedule's constants.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleSpec {
    /// Fixed feedback gain `k` (also used when `|e| ≤ ke` or no rule fires).
    pub k_fixed: f64,
    /// Input normalisation `e_n = min(kp |e|, 1)`.
    pub kp: f64,
    /// Input normalisation `ė_n = min(kd |ė|, 1)`.
    pub kd: f64,
    /// The fuzzy gain is used only while `|e| > ke`.
    pub ke: f64,
    /// Gain update period in s (zero-order hold in between).
    pub gain_period: f64,
}

/// Everything that defines one experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec {
    pub plant: PlantSpec,
    pub l1: L1Spec,
    pub schedule: ScheduleSpec,
    pub reference: Reference,
    /// Horizon in s.
    pub t_end: f64,
    /// Integration step of RK4 in s.
    pub dt: f64,
    /// How the loop is integrated.
    pub integrator: IntegratorSpec,
    /// Sampling period of the objective and the recorded trajectory, in s.
    pub sample_dt: f64,
    /// Objective weights `J = Σ γ₁ e² + γ₂ u²`.
    pub gamma1: f64,
    pub gamma2: f64,
    /// Initial states, disturbance and sensor noise (all absent by default).
    pub signals: SignalsSpec,
}

impl ModelSpec {
    /// The paper's test case 1, 2 or 3 (docs/MODEL.md §1), 8 s, as the shipped scenario
    /// files give it: on the guarded multirate default (macro step 1e-3 s and RK4 step
    /// `dt` = 1e-5 s for its fallback and checks in cases 1 and 2; 2e-4 s and 2e-6 s in
    /// case 3, docs/MODEL.md §6.4).
    pub fn paper(case: u32) -> Result<Self> {
        let re = match case {
            1 | 2 => -21.0,
            3 => -84.0,
            _ => {
                return Err(CoreError::OutOfRange {
                    field: "case".into(),
                    value: case as f64,
                    allowed: "1, 2 or 3".into(),
                })
            }
        };
        let (nonlinearity, unmodeled) = if case == 1 {
            (Nonlinearity::Paper1, None)
        } else {
            (
                Nonlinearity::Paper2,
                Some(UnmodeledSpec {
                    num: vec![1.0, -1.0],
                    den: vec![1.0, 3.0, 2.0],
                    drive: Drive::Paper2,
                }),
            )
        };
        Ok(ModelSpec {
            plant: PlantSpec {
                a: vec![0.0, 1.0, 0.0, 0.0],
                b: vec![0.0, 1.0],
                c: vec![1.0, 0.0],
                feedback: Feedback::Poles(vec![Pole { re, im: 0.743 }, Pole { re, im: -0.743 }]),
                channel: InputChannel::Lag { omega_a: 75.0 },
                unmodeled,
                nonlinearity,
                input_delay: 0.0,
            },
            l1: L1Spec {
                gamma: 1e6,
                q: vec![1.0, 0.0, 0.0, 1.0],
                omega_bounds: [0.1, 10.0],
                theta_bound: 10.0,
                sigma_bound: 100.0,
                eps: 0.1,
                filter_num: vec![1.0],
                filter_den: vec![1.0, 0.0],
            },
            schedule: ScheduleSpec {
                k_fixed: 20.0,
                kp: 0.1,
                kd: 0.05,
                ke: 0.1,
                gain_period: 1e-3,
            },
            reference: Reference::paper(),
            t_end: 8.0,
            dt: if case == 3 { 2e-6 } else { 1e-5 },
            // |p|·H ≈ 0.02 for the plant's RK4 macro steps.
            integrator: IntegratorSpec::Multirate(MultirateSettings {
                macro_step: if case == 3 { 2e-4 } else { 1e-3 },
                ..MultirateSettings::default()
            }),
            sample_dt: 0.01,
            gamma1: 1.0,
            gamma2: 1e-3,
            signals: SignalsSpec::default(),
        })
    }
}
