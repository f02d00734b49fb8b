//! Shared helpers of the integration tests.

use solver::driver::{run, RunConfig};
use solver::scheme::Stepper;
use solver::{Model, Params, Result, State};

/// The paper's parameters with a small grid, a given Péclet number and
/// substrate friction (everything else from Appendix C).
pub fn params(n: usize, pe: f64, gamma: f64) -> Params {
    Params {
        n,
        pe,
        gamma,
        ..Params::default()
    }
}

/// A validated model for [`params`].
pub fn model(n: usize, pe: f64, gamma: f64) -> Model {
    Model::new(params(n, pe, gamma)).expect("valid test parameters")
}

/// Integrate `state` with the fixed step `dt` (s) to `t_end` (s) with the
/// scheme `name`, without the driver (so that `dt` is used exactly; the
/// span must be a whole number of steps).
pub fn integrate(model: &Model, state: &mut State, name: &str, dt: f64, t_end: f64) -> Result<()> {
    let steps = ((t_end - state.t_s) / dt).round() as u64;
    assert!(
        ((steps as f64) * dt - (t_end - state.t_s)).abs() < 1e-9 * t_end.max(1.0),
        "{t_end} - {} is not a whole number of steps {dt}",
        state.t_s
    );
    let mut stepper = Stepper::new(name, model, dt)?;
    for _ in 0..steps {
        stepper.step(model, state, dt)?;
        state.check()?;
    }
    Ok(())
}

/// Run with the driver and keep every sample (the start included).
pub fn samples(
    model: &Model,
    state: &mut State,
    scheme: &str,
    dt: f64,
    t_end: f64,
    sample_s: f64,
) -> Result<Vec<State>> {
    let cfg = RunConfig::new(scheme, dt, t_end, sample_s);
    let mut out = Vec::new();
    run(model, state, &cfg, |_, s| {
        out.push(s.clone());
        Ok(())
    })?;
    Ok(out)
}

/// `max_j |a_j|`.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|v| v.abs()).fold(0.0, f64::max)
}

/// `max_j |a_j - b_j|`.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Max-norm distance of two states over both fields, each field relative to
/// its own scale: `max(|Δc|_∞, |Δu|_∞ / u_scale)`.
pub fn state_error(a: &State, b: &State, u_scale: f64) -> f64 {
    max_diff(&a.c, &b.c).max(max_diff(&a.u_um, &b.u_um) / u_scale)
}

/// Observed orders `log2(e_k / e_{k+1})` of errors at steps halving each time.
pub fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// Least-squares slope and intercept of `y` against `x`.
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    assert_eq!(x.len(), y.len());
    assert!(x.len() >= 2, "need two points for a line");
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Local extrema of a sampled signal `(t, y)` with uniform sampling, each
/// refined by the parabola through the three samples around it:
/// `(time, value)`.
pub fn extrema(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 1..y.len().saturating_sub(1) {
        let (a, b, c) = (y[k - 1], y[k], y[k + 1]);
        let is_max = b > a && b >= c;
        let is_min = b < a && b <= c;
        if is_max || is_min {
            let h = t[k + 1] - t[k];
            let den = a - 2.0 * b + c;
            let s = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
            out.push((t[k] + s * h, b - 0.25 * (a - c) * s));
        }
    }
    out
}

/// The samples of `(t, y)` with `t` in `[t_a, t_b]`.
pub fn window(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> (Vec<f64>, Vec<f64>) {
    solver::diagnostics::window(t, y, t_a, t_b)
}

/// Zero crossings (both directions) of `(t, y)`, linearly interpolated.
pub fn zero_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..y.len() {
        let (a, b) = (y[k - 1], y[k]);
        if (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0) {
            out.push(t[k - 1] + a / (a - b) * (t[k] - t[k - 1]));
        }
    }
    out
}

