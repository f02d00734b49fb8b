//! Temporal convergence of every scheme on a smooth nonlinear solution at
//! fixed N: observed orders from errors at dt, dt/2, dt/4.

use porodrop_tests::convergence_setup as setup;
use porodrop_tests::{check_orders, integrate, max_diff, step_halving_errors};
use solver::scheme::imex_tableaux;
use solver::{Model, State};

const T_END: f64 = 20.0;

/// Reference: ars443 at dt = 0.05/64. Its error (≈ 6e-12 in c by the
/// third-order extrapolation of the errors printed below) is far below
/// the smallest error measured against it (≈ 2.6e-8).
fn reference(model: &Model, s0: &State) -> State {
    let mut r = s0.clone();
    integrate(model, &mut r, "ars443", 0.05 / 64.0, T_END).unwrap();
    r
}

fn errors(model: &Model, s0: &State, r: &State, name: &str, dt: f64) -> (Vec<f64>, Vec<f64>) {
    step_halving_errors(model, s0, r, name, dt, T_END)
}

#[test]
fn imex_schemes_converge_at_their_design_order() {
    let (model, s0) = setup();
    let r = reference(&model, &s0);
    // Steps in the asymptotic range of each scheme (errors at dt = 0.8 ... 0.00625
    // were scanned: ars111 and ars222 are asymptotic below 0.1, ars443 below
    // 0.05; the largest steps here still sit well above round-off).
    // Embedded (adaptive) pairs are covered by solver_convergence_more.rs.
    let tableaux: Vec<_> = imex_tableaux()
        .into_iter()
        .filter(|t| t.embedded_order.is_none())
        .collect();
    assert_eq!(tableaux.len(), 3, "a new tableau needs a step choice here");
    for t in &tableaux {
        let dt = match t.name {
            "ars111" => 0.05,
            "ars222" => 0.1,
            "ars443" => 0.05,
            other => panic!("no step chosen for {other}"),
        };
        let (ec, eu) = errors(&model, &s0, &r, t.name, dt);
        check_orders(t.name, t.order, dt, &ec, &eu);
    }
}

#[test]
fn paper_scheme_is_first_order_and_converges_to_the_reduced_model() {
    let (model, s0) = setup();
    let r = reference(&model, &s0);
    let dt = 0.025;
    let (ec, eu) = errors(&model, &s0, &r, "paper", dt);
    check_orders("paper", 1, dt, &ec, &eu);
    // Richardson limit of the paper scheme (2 y(dt/2) - y(dt)): its distance
    // to the reduced model is the difference of the two spatial
    // discretisations (boundary rows c' = 0 vs the conservative penalty)
    // plus O(dt²); it must be far below the temporal errors measured, or
    // the halving above would not be about the time step.
    let run = |h: f64| {
        let mut s = s0.clone();
        integrate(&model, &mut s, "paper", h, T_END).unwrap();
        s
    };
    let (a, b) = (run(dt / 2.0), run(dt / 4.0));
    let lim: Vec<f64> = a.c.iter().zip(&b.c).map(|(x, y)| 2.0 * y - x).collect();
    let delta = max_diff(&lim, &r.c);
    println!(
        "paper scheme: Richardson limit vs reduced reference, max|Δc| = {delta:.2e} \
         (error at dt/4 {:.2e})",
        ec[2]
    );
    assert!(delta < 0.05 * ec[2], "{delta:e}");
}

#[test]
fn linearised_schemes_converge_at_their_design_order() {
    // The frozen-Jacobian split changes the stages, not the order: both
    // variants must show ars443's third order on the same problem.
    let (model, s0) = setup();
    let r = reference(&model, &s0);
    let names: Vec<_> = solver::scheme::linearised_schemes()
        .into_iter()
        .map(|l| l.0)
        .collect();
    assert_eq!(names, ["ars443-lin", "ars443-linc"]);
    for name in names {
        let info = solver::scheme::info(name).unwrap();
        let (ec, eu) = errors(&model, &s0, &r, name, 0.05);
        check_orders(name, info.order, 0.05, &ec, &eu);
    }
}

#[test]
fn linearised_jacobian_matches_finite_differences() {
    use solver::model::Workspace;
    use solver::scheme::linearised::{Coupling, LinearisedImex};
    let (model, s0) = setup();
    let mut s = s0.clone();
    integrate(&model, &mut s, "ars443", 0.05, 5.0).unwrap();
    let n = model.n();
    let tab = solver::scheme::imex_tableau("ars443").unwrap().unwrap();
    let mut lin = LinearisedImex::new(&model, tab, Coupling::Full).unwrap();
    lin.assemble(&model, &s.u_um, &s.c).unwrap();
    let jac = lin.jacobian().clone();
    let mut ws = Workspace::new(n);
    let f = |u: &[f64], c: &[f64], ws: &mut Workspace| {
        let (mut du, mut dc, mut sc, mut di) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        model.explicit_rhs(u, c, &mut du, &mut dc, ws).unwrap();
        model.implicit_rhs(c, &mut di, &mut sc);
        dc.iter_mut().zip(&di).for_each(|(a, b)| *a += b);
        [du, dc].concat()
    };
    let mut worst = 0.0f64;
    let scale = jac.data.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for k in 0..2 * n {
        let h = 1e-6;
        let (mut up, mut cp, mut um, mut cm) =
            (s.u_um.clone(), s.c.clone(), s.u_um.clone(), s.c.clone());
        if k < n {
            up[k] += h;
            um[k] -= h;
        } else {
            cp[k - n] += h;
            cm[k - n] -= h;
        }
        let (fp, fm) = (f(&up, &cp, &mut ws), f(&um, &cm, &mut ws));
        for i in 0..2 * n {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            worst = worst.max((fd - jac[(i, k)]).abs());
        }
    }
    println!(
        "linearised Jacobian vs central differences: max |Δ| = {worst:.2e} (max |J| = {scale:.2e})"
    );
    assert!(worst < 1e-6 * scale, "{worst:e} vs {scale:e}");
    // The regulator-only variant is the c–c block of the same matrix.
    let tab = solver::scheme::imex_tableau("ars443").unwrap().unwrap();
    let mut linc = LinearisedImex::new(&model, tab, Coupling::Regulator).unwrap();
    linc.assemble(&model, &s.u_um, &s.c).unwrap();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(linc.jacobian()[(i, j)], jac[(n + i, n + j)]);
        }
    }
}
