//! The study: elasticities with error estimates, the single-parameter
//! factor that brings each differing claim to the paper's value, and the key
//! numbers of every model variant.
//!
//! **Elasticity** of a key number `q` in a parameter `p`:
//! `E = ∂ ln q / ∂ ln p = (∂q/∂x) / q(0)` with `x = ln p`. The orbit numbers
//! take `∂q/∂x` from the implicit-function theorem on the converged base
//! orbits ([`super::ift`], assembled by [`super::derivatives`]); the
//! linear-stability numbers from central differences of the eigenvalue
//! problem ([`central_differences`]). Either way the derivative comes at two
//! steps, `D(h_1)` and `D(h_2 = 2 h_1)` (differences of `q`, not of `ln q`,
//! so that a growth exponent that changes sign within the step is still
//! differentiated), `D(h) = E + c h² + O(h⁴)`, so `E ≈ (4 D(h_1) - D(h_2)) /
//! 3` (Richardson) and `|D(h_1) - D(h_2)| / 3` estimates the error of
//! `D(h_1)`; it is reported as the error estimate of `E` (conservative: the
//! extrapolated value's own error is O(h⁴)), plus the effect of the key
//! number's own accuracy `δq` ([`accuracy`]): `1.5 δq / (q h_1)` for a
//! difference of perturbed solves, `1.5 δq / q` for a derivative at the
//! base orbit.
//!
//! **Smallest single change.** For a differing claim with paper value `q*`,
//! and each parameter, the factor `f ∈ [f_lo, f_hi]` with `q(f) = q*`, by
//! Newton's method in `x = ln f` started with the IFT derivative at the
//! base: the first step is `x_1 = ln(q*/q)/E`; later steps take the slope
//! of the secant through the last two points (each evaluation one orbit
//! continued along the parameter from the points already found, the first
//! predicted from the base orbit's tangent, [`super::path::Path`]), to
//! `|Δ ln f| ≤ 1e-4`. Where the key stops being measurable on the way
//! (the orbit ends at a Hopf point) the path is scanned ([`super::branch`]).
//! A linear estimate beyond `2 ln(f_hi)` is reported as out of range without
//! a run. An elasticity zero within its own error estimate gives no
//! direction (its sign is round-off): the parameter is reported
//! `insensitive`.
//! The claim "resting droplet at γ 1e-5, Pe 6.5" is read as `σ_as < 0` on
//! the symmetric orbit at Pe 6.5 (the symmetric oscillation is then stable:
//! the paper's "non-moving"); its root is where `σ_as = 0`, and the
//! hypothesis is evaluated 1 % beyond it, on the resting side.

use super::branch;
use super::hypothesis::{Hypothesis, KeyNumbers, Param, KEYS};
use super::keys::{OrbitSource, Orbits, Part, Tangents};
use super::path::Path;
use crate::figs::report::{judge, Claim, Verdict};
use rayon::prelude::*;
use solver::root::Illinois;
use solver::variant::Variant;

/// The claims of `paper/claims.toml` this study judges, with the key number
/// that answers each (the last two are derived indicators, see [`indicator`]).
pub const JUDGED: [(&str, &str); 9] = [
    ("fig1.symmetric_period", "symmetric_period_s"),
    ("fig1.antisymmetric_period", "antisymmetric_period_s"),
    ("fig1.transition_caption", "transition_time_s"),
    ("fig1.transition_text", "transition_time_s"),
    ("fig1.amplitude", "position_amplitude_um"),
    ("fig1.max_speed", "max_speed_um_s"),
    ("fig1.pe_cr", "pe_cr_antisymmetric"),
    ("fig3.pe65_rest", "rest"),
    ("fig3.hss_stable_gamma_1e-2", "hss_stable_gamma_1e-2"),
];

/// The differing claims whose single-parameter fixes are searched:
/// `(claim id, key number, value to reach)`; `None` = the claim's paper value.
pub const TO_FIX: [(&str, &str, Option<f64>); 5] = [
    ("fig1.symmetric_period", "symmetric_period_s", None),
    ("fig1.max_speed", "max_speed_um_s", None),
    ("fig1.pe_cr", "pe_cr_antisymmetric", None),
    ("fig1.transition_text", "transition_time_s", None),
    ("fig3.pe65_rest", "rest_growth_pe6.5_1_s", Some(0.0)),
];

/// The key numbers whose elasticities are tabulated.
pub const ELASTIC_KEYS: &[&str] = KEYS.split_at(11).0;

