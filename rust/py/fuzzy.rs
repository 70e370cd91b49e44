//! `_core.FuzzySystem`: the Mamdani engine as a Python object.

use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{CoreError, Result};
use crate::fuzzy::{
    paper_params_from_slice, paper_system, FuzzySystem, MembershipFn, Rule, Shape, Variable,
};
use crate::fuzzy::{Aggregation, AndOp, Connective, Defuzzifier, Implication, OrOp, RuleLogic};

use crate::model::schedule::GainSchedule;

use super::errors::IntoPyResult;

/// A validated fuzzy inference system (immutable; evaluation is thread-safe).
#[pyclass(name = "FuzzySystem", module = "fuzzy_l1._core", frozen)]
pub struct PyFuzzySystem {
    pub inner: FuzzySystem,
}

fn membership(field: &str, kind: &str, p: &[f64]) -> Result<MembershipFn> {
    let want = |n: usize| -> Result<()> {
        if p.len() == n {
            Ok(())
        } else {
            Err(CoreError::shape(
                field,
                format!("{n} parameters for a {kind}"),
                format!("{}", p.len()),
            ))
        }
    };
    match kind {
        "triangle" => {
            want(3)?;
            MembershipFn::triangle(field, p[0], p[1], p[2])
        }
        "trapezoid" => {
            want(4)?;
            MembershipFn::trapezoid(field, p[0], p[1], p[2], p[3])
        }
        "gaussian" => {
            want(2)?;
            MembershipFn::gaussian(field, p[0], p[1])
        }
        _ => match Shape::from_name(field, kind, p) {
            Some(shape) => shape.map(MembershipFn::Other),
            None => Err(CoreError::invalid(
                field,
                format!(
                    "unknown membership kind {kind:?}, allowed: triangle, trapezoid, gaussian, \
                     gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, constant"
                ),
            )),
        },
    }
}

fn variable(obj: &Bound<'_, PyAny>, field: &str) -> Result<Variable> {
    let d = obj
        .cast::<PyDict>()
        .map_err(|_| CoreError::invalid(field, "must be a mapping"))?;
    let get = |k: &str| {
        d.get_item(k)
            .ok()
            .flatten()
            .ok_or_else(|| CoreError::invalid(format!("{field}.{k}"), "missing"))
    };
    let name: String = get("name")?
        .extract()
        .map_err(|_| CoreError::invalid(format!("{field}.name"), "must be a string"))?;
    let universe: [f64; 2] = get("universe")?
        .extract()
        .map_err(|_| CoreError::shape(format!("{field}.universe"), "[lo, hi]", "other"))?;
    let raw: Vec<(String, String, Vec<f64>)> = get("terms")?.extract().map_err(|_| {
        CoreError::shape(
            format!("{field}.terms"),
            "a list of (label, kind, params)",
            "other",
        )
    })?;
    let mut terms = Vec::with_capacity(raw.len());
    for (label, kind, params) in raw {
        let f = format!("{field}.{label}");
        terms.push((label, membership(&f, &kind, &params)?));
    }
    Variable::new_in(field, name, universe, terms)
}

fn fuzzify_inputs(values: &[f64], n: usize) -> Result<()> {
    if values.len() != n {
        return Err(CoreError::shape(
            "inputs",
            format!("{n} values"),
            format!("{}", values.len()),
        ));
    }
    no_nan("inputs", values)
}

/// A NaN input matches no term, so the answer would read "no rule fired": refused, as
/// nothing can be meant by it. (±inf is meaningful: it saturates to the universe's end.)
fn no_nan(field: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| v.is_nan()) {
        None => Ok(()),
        Some(i) => Err(CoreError::NonFinite {
            field: format!("{field}[{i}]"),
        }),
    }
}

