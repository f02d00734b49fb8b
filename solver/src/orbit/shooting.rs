//! Newton shooting for a periodic orbit of the discrete flow map.
//!
//! Unknowns: the coordinates `y ∈ R^{2N-3}` of the initial state
//! `x_0 = x_c + Q_W y` in `W` (the affine part of `u` pinned to zero, the
//! total regulator that of the HSS `x_c`; see [`super::symmetry`]) and the
//! period `T`. Equations:
//!
//! ```text
//!   Q_Wᵀ (Φ_T(x_0) - x_0) = 0          (2N - 3 rows: periodic modulo the affine part of u)
//!   f_refᵀ (y - y_ref)     = 0          (phase: orthogonal to the vector field at the last iterate)
//! ```
//!
//! with `f_ref = Q_Wᵀ F(x_ref)` (as in AUTO and BifurcationKit). `Φ_T` takes
//! `n` fixed steps of `h = T/n` (`n` chosen once from the first guess). The
//! bordered Jacobian
//! `[Q_Wᵀ M Q_W - I, Q_Wᵀ F(Φ_T); f_refᵀ, 0]` is solved by dense LU (faer,
//! `Par::Seq`); `∂Φ/∂T` is taken as `F(Φ_T)` (exact for the flow, `O(h^p)` off
//! for the discrete map: it slows the last Newton steps from quadratic to
//! fast linear convergence, it does not move the solution). The tangent block
//! is only recomputed when the residual did not fall by a factor 10 or is
//! near convergence (chord steps in between).

use super::period_map::FlowMap;
use super::symmetry::Basis;
use crate::error::{Error, Result};
use crate::linalg::{Dense, Lu};

/// Settings of the shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct ShootingOptions {
    /// Target step (s): `n = ceil(T / dt)` steps per period, rounded up to even.
    pub dt_s: f64,
    /// Converged when `|Q_Wᵀ(Φ_T(x_0) - x_0)| <= tol · |y|`.
    pub tol: f64,
    /// Most Newton iterations.
    pub max_iterations: usize,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            dt_s: 0.05,
            tol: 1e-10,
            max_iterations: 20,
        }
    }
}

/// A converged orbit of the discrete map with its monodromy.
#[derive(Debug, Clone)]
pub struct Shot {
    /// Initial state `x_0 = [u; c]` on the orbit.
    pub x0: Vec<f64>,
    /// Period (s).
    pub period_s: f64,
    /// Steps per period.
    pub steps: usize,
    /// `|Q_Wᵀ(Φ_T(x_0) - x_0)| / |y|` at the returned point.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Period maps with the tangent block (the costly ones).
    pub tangent_maps: usize,
    /// `Bᵀ M B` (`2N × 2N`) at `x_0`.
    pub monodromy: Dense,
    /// `u(0, t_k)` (µm) and `c(0, t_k)` at every step `k = 0..=n`.
    pub position_um: Vec<f64>,
    /// `c(0, t_k)`.
    pub c_left: Vec<f64>,
    /// State after `n/2` steps (for the half-period reflection check).
    pub x_half: Vec<f64>,
}

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// One map evaluation: `Φ_T(x)` and, if asked, `Bᵀ M B`; plus the traces.
pub(super) struct Eval {
    pub(super) end: Vec<f64>,
    pub(super) mb: Option<Dense>,
    pub(super) position: Vec<f64>,
    pub(super) c_left: Vec<f64>,
    pub(super) half: Vec<f64>,
}

pub(super) fn evaluate(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period: f64,
    steps: usize,
    tangent: bool,
) -> Result<Eval> {
    let n2 = x.len();
    let mut end = x.to_vec();
    let h = period / steps as f64;
    let mut block = if tangent { basis.block() } else { Vec::new() };
    let (mut position, mut c_left) = (Vec::with_capacity(steps + 1), Vec::with_capacity(steps + 1));
    let mut half = Vec::new();
    let nn = n2 / 2;
    let obs = |k: usize, s: &[f64]| {
        position.push(s[0]);
        c_left.push(s[nn]);
        if k == steps / 2 {
            half = s.to_vec();
        }
    };
    if tangent {
        map.advance(&mut end, h, steps, Some((&mut block, n2)), obs)?;
    } else {
        map.advance(&mut end, h, steps, None, obs)?;
    }
    let mb = tangent.then(|| {
        let cols: Vec<&Vec<f64>> = basis.columns().collect();
        let mut mb = Dense::zeros(n2, n2);
        for (i, bi) in cols.iter().enumerate() {
            for j in 0..n2 {
                let mj = &block[j * n2..(j + 1) * n2];
                mb[(i, j)] = bi.iter().zip(mj).map(|(a, b)| a * b).sum();
            }
        }
        mb
    });
    Ok(Eval {
        end,
        mb,
        position,
        c_left,
        half,
    })
}