/// The value answering a judged claim: a key number, or an indicator
/// (1 = the paper's statement holds) for `rest` (σ_as(Pe 6.5) < 0 and
/// the HSS stable at Pe 6.5, γ = 5e-4) and `hss_stable_gamma_1e-2`
/// (every leading growth rate on the paper's Pe grid negative).
pub fn indicator(k: &KeyNumbers, key: &str) -> f64 {
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    match key {
        "rest" => {
            let (g, g2) = (
                k.get("rest_growth_pe6.5_1_s"),
                k.get("max_growth_pe6.5_gamma_5e-4_1_s"),
            );
            if g.is_nan() || g2.is_nan() {
                f64::NAN
            } else {
                flag(g < 0.0 && g2 < 0.0)
            }
        }
        "hss_stable_gamma_1e-2" => {
            let g = k.get("max_growth_gamma_1e-2_1_s");
            if g.is_nan() {
                f64::NAN
            } else {
                flag(g < 0.0)
            }
        }
        other => k.get(other),
    }
}

/// Verdict of every judged claim for `k`: `(claim id, value, reproduced?)`
/// (`None` when not measurable).
pub fn verdicts(claims: &[Claim], k: &KeyNumbers) -> Vec<(String, f64, Option<bool>)> {
    JUDGED
        .iter()
        .filter_map(|(id, key)| {
            let c = claims.iter().find(|c| c.id == *id)?;
            let v = indicator(k, key);
            let j = judge(c, Some(v));
            let ok = match j.verdict {
                Verdict::Reproduced => Some(true),
                Verdict::Differs => Some(false),
                _ => None,
            };
            Some((id.to_string(), v, ok))
        })
        .collect()
}

/// One elasticity.
#[derive(Debug, Clone, PartialEq)]
pub struct Elasticity {
    /// Parameter.
    pub param: Param,
    /// Key number.
    pub key: &'static str,
    /// Base value of the key number.
    pub base: f64,
    /// `D(h_1)`.
    pub d_h1: f64,
    /// `D(h_2)`.
    pub d_h2: f64,
    /// Richardson-extrapolated elasticity.
    pub elasticity: f64,
    /// `|D(h_1) - D(h_2)| / 3`.
    pub error: f64,
}

/// Evaluate `hyps` in parallel from the base orbits (order kept, so the
/// result is the same at any thread count).
pub fn evaluate_all(src: &OrbitSource, hyps: &[Hypothesis], parts: &[Part]) -> Vec<KeyNumbers> {
    hyps.par_iter()
        .map(|h| src.key_numbers_from(h, parts, &[None, None, None]).0)
        .collect()
}

/// Absolute accuracy `δq` of a key number `q` with base value `q0` at the
/// base, from the solvers' tolerances: Pe_cr to its regula-falsi tolerance
/// 1e-9; onset periods to 1e-9 relative (eigenvalues to round-off at a Pe
/// 1e-9 off); orbit periods, amplitude and v_drop to 1e-8 relative (Newton
/// tolerance 1e-10 on the state; the solver's stated accuracy); `σ_as` to
/// 1e-9 / T_s (|μ| from the exact monodromy of an orbit converged to
/// 1e-10); the transition through `σ_as`, `δt = t δσ / σ`.
pub fn accuracy(key: &str, q0: f64, base: &KeyNumbers) -> f64 {
    let ts = base.get("symmetric_period_s");
    match key {
        "pe_cr_antisymmetric" | "pe_cr_symmetric" => 1e-9,
        "onset_period_antisymmetric_s" | "onset_period_symmetric_s" => 1e-9 * q0.abs(),
        "antisymmetric_growth_1_s" | "rest_growth_pe6.5_1_s" => 1e-9 / ts,
        "transition_time_s" => {
            q0.abs() * (1e-9 / ts) / base.get("antisymmetric_growth_1_s").abs() + 1e-8 * q0.abs()
        }
        _ => 1e-8 * q0.abs(),
    }
}

