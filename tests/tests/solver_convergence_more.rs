//! Order conditions and temporal convergence of the higher-order and
//! adaptive schemes (ARK4(3)6L[2]SA, SBDF2–4, ETDRK4), and the accuracy of
//! the φ-functions used by ETDRK4.

use porodrop_tests::convergence_setup as setup;
use porodrop_tests::{check_orders, integrate, max_abs, max_diff, model, step_halving_errors};
use solver::driver::{run, RunConfig};
use solver::linalg::Dense;
use solver::scheme::etd::{phi_functions, phi_functions_augmented};
use solver::scheme::tableau::ark436l2sa;
use solver::scheme::{imex_tableau, registry, Family};
use solver::{Model, State};

const T_END: f64 = 20.0;

/// Reference: ark436l2sa (fourth order) at the fixed step 0.05/32 s.
fn reference(model: &Model, s0: &State) -> State {
    let mut r = s0.clone();
    integrate(model, &mut r, "ark436l2sa", 0.05 / 32.0, T_END).unwrap();
    r
}

fn mat(t: &[f64], s: usize) -> Vec<Vec<f64>> {
    (0..s).map(|i| t[i * s..(i + 1) * s].to_vec()).collect()
}

fn mv(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    a.iter()
        .map(|r| r.iter().zip(x).map(|(p, q)| p * q).sum())
        .collect()
}

fn dotv(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p * q).sum()
}

/// Classical and coupling order conditions of ARK4(3)6L[2]SA up to order 4
/// for the main pair and order 3 for the embedded one (Kennedy & Carpenter
/// 2003, §2.2, Table 1). The coefficients are the published 13-digit
/// rationals, so the conditions hold to ~1e-12, not to eps.
#[test]
fn ark436l2sa_satisfies_its_order_conditions() {
    let t = ark436l2sa().checked().expect("consistent tableau");
    let s = t.stages;
    let (ae, ai) = (mat(&t.ae, s), mat(&t.ai, s));
    let c = &t.c;
    let bh = t.be_hat.clone().unwrap();
    assert_eq!(t.be_hat, t.bi_hat);
    let mut worst: f64 = 0.0;
    let mut check = |what: String, v: f64, exact: f64| {
        let e = (v - exact).abs();
        worst = worst.max(e);
        assert!(e < 1e-11, "{what}: {v} vs {exact}");
    };
    for i in 0..s {
        check(format!("explicit row {i}"), ae[i].iter().sum(), c[i]);
        check(format!("implicit row {i}"), ai[i].iter().sum(), c[i]);
    }
    let ck = |k: i32| c.iter().map(|x| x.powi(k)).collect::<Vec<f64>>();
    for (name, b) in [("bE", &t.be), ("bI", &t.bi)] {
        for k in 0..4 {
            check(
                format!("{name}·c^{k}"),
                dotv(b, &ck(k)),
                1.0 / (k + 1) as f64,
            );
        }
    }
    for k in 0..3 {
        check(format!("b̂·c^{k}"), dotv(&bh, &ck(k)), 1.0 / (k + 1) as f64);
    }
    // The embedded weights must not satisfy the fourth-order quadrature
    // condition (else the error estimate would vanish).
    assert!((dotv(&bh, &ck(3)) - 0.25).abs() > 1e-4);
    // Coupling conditions: b^T X c = 1/6; b^T (c∘Xc) = 1/8, b^T X c² = 1/12,
    // b^T X Y c = 1/24 for X, Y ∈ {aE, aI}; b̂^T X c = 1/6.
    let both = [("E", &ae), ("I", &ai)];
    for (nx, x) in both {
        let xc = mv(x, c);
        check(format!("b·{nx}c"), dotv(&t.be, &xc), 1.0 / 6.0);
        check(format!("b̂·{nx}c"), dotv(&bh, &xc), 1.0 / 6.0);
        let cxc: Vec<f64> = c.iter().zip(&xc).map(|(p, q)| p * q).collect();
        check(format!("b·(c∘{nx}c)"), dotv(&t.be, &cxc), 1.0 / 8.0);
        check(format!("b·{nx}c²"), dotv(&t.be, &mv(x, &ck(2))), 1.0 / 12.0);
        for (ny, y) in both {
            let xyc = mv(x, &mv(y, c));
            check(format!("b·{nx}{ny}c"), dotv(&t.be, &xyc), 1.0 / 24.0);
        }
    }
    println!("ark436l2sa: worst order-condition defect {worst:.2e}");
}

