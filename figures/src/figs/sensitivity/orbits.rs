//! Periodic orbits of neighbouring parameter sets, by Newton from an orbit
//! already found.
//!
//! The base orbits (Pe 6 symmetric and antisymmetric, Pe 6.5 symmetric at
//! the nominal parameters) come from the periodic-orbit solver
//! [`solver::orbit::solve`] (Newton shooting from a simulated guess, then
//! the Floquet spectrum). A perturbed parameter set's orbit is the fixed
//! point of the *same* discrete period map — ars443 with the base orbit's
//! number of steps `n` per period, so the step `T/n` follows the period and
//! the discrete orbit is a smooth function of the parameters — found by a
//! chord Newton iteration ([`Tracker::converge`]) in the solver's
//! coordinates ([`solver::orbit::symmetry::Basis`]): the unknowns are the
//! `W` coordinates `y` of the initial state and `T`, the equations
//! `Q_Wᵀ(Φ_T(x) − x) = 0` and the phase condition `f_0ᵀ(y − y_0) = 0`
//! (`f_0` the vector field at the base orbit's initial state `y_0`: every
//! neighbouring orbit is cut by the same section). The bordered Jacobian is
//! the base orbit's (`[M − I, F(Φ_T); f_0ᵀ, 0]` with the exact monodromy of
//! the tangent block, [`solver::orbit::period_map`]), corrected after every
//! step by Broyden's second rank-one update of the inverse (so the
//! iteration needs plain period maps only and converges superlinearly); it
//! An antisymmetric orbit closes the reflected half-period map `R Φ_{T/2}`
//! instead (`n/2` steps, `R` the reflection x → L − x, as in
//! `solver::orbit::shooting`: its discrete orbit is the same, since the
//! step commutes with `R` and `(R Φ_{T/2})² = Φ_T`), with half the steps of
//! every plain map and of the tangent block; its observables are still
//! taken from one full period. The Jacobian
//! is re-assembled at the current iterate only after three steps in a row
//! that contract the residual by less than [`REFRESH_RATE`]. A few-percent
//! change of a parameter costs a few plain period maps. Converged when
//! `|Q_Wᵀ(Φ_T(x) − x)| ≤ tol |y|` with the solver's tolerance 1e-10.
//!
//! The leading antisymmetric multiplier `μ_as` of a symmetric orbit is the
//! largest eigenvalue modulus of the antisymmetric block `Q_aᵀ M Q_a`
//! (exact to round-off: the tangent block of the `N − 1` antisymmetric basis
//! columns), `σ_as = ln|μ_as| / T_s`. On a symmetric orbit the classes
//! decouple exactly, so this is the class's spectrum (as in
//! [`solver::orbit::floquet::analyse`]).
//!
//! Orbit observables are taken from the `n + 1` states of the converged
//! period map: the position `X(0) = u(0)` and the boundary velocity
//! `U(0) = u̇(0)` (the right-hand side at each state), each extremum refined
//! by the parabola through the three samples around it (sampling error
//! `O((2π h/T)⁴)` relative, ~1e-11 here, instead of `O((2π h/T)²)`).

use solver::linalg::{Dense, Lu};
use solver::model::{Model, Workspace};
use solver::orbit::period_map::FlowMap;
use solver::orbit::shooting::{close_map, MapKind};
use solver::orbit::symmetrise;
use solver::orbit::symmetry::Basis;
use solver::scheme::tableau::ars443;

/// Period maps spent so far (process-wide, for cost reports):
/// `[symmetric plain, symmetric tangent, antisymmetric plain, antisymmetric tangent]`.
pub static MAPS: [std::sync::atomic::AtomicUsize; 4] = [
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
];