/// Elasticities of `keys` in each of `params` by central differences of
/// perturbed solves (the check of [`super::derivatives`], and the method of
/// the stability keys): for each parameter and direction a [`Path`] from
/// the base to `±h_1`, then `±2 h_1` (predicted linearly from the base and
/// `±h_1`), the key numbers of `parts` there.
pub fn central_differences(
    src: &OrbitSource,
    base: &KeyNumbers,
    h1: f64,
    params: &[Param],
    keys: &[&'static str],
    parts: &[Part],
) -> Vec<Elasticity> {
    let h2 = 2.0 * h1;
    let jobs: Vec<(Param, f64)> = params.iter().flat_map(|&p| [(p, 1.0), (p, -1.0)]).collect();
    let ks: Vec<[KeyNumbers; 2]> = jobs
        .par_iter()
        .map(|&(p, sign)| {
            let mut path = Path::new(src, p);
            let a = path.eval(sign * h1, parts);
            let b = path.eval(sign * h2, parts);
            [a, b]
        })
        .collect();
    let mut out = Vec::new();
    for (i, p) in params.iter().enumerate() {
        let (plus, minus) = (&ks[2 * i], &ks[2 * i + 1]);
        for &key in keys {
            let q0 = base.get(key);
            let d1 = (plus[0].get(key) - minus[0].get(key)) / (2.0 * h1 * q0);
            let d2 = (plus[1].get(key) - minus[1].get(key)) / (2.0 * h2 * q0);
            let round_off = 1.5 * accuracy(key, q0, base) / (h1 * q0.abs());
            out.push(Elasticity {
                param: *p,
                key,
                base: q0,
                d_h1: d1,
                d_h2: d2,
                elasticity: (4.0 * d1 - d2) / 3.0,
                error: (d1 - d2).abs() / 3.0 + round_off,
            });
        }
    }
    out
}

/// Outcome of one root search.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    /// Claim id.
    pub claim: &'static str,
    /// Parameter.
    pub param: Param,
    /// The factor (`NaN` if none in range).
    pub factor: f64,
    /// How the search ended.
    pub status: &'static str,
    /// Key-number evaluations spent.
    pub evaluations: usize,
    /// Every key number at the hypothesis the root stands for ([`root_factor`]).
    pub numbers: Option<KeyNumbers>,
    /// Why no root was found, computed ([`branch::scan`]; empty when found).
    pub why: String,
}

fn part_of(key: &str) -> Part {
    match key {
        "symmetric_period_s" => Part::SymmetricPeriod,
        "antisymmetric_growth_1_s" | "transition_time_s" => Part::Symmetric,
        "rest_growth_pe6.5_1_s" => Part::Rest,
        "pe_cr_antisymmetric" | "pe_cr_symmetric" => Part::Stability,
        _ => Part::Orbit,
    }
}

/// The factor on `param` that brings `key` to `target` (see the module
/// doc), then every key number at it ([`root_factor`]).
#[allow(clippy::too_many_arguments)]
pub fn find_root(
    src: &OrbitSource,
    claim: &'static str,
    key: &'static str,
    target: f64,
    param: Param,
    q0: f64,
    (elasticity, elasticity_error): (f64, f64),
    range: [f64; 2],
    tangent: Orbits,
) -> Root {
    let parts = [part_of(key)];
    let mut path = Path::new(src, param).with_tangents(tangent);
    let mut evals = 0usize;
    let mut g = |path: &mut Path, x: f64| {
        evals += 1;
        path.eval(x, &parts).get(key) - target
    };
    let (lo, hi) = (range[0].ln(), range[1].ln());
    let g0 = q0 - target;
    let slope = elasticity * q0; // dq / d ln p
    let x_lin = -g0 / slope;
    let done =
        |path: &mut Path, factor: f64, status: &'static str, evaluations: usize, why: String| {
            let numbers = factor.is_finite().then(|| {
                path.eval(
                    root_factor(claim, factor).ln(),
                    &[
                        Part::Stability,
                        Part::Symmetric,
                        Part::Rest,
                        Part::Orbit,
                        Part::Fig3,
                    ],
                )
            });
            Root {
                claim,
                param,
                factor,
                status,
                evaluations,
                numbers,
                why,
            }
        };
    if !x_lin.is_finite() {
        let why = format!("`{key}` does not change with {} at the base", param.name());
        return done(&mut path, f64::NAN, "insensitive", 0, why);
    }
    if elasticity.abs() <= elasticity_error {
        // Its sign, and so the direction of the search, is round-off.
        let why = format!(
            "the elasticity of `{key}` in {} at the base, {elasticity:.2e} ± {elasticity_error:.2e}, \
             is zero within its error estimate: no direction to search",
            param.name()
        );
        return done(&mut path, f64::NAN, "insensitive", 0, why);
    }
    if x_lin > 2.0 * hi || x_lin < 2.0 * lo {
        let why = format!(
            "the linear estimate, factor {:.3e} from the elasticity {elasticity:.4}, lies beyond \
             twice the range in ln p",
            x_lin.exp()
        );
        return done(
            &mut path,
            f64::NAN,
            "out of range (linear estimate)",
            0,
            why,
        );
    }
    // Secant iteration from (0, g0) and the clamped linear estimate.
    let (mut x0, mut gx0) = (0.0, g0);
    let mut x1 = x_lin.clamp(lo, hi);
    for _ in 0..12 {
        let mut g1 = g(&mut path, x1);
        let mut halvings = 0;
        while g1.is_nan() && halvings < 3 {
            x1 = 0.5 * (x0 + x1);
            g1 = g(&mut path, x1);
            halvings += 1;
        }
        if g1.is_nan() {
            // The key stops being measurable before x_first: scan the
            // path there for a root or the reason there is none.
            let pe = src.spec.params.pe;
            let x_bad = x1;
            let (sc, n) = branch::scan(
                &mut path,
                param,
                key,
                target,
                parts[0],
                q0,
                x_bad,
                [lo, hi],
                pe,
                src.spec.rest_pe,
            );
            let e = evals + n;
            return match sc {
                branch::Scan::NoRoot(why) => done(
                    &mut path,
                    f64::NAN,
                    "no root before the branch ends",
                    e,
                    why,
                ),
                branch::Scan::Bracket(b) => {
                    let (x, m) = illinois(&mut path, &parts, key, target, b);
                    if x.is_finite() {
                        done(
                            &mut path,
                            x.exp(),
                            "found (branch scan)",
                            e + m,
                            String::new(),
                        )
                    } else {
                        let why = "the branch scan's bracket met an unmeasurable point".into();
                        done(&mut path, f64::NAN, "not measurable on the way", e + m, why)
                    }
                }
            };
        }
        if g1 == 0.0 {
            let e = evals;
            return done(&mut path, x1.exp(), "found", e, String::new());
        }
        let x2 = (x1 - g1 * (x1 - x0) / (g1 - gx0)).clamp(lo, hi);
        if !x2.is_finite() {
            break;
        }
        if (x2 - x1).abs() <= 1e-4 {
            let e = evals;
            return if x2 == x1 && (x1 == lo || x1 == hi) && g1.signum() == g0.signum() {
                let why = format!(
                    "`{key}` = {:.6} at the range end (factor {:.4}), still on the base's side \
                     of {target}",
                    g1 + target,
                    x1.exp()
                );
                done(&mut path, f64::NAN, "no root in range", e, why)
            } else {
                done(&mut path, x2.exp(), "found", e, String::new())
            };
        }
        (x0, gx0, x1) = (x1, g1, x2);
    }
    let e = evals;
    let why = "12 secant steps without |Δ ln f| ≤ 1e-4".into();
    done(&mut path, f64::NAN, "secant did not converge", e, why)
}

