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
    fn observed_orders_of_a_power_law() {
        let e = [8e-3, 1e-3, 1.25e-4];
        for p in observed_orders(&e) {
            assert!((p - 3.0).abs() < 1e-12);
        }
    }
}
