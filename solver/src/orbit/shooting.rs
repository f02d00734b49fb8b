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
//! with `f_ref = Q_Wᵀ F(x_ref)` (as in AUTO and BifurcationKit).
//!
//! **Half-period map.** An antisymmetric orbit satisfies `R Φ_{T/2}(x_0) =
//! x_0` (`R` the reflection of [`super::symmetry`]): the reflection maps the
//! orbit onto itself shifted by half a period. With [`MapKind::HalfReflected`]
//! the shooting closes `P(x) = R Φ_{T/2}(x)` instead of `Φ_T`: half the steps
//! (and half the tangent block), `∂P/∂T = F(P(x)) / 2` (equivariance
//! `R F(x) = F(R x)`). Since `R` commutes with the flow and `R² = I`,
//! `P² = Φ_T`, so the monodromy is `M = M_h²` with the half-period monodromy
//! `M_h = R DΦ_{T/2}`, and the Floquet multipliers are `μ = ν²` for the
//! eigenvalues `ν` of `M_h` (same eigenvectors). The discrete map with `n`
//! (even) steps is `P²` exactly, so both shootings find the same discrete
//! orbit. `Φ_T` takes
//! `n` fixed steps of `h = T/n` (`n` chosen once from the first guess). The
//! bordered Jacobian
//! `[Q_Wᵀ M Q_W - I, Q_Wᵀ F(Φ_T); f_refᵀ, 0]` is solved by dense LU (faer,
//! `Par::Seq`); `∂Φ/∂T` is taken as `F(Φ_T)` (exact for the flow, `O(h^p)` off
//! for the discrete map: it slows the last Newton steps from quadratic to
//! fast linear convergence, it does not move the solution). The tangent block
//! is only recomputed when the residual did not fall by a factor 10 or is
//! near convergence (chord steps in between).

pub(super) use super::closing::norm;
pub use super::closing::{close_map, MapKind};
use super::period_map::FlowMap;
use super::step_control::{at_floor, floor_estimate};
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
    /// `Bᵀ M B` (`2N × 2N`) at `x_0` (for the half-period map `M_h²`).
    pub monodromy: Dense,
    /// `Bᵀ M_h B` with `M_h = R DΦ_{T/2}` when the shooting used the
    /// half-period map ([`MapKind::HalfReflected`]), else `None`.
    pub half_monodromy: Option<Dense>,
    /// `u(0, t_k)` (µm) and `c(0, t_k)` at every step `k = 0..=n`.
    pub position_um: Vec<f64>,
    /// `c(0, t_k)`.
    pub c_left: Vec<f64>,
    /// State after `n/2` steps (for the half-period reflection check).
    pub x_half: Vec<f64>,
}

/// One map evaluation: the map's image of `x` and, if asked, `Bᵀ (DP) B`
/// of the map `P` (period or reflected half-period map); plus the traces
/// over the full period.
pub(super) struct Eval {
    pub(super) end: Vec<f64>,
    pub(super) mb: Option<Dense>,
    pub(super) position: Vec<f64>,
    pub(super) c_left: Vec<f64>,
    pub(super) half: Vec<f64>,
}