fn count(symmetric: bool, tangent: bool) {
    let i = if symmetric { 0 } else { 2 } + usize::from(tangent);
    MAPS[i].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// Refresh the Jacobian when a chord step reduces the residual by less than this factor.
pub const REFRESH_RATE: f64 = 0.25;

/// Most quasi-Newton iterations (plain period maps) per orbit.
pub const MAX_ITERATIONS: usize = 30;

/// Most Jacobian refreshes (tangent-block maps) per orbit.
pub const MAX_REFRESHES: usize = 2;

/// Newton tolerance on `|Q_Wᵀ(Φ_T(x) − x)| / |y|` (the solver's default).
pub const TOL: f64 = 1e-10;

/// A point on an orbit: initial state `[u (µm); c]` and period (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Initial state.
    pub x: Vec<f64>,
    /// Period (s).
    pub period_s: f64,
}

impl Point {
    /// `self + t (other − self)`: linear inter-/extrapolation.
    pub fn towards(&self, other: &Point, t: f64) -> Point {
        Point {
            x: self
                .x
                .iter()
                .zip(&other.x)
                .map(|(a, b)| a + t * (b - a))
                .collect(),
            period_s: self.period_s + t * (other.period_s - self.period_s),
        }
    }

    /// `2 self − other`: the linear predictor one step beyond `self` from `other`.
    pub fn extrapolate(&self, other: &Point) -> Point {
        Point {
            x: self
                .x
                .iter()
                .zip(&other.x)
                .map(|(a, b)| 2.0 * a - b)
                .collect(),
            period_s: 2.0 * self.period_s - other.period_s,
        }
    }
}

/// What a converged orbit yields.
#[derive(Debug, Clone, PartialEq)]
pub struct Numbers {
    /// The orbit.
    pub point: Point,
    /// Half peak-to-peak of `X(0, t)` (µm), refined.
    pub position_amplitude_um: f64,
    /// Largest `|U(0, t)|` (µm/s), refined.
    pub max_speed_um_s: f64,
    /// `σ_as = ln|μ_as| / T` (1/s) for a symmetric orbit when asked.
    pub growth_1_s: Option<f64>,
    /// Plain period maps and tangent-block maps spent.
    pub maps: (usize, usize),
}

