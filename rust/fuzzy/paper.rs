//! The paper's fuzzy gain scheduler: two inputs `e` and `de` on `[0, 1]`, one output on
//! `[0, 12]`, five terms each, a 5 x 5 rule table, classic Mamdani (min, min, max,
//! centroid). The output terms are set by a 9-vector of parameters that an optimiser
//! tunes within [`PAPER_BOUNDS`].

use super::engine::{FuzzySystem, DEFAULT_RESOLUTION};
use super::mf::{MembershipFn, Variable};
use super::operators::{Aggregation, AndOp, Defuzzifier, Implication};
use super::rules::rules_from_labelled_table;
use crate::error::{CoreError, Result};

/// Names of the 9 parameters, in vector order.
pub const PAPER_PARAM_NAMES: [&str; 9] = [
    "VL_c", "VL_l", "L_l", "L_c", "L_h", "S_l", "S_c", "VS_l", "VS_c",
];

/// Allowed `[lo, hi]` of each parameter (output units), in vector order.
pub const PAPER_BOUNDS: [[f64; 2]; 9] = [
    [8.0, 12.0],
    [4.0, 8.0],
    [1.5, 3.0],
    [3.0, 6.0],
    [6.0, 10.0],
    [0.3, 1.5],
    [1.5, 4.0],
    [0.0, 0.5],
    [0.5, 1.5],
];

/// The paper's reference parameters.
pub const PAPER_REFERENCE_PARAMS: [f64; 9] = [10.0, 6.0, 2.25, 4.5, 8.0, 0.9, 2.75, 0.0, 1.0];

/// Term labels, in term order (also the order of [`paper_output_mfs`]).
pub const PAPER_TERMS: [&str; 5] = ["Z", "VS", "S", "L", "VL"];

/// Input terms `[l, c, h]` shared by `e` and `de`, in [`PAPER_TERMS`] order.
pub const PAPER_INPUT_MFS: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.08],
    [0.0, 0.08, 0.25],
    [0.08, 0.25, 0.5],
    [0.25, 0.5, 1.0],
    [0.5, 1.0, 1.0],
];

/// Universe of both inputs.
pub const PAPER_INPUT_UNIVERSE: [f64; 2] = [0.0, 1.0];

/// Universe of the output (the gain).
pub const PAPER_OUTPUT_UNIVERSE: [f64; 2] = [0.0, 12.0];

/// Order of the rows (terms of `de`) and columns (terms of `e`) of
/// [`PAPER_RULE_TABLE`].
pub const PAPER_TABLE_ORDER: [&str; 5] = ["VL", "L", "S", "VS", "Z"];

/// Output label for `de` = row, `e` = column, both in [`PAPER_TABLE_ORDER`].
pub const PAPER_RULE_TABLE: [[&str; 5]; 5] = [
    ["VL", "VL", "VL", "VL", "L"],
    ["VL", "VL", "VL", "L", "S"],
    ["VL", "VL", "L", "S", "VS"],
    ["VL", "L", "S", "VS", "VS"],
    ["L", "S", "VS", "VS", "Z"],
];

/// Output terms `[l, c, h]` in [`PAPER_TERMS`] order (Z, VS, S, L, VL) from the
/// parameters `p = [VL_c, VL_l, L_l, L_c, L_h, S_l, S_c, VS_l, VS_c]`. Neighbouring terms
/// share feet, so the parameters tie them together. Does not validate.
pub fn paper_output_mfs(p: &[f64; 9]) -> [[f64; 3]; 5] {
    let [vl_c, vl_l, l_l, l_c, l_h, s_l, s_c, vs_l, vs_c] = *p;
    [
        [0.0, 0.0, s_l],
        [vs_l, vs_c, l_l],
        [s_l, s_c, vl_l],
        [l_l, l_c, l_h],
        [vl_l, vl_c, vl_c],
    ]
}

/// Copies a parameter slice of any length into the fixed vector, checking its length
/// (error field `params`). Bounds are checked by [`paper_system`].
pub fn paper_params_from_slice(p: &[f64]) -> Result<[f64; 9]> {
    <[f64; 9]>::try_from(p)
        .map_err(|_| CoreError::shape("params", "9 values", format!("{} values", p.len())))
}

