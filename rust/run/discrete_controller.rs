//! The deployed controller (`fuzzy_l1_deploy`) behind one object-safe interface, with its
//! float type and plant order chosen at run time: the code the sampled-data simulation
//! and the Python `DiscreteController` step is the crate's own `State::step`.

use fuzzy_l1_deploy::{Design, Real, State, MAX_FILTER};

use super::discrete_design::DiscreteDesign;
use crate::error::{CoreError, Result};

/// Float type of the deployed controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

impl Precision {
    /// Parses `"f32"` or `"f64"`; errors name `dtype`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "f32" => Ok(Precision::F32),
            "f64" => Ok(Precision::F64),
            _ => Err(CoreError::invalid(
                "dtype",
                format!("unknown dtype '{name}', expected 'f32' or 'f64'"),
            )),
        }
    }
}

/// The telemetry of the last step, widened to `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct TelemetryF64 {
    pub k: f64,
    /// `[σ̂_m; σ̂_um]` (n entries).
    pub sigma: Vec<f64>,
    /// Filter state (`order` entries).
    pub xi: Vec<f64>,
    pub u_ad: f64,
    /// Predictor state for the next sample (n entries).
    pub x_hat: Vec<f64>,
    pub steps: u32,
    pub no_rule: u32,
}

/// One deployed controller with its own copy of the design.
pub trait DynController: Send + Sync {
    /// One sample (`x` has n entries; values rounded to the controller's float type and
    /// `u` widened back exactly).
    fn step(&mut self, x: &[f64], r: f64, r_dot: f64) -> f64;
    /// Back to rest.
    fn reset(&mut self);
    /// Starts the predictor at `x_hat` (`f64`, length at least the order).
    fn start_predictor(&mut self, x_hat: &[f64]);
    /// The gain in force.
    fn k(&self) -> f64;
    /// `σ̂_m` and `u_ad` of the last step.
    fn sigma_m_u_ad(&self) -> (f64, f64);
    /// Writes `x̂` into `out[..n]`.
    fn x_hat(&self, out: &mut [f64]);
    /// Everything the controller holds.
    fn telemetry(&self) -> TelemetryF64;
}

struct Owned<F, const N: usize> {
    design: Design<F, N>,
    state: State<F, N>,
    order: usize,
}

impl<F: Real + Send + Sync, const N: usize> DynController for Owned<F, N> {
    #[inline]
    fn step(&mut self, x: &[f64], r: f64, r_dot: f64) -> f64 {
        let x: [F; N] = core::array::from_fn(|i| F::from_f64(x[i]));
        self.state
            .step(&self.design, &x, F::from_f64(r), F::from_f64(r_dot))
            .to_f64()
    }

    fn reset(&mut self) {
        self.state = State::new(&self.design);
    }

    fn start_predictor(&mut self, x_hat: &[f64]) {
        let v: [F; N] = core::array::from_fn(|i| F::from_f64(x_hat[i]));
        self.state.start_predictor(&v);
    }

    fn k(&self) -> f64 {
        self.state.telemetry().k.to_f64()
    }

    fn sigma_m_u_ad(&self) -> (f64, f64) {
        let t = self.state.telemetry();
        (t.sigma[0].to_f64(), t.u_ad.to_f64())
    }

    fn x_hat(&self, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(self.state.telemetry().x_hat) {
            *o = v.to_f64();
        }
    }

    fn telemetry(&self) -> TelemetryF64 {
        let t = self.state.telemetry();
        TelemetryF64 {
            k: t.k.to_f64(),
            sigma: t.sigma.iter().map(|v| v.to_f64()).collect(),
            xi: t.xi[..self.order.min(MAX_FILTER)]
                .iter()
                .map(|v| v.to_f64())
                .collect(),
            u_ad: t.u_ad.to_f64(),
            x_hat: t.x_hat.iter().map(|v| v.to_f64()).collect(),
            steps: t.steps,
            no_rule: t.no_rule,
        }
    }
}

fn owned<F: Real + Send + Sync + 'static, const N: usize>(
    d: &DiscreteDesign,
) -> Box<dyn DynController> {
    let design = d.to_fixed::<F, N>();
    let state = State::new(&design);
    Box::new(Owned {
        design,
        state,
        order: d.filter.order,
    })
}

fn by_order<F: Real + Send + Sync + 'static>(d: &DiscreteDesign) -> Box<dyn DynController> {
    match d.n {
        1 => owned::<F, 1>(d),
        2 => owned::<F, 2>(d),
        3 => owned::<F, 3>(d),
        4 => owned::<F, 4>(d),
        5 => owned::<F, 5>(d),
        6 => owned::<F, 6>(d),
        7 => owned::<F, 7>(d),
        _ => owned::<F, 8>(d),
    }
}

/// The controller of `design` in `precision`, at rest.
pub fn controller(design: &DiscreteDesign, precision: Precision) -> Box<dyn DynController> {
    match precision {
        Precision::F32 => by_order::<f32>(design),
        Precision::F64 => by_order::<f64>(design),
    }
}