/// The chord-Newton machinery around one base orbit.
pub struct Tracker {
    /// Symmetric branch (iterates are symmetrised)?
    pub symmetric: bool,
    /// Steps per period.
    pub steps: usize,
    /// The base orbit.
    pub base: Point,
    /// `W` coordinates of the base orbit's initial state relative to the HSS.
    pub(super) y0: Vec<f64>,
    /// `W` coordinates of the vector field there (the phase condition's normal).
    pub(super) f0: Vec<f64>,
    /// The factorised bordered Jacobian at the base orbit (see [`bordered`]).
    pub(super) lu: Lu,
    /// Its last column's first `m` entries, `Q_Wᵀ F(P(x_0))` (× ½ for the
    /// half-period map): the vector field standing in for `∂P/∂T`.
    pub(super) t_col: Vec<f64>,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// The homogeneous steady state `[0; c_0]` of `model`.
pub(super) fn hss(model: &Model) -> Vec<f64> {
    let n = model.n();
    let mut xc = vec![0.0; 2 * n];
    xc[n..].iter_mut().for_each(|v| *v = model.params.c0);
    xc
}

/// The map closed by an orbit: `Φ_T(x)` (`steps` steps of `T/steps`), or
/// with `half` the reflected half-period map `R Φ_{T/2}(x)` (`steps/2` of
/// them, `steps` even) of an antisymmetric orbit; with the block `DP ·
/// block` when `block` is given (column-major `2N × m`), and the states
/// after every step when `trace`.
pub(super) fn map_of(
    map: &mut FlowMap,
    x: &[f64],
    period: f64,
    steps: usize,
    block: Option<(&mut [f64], usize)>,
    trace: bool,
    half: bool,
) -> solver::Result<(Vec<f64>, Vec<Vec<f64>>)> {
    // A symmetrised state has u(0) = -u(L) exactly.
    count(x[0] == -x[x.len() / 2 - 1], block.is_some());
    let mut end = x.to_vec();
    let mut states = Vec::new();
    let kind = if half {
        MapKind::HalfReflected
    } else {
        MapKind::Period
    };
    close_map(map, &mut end, period, steps, kind, block, |_, s| {
        if trace {
            states.push(s.to_vec());
        }
    })?;
    Ok((end, states))
}

/// `Q_Wᵀ DP Q_W` bordered by `∂P/∂T = Q_Wᵀ F(P(x))` (times ½ for the
/// half-period map: `R F = F R`) and `f0ᵀ`, factorised; `P` as in [`map_of`].
fn bordered(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period: f64,
    steps: usize,
    f0: &[f64],
    half: bool,
) -> solver::Result<(Lu, Vec<f64>)> {
    let n2 = x.len();
    let cols: Vec<&Vec<f64>> = basis.sym.iter().chain(&basis.anti).collect();
    let m = cols.len();
    let mut block: Vec<f64> = cols.iter().flat_map(|c| c.iter().copied()).collect();
    let (end, _) = map_of(map, x, period, steps, Some((&mut block, m)), false, half)?;
    let scale = if half { 0.5 } else { 1.0 };
    let f_end: Vec<f64> = basis
        .w_coords(&map.rhs(&end)?)
        .iter()
        .map(|v| v * scale)
        .collect();
    let mut a = Dense::zeros(m + 1, m + 1);
    for j in 0..m {
        let mj = &block[j * n2..(j + 1) * n2];
        for (i, bi) in cols.iter().enumerate() {
            let v: f64 = bi.iter().zip(mj).map(|(p, q)| p * q).sum();
            a[(i, j)] = v - if i == j { 1.0 } else { 0.0 };
        }
        a[(m, j)] = f0[j];
        a[(j, m)] = f_end[j];
    }
    Ok((Lu::new(&a)?, f_end))
}

/// The antisymmetric block `Q_aᵀ M Q_a` of the monodromy of the symmetric
/// orbit through `x` (`dim W_a` square).
pub(super) fn antisymmetric_block(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period: f64,
    steps: usize,
) -> solver::Result<Dense> {
    let n2 = x.len();
    let m = basis.anti.len();
    let mut block: Vec<f64> = basis.anti.iter().flat_map(|c| c.iter().copied()).collect();
    map_of(map, x, period, steps, Some((&mut block, m)), false, false)?;
    let mut a = Dense::zeros(m, m);
    for j in 0..m {
        let mj = &block[j * n2..(j + 1) * n2];
        for (i, bi) in basis.anti.iter().enumerate() {
            a[(i, j)] = bi.iter().zip(mj).map(|(p, q)| p * q).sum();
        }
    }
    Ok(a)
}

/// The leading antisymmetric multiplier modulus `|μ_as|` of the symmetric orbit through `x`.
pub fn antisymmetric_multiplier(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period: f64,
    steps: usize,
) -> solver::Result<f64> {
    let a = antisymmetric_block(map, basis, x, period, steps)?;
    let ev = a
        .eigenvalues()
        .map_err(|e| solver::Error::LinearAlgebra(format!("antisymmetric block: {e:?}")))?;
    Ok(ev
        .iter()
        .map(|z| z.re.hypot(z.im))
        .fold(f64::NEG_INFINITY, f64::max))
}

/// Parabola-refined largest value of the periodic samples `y` (one period,
/// `y[n] ≈ y[0]` dropped).
fn refined_max(y: &[f64]) -> f64 {
    let n = y.len();
    let k = (0..n).max_by(|&i, &j| y[i].total_cmp(&y[j])).unwrap_or(0);
    let (a, b, c) = (y[(k + n - 1) % n], y[k], y[(k + 1) % n]);
    let den = a - 2.0 * b + c;
    if den == 0.0 {
        b
    } else {
        b - (c - a) * (c - a) / (8.0 * den)
    }
}

/// Position amplitude (µm) and largest `|U(0, t)|` (µm/s) of the
/// trajectory from `x` over one period `period` (s) of `steps` steps, each
/// extremum refined by the parabola through the samples around it.
pub(super) fn observables(
    model: &Model,
    map: &mut FlowMap,
    x: &[f64],
    period: f64,
    steps: usize,
) -> solver::Result<(f64, f64)> {
    let (_, states) = map_of(map, x, period, steps, None, true, false)?;
    let n = model.n();
    let mut ws = Workspace::new(n);
    let (mut fu, mut fc) = (vec![0.0; n], vec![0.0; n]);
    let mut pos = Vec::with_capacity(steps);
    let mut vel = Vec::with_capacity(steps);
    // The samples of one period: x_0 and the states after steps 1..n-1
    // (the state after step n is x_0 again to the Newton tolerance).
    for s in std::iter::once(x).chain(states.iter().take(steps - 1).map(|v| v.as_slice())) {
        model.rhs(&s[..n], &s[n..], &mut fu, &mut fc, &mut ws)?;
        pos.push(s[0]);
        vel.push(fu[0]);
    }
    let neg = |v: &[f64]| v.iter().map(|a| -a).collect::<Vec<f64>>();
    let amp = 0.5 * (refined_max(&pos) + refined_max(&neg(&pos)));
    let vmax = refined_max(&vel).max(refined_max(&neg(&vel)));
    Ok((amp, vmax))
}

impl Tracker {
    /// The tracker of the converged base orbit `(x, T)` with `steps` steps per period.
    pub fn new(
        model: &Model,
        symmetric: bool,
        base: Point,
        steps: usize,
    ) -> solver::Result<Tracker> {
        if !symmetric && !steps.is_multiple_of(2) {
            return Err(solver::Error::Invalid(format!(
                "sensitivity: the half-period map needs an even number of steps, got {steps}"
            )));
        }
        let basis = Basis::new(model);
        let mut map = FlowMap::new(model, ars443())?;
        let xc = hss(model);
        let dev: Vec<f64> = base.x.iter().zip(&xc).map(|(a, b)| a - b).collect();
        let y0 = basis.w_coords(&dev);
        let f0 = basis.w_coords(&map.rhs(&base.x)?);
        let (lu, t_col) = bordered(
            &mut map,
            &basis,
            &base.x,
            base.period_s,
            steps,
            &f0,
            !symmetric,
        )?;
        Ok(Tracker {
            symmetric,
            steps,
            base,
            y0,
            f0,
            lu,
            t_col,
        })
    }

