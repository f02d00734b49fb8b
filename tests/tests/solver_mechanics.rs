//! The reduced mechanics of `docs/model.md` against the paper's monolithic
//! collocation system for `(u, U, v, p)`, and the rank of that system.

use porodrop_tests::{max_abs, max_diff, model};
use solver::initial::Perturbation;
use solver::linalg::Lu;
use solver::scheme::paper::{monolithic_matrix, monolithic_rhs, Closure};
use solver::{Mechanics, Model, State};

/// A clearly non-uniform state: a visible regulator pattern with both
/// symmetry classes, and a displacement that is neither odd nor even.
fn perturbed(model: &Model) -> State {
    let mut s = Perturbation {
        symmetric_amplitude: 0.1,
        antisymmetric_amplitude: 0.05,
        seed: 7,
    }
    .state(model);
    let l = model.params.length_um;
    for (u, &x) in s.u_um.iter_mut().zip(&model.grid.x_um) {
        let th = std::f64::consts::PI * x / l;
        *u = 0.3 * th.sin() + 0.1 * (x / l - 0.5) + 0.05 * (3.0 * th).cos();
    }
    s
}

/// Solve the monolithic system at `dt = 0` (the instantaneous mechanics of
/// the given `u`) and return `[u, U, v, p]`.
fn monolithic_solution(model: &Model, state: &State) -> Vec<f64> {
    let n = model.n();
    let a = monolithic_matrix(model, 0.0, Closure::GlobalForceBalance);
    let (mut b, mut tension) = (vec![0.0; 4 * n], vec![0.0; n]);
    monolithic_rhs(model, state, &mut b, &mut tension);
    Lu::new(&a).unwrap().solve_in_place(&mut b).unwrap();
    b
}

/// The monolithic system's fields and the reduced ones for the same state.
struct Pair {
    model: Model,
    state: State,
    mech: Mechanics,
    /// `[u, U, v, p]` of the monolithic solve.
    mono: Vec<f64>,
}

fn pair(n: usize, gamma: f64) -> Pair {
    let model = model(n, 6.0, gamma);
    let state = perturbed(&model);
    let mech = model.mechanics(&state).unwrap();
    let mono = monolithic_solution(&model, &state);
    Pair {
        model,
        state,
        mech,
        mono,
    }
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    max_diff(a, b) / max_abs(b)
}

/// Round-off tolerance of a comparison of two dense solves of the same
/// collocation problem: their round-off is amplified by the spectral
/// operators like N² (D1 entries ~ N²/L, the solutions normalised by their
/// own size); 64 eps N² is 1.5e-11 at N = 32.
fn roundoff_tol(n: usize) -> f64 {
    64.0 * f64::EPSILON * (n * n) as f64
}

#[test]
fn reduced_velocities_equal_the_monolithic_system() {
    for &(n, gamma) in &[
        (24usize, 1e-5),
        (32, 1e-5),
        (48, 1e-5),
        (64, 1e-5),
        (32, 1e-2),
        (32, 1e-9),
        (32, 0.0),
    ] {
        let Pair {
            state, mech, mono, ..
        } = pair(n, gamma);
        let (u, gel, fluid) = (&mono[..n], &mono[n..2 * n], &mono[2 * n..3 * n]);
        let w: Vec<f64> = fluid.iter().zip(gel).map(|(v, g)| v - g).collect();
        let tol = roundoff_tol(n);
        // With dt = 0 the first block row is `u = u^t`.
        let e_u = rel(u, &state.u_um);
        let e_gel = rel(&mech.gel_velocity_um_s, gel);
        let e_fluid = rel(&mech.fluid_velocity_um_s, fluid);
        let e_w = rel(&mech.w_um_s, &w);
        println!(
            "N={n} gamma={gamma:e}: rel. differences U {e_gel:.2e}, v {e_fluid:.2e}, \
             w {e_w:.2e}  (max|U| {:.3e} µm/s, max|w| {:.3e} µm/s)",
            max_abs(gel),
            max_abs(&w)
        );
        for (what, e) in [("u", e_u), ("U", e_gel), ("v", e_fluid), ("w", e_w)] {
            assert!(
                e < tol,
                "N={n} gamma={gamma}: {what} differs by {e:e} > {tol:e}"
            );
        }
        // The comparison is not empty: the fields are far from zero.
        assert!(max_abs(gel) > 1e-2 && max_abs(&w) > 1e-2, "trivial state");
    }
}

