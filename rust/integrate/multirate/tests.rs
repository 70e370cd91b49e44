//! The compact controller block against the general right-hand side.

use super::*;
use crate::integrate::rk4::Rk4;
use crate::model::plant::InputChannel;
use crate::model::{Model, ModelSpec};

/// The compact block and the general right-hand side sub-step the same controller:
/// from a state on the trajectory, one pass of each agrees to rounding.
#[test]
fn compact_block_matches_the_general_path() {
    let mut checked = 0;
    for (case, channel) in [
        (1, None),
        (2, None),
        (1, Some(InputChannel::Identity)),
        (2, Some(InputChannel::Gain(0.8))),
    ] {
        let mut spec = ModelSpec::paper(case).unwrap();
        if let Some(ch) = channel {
            spec.plant.channel = ch;
        }
        let model = Model::new(&spec).unwrap();
        let cl = ClosedLoop::new(&model, 13.0);
        // Drive the loop for 50 ms with RK4 to reach a state with everything moving.
        let mut s = cl.initial_state();
        let mut rk = Rk4::<MAX_STATE>::default();
        for i in 0..5000 {
            rk.step(&cl, i as f64 * 1e-5, 1e-5, &mut s);
        }
        let (t, h) = (0.05, 1e-3);
        let mut mr = Multirate::new(&cl);
        // Plant end state and rates as the macro step would have them.
        let se = cl.layout.slow_end;
        mr.slow_start[..se].copy_from_slice(&s[..se]);
        cl.slow_rhs(t, &s, cl.coupling(&s), &mut mr.slow_rate_start);
        let mut end = s;
        let rate = mr.slow_rate_start;
        for i in 0..se {
            end[i] += h * rate[i];
        }
        cl.slow_rhs(t + h, &end, cl.coupling(&end), &mut mr.slow_rate_end);
        let (ra, dra) = model.reference.eval(t);
        let (rb, drb) = model.reference.eval_left(t + h);
        let r_ends = [ra, dra, rb, drb];

        let mut b = end;
        let general = mr.fast_pass::<2>(&cl, t, h, 16, r_ends, &mut b);
        // The canonical-form and the general compact block, each against the general
        // right-hand side.
        for canon in [true, false] {
            let mut a = end;
            let lag = cl.layout.ua.is_some();
            let compact = match (canon, lag) {
                (true, true) => mr.compact_pass::<2, true, true, 7>(&cl, t, h, 16, r_ends, &mut a),
                (false, true) => {
                    mr.compact_pass::<2, true, false, 7>(&cl, t, h, 16, r_ends, &mut a)
                }
                (true, false) => {
                    mr.compact_pass::<2, false, true, 6>(&cl, t, h, 16, r_ends, &mut a)
                }
                (false, false) => {
                    mr.compact_pass::<2, false, false, 6>(&cl, t, h, 16, r_ends, &mut a)
                }
            }
            .expect("the paper shapes are compact");
            let scale = a[..cl.layout.dim]
                .iter()
                .fold(1.0f64, |m, v| m.max(v.abs()));
            for i in 0..cl.layout.dim {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-12 * scale,
                    "case {case} {channel:?} canon {canon}: state {i}: {} vs {}",
                    a[i],
                    b[i]
                );
            }
            assert!((compact.0 - general.0).abs() <= 1e-12 * general.0.abs().max(1.0));
            assert!((compact.1 - general.1).abs() <= 1e-12 * general.1.abs().max(1.0));
            checked += 1;
        }
    }
    assert_eq!(checked, 8);
}
