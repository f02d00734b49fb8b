//! Why a root search met a point where its key number is not measurable,
//! and whether a root lies before it.
//!
//! A key number of an orbit (`T_s`, `σ_as`, the transition time, `T_as`,
//! amplitude, `v_drop`) exists only where its orbit does. Along a path
//! `p × e^x` the orbit can end — at its Hopf point, where the class's
//! `Pe_cr` passes the orbit's Pe and the branch shrinks to the HSS — and a
//! secant step can jump past a minimum of a non-monotone key into that
//! region. [`scan`] then samples the path from the base (`x = 0`) to the
//! first unmeasurable point `x_bad` at [`SCAN_POINTS`] evenly spaced points,
//! narrows the branch end by [`END_BISECTIONS`] bisections between the last
//! measurable point and `x_bad`, and returns either a sign change of
//! `q − q*` (a bracket the caller refines) or the computed reason there is
//! no root before the branch ends:
//! - the class's Hopf point passes the orbit's Pe (stability at the first
//!   unmeasurable point), with the range `q` takes on the sampled branch and
//!   the class's onset period there (the limit of the orbit's period at its
//!   Hopf point);
//! - `σ_as ≤ 0` (a transition time needs a growing antisymmetric seed);
//! - or the orbit was not found although the HSS is unstable there: a
//!   solver failure, reported as such.
//!
//! The scan assumes no root between two sampled points without a sign
//! change of `q − q*` between them (two roots closer than the spacing would
//! be missed); it states the sampled range, so a reader sees how close the
//! key comes.

use super::hypothesis::{KeyNumbers, Param};
use super::keys::Part;
use super::path::Path;
use solver::root::Illinois;

/// Points sampled between the base and the first unmeasurable point.
pub const SCAN_POINTS: usize = 4;
/// Bisections of the interval that holds the branch end.
pub const END_BISECTIONS: usize = 2;

/// The orbit a key number belongs to: `(part, orbit name, Pe_cr key,
/// onset period key, Pe of the orbit)`.
fn orbit_of(
    part: Part,
    pe: f64,
    rest_pe: f64,
) -> Option<(&'static str, &'static str, &'static str, f64)> {
    match part {
        Part::Symmetric | Part::SymmetricPeriod => Some((
            "symmetric",
            "pe_cr_symmetric",
            "onset_period_symmetric_s",
            pe,
        )),
        Part::Rest => Some((
            "symmetric (Pe 6.5)",
            "pe_cr_symmetric",
            "onset_period_symmetric_s",
            rest_pe,
        )),
        Part::Orbit => Some((
            "antisymmetric",
            "pe_cr_antisymmetric",
            "onset_period_antisymmetric_s",
            pe,
        )),
        Part::Stability | Part::Fig3 => None,
    }
}

/// What the scan found.
#[derive(Debug, Clone, PartialEq)]
pub enum Scan {
    /// `q − q*` changes sign between `(x_a, g_a)` and `(x_b, g_b)`.
    Bracket([f64; 4]),
    /// No root before the key stops being measurable; why.
    NoRoot(String),
}