    /// The orbit of `model` from `guess` (see the module doc); with
    /// `growth` also `σ_as` (symmetric orbits only).
    pub fn converge(&self, model: &Model, guess: &Point, growth: bool) -> solver::Result<Numbers> {
        self.converge_refreshing(model, guess, growth, MAX_REFRESHES)
    }

    /// [`Self::converge`] with at most `refreshes` Jacobian refreshes.
    pub fn converge_refreshing(
        &self,
        model: &Model,
        guess: &Point,
        growth: bool,
        refreshes: usize,
    ) -> solver::Result<Numbers> {
        let basis = Basis::new(model);
        let mut map = FlowMap::new(model, ars443())?;
        let xc = hss(model);
        let mut x0 = guess.x.clone();
        if self.symmetric {
            symmetrise(&mut x0);
        }
        let dev: Vec<f64> = x0.iter().zip(&xc).map(|(a, b)| a - b).collect();
        let mut y = basis.w_coords(&dev);
        let mut period = guess.period_s;
        let m = basis.w_dim();
        let mut own_lu: Option<Lu> = None;
        // Broyden's second ("bad") update of the inverse Jacobian H:
        // H_{k+1} = H_k + (s − H_k q) qᵀ / (qᵀ q), stored as pairs (u, q / |q|²).
        let mut pairs: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        let (mut plain, mut tangent) = (0usize, 0usize);
        let mut prev = f64::INFINITY;
        let mut first = f64::NAN;
        let mut slow = 0usize;
        let mut last: Option<(Vec<f64>, Vec<f64>)> = None; // (step s, residual R)
        for _ in 0..MAX_ITERATIONS {
            let mut x: Vec<f64> = basis
                .from_w(&y)
                .iter()
                .zip(&xc)
                .map(|(a, b)| a + b)
                .collect();
            if self.symmetric {
                symmetrise(&mut x);
            }
            let (end, _) = map_of(
                &mut map,
                &x,
                period,
                self.steps,
                None,
                false,
                !self.symmetric,
            )?;
            plain += 1;
            let diff: Vec<f64> = end.iter().zip(&x).map(|(a, b)| a - b).collect();
            let mut r = basis.w_coords(&diff);
            let res = norm(&r) / norm(&y).max(f64::MIN_POSITIVE);
            if first.is_nan() {
                first = res;
            }
            if !res.is_finite() || res > 10.0 * first {
                break;
            }
            if res <= TOL {
                return self.finish(model, &mut map, &basis, x, period, growth, (plain, tangent));
            }
            let phase: f64 = self
                .f0
                .iter()
                .zip(y.iter().zip(&self.y0))
                .map(|(f, (a, b))| f * (a - b))
                .sum();
            r.push(phase);
            slow = if res > REFRESH_RATE * prev {
                slow + 1
            } else {
                0
            };
            if slow >= 3 {
                // Three poorly contracting steps in a row: the Jacobian at
                // this iterate (at most `refreshes` times).
                if tangent >= refreshes {
                    break;
                }
                own_lu = Some(
                    bordered(
                        &mut map,
                        &basis,
                        &x,
                        period,
                        self.steps,
                        &self.f0,
                        !self.symmetric,
                    )?
                    .0,
                );
                tangent += 1;
                pairs.clear();
                last = None;
                slow = 0;
            }
            prev = res;
            let lu = own_lu.as_ref().unwrap_or(&self.lu);
            let apply_h = |v: &[f64], pairs: &[(Vec<f64>, Vec<f64>)]| -> solver::Result<Vec<f64>> {
                let mut out = v.to_vec();
                lu.solve_in_place(&mut out)?;
                for (u, w) in pairs {
                    let d: f64 = w.iter().zip(v).map(|(a, b)| a * b).sum();
                    out.iter_mut().zip(u).for_each(|(o, ui)| *o += d * ui);
                }
                Ok(out)
            };
            if let Some((s_prev, r_prev)) = last.take() {
                let q: Vec<f64> = r.iter().zip(&r_prev).map(|(a, b)| a - b).collect();
                let qq: f64 = q.iter().map(|a| a * a).sum();
                if qq > 0.0 {
                    let hq = apply_h(&q, &pairs)?;
                    let u: Vec<f64> = s_prev.iter().zip(&hq).map(|(a, b)| a - b).collect();
                    pairs.push((u, q.iter().map(|a| a / qq).collect()));
                }
            }
            let step: Vec<f64> = apply_h(&r, &pairs)?.iter().map(|v| -v).collect();
            for (yi, d) in y.iter_mut().zip(&step[..m]) {
                *yi += d;
            }
            period += step[m];
            if !(period.is_finite() && period > 0.0) {
                break;
            }
            last = Some((step, r));
        }
        Err(solver::Error::Invalid(format!(
            "sensitivity: no {} orbit near the guess (chord Newton did not converge)",
            if self.symmetric {
                "symmetric"
            } else {
                "antisymmetric"
            }
        )))
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        model: &Model,
        map: &mut FlowMap,
        basis: &Basis,
        x: Vec<f64>,
        period: f64,
        growth: bool,
        maps: (usize, usize),
    ) -> solver::Result<Numbers> {
        let (amp, vmax) = observables(model, map, &x, period, self.steps)?;
        let mut maps = maps;
        let growth_1_s = if growth {
            maps.1 += 1;
            Some(antisymmetric_multiplier(map, basis, &x, period, self.steps)?.ln() / period)
        } else {
            None
        };
        Ok(Numbers {
            point: Point {
                x,
                period_s: period,
            },
            position_amplitude_um: amp,
            max_speed_um_s: vmax,
            growth_1_s,
            maps: (maps.0 + 1, maps.1),
        })
    }
}