/// Newton shooting from the guess `(x_guess, t_guess)`.
pub fn shoot(
    map: &mut FlowMap,
    basis: &Basis,
    x_guess: &[f64],
    t_guess: f64,
    opts: &ShootingOptions,
) -> Result<Shot> {
    if !(t_guess.is_finite() && t_guess > 0.0) {
        return Err(Error::Invalid(format!(
            "shooting needs a positive period guess, got {t_guess} s"
        )));
    }
    let model = map.model();
    let n = model.n();
    let c0 = model.params.c0;
    let mut xc = vec![0.0; 2 * n];
    xc[n..].iter_mut().for_each(|v| *v = c0);
    let dev: Vec<f64> = x_guess.iter().zip(&xc).map(|(a, b)| a - b).collect();
    let mut y = basis.w_coords(&dev);
    let mut period = t_guess;
    let steps = {
        let s = (t_guess / opts.dt_s).ceil() as usize;
        s + s % 2
    };
    let m = basis.w_dim();
    let mut lu: Option<Lu> = None;
    let mut prev_res = f64::INFINITY;
    let mut tangent_maps = 0;
    for it in 0..opts.max_iterations {
        let x: Vec<f64> = basis
            .from_w(&y)
            .iter()
            .zip(&xc)
            .map(|(a, b)| a + b)
            .collect();
        let near = prev_res < 1e3 * opts.tol;
        let want_tangent = lu.is_none() || near;
        let ev = evaluate(map, basis, &x, period, steps, want_tangent)?;
        if ev.mb.is_some() {
            tangent_maps += 1;
        }
        let diff: Vec<f64> = ev.end.iter().zip(&x).map(|(a, b)| a - b).collect();
        let r = basis.w_coords(&diff);
        let res = norm(&r) / norm(&y).max(f64::MIN_POSITIVE);
        if std::env::var_os("PORODROP_ORBIT_DEBUG").is_some() {
            eprintln!(
                "shoot it {it}: T {period:.10} res {res:.3e} tangent {}",
                ev.mb.is_some()
            );
        }
        if res <= opts.tol {
            let mb = match ev.mb {
                Some(mb) => mb,
                None => {
                    tangent_maps += 1;
                    evaluate(map, basis, &x, period, steps, true)?.mb.unwrap()
                }
            };
            return Ok(Shot {
                x0: x,
                period_s: period,
                steps,
                residual: res,
                iterations: it,
                tangent_maps,
                monodromy: mb,
                position_um: ev.position,
                c_left: ev.c_left,
                x_half: ev.half,
            });
        }
        // A chord step that did not contract enough: refresh the Jacobian.
        if ev.mb.is_none() && res > 0.1 * prev_res {
            prev_res = f64::INFINITY;
            lu = None;
            continue;
        }
        prev_res = res;
        let f_end = basis.w_coords(&map.rhs(&ev.end)?);
        let f_ref = basis.w_coords(&map.rhs(&x)?);
        if let Some(mb) = &ev.mb {
            let mut a = Dense::zeros(m + 1, m + 1);
            for i in 0..m {
                for j in 0..m {
                    a[(i, j)] = mb[(i, j)] - if i == j { 1.0 } else { 0.0 };
                }
                a[(i, m)] = f_end[i];
                a[(m, i)] = f_ref[i];
            }
            lu = Some(Lu::new(&a)?);
        }
        let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        rhs.push(0.0);
        lu.as_ref().unwrap().solve_in_place(&mut rhs)?;
        let dt = rhs[m];
        // Damp steps that would change the period by more than a fifth.
        let damp = if dt.abs() > 0.2 * period {
            0.2 * period / dt.abs()
        } else {
            1.0
        };
        for (yi, d) in y.iter_mut().zip(&rhs[..m]) {
            *yi += damp * d;
        }
        period += damp * dt;
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::Invalid(format!(
                "shooting diverged: period {period} s after {it} iterations"
            )));
        }
    }
    Err(Error::Invalid(format!(
        "shooting did not converge in {} iterations (last residual {prev_res:.2e})",
        opts.max_iterations
    )))
}