/// Evaluate the map of `kind` at `x` (period `period` s in `steps` steps,
/// `steps` even), with the projected tangent if `tangent`.
pub(super) fn evaluate(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period: f64,
    steps: usize,
    tangent: bool,
    kind: MapKind,
) -> Result<Eval> {
    let n2 = x.len();
    let nn = n2 / 2;
    let mut end = x.to_vec();
    let mut block = if tangent { basis.block() } else { Vec::new() };
    let (mut position, mut c_left) = (Vec::with_capacity(steps + 1), Vec::with_capacity(steps + 1));
    // Right-end traces, reflected: `-u(L)` and `c(L)` (the second half of an
    // antisymmetric orbit's left-end traces).
    let (mut pos_r, mut c_r) = (Vec::new(), Vec::new());
    let mut half = Vec::new();
    let obs = |k: usize, s: &[f64]| {
        position.push(s[0]);
        c_left.push(s[nn]);
        if kind == MapKind::HalfReflected && k > 0 {
            pos_r.push(-s[nn - 1]);
            c_r.push(s[n2 - 1]);
        }
        if k == steps / 2 {
            half = s.to_vec();
        }
    };
    let block_arg = tangent.then_some((&mut block[..], n2));
    close_map(map, &mut end, period, steps, kind, block_arg, obs)?;
    if kind == MapKind::HalfReflected {
        // x(T/2 + t) = R Φ_t(x) + (Φ_{T/2}(x) - R x): the offset is the
        // affine part of u the half-period map leaves (exact symmetries).
        let (off_u, off_c) = (half[0] + x[nn - 1], half[nn] - x[n2 - 1]);
        position.extend(pos_r.iter().map(|v| v + off_u));
        c_left.extend(c_r.iter().map(|v| v + off_c));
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

/// `Bᵀ (DP) B` (`2N × 2N`) of the map `P` of `kind` at `x` (period
/// `period_s` s in `steps` steps): the monodromy for [`MapKind::Period`],
/// the half-period monodromy `Bᵀ R DΦ_{T/2} B` for [`MapKind::HalfReflected`].
pub fn monodromy(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period_s: f64,
    steps: usize,
    kind: MapKind,
) -> Result<Dense> {
    Ok(evaluate(map, basis, x, period_s, steps, true, kind)?
        .mb
        .expect("tangent requested"))
}

/// `a²` for a square matrix.
fn square(a: &Dense) -> Dense {
    let k = a.rows;
    let mut out = Dense::zeros(k, k);
    let src = faer::MatRef::from_row_major_slice(&a.data, k, k);
    let dst = faer::MatMut::from_row_major_slice_mut(&mut out.data, k, k);
    faer::linalg::matmul::matmul(dst, faer::Accum::Replace, src, src, 1.0, faer::Par::Seq);
    out
}

/// What a Newton loop knows when its residual is below tolerance.
pub(super) struct Converged {
    pub(super) x: Vec<f64>,
    pub(super) period: f64,
    pub(super) steps: usize,
    pub(super) residual: f64,
    pub(super) iterations: usize,
    pub(super) tangent_maps: usize,
    pub(super) kind: MapKind,
}

/// Close a converged Newton loop: the monodromy from the last evaluation
/// `ev` (or from one more tangent map if it had none) and the [`Shot`].
pub(super) fn close(map: &mut FlowMap, basis: &Basis, c: Converged, ev: Eval) -> Result<Shot> {
    let mut tangent_maps = c.tangent_maps;
    let mb = match ev.mb {
        Some(mb) => mb,
        None => {
            tangent_maps += 1;
            evaluate(map, basis, &c.x, c.period, c.steps, true, c.kind)?
                .mb
                .expect("tangent requested")
        }
    };
    let (monodromy, half_monodromy) = match c.kind {
        MapKind::Period => (mb, None),
        MapKind::HalfReflected => (square(&mb), Some(mb)),
    };
    Ok(Shot {
        x0: c.x,
        period_s: c.period,
        steps: c.steps,
        residual: c.residual,
        iterations: c.iterations,
        tangent_maps,
        monodromy,
        half_monodromy,
        position_um: ev.position,
        c_left: ev.c_left,
        x_half: ev.half,
    })
}

/// The homogeneous steady state `x_c = [0; c_0]` of `2N` entries, the origin
/// of the orbit coordinates `y`.
pub(super) fn hss_origin(n: usize, c0: f64) -> Vec<f64> {
    let mut xc = vec![0.0; 2 * n];
    xc[n..].iter_mut().for_each(|v| *v = c0);
    xc
}

/// The full state `x_c + Q_W y`.
pub(super) fn state_at(basis: &Basis, xc: &[f64], y: &[f64]) -> Vec<f64> {
    basis.from_w(y).iter().zip(xc).map(|(a, b)| a + b).collect()
}

/// Steps per period for a period `t` (s) at target step `dt` (s): `⌈t/dt⌉`
/// rounded up to even.
pub(super) fn steps_for(t: f64, dt: f64) -> usize {
    let s = (t / dt).ceil() as usize;
    s + s % 2
}

/// Newton shooting on the period map from the guess `(x_guess, t_guess)`.
pub fn shoot(
    map: &mut FlowMap,
    basis: &Basis,
    x_guess: &[f64],
    t_guess: f64,
    opts: &ShootingOptions,
) -> Result<Shot> {
    shoot_with(map, basis, x_guess, t_guess, opts, MapKind::Period)
}

/// Newton shooting on the map of `kind` from the guess `(x_guess, t_guess)`.
pub fn shoot_with(
    map: &mut FlowMap,
    basis: &Basis,
    x_guess: &[f64],
    t_guess: f64,
    opts: &ShootingOptions,
    kind: MapKind,
) -> Result<Shot> {
    if !(t_guess.is_finite() && t_guess > 0.0) {
        return Err(Error::Invalid(format!(
            "shooting needs a positive period guess, got {t_guess} s"
        )));
    }
    let model = map.model();
    let n = model.n();
    let xc = hss_origin(n, model.params.c0);
    let dev: Vec<f64> = x_guess.iter().zip(&xc).map(|(a, b)| a - b).collect();
    let mut y = basis.w_coords(&dev);
    let mut period = t_guess;
    let steps = steps_for(t_guess, opts.dt_s);
    let m = basis.w_dim();
    let mut lu: Option<Lu> = None;
    let mut prev_res = f64::INFINITY;
    let mut tangent_maps = 0;
    for it in 0..opts.max_iterations {
        let x = state_at(basis, &xc, &y);
        let near = prev_res < 1e3 * opts.tol;
        let want_tangent = lu.is_none() || near;
        let ev = evaluate(map, basis, &x, period, steps, want_tangent, kind)?;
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
        // Near the tolerance, a step that did not halve the residual may
        // have met its round-off floor (at N 64, dt 0.05 s the period's
        // round-off alone moves it by ~1e-9): `step_control::at_floor`.
        let floor = at_floor(res, prev_res, opts.tol, || {
            floor_estimate(map, basis, &x, period, steps, kind, norm(&y))
        })?;
        if res <= opts.tol || floor {
            let c = Converged {
                x,
                period,
                steps,
                residual: res,
                iterations: it,
                tangent_maps,
                kind,
            };
            return close(map, basis, c, ev);
        }
        // A chord step that did not contract enough: refresh the Jacobian.
        if ev.mb.is_none() && res > 0.1 * prev_res {
            prev_res = f64::INFINITY;
            lu = None;
            continue;
        }
        prev_res = res;
        let f_end: Vec<f64> = basis
            .w_coords(&map.rhs(&ev.end)?)
            .iter()
            .map(|v| v * kind.fraction())
            .collect();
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
