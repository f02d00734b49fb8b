//! The key numbers of one hypothesis from the linear stability of the HSS:
//! the critical Péclet numbers and onset periods of both symmetry classes
//! (bracket and Illinois regula falsi on the leading growth rate), and the
//! largest growth rates behind the Fig. 3 claims.

use super::keys::{Hypothesis, KeyNumbers};
use super::StudySpec;
use solver::params::Params;
use solver::stability::{max_growth_rate, ClassJacobian, Symmetry};

pub(super) fn stability(s: &StudySpec, h: &Hypothesis, k: &mut KeyNumbers) {
    for (sym, name) in [
        (Symmetry::Antisymmetric, "antisymmetric"),
        (Symmetry::Symmetric, "symmetric"),
    ] {
        let (pe, per) = pe_critical(h, &s.params, s.params.gamma, sym, 0.5, 40.0, 1e-9);
        k.set(&format!("pe_cr_{name}"), pe);
        k.set(&format!("onset_period_{name}_s"), per);
    }
}

pub(super) fn fig3(s: &StudySpec, h: &Hypothesis, k: &mut KeyNumbers) {
    let p = h.params(&s.params, s.rest_pe, 5e-4);
    k.set("max_growth_pe6.5_gamma_5e-4_1_s", max_growth(&p));
    // The paper's Pe grid 0.5, 1, …, 13 at γ = 1e-2: the largest leading
    // growth rate (negative = HSS stable on the whole grid).
    let worst = (1..=26)
        .map(|i| max_growth(&h.params(&s.params, 0.5 * i as f64, 1e-2)))
        .fold(f64::NEG_INFINITY, f64::max);
    k.set("max_growth_gamma_1e-2_1_s", worst);
}

/// The largest growth rate of any non-trivial HSS mode at `p` (`NaN` if
/// invalid), from the two class blocks ([`max_growth_rate`]).
fn max_growth(p: &Params) -> f64 {
    max_growth_rate(p).unwrap_or(f64::NAN)
}

/// The critical nominal Péclet number of `sym` and the onset period there:
/// the first sign change of the leading growth rate on the scan
/// `step, 2 step, …, pe_max`, then Illinois regula falsi to `|ΔPe| ≤ tol`.
pub fn pe_critical(
    h: &Hypothesis,
    base: &Params,
    gamma: f64,
    sym: Symmetry,
    step: f64,
    pe_max: f64,
    tol: f64,
) -> (f64, f64) {
    // The class block, affine in the actual Pe ([`ClassJacobian`]; a factor
    // on Pe scales the nominal Pe, so the actual one is read off the
    // hypothesis' parameters): one N × N eigenvalue problem per Pe.
    let Ok(cj) = ClassJacobian::new(&h.params(base, 1.0, gamma), sym) else {
        return (f64::NAN, f64::NAN);
    };
    let g = |pe: f64| {
        cj.leading(h.params(base, pe, gamma).pe)
            .unwrap_or((f64::NAN, f64::NAN))
    };
    let (mut a, mut ga) = (step, g(step).0);
    if ga.is_nan() || ga >= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let mut b = a;
    let mut gb = ga;
    while b < pe_max {
        b = (b + step).min(pe_max);
        gb = g(b).0;
        if gb.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        if gb > 0.0 {
            break;
        }
        a = b;
        ga = gb;
    }
    if gb.is_nan() || gb <= 0.0 {
        return (f64::INFINITY, f64::NAN);
    }
    let mut it = Illinois::new(a, ga, b, gb);
    for _ in 0..100 {
        if it.b - it.a <= tol {
            break;
        }
        let m = it.propose();
        let gm = g(m).0;
        it.update(m, gm, gm > 0.0);
    }
    let (a, b) = (it.a, it.b);
    let pe = 0.5 * (a + b);
    (pe, g(pe).1)
}

/// Illinois regula falsi on a bracket `[a, b]` whose values `ga`, `gb` have
/// opposite signs: secant steps, and the value of an end kept twice in a row
/// is halved (so the bracket shrinks from both sides).
pub(super) struct Illinois {
    /// One end of the bracket.
    pub a: f64,
    /// The other end.
    pub b: f64,
    /// The function's value at `a`.
    pub ga: f64,
    /// The function's value at `b`.
    pub gb: f64,
    /// Which end was replaced last (1: `b`, -1: `a`, 0: none yet).
    side: i8,
}

impl Illinois {
    /// The bracket `[a, b]` with its values.
    pub fn new(a: f64, ga: f64, b: f64, gb: f64) -> Self {
        Illinois {
            a,
            b,
            ga,
            gb,
            side: 0,
        }
    }

    /// Refine the bracket `(a, g_a)`, `(b, g_b)` (either order, values of
    /// opposite signs) of `g` until it is at most `tol` wide or `max_evals`
    /// evaluations are spent; returns `(x, evaluations)`, `x` the bracket's
    /// midpoint, an exact zero, or `NaN` where `g` is not finite.
    pub fn solve(
        mut g: impl FnMut(f64) -> f64,
        (a, ga): (f64, f64),
        (b, gb): (f64, f64),
        tol: f64,
        max_evals: usize,
    ) -> (f64, usize) {
        let mut it = if a < b {
            Illinois::new(a, ga, b, gb)
        } else {
            Illinois::new(b, gb, a, ga)
        };
        let mut evals = 0;
        while it.b - it.a > tol && evals < max_evals {
            let m = it.propose();
            let gm = g(m);
            evals += 1;
            if !gm.is_finite() {
                return (f64::NAN, evals);
            }
            if gm == 0.0 {
                return (m, evals);
            }
            it.update(m, gm, gm.signum() == it.gb.signum());
        }
        (0.5 * (it.a + it.b), evals)
    }

    /// The next point: the secant root, or the midpoint where that root
    /// falls outside the bracket (or is not finite).
    pub fn propose(&self) -> f64 {
        let (a, b) = (self.a, self.b);
        let m = (a * self.gb - b * self.ga) / (self.gb - self.ga);
        if (m - a) * (m - b) < 0.0 {
            m
        } else {
            0.5 * (a + b)
        }
    }

    /// Put `(m, gm)` in place of `b` (`replaces_b`, `gm` has `b`'s sign) or
    /// of `a`, halving the other end's value if it was kept last time too.
    pub fn update(&mut self, m: f64, gm: f64, replaces_b: bool) {
        if replaces_b {
            self.b = m;
            self.gb = gm;
            if self.side == 1 {
                self.ga *= 0.5;
            }
            self.side = 1;
        } else {
            self.a = m;
            self.ga = gm;
            if self.side == -1 {
                self.gb *= 0.5;
            }
            self.side = -1;
        }
    }
}