/// Illinois regula falsi ([`Illinois::solve`]) on `[x_a, x_b]` with
/// `g = q − q*` of opposite signs at the ends (`b = [x_a, g_a, x_b, g_b]`),
/// to `|Δx| ≤ 1e-4`; returns `(x, evaluations)`, `x = NaN` if an evaluation
/// is not measurable.
fn illinois(path: &mut Path, parts: &[Part], key: &str, target: f64, b: [f64; 4]) -> (f64, usize) {
    if b[1] == 0.0 {
        return (b[0], 0);
    }
    let g = |x: f64| path.eval(x, parts).get(key) - target;
    Illinois::solve(g, (b[0], b[1]), (b[2], b[3]), 1e-4, 40)
}

/// Every root search of [`TO_FIX`] × [`Param::ALL`], in parallel.
pub fn roots(
    src: &OrbitSource,
    claims: &[Claim],
    base: &KeyNumbers,
    el: &[Elasticity],
    range: [f64; 2],
    tangents: &Tangents,
) -> Vec<Root> {
    let mut jobs = Vec::new();
    for (claim, key, target) in TO_FIX {
        let target = target.or_else(|| claims.iter().find(|c| c.id == claim).map(|c| c.paper));
        for p in Param::ALL {
            jobs.push((claim, key, target.unwrap_or(f64::NAN), p));
        }
    }
    jobs.par_iter()
        .map(|&(claim, key, target, p)| {
            let e = el
                .iter()
                .find(|e| e.param == p && e.key == key)
                .map_or((f64::NAN, f64::NAN), |e| (e.elasticity, e.error));
            let i = Param::ALL.iter().position(|q| *q == p).unwrap_or(0);
            let t = tangents.get(i).cloned().unwrap_or([None, None, None]);
            find_root(src, claim, key, target, p, base.get(key), e, range, t)
        })
        .collect()
}

/// The factor a found root stands for: the rest claim's 1 % beyond its
/// root, away from the base (where σ_as > 0: ours moves).
pub fn root_factor(claim: &str, f: f64) -> f64 {
    if claim == "fig3.pe65_rest" {
        if f > 1.0 {
            f * 1.01
        } else {
            f / 1.01
        }
    } else {
        f
    }
}

/// The model variants, each at the nominal parameters.
pub fn variant_hypotheses() -> Vec<Hypothesis> {
    Variant::ALL
        .iter()
        .map(|&v| Hypothesis {
            variant: v,
            scale: None,
        })
        .collect()
}
