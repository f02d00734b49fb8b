//! Measure one orbit: `cargo run -p porodrop-solver --example orbit_probe -- PE GAMMA N DT BRANCH`.
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve, Branch};
use solver::{Model, Params};
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let pe: f64 = a.get(1).map_or(6.0, |s| s.parse().unwrap());
    let gamma: f64 = a.get(2).map_or(1e-5, |s| s.parse().unwrap());
    let n: usize = a.get(3).map_or(48, |s| s.parse().unwrap());
    let dt: f64 = a.get(4).map_or(0.05, |s| s.parse().unwrap());
    let branch = Branch::parse(a.get(5).map_or("symmetric", |s| s.as_str())).unwrap();
    let model = Model::new(Params {
        pe,
        gamma,
        n,
        ..Params::default()
    })
    .unwrap();
    let t0 = Instant::now();
    let g = guess::from_simulation(&model, branch, dt, 20000.0).unwrap();
    println!(
        "guess: T {} after {} s simulated, {:.2} s wall",
        g.period_s,
        g.simulated_s,
        t0.elapsed().as_secs_f64()
    );
    let t1 = Instant::now();
    let o = solve(
        &model,
        branch,
        &g.x,
        g.period_s,
        &ShootingOptions {
            dt_s: dt,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "orbit: T {:.12} steps {} res {:.2e} it {} tangents {} wall {:.2} s",
        o.period_s,
        o.steps,
        o.residual,
        o.iterations,
        o.tangent_maps,
        t1.elapsed().as_secs_f64()
    );
    println!("amp X {:.6} um, amp c {:.6}, drift {:.2e}, sym defect {:.2e}, trivial dist {:.2e}, coupling {:.2e}",
        o.position_amplitude_um, o.c_amplitude, o.drift_um, o.symmetry_defect, o.floquet.trivial_distance, o.floquet.class_coupling);
    for m in o
        .floquet
        .multipliers
        .iter()
        .filter(|m| m.modulus > 0.02 || m.trivial.is_some())
    {
        println!(
            "  {:?} |mu| {:.10} arg {:+.6} exp {:+.6e} trivial {:?} purity {:.3}",
            m.class, m.modulus, m.argument_rad, m.exponent_1_s, m.trivial, m.purity
        );
    }
}