#[pymethods]
impl PyFuzzySystem {
    /// Builds a system from plain data (see `fuzzy_l1.FuzzyGain` for the friendly form).
    #[new]
    #[pyo3(signature = (inputs, output, rules, and_op="min", implication="min",
                        aggregation="max", defuzzifier="centroid", resolution=1001,
                        or_op="max", logic=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        inputs: Vec<Bound<'_, PyAny>>,
        output: Bound<'_, PyAny>,
        rules: Vec<(Vec<Option<usize>>, usize, f64)>,
        and_op: &str,
        implication: &str,
        aggregation: &str,
        defuzzifier: &str,
        resolution: usize,
        or_op: &str,
        logic: Option<Vec<(String, Vec<bool>)>>,
    ) -> PyResult<Self> {
        let build = || -> Result<FuzzySystem> {
            let ins = inputs
                .iter()
                .enumerate()
                .map(|(i, v)| variable(v, &format!("fuzzy.inputs[{i}]")))
                .collect::<Result<Vec<_>>>()?;
            let out = variable(&output, "fuzzy.output")?;
            let rules = rules
                .into_iter()
                .map(|(antecedents, consequent, weight)| Rule {
                    antecedents,
                    consequent,
                    weight,
                })
                .collect();
            let or_op = OrOp::from_name("fuzzy.or_op", or_op)?;
            let system = FuzzySystem::new(
                ins,
                out,
                rules,
                AndOp::from_name("fuzzy.and_op", and_op)?,
                Implication::from_name("fuzzy.implication", implication)?,
                Aggregation::from_name("fuzzy.aggregation", aggregation)?,
                Defuzzifier::from_name("fuzzy.defuzzifier", defuzzifier)?,
                resolution,
            )?;
            let Some(logic) = logic else {
                let n_rules = system.rules().len();
                return system.with_logic(or_op, vec![RuleLogic::default(); n_rules]);
            };
            let logic = logic
                .into_iter()
                .enumerate()
                .map(|(k, (conn, negated))| {
                    let field = format!("fuzzy.rules[{k}].connective");
                    Ok(RuleLogic {
                        connective: Connective::from_name(&field, &conn)?,
                        negated,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            system.with_logic(or_op, logic)
        };
        build()
            .into_py_result()
            .map(|inner| PyFuzzySystem { inner })
    }

    /// The paper's controller with the 9 output-MF parameters `params` (docs/MODEL.md §4).
    #[staticmethod]
    fn paper(params: Vec<f64>) -> PyResult<Self> {
        let p = paper_params_from_slice(&params).into_py_result()?;
        paper_system(&p)
            .into_py_result()
            .map(|inner| PyFuzzySystem { inner })
    }

    /// Number of inputs.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.inner.inputs().len()
    }

    /// Crisp output for one input vector, or None when no rule fires.
    fn evaluate(&self, inputs: Vec<f64>) -> PyResult<Option<f64>> {
        fuzzify_inputs(&inputs, self.inner.inputs().len()).into_py_result()?;
        let mut ws = self.inner.workspace();
        Ok(self.inner.evaluate(&inputs, &mut ws))
    }

    /// Crisp outputs for each row of `points` (shape `(m, n_inputs)`); NaN where no rule
    /// fires. Runs without the interpreter lock.
    fn evaluate_many<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arr = points.as_array();
        let n = self.inner.inputs().len();
        if arr.ncols() != n {
            return Err(super::errors::to_pyerr(CoreError::shape(
                "points",
                format!("shape (m, {n})"),
                format!("({}, {})", arr.nrows(), arr.ncols()),
            )));
        }
        let rows: Vec<f64> = arr.iter().copied().collect();
        no_nan("points", &rows).into_py_result()?;
        let sys = &self.inner;
        let out = py.detach(|| {
            let mut ws = sys.workspace();
            rows.chunks_exact(n)
                .map(|p| sys.evaluate(p, &mut ws).unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        });
        Ok(PyArray1::from_vec(py, out))
    }
}

/// The gain schedule of an optional fuzzy system: the fixed gain without one.
pub(super) fn schedule_of(system: Option<PyRef<'_, PyFuzzySystem>>) -> GainSchedule {
    match system {
        None => GainSchedule::Fixed,
        Some(s) => GainSchedule::Fuzzy(Box::new(s.inner.clone())),
    }
}
