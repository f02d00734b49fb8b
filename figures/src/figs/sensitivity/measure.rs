//! Orbit quantities measured from short simulations, with the checks that
//! refuse a measurement (returning `None`) rather than report a number from
//! a run that has not reached the state it is meant to measure.
//!
//! **Symmetric orbit** ([`growth_on_symmetric_orbit`]). From the HSS plus
//! the scene's symmetric perturbation alone (the run then stays symmetric to
//! round-off), the run goes to `symmetric_t_end_s`. In the window
//! `symmetric_window_s` the upward crossings `t_0 < … < t_K` of `c(L/2, t)`
//! through its window mean give `T_s = (t_K - t_0)/K`. Refused (not yet on
//! the orbit) when there are fewer than 6 crossings, `T_s` of the two
//! halves differ by more than 1e-3 relative, or the range of `c(L/2)` of the
//! two halves by more than 1 %. The growth exponent of antisymmetric
//! perturbations is the leading Floquet exponent of the antisymmetric class,
//! `σ_as = ln |μ| / T_s`: `μ` is the largest Ritz value of `arnoldi_steps`
//! Arnoldi steps on the map `v ↦ P (Φ(x_0 + ε v) - Φ(x_0)) / ε`, with `Φ` one
//! period `T_s` of the same scheme from the final state `x_0`, `ε = 1e-6`
//! and `P` the projection on the antisymmetric class (odd `c`, even `u`)
//! without the rigid shift (its multiplier is exactly 1). A direct fit of the
//! antisymmetric part's growth does not work here: the leading multiplier is
//! a complex pair, so the antisymmetric amplitude is modulated (by a factor
//! up to e^1.5 with a period of several hundred seconds at Pe 6–6.5) and a
//! 1000 s fit is biased by 20 % and more. Error estimate (`growth_error_1_s`):
//! the change of `σ_as` from `arnoldi_steps - 2` to `arnoldi_steps` steps
//! plus the round-off of the central difference ([`FD_ROUND_OFF`]` / T_s`);
//! its truncation error `O(ε²)` ≈ 1e-12 is below that. Not included: the
//! distance of `x_0` from the orbit, bounded only through the `T_s` check.
//!
//! **Antisymmetric orbit** ([`orbit_numbers`]). Fig. 1's protocol (its
//! initial perturbation, scheme, step and span). Over the last
//! `saturated_window_s`: `T_as` from crossings of `X(0, t)` (as Fig. 1),
//! the amplitude and `v_drop = max |U(0, t)|` from sample extrema refined by
//! the parabola through the three samples around each (error O(Δt⁴) instead
//! of O(Δt²) of the raw extremum; the raw values of Fig. 1 differ by at most
//! `A (π Δt / T)² / 2` ≈ 5e-3 µm). The transition time is the time at which
//! the envelope of `|X(0, t)|` (its refined local maxima, log-linearly
//! interpolated) reaches half the saturated amplitude: continuous in the
//! parameters, unlike Fig. 1's first sample at that level, which jumps by
//! half a period when a peak crosses the level (the two differ by less than
//! `T_as / 2`). Refused when the transition is not at least 500 s before
//! the window, or the amplitude of the window's two halves differs by more
//! than 1e-3 relative (not yet saturated). Known defect: the transition's
//! elasticities violate the exact friction-scaling identity (their sum over
//! η_g, η_f, β, γ, E is -0.46 instead of 0, with error estimates summing to
//! 0.17; `tests/tests/sensitivity.rs`), so the envelope is not smooth enough
//! in the parameters for central differences at these steps; trust their
//! signs and rough sizes only.

use super::StudySpec;
use solver::diagnostics::{period, Observables};
use solver::driver::run;
use solver::initial::Perturbation;
use solver::model::Model;
use solver::params::Params;

/// Round-off of the central difference in `ln |μ|`: `u / ε` with unit
/// round-off `u` ≈ 1.1e-16 on O(1) states and `ε = 1e-6`, times 10 for the
/// `2 k` runs of the Arnoldi process.
pub const FD_ROUND_OFF: f64 = 1e-9;

/// What [`growth_on_symmetric_orbit`] measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetricGrowth {
    /// Period `T_s` of the symmetric orbit (s).
    pub symmetric_period_s: f64,
    /// Growth exponent `σ_as` of the antisymmetric component (1/s).
    pub growth_1_s: f64,
    /// `|σ(first half) - σ(second half)|` (1/s).
    pub growth_error_1_s: f64,
}

/// What [`orbit_numbers`] measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitNumbers {
    /// Envelope transition time (s).
    pub transition_time_s: f64,
    /// Period of `X(0, t)` (s).
    pub antisymmetric_period_s: f64,
    /// Half the peak-to-peak range of `X(0, t)` (µm).
    pub position_amplitude_um: f64,
    /// Largest `|U(0, t)|` (µm/s).
    pub max_speed_um_s: f64,
}