/// Growth rate (1/s) and period (s) of a signal `A e^{σt} cos(ωt + φ)`
/// sampled uniformly: `σ` from the least-squares slope of `ln |extremum|`
/// against the extremum time (successive extrema of such a signal are half
/// a period apart and their magnitudes grow by exactly `e^{σT/2}`), `T` from
/// the mean spacing of the zero crossings (which the growth does not move),
/// doubled. Returns `None` with fewer than three extrema or crossings.
pub fn growth_and_period(t: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let ext = extrema(t, y);
    let cr = zero_crossings(t, y);
    if ext.len() < 3 || cr.len() < 3 {
        return None;
    }
    let te: Vec<f64> = ext.iter().map(|e| e.0).collect();
    let le: Vec<f64> = ext.iter().map(|e| e.1.abs().ln()).collect();
    let (sigma, _) = linear_fit(&te, &le);
    let half = (cr[cr.len() - 1] - cr[0]) / (cr.len() - 1) as f64;
    Some((sigma, 2.0 * half))
}

/// `[a, b, c]` with each number in scientific notation, 3 digits.
pub fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}

/// `[a, b, c]` with each number to 3 decimals.
pub fn fixed(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The convergence-test problem shared by `solver_convergence*.rs`: N = 32,
/// Pe = 7 (above both thresholds: the solution grows and becomes nonlinear,
/// max|c - c0| ≈ 0.2 and max|u| ≈ 6.5 µm at 20 s), with a visible
/// perturbation of both symmetry classes.
pub fn convergence_setup() -> (Model, State) {
    let model = model(32, 7.0, 1e-5);
    let s0 = solver::initial::Perturbation {
        symmetric_amplitude: 0.05,
        antisymmetric_amplitude: 0.01,
        seed: 1,
    }
    .state(&model);
    (model, s0)
}

/// Max-norm errors of `c` and of `u` (relative to max|u_ref|) at the end
/// time `t_end` (s) for steps `dt`, `dt/2`, `dt/4`, against the reference `r`.
pub fn step_halving_errors(
    model: &Model,
    s0: &State,
    r: &State,
    name: &str,
    dt: f64,
    t_end: f64,
) -> (Vec<f64>, Vec<f64>) {
    let umax = max_abs(&r.u_um);
    let (mut ec, mut eu) = (Vec::new(), Vec::new());
    for k in 0..3 {
        let mut s = s0.clone();
        integrate(model, &mut s, name, dt / 2f64.powi(k), t_end).unwrap();
        ec.push(max_diff(&s.c, &r.c));
        eu.push(max_diff(&s.u_um, &r.u_um) / umax);
    }
    (ec, eu)
}

/// Print the errors and observed orders of a step-halving study and assert
/// that every observed order is within 0.3 of `design`, with errors at the
/// smallest step still above 1e-9 (far above reference error and round-off).
pub fn check_orders(name: &str, design: u32, dt: f64, ec: &[f64], eu: &[f64]) {
    let (oc, ou) = (observed_orders(ec), observed_orders(eu));
    println!(
        "{name} (design order {design}), dt = {dt}, {}, {}: errors c {}, u/max|u| {}; \
         observed orders c {}, u {}",
        dt / 2.0,
        dt / 4.0,
        sci(ec),
        sci(eu),
        fixed(&oc),
        fixed(&ou)
    );
    for o in oc.iter().chain(&ou) {
        assert!(
            (o - design as f64).abs() <= 0.3,
            "{name}: observed order {o} vs design {design}"
        );
    }
    assert!(
        ec[2] > 1e-9 && eu[2] > 1e-9,
        "{name}: errors too small to measure"
    );
}

/// Worst-case round-off per step in the total regulator `Q = ∫c dx`, in
/// units of `ε · Q · max|c| / c0`, for the scheme `name` on `n` nodes.
///
/// Every scheme conserves `Q` exactly in exact arithmetic (the flux-form
/// right-hand side has `qᵀ F(c) = 0` for any `c`, and the implicit operators
/// preserve `qᵀ`), so only the roundings that form the new `c` change it.
/// Counting each rounded term of the new `c` as at most one ulp of its
/// magnitude (the standard summation bound `γ_k = k ε` for a `k`-term sum):
/// - the dense implicit solve or exponential (a precomputed `N × N` matrix
///   times a vector): `N` terms;
/// - IMEX RK (also the linearised variants): `y_n + dt Σ_j b_j K_j`, `s + 1`
///   terms (`s` stages, `Σ b_j = 1`, `dt |K_j| ≪ |y_n|`);
/// - SBDF-q: the history `Σ_{j≥1} α_j c_{n+1-j} / α_0` (q terms of total
///   weight `Σ_{j≥1} |α_j| / α_0`, 4.1 for SBDF4) and the q extrapolated
///   explicit terms;
/// - ETDRK4: four stage terms after the exponential;
/// - the paper's Euler step: 2 terms after its solve.
///
/// Worst case, every rounding of every step has the same sign, so the bound
/// on the relative drift after `M` steps is `M ε units(max|c|/c0)`
/// ([`regulator_drift_bound`]); random signs would give `√M` instead, but
/// the measured drifts grow faster than `√M` (a systematic part), so the
/// linear bound is the safe one.
pub fn round_off_units_per_step(name: &str, n: usize) -> f64 {
    use solver::scheme::{imex_tableau, info, multistep, Family};
    let info = info(name).unwrap_or_else(|| panic!("unknown scheme {name}"));
    let n = n as f64;
    match info.family {
        Family::ImexRk | Family::Linearised => {
            let base = solver::scheme::linearised_schemes()
                .into_iter()
                .find(|l| l.0 == name)
                .map_or(name, |l| l.1);
            let t = imex_tableau(base).unwrap().unwrap();
            n + t.stages as f64 + 1.0
        }
        Family::Multistep => {
            let t = multistep::tables()
                .into_iter()
                .find(|t| t.name == name)
                .unwrap();
            let q = t.order as f64;
            let hist: f64 = t.alpha[1..].iter().map(|a| a.abs()).sum::<f64>() / t.alpha[0];
            n + q * hist + q
        }
        Family::Exponential => n + 4.0,
        Family::Paper => n + 2.0,
    }
}

/// Worst-case relative drift of the total regulator after `steps` steps of
/// `scheme` on `n` nodes with `max|c| / c0 <= c_ratio`: `steps ε units
/// c_ratio` ([`round_off_units_per_step`]).
pub fn regulator_drift_bound(scheme: &str, n: usize, steps: u64, c_ratio: f64) -> f64 {
    steps as f64 * f64::EPSILON * round_off_units_per_step(scheme, n) * c_ratio
}

/// One expected key number: its committed value, the largest deviation
/// accepted and where that tolerance comes from.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expected {
    /// The committed value (from a run whose numbers were checked; see the file's header).
    pub value: f64,
    /// Largest accepted `|ours - value|`, in the key's unit (absolute).
    pub tol: f64,
    /// Where `tol` comes from: the number's error estimate and the factor on it.
    pub basis: String,
}

