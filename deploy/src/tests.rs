//! Host tests of the crate against independent oracles: the standard library's `exp`,
//! the closed-form and finely integrated solutions of the filter ODE, the deadbeat
//! estimate of a first-order plant, the exact centroid of hand-integrated sets.

extern crate std;

use crate::exp::exp;
use crate::filter::FilterDesign;
use crate::flc::{AndOp, FlcTables, Schedule, MAX_RULES, MAX_TERMS, NO_TERM};
use crate::pwl::{Clip, Combine, Pwl};
use crate::{Controller, Design};

fn ulps64(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

#[test]
fn exp_matches_std_within_two_ulp() {
    let mut worst = 0;
    for i in 0..200_001 {
        let x = -700.0 + 1400.0 * i as f64 / 200_000.0;
        worst = worst.max(ulps64(exp(x), x.exp()));
    }
    for i in 0..20_001 {
        let x = -1.0 + 2.0 * i as f64 / 20_000.0;
        worst = worst.max(ulps64(exp(x), x.exp()));
    }
    assert!(worst <= 2, "worst {worst} ulp");
    assert_eq!(exp(0.0f64), 1.0);
    assert_eq!(exp(-800.0f64), 0.0);
    assert_eq!(exp(800.0f64), f64::INFINITY);
    assert!(exp(f64::NAN).is_nan());
}

#[test]
fn exp_f32_matches_rounded_f64_within_two_ulp() {
    let mut worst = 0;
    for i in 0..100_001 {
        let x = -87.0f32 + 175.0 * i as f32 / 100_000.0;
        let x = x.min(88.0);
        let want = (x as f64).exp() as f32;
        let d = (exp(x).to_bits() as i64 - want.to_bits() as i64).unsigned_abs();
        worst = worst.max(d);
    }
    assert!(worst <= 2, "worst {worst} ulp");
}

/// `ξ(Ts)` of `ξ̇ = −k ξ + k w` with `w` held: `e^{−k Ts} ξ₀ + (1 − e^{−k Ts}) w`.
#[test]
fn first_order_zoh_is_the_exact_solution() {
    let f = FilterDesign {
        order: 1,
        den: [0.0; 4],
        num: [1.0, 0.0, 0.0, 0.0],
    };
    for &(k, ts) in &[(20.0f64, 1e-3f64), (3.7, 1e-2), (11.0, 2e-4)] {
        let s = f.step_at(k, ts);
        let (xi0, w) = (0.3, -1.7);
        let got = s.a[0][0] * xi0 + s.b[0] * w;
        let a = (-k * ts).exp();
        let want = a * xi0 + (1.0 - a) * w;
        assert!((got - want).abs() < 1e-15, "k={k}: {got} vs {want}");
        assert_eq!(s.c[0], 1.0);
    }
}

/// A second-order `D(s) = (s + 3)/(s² + 2s)`: the ZOH step against RK4 of the filter loop
/// ODE at 1e5 steps per sample, and a first-order `2/(s + 1)` likewise.
#[test]
fn general_zoh_matches_the_integrated_ode() {
    let cases = [
        FilterDesign {
            order: 2,
            den: [0.0, 2.0, 0.0, 0.0],
            num: [3.0, 1.0, 0.0, 0.0],
        },
        FilterDesign {
            order: 1,
            den: [1.0, 0.0, 0.0, 0.0],
            num: [2.0, 0.0, 0.0, 0.0],
        },
    ];
    for f in &cases {
        let (k, ts, w) = (7.0, 5e-3, 0.8);
        let m = f.order;
        let z0 = [0.2, -0.4];
        let rhs = |z: &[f64; 2]| {
            let y: f64 = (0..m).map(|i| f.num[i] * z[i]).sum();
            let mut dz = [0.0; 2];
            dz[..m - 1].copy_from_slice(&z[1..m]);
            let last: f64 = (0..m).map(|j| -f.den[j] * z[j]).sum();
            dz[m - 1] = last + k * (w - y);
            dz
        };
        let n = 100_000;
        let h = ts / n as f64;
        let mut z = z0;
        for _ in 0..n {
            let k1 = rhs(&z);
            let k2 = rhs(&[z[0] + 0.5 * h * k1[0], z[1] + 0.5 * h * k1[1]]);
            let k3 = rhs(&[z[0] + 0.5 * h * k2[0], z[1] + 0.5 * h * k2[1]]);
            let k4 = rhs(&[z[0] + h * k3[0], z[1] + h * k3[1]]);
            for i in 0..2 {
                z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let s = f.step_at(k, ts);
        if m == 1 {
            // The first-order state is u_ad = c₀ ζ.
            let got = s.a[0][0] * (f.num[0] * z0[0]) + s.b[0] * w;
            assert!(
                (got - f.num[0] * z[0]).abs() < 1e-13,
                "{got} vs {}",
                f.num[0] * z[0]
            );
        } else {
            for i in 0..m {
                let got: f64 = (0..m).map(|j| s.a[i][j] * z0[j]).sum::<f64>() + s.b[i] * w;
                assert!((got - z[i]).abs() < 1e-13, "row {i}: {got} vs {}", z[i]);
            }
        }
    }
}

fn unit_pwl() -> Pwl<f64> {
    Pwl::Triangle {
        l: 0.0,
        c: 0.0,
        h: 1.0,
    }
}

fn one_rule_flc(out: [Pwl<f64>; 2], clip: Clip) -> FlcTables<f64> {
    let mut t = FlcTables {
        in_universe: [[0.0, 1.0]; 2],
        in_terms: [[unit_pwl(); MAX_TERMS]; 2],
        n_in_terms: [1, 1],
        out_universe: [0.0, 10.0],
        out_terms: [out[0]; MAX_TERMS],
        n_out_terms: 2,
        antecedents: [[0, NO_TERM]; MAX_RULES],
        consequents: [0; MAX_RULES],
        weights: [1.0; MAX_RULES],
        n_rules: 2,
        and: AndOp::Min,
        clip,
        combine: Combine::Max,
    };
    t.out_terms[1] = out[1];
    t.consequents[1] = 1;
    t.antecedents[1] = [NO_TERM, 0];
    t
}

/// Two triangles clipped at 1/2 (input 0.5 gives level 0.5 on both): centroid of the
/// union by hand, `∫ y μ / ∫ μ` of trapezoids on `[0, 4]` and `[6, 10]`.
#[test]
fn exact_centroid_of_clipped_triangles() {
    let a = Pwl::Triangle {
        l: 0.0,
        c: 2.0,
        h: 4.0,
    };
    let b = Pwl::Trapezoid {
        a: 6.0,
        b: 8.0,
        c: 9.0,
        d: 10.0,
    };
    let t = one_rule_flc([a, b], Clip::Min);
    let y = t.evaluate([0.5, 0.5]).unwrap();
    // Clip at 1/2: a → trapezoid 0,1,3,4 (area 1.5, centre 2); b → 6,7,9.5,10 at 1/2:
    // area 0.5·(4 + 2.5)/2 = 1.625; its moment by the piece formula.
    let pieces = [
        (6.0, 7.0, 0.0, 0.5),
        (7.0, 9.5, 0.5, 0.5),
        (9.5, 10.0, 0.5, 0.0),
    ];
    let (mut ab, mut mb) = (0.0, 0.0);
    for (x0, x1, v0, v1) in pieces {
        let w: f64 = x1 - x0;
        ab += w * (v0 + v1) / 2.0;
        // ∫ x (v0 + (v1 − v0)(x − x0)/w) dx, integrated symbolically.
        mb += v0 * (x1 * x1 - x0 * x0) / 2.0
            + (v1 - v0) / w
                * ((x1 * x1 * x1 - x0 * x0 * x0) / 3.0 - x0 * (x1 * x1 - x0 * x0) / 2.0);
    }
    let want = (1.5 * 2.0 + mb) / (1.5 + ab);
    assert!((y - want).abs() < 1e-13, "{y} vs {want}");
    // f32 gives the same to its precision.
    let t32 = FlcTables {
        in_universe: [[0.0f32, 1.0]; 2],
        in_terms: [[Pwl::Triangle {
            l: 0.0,
            c: 0.0,
            h: 1.0,
        }; MAX_TERMS]; 2],
        n_in_terms: t.n_in_terms,
        out_universe: [0.0, 10.0],
        out_terms: [
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Trapezoid {
                a: 6.0,
                b: 8.0,
                c: 9.0,
                d: 10.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
            Pwl::Triangle {
                l: 0.0,
                c: 2.0,
                h: 4.0,
            },
        ],
        n_out_terms: 2,
        antecedents: t.antecedents,
        consequents: t.consequents,
        weights: [1.0; MAX_RULES],
        n_rules: 2,
        and: AndOp::Min,
        clip: Clip::Min,
        combine: Combine::Max,
    };
    let y32 = t32.evaluate([0.5, 0.5]).unwrap();
    assert!(((y32 as f64) - want).abs() < 1e-5 * want);
    // Nothing fires at input (1, 1): no answer, the schedule falls back.
    assert_eq!(t.evaluate([1.0, 1.0]), None);
    assert_eq!(t.evaluate([f64::NAN, 0.0]), None);
}

/// A first-order plant `ẋ = −a x + b(u_ad + d)` sampled exactly (the predictor's own
/// model) under a constant matched disturbance `d`: after one step `x̃ = −Φ b d` and from
/// then on `σ̂ = E d` (`B̄ = b`, `Φ⁻¹ E Φ = E`), the values the law predicts.
#[test]
fn estimate_is_deadbeat_under_a_constant_disturbance() {
    let (a, b, ts, d) = (3.0f64, 2.0, 1e-2, 0.7);
    let e = (-a * ts).exp();
    let phi = (1.0 - e) / a;
    let design = Design::<f64, 1> {
        ts,
        gain_every: 1,
        e: [[e]],
        h: [[phi * b]],
        g: [[-e / (phi * b)]],
        km: [0.0],
        c: [1.0],
        kg: a / b,
        c_am: [-a],
        c_bbar: [b],
        filter: FilterDesign {
            order: 1,
            den: [0.0; 4],
            num: [1.0, 0.0, 0.0, 0.0],
        },
        schedule: Schedule {
            k_fixed: 20.0,
            kp: 0.1,
            kd: 0.05,
            ke: 0.1,
            flc: None,
        },
    };
    let mut ctl = Controller::new(&design);
    let mut x = 0.0;
    let r = 1.0;
    let mut xt_prev = f64::NAN;
    for step in 0..6 {
        ctl.step(&[x], r, 0.0);
        let t = *ctl.telemetry();
        if step >= 1 {
            assert!(
                (xt_prev - (-phi * b * d)).abs() < 1e-15,
                "x̃ at step {step}: {xt_prev}"
            );
            assert!(
                (t.sigma[0] - e * d).abs() < 1e-14,
                "σ̂ at step {step}: {}",
                t.sigma[0]
            );
        }
        x = e * x + phi * b * (t.u_ad + d);
        xt_prev = t.x_hat[0] - x;
    }
    ctl.reset();
    assert_eq!(ctl.telemetry().x_hat, [0.0]);
    assert_eq!(ctl.telemetry().steps, 0);
}