/// Upward crossings of the window mean of `y` inside `[a, b]`.
fn crossings(t: &[f64], y: &[f64], a: f64, b: f64) -> Vec<f64> {
    let (tw, yw) = solver::diagnostics::window(t, y, a, b);
    if yw.is_empty() {
        return Vec::new();
    }
    let mean = yw.iter().sum::<f64>() / yw.len() as f64;
    solver::diagnostics::upward_crossings(&tw, &yw, mean)
}

fn range(t: &[f64], y: &[f64], a: f64, b: f64) -> f64 {
    let (_, yw) = solver::diagnostics::window(t, y, a, b);
    let hi = yw.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let lo = yw.iter().cloned().fold(f64::INFINITY, f64::min);
    hi - lo
}

/// Reflection `x -> L - x` parts of a state `[u; c]`: the antisymmetric
/// class (odd `c`, even `u`), with the rigid shift (`u` = const, an exact
/// neutral mode) removed by subtracting the Clenshaw–Curtis mean of `u`.
fn antisymmetric_part(model: &Model, v: &mut [f64]) {
    let n = model.n();
    let (u, c) = v.split_at_mut(n);
    for j in 0..n / 2 {
        let jm = n - 1 - j;
        let (a, b) = (0.5 * (u[j] + u[jm]), 0.5 * (c[j] - c[jm]));
        u[j] = a;
        u[jm] = a;
        c[j] = b;
        c[jm] = -b;
    }
    if n % 2 == 1 {
        c[n / 2] = 0.0;
    }
    let mean = model.grid.mean(u);
    u.iter_mut().for_each(|x| *x -= mean);
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Leading modulus of the Ritz values of the leading `k × k` block of `h`.
fn leading_ritz(h: &solver::linalg::Dense, k: usize) -> Option<f64> {
    let mut m = solver::linalg::Dense::zeros(k, k);
    for i in 0..k {
        for j in 0..k {
            m[(i, j)] = h[(i, j)];
        }
    }
    let ev = m.to_faer().eigenvalues().ok()?;
    ev.iter().map(|z| z.re.hypot(z.im)).reduce(f64::max)
}

/// The growth of antisymmetric perturbations on the symmetric orbit at `p`
/// (see the module doc).
pub fn growth_on_symmetric_orbit(p: &Params, s: &StudySpec) -> Option<SymmetricGrowth> {
    let model = Model::new(p.clone()).ok()?;
    let init = Perturbation {
        antisymmetric_amplitude: 0.0,
        ..s.initial.clone()
    };
    let mut state = init.state(&model);
    let mut cfg = s.run.clone();
    cfg.t_end_s = s.symmetric_t_end_s;
    let l = model.params.length_um;
    let (mut t, mut cc) = (Vec::new(), Vec::new());
    run(&model, &mut state, &cfg, |m, st| {
        t.push(st.t_s);
        cc.push(m.grid.interpolate(&st.c, 0.5 * l));
        Ok(())
    })
    .ok()?;
    let [wa, wb] = s.symmetric_window_s;
    let cr = crossings(&t, &cc, wa, wb);
    if cr.len() < 6 {
        return None;
    }
    let k = cr.len() - 1;
    let m = k / 2;
    let per = |i: usize, j: usize| (cr[j] - cr[i]) / (j - i) as f64;
    let ts = per(0, k);
    let (t1, t2) = (per(0, m), per(m, k));
    let mid = cr[m];
    let (r1, r2) = (range(&t, &cc, wa, mid), range(&t, &cc, mid, wb));
    if (t1 - t2).abs() > 1e-3 * ts || (r1 - r2).abs() > 1e-2 * r1.max(r2) || r1 < 1e-3 {
        return None;
    }
    // One period of the flow from a state of the symmetric orbit.
    let n = model.n();
    let flow = |x: &[f64]| -> Option<Vec<f64>> {
        let mut st = solver::State {
            t_s: 0.0,
            u_um: x[..n].to_vec(),
            c: x[n..].to_vec(),
        };
        let mut c1 = s.run.clone();
        c1.t_end_s = ts;
        c1.sample_s = ts;
        run(&model, &mut st, &c1, |_, _| Ok(())).ok()?;
        Some([st.u_um, st.c].concat())
    };
    let x0: Vec<f64> = [state.u_um.clone(), state.c.clone()].concat();
    // Arnoldi on the antisymmetric monodromy map
    // v -> P (Φ(x0 + ε v) - Φ(x0 - ε v)) / 2ε.
    let dim = s.arnoldi_steps;
    let eps = 1e-6;
    let mut v0 = {
        let seed = Perturbation {
            symmetric_amplitude: 0.0,
            antisymmetric_amplitude: 1.0,
            seed: s.initial.seed,
        };
        let c = seed.state(&model).c;
        let mut v: Vec<f64> = (0..n)
            .map(|j| model.grid.x_um[j] / l - 0.5)
            .map(|x| x * x)
            .chain(c.iter().map(|ci| ci - model.params.c0))
            .collect();
        antisymmetric_part(&model, &mut v);
        v
    };
    let nv = norm(&v0);
    v0.iter_mut().for_each(|x| *x /= nv);
    let mut basis = vec![v0];
    let mut h = solver::linalg::Dense::zeros(dim + 1, dim);
    for j in 0..dim {
        let shifted = |sign: f64| -> Vec<f64> {
            x0.iter()
                .zip(&basis[j])
                .map(|(a, b)| a + sign * eps * b)
                .collect()
        };
        let (fp, fm) = (flow(&shifted(1.0))?, flow(&shifted(-1.0))?);
        let mut w: Vec<f64> = fp
            .iter()
            .zip(&fm)
            .map(|(a, b)| (a - b) / (2.0 * eps))
            .collect();
        antisymmetric_part(&model, &mut w);
        for (i, b) in basis.iter().enumerate() {
            let d: f64 = w.iter().zip(b).map(|(a, c)| a * c).sum();
            h[(i, j)] = d;
            w.iter_mut().zip(b).for_each(|(a, c)| *a -= d * c);
        }
        let nw = norm(&w);
        h[(j + 1, j)] = nw;
        if nw.is_nan() || nw <= 0.0 {
            return None;
        }
        w.iter_mut().for_each(|x| *x /= nw);
        basis.push(w);
    }
    let mu = leading_ritz(&h, dim)?;
    let mu_prev = leading_ritz(&h, dim - 2)?;
    let growth = mu.ln() / ts;
    Some(SymmetricGrowth {
        symmetric_period_s: ts,
        growth_1_s: growth,
        growth_error_1_s: (growth - mu_prev.ln() / ts).abs() + FD_ROUND_OFF / ts,
    })
}

/// Refined extremum (value) of the parabola through `y[k-1], y[k], y[k+1]`.
fn parabolic_peak(y: &[f64], k: usize) -> f64 {
    if k == 0 || k + 1 >= y.len() {
        return y[k];
    }
    let (a, b, c) = (y[k - 1], y[k], y[k + 1]);
    let den = a - 2.0 * b + c;
    if den == 0.0 {
        return b;
    }
    b - (c - a) * (c - a) / (8.0 * den)
}

/// Refined maximum of `sign·y` over the samples in `[a, b]` (interior local maxima
/// and the window's end samples).
fn refined_max(t: &[f64], y: &[f64], a: f64, b: f64, sign: f64) -> Option<f64> {
    let r = super::super::common::index_window(t, a, b);
    let ys: Vec<f64> = y.iter().map(|v| sign * v).collect();
    let k = r.clone().max_by(|&i, &j| ys[i].total_cmp(&ys[j]))?;
    Some(parabolic_peak(&ys, k))
}

/// `(time, refined value)` of the local maxima of `|y|` up to `t_b`.
fn abs_peaks(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let a: Vec<f64> = y.iter().map(|v| v.abs()).collect();
    (1..a.len().saturating_sub(1))
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| (t[k], parabolic_peak(&a, k)))
        .collect()
}