/// The committed expected numbers `tests/expected/<name>.toml`: a table per
/// key with `value`, `tol` and `basis` ([`Expected`]).
pub fn expected_numbers(name: &str) -> std::collections::BTreeMap<String, Expected> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("expected")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let table: std::collections::BTreeMap<String, Expected> =
        toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    for (k, e) in &table {
        assert!(
            e.value.is_finite() && e.tol.is_finite() && e.tol >= 0.0 && !e.basis.trim().is_empty(),
            "{}: `{k}` needs a finite value, a tolerance >= 0 and its basis",
            path.display()
        );
    }
    table
}

/// Compare key numbers with `tests/expected/<name>.toml`: every expected
/// key must be present in `ours` and within its tolerance; all failures at
/// once, each with its tolerance's basis. Keys of `ours` not in the file are
/// ignored (the file lists what is guarded). Returns the number of keys
/// checked.
///
/// Unlike a rounded text snapshot, a number next to a rounding boundary does
/// not flip on a change far below its error, and a number far from one does
/// not hide a change far above it: each key has its own tolerance.
pub fn check_numbers(
    name: &str,
    ours: &std::collections::BTreeMap<String, f64>,
) -> std::result::Result<usize, String> {
    let expected = expected_numbers(name);
    let mut failures = Vec::new();
    for (k, e) in &expected {
        match ours.get(k) {
            None => failures.push(format!("`{k}`: missing (expected {})", e.value)),
            Some(&v) => {
                let d = (v - e.value).abs();
                // A NaN deviation fails too.
                if d.is_nan() || d > e.tol {
                    failures.push(format!(
                        "`{k}` = {v:.12e}, expected {:.12e} ± {:.3e} (off by {d:.3e}; tolerance: {})",
                        e.value, e.tol, e.basis
                    ));
                }
            }
        }
    }
    if failures.is_empty() {
        Ok(expected.len())
    } else {
        Err(format!(
            "{name}: {} of {} key numbers drifted (tests/expected/{name}.toml):\n{}",
            failures.len(),
            expected.len(),
            failures.join("\n")
        ))
    }
}