fn errors(model: &Model, s0: &State, r: &State, name: &str, dt: f64) -> (Vec<f64>, Vec<f64>) {
    step_halving_errors(model, s0, r, name, dt, T_END)
}

/// Every scheme of order ≥ 2 outside the ARS family, run at a fixed step,
/// reaches its design order (±0.3) on dt, dt/2, dt/4. Steps chosen in each
/// scheme's asymptotic range, errors ≥ 1e-9 (well above the reference's
/// ~1e-13 and round-off).
#[test]
fn higher_order_schemes_converge_at_their_design_order() {
    let (model, s0) = setup();
    let r = reference(&model, &s0);
    let chosen = [
        ("ark436l2sa", 0.2),
        ("sbdf2", 0.05),
        ("sbdf3", 0.05),
        ("sbdf4", 0.1),
        ("etdrk4", 0.2),
    ];
    // Every registered non-ARS, non-paper scheme has a step here.
    for s in registry() {
        if s.family != Family::Paper && !s.name.starts_with("ars") {
            assert!(
                chosen.iter().any(|(n, _)| *n == s.name),
                "no step chosen for {}",
                s.name
            );
        }
    }
    for (name, dt) in chosen {
        let design = registry()
            .into_iter()
            .find(|s| s.name == name)
            .unwrap()
            .order;
        let (ec, eu) = errors(&model, &s0, &r, name, dt);
        check_orders(name, design, dt, &ec, &eu);
    }
}

/// The adaptive driver: errors at the end time scale with the tolerance
/// (each decade of rtol buys at least 0.6 decades of error, the
/// proportionality a PI-controlled fourth-order pair should give), stay
/// within 30× the tolerance, every sample time is delivered exactly, and
/// rejected steps are counted.
#[test]
fn adaptive_errors_follow_the_tolerance() {
    let (model, s0) = setup();
    let r = reference(&model, &s0);
    let umax = max_abs(&r.u_um);
    let mut prev: Option<f64> = None;
    let mut rejected_total = 0;
    for rtol in [1e-4, 1e-6, 1e-8] {
        let mut s = s0.clone();
        let cfg = RunConfig {
            rtol,
            atol: rtol * 1e-2,
            ..RunConfig::new("ark436l2sa", 0.5, T_END, 0.5)
        };
        let mut times = Vec::new();
        let stats = run(&model, &mut s, &cfg, |_, st| {
            times.push(st.t_s);
            Ok(())
        })
        .unwrap();
        let err = max_diff(&s.c, &r.c).max(max_diff(&s.u_um, &r.u_um) / umax);
        println!(
            "ark436l2sa rtol {rtol:.0e}: error {err:.2e}, {} steps, {} rejected, \
             {} rhs, mean step {:.3e} s",
            stats.steps, stats.rejected_steps, stats.rhs_evals, stats.dt_s
        );
        assert_eq!(times.len(), 41);
        for (k, t) in times.iter().enumerate() {
            assert!((t - 0.5 * k as f64).abs() < 1e-12, "sample {k} at {t}");
        }
        assert!(err < 30.0 * rtol, "rtol {rtol:e}: error {err:e}");
        if let Some(p) = prev {
            assert!(err < p * 10f64.powf(-1.2), "{err:e} vs previous {p:e}");
        }
        prev = Some(err);
        rejected_total += stats.rejected_steps;
        assert!(stats.rhs_evals >= 5 * stats.steps);
    }
    // The large initial step (0.5 s) at rtol 1e-8 must have been rejected.
    assert!(rejected_total > 0);
}

