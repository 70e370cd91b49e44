//! The fuzzy gain schedule in fixed capacity: a two-input Mamdani system whose terms
//! are piecewise linear, evaluated exactly as the simulator's engine evaluates it
//! (fuzzify, fire, aggregate levels per output term, exact centroid from [`crate::pwl`]),
//! plus the schedule around it (docs/MODEL.md §3: the `|e| > ke` switch, the `kp`/`kd`
//! scaling saturated at 1, the fixed gain when no rule fires).

use crate::pwl::{exact_centroid, finish, Clip, Combine, PieceSet, Pwl};
use crate::real::Real;

/// Most terms of one variable.
pub const MAX_TERMS: usize = 8;
/// Most rules.
pub const MAX_RULES: usize = 64;
/// An antecedent that does not take part ("don't care").
pub const NO_TERM: u8 = u8::MAX;

const BPS: usize = crate::pwl::breakpoint_capacity(MAX_TERMS);

/// Fuzzy AND of a rule's antecedents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AndOp {
    /// `min(a, b)`.
    Min,
    /// `a · b`.
    Product,
}

/// A two-input, one-output Mamdani system, centroid defuzzified, every term piecewise
/// linear. Unused slots of the fixed arrays are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlcTables<F> {
    /// `[lo, hi]` of input 0 (`e_n`) and input 1 (`ė_n`); inputs are clamped into them.
    pub in_universe: [[F; 2]; 2],
    /// Terms of each input; the first `n_in_terms[i]` are used.
    pub in_terms: [[Pwl<F>; MAX_TERMS]; 2],
    pub n_in_terms: [usize; 2],
    /// `[lo, hi]` of the output (the gain `k`).
    pub out_universe: [F; 2],
    /// Output terms; the first `n_out_terms` are used.
    pub out_terms: [Pwl<F>; MAX_TERMS],
    pub n_out_terms: usize,
    /// Per rule, the term of input 0 and of input 1 (or [`NO_TERM`]).
    pub antecedents: [[u8; 2]; MAX_RULES],
    /// Per rule, the output term.
    pub consequents: [u8; MAX_RULES],
    /// Per rule, the weight in `[0, 1]`.
    pub weights: [F; MAX_RULES],
    pub n_rules: usize,
    pub and: AndOp,
    pub clip: Clip,
    /// [`Combine::Max`] or [`Combine::BoundedSum`] (levels combine per output term).
    pub combine: Combine,
}

impl<F: Real> FlcTables<F> {
    /// Crisp output for `(e_n, ė_n)`, or `None` when an input is NaN or no rule fires.
    ///
    /// Steps, in order: clamp each input to its universe and take its memberships; per
    /// rule `strength = weight · AND(memberships)` (AND folded from 1 over inputs 0, 1);
    /// a positive strength adds to the total and to its term's level (max, or a sum
    /// capped at 1 afterwards); then the exact centroid over the terms with a positive
    /// level, clamped into the universe; if that set has no area, the level-weighted mean
    /// of the fired terms' peaks.
    pub fn evaluate(&self, inputs: [F; 2]) -> Option<F> {
        if inputs[0].is_nan() || inputs[1].is_nan() {
            return None;
        }
        let mut memb = [[F::ZERO; MAX_TERMS]; 2];
        for i in 0..2 {
            let [lo, hi] = self.in_universe[i];
            let x = inputs[i].clamp(lo, hi);
            for k in 0..self.n_in_terms[i] {
                memb[i][k] = self.in_terms[i][k].eval(x);
            }
        }
        let mut levels = [F::ZERO; MAX_TERMS];
        let mut total = F::ZERO;
        for r in 0..self.n_rules {
            let mut degree = F::ONE;
            for i in 0..2 {
                let t = self.antecedents[r][i];
                if t != NO_TERM {
                    let mu = memb[i][t as usize];
                    degree = match self.and {
                        AndOp::Min => degree.min(mu),
                        AndOp::Product => degree * mu,
                    };
                }
            }
            let strength = self.weights[r] * degree;
            if strength > F::ZERO {
                total += strength;
                let k = self.consequents[r] as usize;
                levels[k] = match self.combine {
                    Combine::Max => levels[k].max(strength),
                    Combine::BoundedSum | Combine::Sum => levels[k] + strength,
                };
            }
        }
        if self.combine == Combine::BoundedSum {
            levels.iter_mut().for_each(|l| *l = l.min(F::ONE));
        }
        if total <= F::ZERO {
            return None;
        }
        let n = self.n_out_terms;
        self.centroid(&levels[..n])
            .or_else(|| self.peak_mean(&levels[..n]))
    }