/// Fig. 1's key numbers on the antisymmetric orbit at `p`.
pub fn orbit_numbers(p: &Params, s: &StudySpec) -> Option<OrbitNumbers> {
    let model = Model::new(p.clone()).ok()?;
    let mut state = s.initial.state(&model);
    let (mut t, mut x, mut v) = (Vec::new(), Vec::new(), Vec::new());
    run(&model, &mut state, &s.run, |m, st| {
        let o = Observables::of(m, st)?;
        t.push(o.t_s);
        x.push(o.position_um);
        v.push(o.boundary_velocity_um_s);
        Ok(())
    })
    .ok()?;
    let tb = *t.last()?;
    let ta = tb - s.saturated_window_s;
    let tm = 0.5 * (ta + tb);
    let amp_of = |a: f64, b: f64| -> Option<f64> {
        Some(0.5 * (refined_max(&t, &x, a, b, 1.0)? + refined_max(&t, &x, a, b, -1.0)?))
    };
    let amp = amp_of(ta, tb)?;
    let (a1, a2) = (amp_of(ta, tm)?, amp_of(tm, tb)?);
    if amp.is_nan() || amp <= 0.0 || (a1 - a2).abs() > 1e-3 * amp {
        return None;
    }
    let vmax = refined_max(&t, &v, ta, tb, 1.0)?.max(refined_max(&t, &v, ta, tb, -1.0)?);
    let peaks = abs_peaks(&t, &x);
    let half = 0.5 * amp;
    let i = peaks.iter().position(|&(_, h)| h >= half)?;
    let tr = if i == 0 {
        peaks[0].0
    } else {
        let ((t1, h1), (t2, h2)) = (peaks[i - 1], peaks[i]);
        t1 + (half.ln() - h1.ln()) / (h2.ln() - h1.ln()) * (t2 - t1)
    };
    if tr + 500.0 > ta {
        return None;
    }
    Some(OrbitNumbers {
        transition_time_s: tr,
        antisymmetric_period_s: period(&t, &x, ta, tb)?,
        position_amplitude_um: amp,
        max_speed_um_s: vmax,
    })
}