/// A dense non-normal test matrix of small norm (`‖A‖_1 ≈ 3`).
fn small_matrix(n: usize) -> Dense {
    let mut seed = 7u64;
    let mut a = Dense::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            let r = solver::initial::uniform_pm1(&mut seed);
            a[(i, j)] = if j >= i { 0.6 * r } else { 0.05 * r };
        }
        a[(i, i)] -= 0.5;
    }
    let nrm = (0..n)
        .map(|j| (0..n).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    a.scale(3.0 / nrm);
    a
}

fn rel_diff(a: &Dense, b: &Dense) -> f64 {
    let d = a
        .data
        .iter()
        .zip(&b.data)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    d / b.data.iter().map(|v| v.abs()).fold(0.0, f64::max)
}

/// `φ_k(A)` by the Cauchy integral `(1/2πi) ∮ φ_k(z) (zI - A)^{-1} dz` on the
/// circle `z0 + R e^{iθ}` (trapezoid rule, `m` points; Kassam & Trefethen,
/// SIAM J. Sci. Comput. 26 (2005) §4, in its matrix form: one resolvent
/// solve per point). Complex Gaussian elimination with partial pivoting,
/// written out here so that the reference shares no code with the solver.
fn phi_contour(a: &Dense, k: usize, z0: f64, r: f64, m: usize) -> Dense {
    let n = a.rows;
    let mut out = Dense::zeros(n, n);
    let mut fact = [1.0f64; 8];
    for j in 1..8 {
        fact[j] = fact[j - 1] * j as f64;
    }
    type C = (f64, f64);
    let mul = |x: C, y: C| (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0);
    let div = |x: C, y: C| {
        let d = y.0 * y.0 + y.1 * y.1;
        ((x.0 * y.0 + x.1 * y.1) / d, (x.1 * y.0 - x.0 * y.1) / d)
    };
    // Conjugate symmetry: the upper half circle, doubled real part.
    for p in 0..m / 2 {
        let th = std::f64::consts::PI * (p as f64 + 0.5) / (m / 2) as f64;
        let ei = (th.cos(), th.sin());
        let z = (z0 + r * ei.0, r * ei.1);
        // phi_k(z) = (e^z - sum_{j<k} z^j/j!) / z^k
        let ez = (z.0.exp() * z.1.cos(), z.0.exp() * z.1.sin());
        let mut num = ez;
        let mut zj = (1.0, 0.0);
        for j in 0..k {
            num = (num.0 - zj.0 / fact[j], num.1 - zj.1 / fact[j]);
            zj = mul(zj, z);
        }
        let f = div(num, zj);
        let w = mul(f, (r * ei.0, r * ei.1)); // phi(z) (z - z0)
                                              // (zI - A)^{-1} by elimination on [zI - A | I]
        let mut mtx: Vec<Vec<C>> = (0..n)
            .map(|i| {
                (0..2 * n)
                    .map(|j| {
                        if j < n {
                            (
                                if i == j { z.0 } else { 0.0 } - a[(i, j)],
                                if i == j { z.1 } else { 0.0 },
                            )
                        } else if j - n == i {
                            (1.0, 0.0)
                        } else {
                            (0.0, 0.0)
                        }
                    })
                    .collect()
            })
            .collect();
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&x, &y| {
                    let (ax, ay) = (mtx[x][col], mtx[y][col]);
                    (ax.0.hypot(ax.1)).total_cmp(&ay.0.hypot(ay.1))
                })
                .unwrap();
            mtx.swap(col, piv);
            let d = mtx[col][col];
            for j in 0..2 * n {
                mtx[col][j] = div(mtx[col][j], d);
            }
            for i in 0..n {
                if i != col {
                    let f = mtx[i][col];
                    for j in 0..2 * n {
                        let t = mul(f, mtx[col][j]);
                        mtx[i][j] = (mtx[i][j].0 - t.0, mtx[i][j].1 - t.1);
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                out[(i, j)] += 2.0 * mul(w, mtx[i][n + j]).0 / m as f64;
            }
        }
    }
    out
}