    fn centroid(&self, levels: &[F]) -> Option<F> {
        let mut active = [0usize; MAX_TERMS];
        let mut na = 0;
        for (k, &l) in levels.iter().enumerate() {
            if l > F::ZERO {
                active[na] = k;
                na += 1;
            }
        }
        if na == 0 {
            return None;
        }
        let set = PieceSet {
            terms: &self.out_terms[..levels.len()],
            levels,
            active: &active[..na],
            universe: self.out_universe,
            clip: self.clip,
            combine: self.combine,
        };
        let mut bps = [F::ZERO; BPS];
        let mut lines = [(F::ZERO, F::ZERO); MAX_TERMS];
        let y = exact_centroid(&set, &mut bps, &mut lines)?;
        finish(y, self.out_universe)
    }

    /// The limit of the centroid as zero-area sets shrink: the level-weighted mean of the
    /// peaks of the fired terms whose peak lies in the universe.
    fn peak_mean(&self, levels: &[F]) -> Option<F> {
        let (mut num, mut den) = (F::ZERO, F::ZERO);
        let [lo, hi] = self.out_universe;
        for (mf, &w) in self.out_terms.iter().zip(levels) {
            let p = mf.peak();
            if w > F::ZERO && p >= lo && p <= hi {
                num += w * p;
                den += w;
            }
        }
        (den > F::ZERO).then(|| num / den)
    }
}

/// Where the filter gain `k` comes from, with the constants of docs/MODEL.md §3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule<F> {
    /// The fixed gain, used throughout without `flc`, inside the `|e| ≤ ke` band and
    /// when no rule fires.
    pub k_fixed: F,
    /// Input weights: `e_n = min(kp |e|, 1)`, `ė_n = min(kd |ė|, 1)`.
    pub kp: F,
    pub kd: F,
    /// Switch threshold on `|e|`.
    pub ke: F,
    /// The fuzzy system, or `None` for the fixed gain.
    pub flc: Option<FlcTables<F>>,
}

/// One schedule decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision<F> {
    pub k: F,
    /// The fuzzy system was consulted and fired no rule.
    pub no_rule: bool,
}

impl<F: Real> Schedule<F> {
    /// The gain for tracking error `e`; `de` computes `ė` and is called only when the
    /// fuzzy system is consulted.
    pub fn gain(&self, e: F, de: impl FnOnce() -> F) -> Decision<F> {
        let fixed = Decision {
            k: self.k_fixed,
            no_rule: false,
        };
        let Some(flc) = &self.flc else {
            return fixed;
        };
        if !(e.abs() > self.ke) {
            return fixed;
        }
        let e_n = (self.kp * e.abs()).min(F::ONE);
        let de_n = (self.kd * de().abs()).min(F::ONE);
        match flc.evaluate([e_n, de_n]) {
            Some(k) => Decision { k, no_rule: false },
            None => Decision {
                k: self.k_fixed,
                no_rule: true,
            },
        }
    }
}

impl<F: Real> Pwl<F> {
    /// The same function in another float type (each parameter rounded once).
    pub fn cast<G: Real>(&self) -> Pwl<G> {
        let c = |v: F| G::from_f64(v.to_f64());
        match *self {
            Pwl::Triangle { l, c: m, h } => Pwl::Triangle {
                l: c(l),
                c: c(m),
                h: c(h),
            },
            Pwl::Trapezoid { a, b, c: p, d } => Pwl::Trapezoid {
                a: c(a),
                b: c(b),
                c: c(p),
                d: c(d),
            },
        }
    }
}

impl<F: Real> FlcTables<F> {
    /// The same system in another float type (each constant rounded once).
    pub fn cast<G: Real>(&self) -> FlcTables<G> {
        let c = |v: F| G::from_f64(v.to_f64());
        FlcTables {
            in_universe: self.in_universe.map(|u| u.map(c)),
            in_terms: self.in_terms.map(|t| t.map(|p| p.cast())),
            n_in_terms: self.n_in_terms,
            out_universe: self.out_universe.map(c),
            out_terms: self.out_terms.map(|p| p.cast()),
            n_out_terms: self.n_out_terms,
            antecedents: self.antecedents,
            consequents: self.consequents,
            weights: self.weights.map(c),
            n_rules: self.n_rules,
            and: self.and,
            clip: self.clip,
            combine: self.combine,
        }
    }
}

impl<F: Real> Schedule<F> {
    /// The same schedule in another float type.
    pub fn cast<G: Real>(&self) -> Schedule<G> {
        let c = |v: F| G::from_f64(v.to_f64());
        Schedule {
            k_fixed: c(self.k_fixed),
            kp: c(self.kp),
            kd: c(self.kd),
            ke: c(self.ke),
            flc: self.flc.as_ref().map(|f| f.cast()),
        }
    }
}