/// The paper's controller for parameters `p` (see [`paper_output_mfs`]): input 0 is `e`,
/// input 1 is `de`.
///
/// Each `p[i]` must be finite and inside `PAPER_BOUNDS[i]` (error field
/// `"params[i] (NAME)"`), and each output triangle ordered (error field
/// `"fuzzy.output.LABEL"`).
pub fn paper_system(p: &[f64; 9]) -> Result<FuzzySystem> {
    for (i, (&v, [lo, hi])) in p.iter().zip(PAPER_BOUNDS).enumerate() {
        let field = format!("params[{i}] ({})", PAPER_PARAM_NAMES[i]);
        if !v.is_finite() {
            return Err(CoreError::NonFinite { field });
        }
        if !(lo..=hi).contains(&v) {
            return Err(CoreError::OutOfRange {
                field,
                value: v,
                allowed: format!("[{lo}, {hi}]"),
            });
        }
    }
    paper_system_with_outputs(&paper_output_mfs(p))
}

/// The paper's inputs, rule table and operators with arbitrary output triangles
/// `[l, c, h]` in [`PAPER_TERMS`] order; errors name `"fuzzy.output.LABEL"`.
pub fn paper_system_with_outputs(output_mfs: &[[f64; 3]; 5]) -> Result<FuzzySystem> {
    let terms = |mfs: &[[f64; 3]; 5]| -> Vec<(String, MembershipFn)> {
        PAPER_TERMS
            .iter()
            .zip(mfs)
            .map(|(label, &[l, c, h])| (label.to_string(), MembershipFn::Triangle { l, c, h }))
            .collect()
    };
    let e = Variable::new_in(
        "fuzzy.input.e",
        "e",
        PAPER_INPUT_UNIVERSE,
        terms(&PAPER_INPUT_MFS),
    )?;
    let de = Variable::new_in(
        "fuzzy.input.de",
        "de",
        PAPER_INPUT_UNIVERSE,
        terms(&PAPER_INPUT_MFS),
    )?;
    let output = Variable::new_in_allowing_singletons(
        "fuzzy.output",
        "u",
        PAPER_OUTPUT_UNIVERSE,
        terms(output_mfs),
    )?;
    let inputs = vec![e, de];
    // Rows of the printed table are `de` (input 1), columns `e`.
    let rules = rules_from_labelled_table(
        "fuzzy.rules",
        &inputs,
        &output,
        1,
        &PAPER_TABLE_ORDER,
        &PAPER_TABLE_ORDER,
        &PAPER_RULE_TABLE,
    )?;
    FuzzySystem::new(
        inputs,
        output,
        rules,
        AndOp::Min,
        Implication::Min,
        Aggregation::Max,
        Defuzzifier::Centroid,
        DEFAULT_RESOLUTION,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tiny deterministic generator so tests need no `rand`.
    struct XorShift(u64);

    impl XorShift {
        fn next_f64(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn params(&mut self) -> [f64; 9] {
            let mut p = [0.0; 9];
            for (v, [lo, hi]) in p.iter_mut().zip(PAPER_BOUNDS) {
                *v = lo + (hi - lo) * self.next_f64();
            }
            p
        }
    }

    fn reference() -> FuzzySystem {
        paper_system(&PAPER_REFERENCE_PARAMS).unwrap()
    }

    /// Centroid of the aggregated set by the midpoint rule on `n` cells in total, split at
    /// every breakpoint of the output terms so that vertical edges fall on cell edges.
    fn numeric_centroid(sys: &FuzzySystem, ws: &Workspace, n: usize) -> f64 {
        let [lo, hi] = sys.output().universe();
        let mut cuts = vec![lo, hi];
        for (_, mf) in sys.output().terms() {
            let (pts, k) = mf.breakpoints().unwrap();
            cuts.extend(pts[..k].iter().filter(|&&x| x > lo && x < hi));
        }
        cuts.sort_by(f64::total_cmp);
        let (mut area, mut moment) = (0.0, 0.0);
        for w in cuts.windows(2) {
            let cells = ((w[1] - w[0]) / (hi - lo) * n as f64).ceil() as usize;
            let h = (w[1] - w[0]) / cells as f64;
            for j in 0..cells {
                let y = w[0] + (j as f64 + 0.5) * h;
                let mu = sys.output_membership(ws, y);
                area += mu * h;
                moment += mu * y * h;
            }
        }
        moment / area
    }

    use super::super::engine::Workspace;

    #[test]
    fn output_mfs_layout() {
        let mfs = paper_output_mfs(&PAPER_REFERENCE_PARAMS);
        assert_eq!(
            mfs,
            [
                [0.0, 0.0, 0.9],
                [0.0, 1.0, 2.25],
                [0.9, 2.75, 6.0],
                [2.25, 4.5, 8.0],
                [6.0, 10.0, 10.0],
            ]
        );
    }

    #[test]
    fn rule_table_orientation() {
        let sys = reference();
        let rules = sys.rules();
        assert_eq!(rules.len(), 25);
        let find = |e: &str, de: &str| {
            let (ie, ide) = (PAPER_TERMS.iter().position(|t| *t == e).unwrap(), {
                PAPER_TERMS.iter().position(|t| *t == de).unwrap()
            });
            let r = rules
                .iter()
                .find(|r| r.antecedents == vec![Some(ie), Some(ide)])
                .unwrap();
            PAPER_TERMS[r.consequent]
        };
        assert_eq!(find("Z", "Z"), "Z");
        assert_eq!(find("VL", "Z"), "L");
        assert_eq!(find("Z", "VL"), "L");
        assert_eq!(find("Z", "L"), "S");
        assert_eq!(find("VS", "Z"), "VS");
        assert_eq!(find("L", "Z"), "S");
        assert_eq!(find("S", "VS"), "S");
        assert_eq!(find("VL", "VL"), "VL");
    }

    #[test]
    fn corner_values_by_hand() {
        let sys = reference();
        let mut ws = sys.workspace();
        // Corners fire one rule fully, so the output is that term's triangle centroid.
        let cases = [
            ([0.0, 0.0], 0.9 / 3.0),
            ([1.0, 0.0], (2.25 + 4.5 + 8.0) / 3.0),
            ([0.0, 1.0], (2.25 + 4.5 + 8.0) / 3.0),
            ([1.0, 1.0], (6.0 + 10.0 + 10.0) / 3.0),
            ([0.08, 0.0], (0.0 + 1.0 + 2.25) / 3.0),
        ];
        for (x, want) in cases {
            let y = sys.evaluate(&x, &mut ws).unwrap();
            assert!((y - want).abs() < 1e-12, "{x:?}: {y} vs {want}");
        }
    }

    #[test]
    fn exact_centroid_matches_fine_numerical_integration() {
        let mut rng = XorShift(0x9E37_79B9_7F4A_7C15);
        let mut worst = 0.0f64;
        for case in 0..12 {
            let p = if case == 0 {
                PAPER_REFERENCE_PARAMS
            } else {
                rng.params()
            };
            let sys = paper_system(&p).unwrap();
            let mut ws = sys.workspace();
            let x = [rng.next_f64(), rng.next_f64()];
            let y = sys.evaluate(&x, &mut ws).unwrap();
            let num = numeric_centroid(&sys, &ws, 2_000_000);
            worst = worst.max((y - num).abs());
            assert!((y - num).abs() < 1e-6, "p={p:?} x={x:?}: {y} vs {num}");
        }
        assert!(worst < 1e-6);
    }

    #[test]
    fn output_stays_in_universe_and_is_never_none() {
        let mut rng = XorShift(12345);
        for _ in 0..40 {
            let sys = paper_system(&rng.params()).unwrap();
            let mut ws = sys.workspace();
            for _ in 0..50 {
                // Include inputs well outside [0, 1]; they clamp.
                let x = [rng.next_f64() * 1.6 - 0.3, rng.next_f64() * 1.6 - 0.3];
                let (y, total) = sys.evaluate_with_strength(&x, &mut ws);
                // The input terms cover [0, 1], so some rule always fires.
                let y = y.unwrap();
                assert!((0.0..=12.0).contains(&y), "{y}");
                assert!(total > 0.0);
            }
        }
        let sys = reference();
        let mut ws = sys.workspace();
        assert_eq!(sys.evaluate(&[f64::NAN, 0.2], &mut ws), None);
    }

    #[test]
    fn surface_is_monotone_at_the_term_peaks() {
        // Where each input sits on a term's peak exactly one rule fires, so the surface
        // there is the table itself mapped through the consequents' centroids; the table
        // is monotone and the output terms are ordered, so this grid must be monotone.
        let knots = [0.0, 0.08, 0.25, 0.5, 1.0];
        let mut rng = XorShift(777);
        for case in 0..20 {
            let p = if case == 0 {
                PAPER_REFERENCE_PARAMS
            } else {
                rng.params()
            };
            let sys = paper_system(&p).unwrap();
            let mut ws = sys.workspace();
            let mut surf = [[0.0; 5]; 5];
            for (i, &e) in knots.iter().enumerate() {
                for (j, &de) in knots.iter().enumerate() {
                    surf[i][j] = sys.evaluate(&[e, de], &mut ws).unwrap();
                }
            }
            let at = |i: usize, j: usize| surf[i][j];
            for a in 0..5 {
                for b in 1..5 {
                    assert!(at(a, b) >= at(a, b - 1) - 1e-12, "de: {a},{b} p={p:?}");
                    assert!(at(b, a) >= at(b - 1, a) - 1e-12, "e: {b},{a} p={p:?}");
                    // The table is symmetric in e and de.
                    assert!((at(a, b) - at(b, a)).abs() < 1e-12);
                }
            }
            assert!(at(0, 0) < at(4, 0) && at(4, 0) < at(4, 4));
        }
    }

    #[test]
    fn surface_dips_between_peaks_as_min_max_dictates() {
        // Between peaks min-max-centroid is *not* monotone: at e = 0.875 (L .25, VL .75)
        // both de = VS and de = S lead to VL, whose level max(min(.75, VS), min(.75, S))
        // falls as de moves from VS towards the VS/S crossover. The engine must reproduce
        // that, not smooth it away.
        let sys = reference();
        let mut ws = sys.workspace();
        let y0 = sys.evaluate(&[0.875, 0.15], &mut ws).unwrap();
        let vl0 = ws.levels()[4];
        let y1 = sys.evaluate(&[0.875, 0.175], &mut ws).unwrap();
        let vl1 = ws.levels()[4];
        assert!((vl0 - 0.1 / 0.17).abs() < 1e-12 && (vl1 - 0.095 / 0.17).abs() < 1e-12);
        assert_eq!(ws.levels()[3], 0.25);
        assert!(y1 < y0 - 0.01, "{y0} -> {y1}");
    }

    #[test]
    fn parameter_validation() {
        let mut p = PAPER_REFERENCE_PARAMS;
        p[3] = 7.0;
        let e = paper_system(&p).unwrap_err();
        assert_eq!(e.field(), Some("params[3] (L_c)"));
        assert!(e.to_string().contains("[3, 6]"), "{e}");
        p[3] = f64::NAN;
        assert_eq!(
            paper_system(&p).unwrap_err(),
            CoreError::NonFinite {
                field: "params[3] (L_c)".into()
            }
        );
        // Bounds themselves are allowed (a degenerate VS side becomes vertical).
        let mut p = PAPER_REFERENCE_PARAMS;
        p[7] = 0.5;
        p[8] = 0.5;
        assert!(paper_system(&p).is_ok());
        for p in [PAPER_BOUNDS.map(|b| b[0]), PAPER_BOUNDS.map(|b| b[1])] {
            assert!(paper_system(&p).is_ok());
        }

        let mut mfs = paper_output_mfs(&PAPER_REFERENCE_PARAMS);
        mfs[1] = [1.0, 0.5, 2.0];
        let e = paper_system_with_outputs(&mfs).unwrap_err();
        assert_eq!(e.field(), Some("fuzzy.output.VS"));

        assert_eq!(
            paper_params_from_slice(&[1.0; 8]).unwrap_err().field(),
            Some("params")
        );
        assert_eq!(
            paper_params_from_slice(&PAPER_REFERENCE_PARAMS).unwrap(),
            PAPER_REFERENCE_PARAMS
        );
    }

    #[test]
    #[ignore = "timing; run with --release --ignored --nocapture"]
    fn timing_one_evaluation() {
        let sys = reference();
        let mut ws = sys.workspace();
        let n = 2_000_000;
        let mut acc = 0.0;
        let t = std::time::Instant::now();
        for k in 0..n {
            let x = (k % 1000) as f64 / 999.0;
            let dx = (k % 773) as f64 / 772.0;
            acc += sys.evaluate(&[x, dx], &mut ws).unwrap_or(0.0);
        }
        let dt = t.elapsed().as_secs_f64() / n as f64;
        println!(
            "paper system: {:.1} ns per evaluation (checksum {acc})",
            dt * 1e9
        );
    }
}