#[test]
fn reduced_pressure_equals_the_monolithic_to_round_off() {
    let n = 32;
    let Pair {
        model,
        state,
        mech,
        mono,
    } = pair(n, 1e-5);
    let e_p = rel(&mech.pressure, &mono[3 * n..]);
    assert!(e_p < roundoff_tol(n), "p differs by {e_p:e}");
    let stress = model.total_stress(&state, &mech);
    let scale = model.params.xi();
    assert!(
        stress[n - 1].abs() < roundoff_tol(n) * scale,
        "S(L) = {:e}",
        stress[n - 1]
    );
}

/// Singular values of the `dt = 0` monolithic matrix, descending.
fn singular_values(n: usize, gamma: f64, closure: Closure) -> Vec<f64> {
    let model = model(n, 6.0, gamma);
    monolithic_matrix(&model, 0.0, closure)
        .singular_values()
        .unwrap()
}

#[test]
fn monolithic_matrix_rank_and_conditioning() {
    let n = 32;
    // Without the closure: rank 4N - 1 (one incompressibility row is
    // redundant because D1 annihilates constants).
    let s = singular_values(n, 1e-5, Closure::None);
    assert_eq!(s.len(), 4 * n);
    let (smax, smin, s2) = (s[0], s[4 * n - 1], s[4 * n - 2]);
    println!(
        "Closure::None, gamma=1e-5: sigma_min/sigma_max {:.2e}, second smallest {:.2e}",
        smin / smax,
        s2 / smax
    );
    assert!(smin / smax < 1e-12, "no null vector: {:e}", smin / smax);
    assert!(s2 / smax > 1e-9, "rank below 4N - 1: {:e}", s2 / smax);

    // With the global force balance: full rank. Report the condition number
    // over the gamma range where the paper says its system lost rank.
    let mut conds = Vec::new();
    for &gamma in &[1e-2, 1e-5, 1e-7, 1e-9, 0.0] {
        let s = singular_values(n, gamma, Closure::GlobalForceBalance);
        let cond = s[0] / s[4 * n - 1];
        let none = singular_values(n, gamma, Closure::None);
        println!(
            "N={n} gamma={gamma:e}: cond(GlobalForceBalance) = {cond:.3e}; \
             Closure::None sigma_min/sigma_max = {:.2e}",
            none[4 * n - 1] / none[0]
        );
        conds.push((gamma, cond));
    }
    // The paper's own matrix (N = 120, dt = 1e-3 s in the u rows).
    for &gamma in &[1e-2, 1e-5, 1e-7, 1e-9, 0.0] {
        let m = model(120, 6.0, gamma);
        let s = monolithic_matrix(&m, 1e-3, Closure::GlobalForceBalance)
            .singular_values()
            .unwrap();
        let cond = s[0] / s[s.len() - 1];
        println!("N=120 dt=1e-3 gamma={gamma:e}: cond(GlobalForceBalance) = {cond:.3e}");
        conds.push((gamma, cond));
    }
    // Full rank for every gamma, gamma = 0 included (cond ~ 1e6, flat below
    // gamma = 1e-7): with the global force balance closure the rigid
    // translation is fixed and nothing degenerates as gamma -> 0. The
    // smallest singular value is far above the round-off of the largest.
    for &(gamma, cond) in &conds {
        assert!(cond < 1e8, "gamma={gamma}: cond {cond:e}");
    }
}