/// [`check_numbers`], panicking with its report on any failure.
pub fn assert_numbers(name: &str, ours: &std::collections::BTreeMap<String, f64>) -> usize {
    check_numbers(name, ours).unwrap_or_else(|e| panic!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_and_period_recovers_a_synthetic_signal() {
        let (sigma, period) = (0.0158, 27.03);
        let w = 2.0 * std::f64::consts::PI / period;
        let t: Vec<f64> = (0..400).map(|k| 0.5 * k as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| 1e-7 * (sigma * s).exp() * (w * s + 0.3).cos())
            .collect();
        let (gs, gp) = growth_and_period(&t, &y).unwrap();
        assert!((gs - sigma).abs() < 1e-3 * sigma, "{gs}");
        assert!((gp - period).abs() < 1e-3 * period, "{gp}");
        // A pure exponential has no extrema: no answer.
        let e: Vec<f64> = t.iter().map(|&s| (0.01 * s).exp()).collect();
        assert!(growth_and_period(&t, &e).is_none());
    }

    #[test]
    fn check_numbers_fails_outside_and_passes_inside_each_tolerance() {
        use std::collections::BTreeMap;
        let m = |v: &[(&str, f64)]| -> BTreeMap<String, f64> {
            v.iter().map(|(k, x)| (k.to_string(), *x)).collect()
        };
        // tests/expected/selftest.toml: a = 1 ± 0.1, b = 100 ± 1.
        assert_eq!(
            check_numbers("selftest", &m(&[("a", 1.05), ("b", 99.5), ("c", 5.0)])),
            Ok(2)
        );
        assert_eq!(
            check_numbers("selftest", &m(&[("a", 0.9375), ("b", 101.0)])),
            Ok(2)
        );
        for (bad, key) in [
            (m(&[("a", 1.2), ("b", 100.0)]), "`a` = "),
            (m(&[("a", 1.0), ("b", 101.5)]), "`b` = "),
            (m(&[("a", f64::NAN), ("b", 100.0)]), "`a` = NaN"),
            (m(&[("a", 1.0)]), "`b`: missing"),
        ] {
            let e = check_numbers("selftest", &bad).unwrap_err();
            assert!(e.contains(key) && e.contains("1 of 2"), "{bad:?}: {e}");
        }
    }

    #[test]
    fn observed_orders_of_a_power_law() {
        let e = [8e-3, 1e-3, 1.25e-4];
        for p in observed_orders(&e) {
            assert!((p - 3.0).abs() < 1e-12);
        }
    }
}