/// Scan `param`'s path for `key` (target `target`, measured by `part`)
/// from the base value `q0` to the first unmeasurable point `x_bad`
/// (`range`: the searched interval of `ln f`); `pe` and `rest_pe` are the
/// Pe of the nominal and the rest orbit. Returns the
/// scan's verdict and the evaluations spent.
#[allow(clippy::too_many_arguments)]
pub fn scan(
    path: &mut Path,
    param: Param,
    key: &str,
    target: f64,
    part: Part,
    q0: f64,
    x_bad: f64,
    range: [f64; 2],
    pe: f64,
    rest_pe: f64,
) -> (Scan, usize) {
    let parts = [Part::Stability, part];
    let mut evals = 0usize;
    let mut eval = |path: &mut Path, x: f64| -> KeyNumbers {
        evals += 1;
        path.eval(x, &parts)
    };
    // Samples (x, q) of the measurable branch, from the base outwards, and
    // the nearest unmeasurable point with its key numbers.
    let mut ok: Vec<(f64, f64)> = vec![(0.0, q0)];
    let mut bad = (x_bad, None::<KeyNumbers>);
    let mut sample = |path: &mut Path, x: f64, ok: &mut Vec<(f64, f64)>| -> Option<KeyNumbers> {
        let k = eval(path, x);
        let q = k.get(key);
        if q.is_finite() {
            ok.push((x, q));
            None
        } else {
            Some(k)
        }
    };
    for i in 1..=SCAN_POINTS {
        let x = x_bad * i as f64 / (SCAN_POINTS + 1) as f64;
        if let Some(k) = sample(path, x, &mut ok) {
            bad = (x, Some(k));
            break;
        }
    }
    for _ in 0..END_BISECTIONS {
        let x = 0.5 * (ok.last().map_or(0.0, |s| s.0) + bad.0);
        if let Some(k) = sample(path, x, &mut ok) {
            bad = (x, Some(k));
        }
    }
    for w in ok.windows(2) {
        let (ga, gb) = (w[0].1 - target, w[1].1 - target);
        if ga == 0.0 || ga.signum() != gb.signum() {
            return (Scan::Bracket([w[0].0, ga, w[1].0, gb]), evals);
        }
    }
    let k_bad = match bad.1 {
        Some(k) => k,
        None => eval(path, bad.0),
    };
    let (lo, hi) = ok.iter().fold((ok[0], ok[0]), |(lo, hi), &s| {
        (
            if s.1 < lo.1 { s } else { lo },
            if s.1 > hi.1 { s } else { hi },
        )
    });
    let (x_last, q_last) = *ok.last().expect("the base is measurable");
    let spread = format!(
        "on the branch (factors {:.4}–{:.4}, {} points) `{key}` stays in [{:.6}, {:.6}] \
         (min at factor {:.4}, max at {:.4}; {:.6} at the last point), never {}",
        1.0_f64.min(x_last.exp()),
        1.0_f64.max(x_last.exp()),
        ok.len(),
        lo.1,
        hi.1,
        lo.0.exp(),
        hi.0.exp(),
        q_last,
        fmt_target(target)
    );
    let f_bad = bad.0.exp();
    let why = match orbit_of(part, pe, rest_pe) {
        Some((name, pe_key, onset_key, pe_orbit)) => {
            let pe_cr = k_bad.get(pe_key);
            let sigma = k_bad.get("antisymmetric_growth_1_s");
            let past_hopf = |v: f64| v == f64::INFINITY || v.is_finite() && v >= pe_orbit;
            // Where the branch ends: Pe_cr(x) = Pe between the last orbit
            // found and a point past the Hopf point (x_bad, or further out).
            let far = if past_hopf(pe_cr) {
                Some(bad.0)
            } else {
                let x = (bad.0 + 4.0 * (bad.0 - x_last)).clamp(range[0], range[1]);
                // The stability problem alone: only Pe_cr is wanted there.
                evals += 1;
                let v = path.eval(x, &[Part::Stability]).get(pe_key);
                past_hopf(v).then_some(x)
            };
            let hopf = far.map(|xf| {
                let (x, m) = hopf_point(path, pe_key, pe_orbit, x_last, xf);
                evals += m;
                (x.exp(), path.eval(x, &[Part::Stability]).get(onset_key))
            });
            evals += usize::from(hopf.is_some());
            match hopf {
                Some((f_h, t_h)) if past_hopf(pe_cr) => format!(
                    "the {name} orbit ends at its Hopf point, factor {f_h:.4} of {} (there \
                     Pe_cr of the {name} class = Pe {pe_orbit}; onset period {t_h:.4} s, the \
                     limit of the orbit's period); at factor {f_bad:.4} Pe_cr = {pe_cr:.4}; \
                     {spread}",
                    param.name()
                ),
                Some((f_h, t_h)) => format!(
                    "the {name} orbit was not found at factor {f_bad:.4}, only {:.2e} above its \
                     Hopf point in Pe (Pe_cr = {pe_cr:.4}), where the orbit's amplitude tends to \
                     zero; the branch ends at factor {f_h:.4} of {} (Pe_cr = Pe {pe_orbit}; \
                     onset period {t_h:.4} s, the limit of the orbit's period); {spread}",
                    pe_orbit - pe_cr,
                    param.name()
                ),
                None if key == "transition_time_s" && sigma.is_finite() && sigma <= 0.0 => {
                    format!(
                        "at factor {f_bad:.4} σ_as = {sigma:.3e} 1/s ≤ 0: the symmetric orbit \
                         is stable against antisymmetric perturbations, so no transition \
                         happens; {spread}"
                    )
                }
                None => format!(
                    "solver failure: the {name} orbit was not found at factor {f_bad:.4} \
                     although the HSS is unstable there (Pe_cr = {pe_cr:.4} < Pe {pe_orbit}) \
                     and no Hopf point lies near; {spread}"
                ),
            }
        }
        None => format!("`{key}` not measurable at factor {f_bad:.4}; {spread}"),
    };
    (Scan::NoRoot(why), evals)
}

/// `x` where `Pe_cr(x) = pe` (`pe_key`'s class), between `x_in` (below the
/// Hopf point: Pe_cr < pe) and `x_out` (past it), by Illinois regula falsi
/// on the stability problem alone to `|Δx| ≤ 1e-4`; returns `(x, evaluations)`.
fn hopf_point(path: &mut Path, pe_key: &str, pe: f64, x_in: f64, x_out: f64) -> (f64, usize) {
    let mut h = |x: f64| {
        let v = path.eval(x, &[Part::Stability]).get(pe_key);
        if v.is_finite() {
            v - pe
        } else {
            1.0
        }
    };
    let (h_in, h_out) = (h(x_in), h(x_out));
    let (x, n) = Illinois::solve(h, (x_in, h_in), (x_out, h_out), 1e-4, 38);
    (x, n + 2)
}

fn fmt_target(t: f64) -> String {
    if t == 0.0 {
        "reaching 0".into()
    } else {
        format!("reaching the paper's {t}")
    }
}
