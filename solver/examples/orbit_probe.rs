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
    if std::env::var_os("COMPARE").is_some() {
        compare(&model, &o);
    }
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

/// Cost and accuracy of the monodromy: (a) the tangent block, (b) central
/// differences of the period map (4N maps), at the converged orbit.
#[allow(dead_code)]
pub fn compare(model: &Model, o: &solver::orbit::Orbit) {
    use solver::orbit::period_map::FlowMap;
    use solver::scheme::tableau::ars443;
    let n2 = o.x0.len();
    let h = o.period_s / o.steps as f64;
    let mut map = FlowMap::new(model, ars443()).unwrap();
    let t = Instant::now();
    let mut x = o.x0.clone();
    let mut block = vec![0.0; n2 * n2];
    for j in 0..n2 {
        block[j * n2 + j] = 1.0;
    }
    map.advance(&mut x, h, o.steps, Some((&mut block, n2)), |_, _| {})
        .unwrap();
    let ta = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let eps = 1e-6;
    let mut maxdiff = 0.0f64;
    for col in 0..n2 {
        let run = |s: f64, map: &mut FlowMap| {
            let mut y = o.x0.clone();
            y[col] += s * eps;
            map.advance(&mut y, h, o.steps, None, |_, _| {}).unwrap();
            y
        };
        let (a, b) = (run(1.0, &mut map), run(-1.0, &mut map));
        for i in 0..n2 {
            maxdiff = maxdiff.max(((a[i] - b[i]) / (2.0 * eps) - block[col * n2 + i]).abs());
        }
    }
    let tb = t.elapsed().as_secs_f64();
    println!("monodromy: tangent block {ta:.3} s; central differences {tb:.3} s; max |difference| {maxdiff:.2e}");
}