/// φ-functions (a) of a small-norm non-normal matrix against the unscaled
/// Taylor series to 80 terms (terms ≤ 3^j/j!: no cancellation beyond
/// `e^3 eps`); (b) of the stiff `h D L_N` (N = 24, h = 0.05 s,
/// ‖hA‖_1 ≈ 250) against the Cauchy contour integral (an independent method:
/// resolvent solves, no squaring), to 1e-11 relative (max-norm), and against
/// the augmented-matrix exponential (which, through the same squaring
/// arithmetic, agrees to the last bit: a consistency check, not an
/// independent one); (c) the recurrence `A φ_{k+1}(A) = φ_k(A) - I/k!` to
/// `10³ eps ‖A‖ ‖φ_{k+1}‖`.
#[test]
fn phi_functions_are_accurate() {
    let n = 12;
    let a = small_matrix(n);
    let phi = phi_functions(&a);
    let mut fact = [1.0f64; 100];
    for k in 1..100 {
        fact[k] = fact[k - 1] * k as f64;
    }
    let mut taylor: Vec<Dense> = (0..4).map(|_| Dense::zeros(n, n)).collect();
    let mut p = Dense::identity(n);
    for j in 0..80 {
        if j > 0 {
            p = p.matmul(&a);
        }
        for (k, t) in taylor.iter_mut().enumerate() {
            for (d, v) in t.data.iter_mut().zip(&p.data) {
                *d += v / fact[j + k];
            }
        }
    }
    for k in 0..4 {
        let e = rel_diff(&phi[k], &taylor[k]);
        println!("small matrix: phi_{k} vs Taylor: {e:.2e}");
        assert!(e < 1e-13, "phi_{k}: {e:e}");
    }
    let model = model(24, 6.0, 1e-5);
    let mut ha = model.diffusion_operator().clone();
    ha.scale(0.05);
    let nrm = (0..24)
        .map(|j| (0..24).map(|i| ha[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let phi = phi_functions(&ha);
    let aug = phi_functions_augmented(&ha);
    for k in 0..4 {
        let e = rel_diff(&phi[k], &aug[k]);
        // Circle through z = +5 and z = -1.2 |hA|_1 - 5: encloses the
        // spectrum (inside the 1-norm disc, real parts in [-|hA|_1, 0]).
        let r = 0.6 * nrm + 5.0;
        let cont = phi_contour(&ha, k, 5.0 - r, r, 4096);
        let ec = rel_diff(&phi[k], &cont);
        println!(
            "h D L_N (N 24, |hA|_1 = {nrm:.2e}): phi_{k} modified squaring vs augmented \
             {e:.2e}, vs contour integral {ec:.2e}"
        );
        assert!(e < 1e-12, "phi_{k}: {e:e}");
        assert!(ec < 1e-11, "phi_{k} vs contour: {ec:e}");
    }
    for k in 0..3 {
        let mut lhs = ha.matmul(&phi[k + 1]);
        for i in 0..24 {
            lhs[(i, i)] += 1.0 / fact[k];
        }
        let d = lhs
            .data
            .iter()
            .zip(&phi[k].data)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let scale = nrm * phi[k + 1].data.iter().map(|v| v.abs()).fold(0.0, f64::max);
        println!(
            "recurrence k = {k}: defect {d:.2e} (eps |hA| |phi| = {:.2e})",
            f64::EPSILON * scale
        );
        assert!(d < 1e3 * f64::EPSILON * scale, "k = {k}: {d:e}");
    }
}

/// Sanity: the adaptive tableau is in the registry and flagged adaptive.
#[test]
fn ark436l2sa_is_registered_as_adaptive() {
    let s = registry()
        .into_iter()
        .find(|s| s.name == "ark436l2sa")
        .unwrap();
    assert!(s.adaptive && s.order == 4);
    assert!(imex_tableau("ark436l2sa").unwrap().is_ok());
}
