//! Upward crossings of `c(0) - c(L)` of a simulated approach (as
//! `solver::orbit::guess::from_simulation` sees them), then Newton–Picard
//! at the cell's step from its end, the round-off floor of the residual
//! (state and period samples) and the drift of repeated maps:
//! `cargo run -p porodrop-solver --example crossing_probe -- PE GAMMA N DT
//! T_END [CELL_DT]` (`TOL=` the Newton tolerance, `DENSE=1` the dense
//! spectrum, `SMOOTH=T_MAP` the smoothness of the map over `T_MAP` s at
//! the cell's step from the simulated state).
use solver::initial::Perturbation;
use solver::orbit::period_map::FlowMap;
use solver::scheme::tableau::ars443;
use solver::{Model, Params};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (pe, gamma, n, dt, t_end) = (
        arg(1, 11.5),
        arg(2, 0.0),
        arg(3, 64.0) as usize,
        arg(4, 0.025),
        arg(5, 10000.0),
    );
    let model = Model::new(Params {
        pe,
        gamma,
        n,
        ..Params::default()
    })
    .unwrap();
    let s0 = Perturbation {
        symmetric_amplitude: 1e-3,
        antisymmetric_amplitude: 1e-3,
        seed: 1,
    }
    .state(&model);
    let mut x = [s0.u_um, s0.c].concat();
    let mut map = FlowMap::new(&model, ars443()).unwrap();
    let steps = (t_end / dt) as usize;
    let mut prev = 0.0;
    let mut cr = Vec::new();
    let mut amp = 0.0f64;
    let (mut u_lo, mut u_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    map.advance(&mut x, dt, steps, None, |k, s| {
        let g = s[n] - s[2 * n - 1];
        let t = k as f64 * dt;
        if k > 0 && prev < 0.0 && g >= 0.0 {
            cr.push((t, amp));
            amp = 0.0;
        }
        amp = amp.max(g.abs());
        if t > t_end - 1000.0 {
            u_lo = u_lo.min(s[0]);
            u_hi = u_hi.max(s[0]);
        }
        prev = g;
    })
    .unwrap();
    println!(
        "crossings {} ; last-1000 s X half-amplitude {:.4} um",
        cr.len(),
        0.5 * (u_hi - u_lo)
    );
    let k = cr.len();
    // Range of the peak |c(0)-c(L)| over windows of 16 crossings.
    for c in cr.chunks(16).step_by(((k / 16) / 12).max(1)) {
        let lo = c.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let hi = c.iter().map(|p| p.1).fold(0.0, f64::max);
        println!(
            "t {:.0} amp range {:.3e} (rel {:.3e})",
            c[0].0,
            hi - lo,
            (hi - lo) / hi
        );
    }
    if let Some(t_map) = std::env::var("SMOOTH").ok().and_then(|v| v.parse().ok()) {
        smoothness(&mut map, &x, arg(6, 0.05), t_map);
    }
    let period = (cr[k - 1].0 - cr[k - 9].0) / 8.0;
    println!("period guess {period}");
    let branch = solver::orbit::Branch::Antisymmetric;
    let cell_dt: f64 = arg(6, 0.05);
    let tol: f64 = std::env::var("TOL")
        .ok()
        .map_or(1e-10, |s| s.parse().unwrap());
    let opts = solver::orbit::shooting::ShootingOptions {
        dt_s: cell_dt,
        tol,
        max_iterations: 12,
    };
    let lopts = solver::orbit::leading::LeadingOptions {
        per_class: 6,
        max_passes: 12,
        tol: 1e-6,
    };
    let t0 = std::time::Instant::now();
    match solver::orbit::solve_leading(&model, branch, &x, period, &opts, &lopts, None) {
        Ok(o) => {
            println!(
                "Newton-Picard: T {:.9} res {:.2e} passes {} ({:.1} s)",
                o.period_s,
                o.residual,
                o.passes,
                t0.elapsed().as_secs_f64()
            );
            for r in &o.leading.ritz {
                println!(
                    "  ritz |mu| {:.8} arg {:.4} class {:?} trivial {:?} err {:.1e}",
                    r.multiplier.modulus,
                    r.multiplier.argument_rad,
                    r.multiplier.class,
                    r.multiplier.trivial,
                    r.error
                );
            }
            {
                use solver::orbit::step_control::{floor_estimate, residual_vector};
                let basis = solver::orbit::symmetry::Basis::new(&model);
                let mut map = FlowMap::new(&model, ars443()).unwrap();
                let kind = branch.map_kind();
                let xc: Vec<f64> = (0..2 * n)
                    .map(|i| if i < n { 0.0 } else { model.params.c0 })
                    .collect();
                let y: Vec<f64> =
                    basis.w_coords(&o.x0.iter().zip(&xc).map(|(a, b)| a - b).collect::<Vec<_>>());
                let yn = y.iter().map(|v| v * v).sum::<f64>().sqrt();
                let fl =
                    floor_estimate(&mut map, &basis, &o.x0, o.period_s, o.steps, kind, yn).unwrap();
                let r0 =
                    residual_vector(&mut map, &basis, &o.x0, o.period_s, o.steps, kind).unwrap();
                let nrm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
                println!(
                    "floor estimate {fl:.3e}; |r| / |y| {:.3e}; accepted floor {:?}",
                    nrm(&r0) / yn,
                    o.floor
                );
                let mut xk = o.x0.clone();
                for k in 1..=20 {
                    solver::orbit::shooting::close_map(
                        &mut map,
                        &mut xk,
                        o.period_s,
                        o.steps,
                        kind,
                        None,
                        |_, _| {},
                    )
                    .unwrap();
                    if k % 5 == 0 {
                        let d: Vec<f64> = xk.iter().zip(&o.x0).map(|(a, b)| a - b).collect();
                        let cols: Vec<&Vec<f64>> = basis.columns().collect();
                        let nc: Vec<String> = cols[cols.len() - 3..]
                            .iter()
                            .map(|b| {
                                format!("{:.3e}", b.iter().zip(&d).map(|(p, q)| p * q).sum::<f64>())
                            })
                            .collect();
                        println!(
                            "  P^{k}(x0) - x0: |.|_W / |y| {:.3e}; neutral (shift, strain, q) {:?}",
                            nrm(&basis.w_coords(&d)) / yn,
                            nc
                        );
                    }
                }
                for k in [1.0, 2.0, 4.0, 16.0, 1e3, 1e5] {
                    let t = o.period_s * (1.0 + k * f64::EPSILON);
                    let r = residual_vector(&mut map, &basis, &o.x0, t, o.steps, kind).unwrap();
                    let d: Vec<f64> = r.iter().zip(&r0).map(|(a, b)| a - b).collect();
                    println!(
                        "  T (1 + {k:e} eps): |r(T') - r(T)| / |y| {:.3e}",
                        nrm(&d) / yn
                    );
                }
            }
            if std::env::var_os("DENSE").is_some() {
                let d = solver::orbit::solve(&model, branch, &o.x0, o.period_s, &opts).unwrap();
                for m in d.floquet.multipliers.iter().filter(|m| m.modulus > 0.5) {
                    println!(
                        "  dense |mu| {:.8} arg {:.4} class {:?} trivial {:?}",
                        m.modulus, m.argument_rad, m.class, m.trivial
                    );
                }
            }
        }
        Err(e) => {
            println!(
                "Newton-Picard failed: {e} ({:.1} s)",
                t0.elapsed().as_secs_f64()
            );
            let t1 = std::time::Instant::now();
            match solver::orbit::solve(&model, branch, &x, period, &opts) {
                Ok(d) => {
                    println!(
                        "dense: T {:.9} res {:.2e} it {} ({:.1} s) trivial dist {:.1e}",
                        d.period_s,
                        d.residual,
                        d.iterations,
                        t1.elapsed().as_secs_f64(),
                        d.floquet.trivial_distance
                    );
                    for m in d.floquet.multipliers.iter().filter(|m| m.modulus > 0.3) {
                        println!(
                            "  dense |mu| {:.8} arg {:.4} class {:?} trivial {:?}",
                            m.modulus, m.argument_rad, m.class, m.trivial
                        );
                    }
                }
                Err(e) => println!("dense failed: {e} ({:.1} s)", t1.elapsed().as_secs_f64()),
            }
        }
    }
}

/// Smoothness of the map over `t_map` at `x` (fixed step `dt`): second
/// differences `|Φ(x + h d) + Φ(x - h d) - 2 Φ(x)|` against `h` (smooth:
/// ∝ h², a kink: ∝ h, round-off: flat).
fn smoothness(map: &mut FlowMap, x: &[f64], dt: f64, t_map: f64) {
    let steps = (t_map / dt) as usize;
    let phi = |map: &mut FlowMap, x0: &[f64]| {
        let mut y = x0.to_vec();
        map.advance(&mut y, dt, steps, None, |_, _| {}).unwrap();
        y
    };
    let p0 = phi(map, x);
    let xn = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    // A fixed pseudo-random direction of norm |x|.
    let mut d: Vec<f64> = (0..x.len())
        .map(|i| ((i * 7919 + 13) % 101) as f64 / 50.0 - 1.0)
        .collect();
    let dn = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    d.iter_mut().for_each(|v| *v *= xn / dn);
    for e in 2..=14 {
        let h = 10f64.powi(-e);
        let xp: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + h * b).collect();
        let xm: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a - h * b).collect();
        let (pp, pm) = (phi(map, &xp), phi(map, &xm));
        let sd = pp
            .iter()
            .zip(&pm)
            .zip(&p0)
            .map(|((a, b), c)| (a + b - 2.0 * c).powi(2))
            .sum::<f64>()
            .sqrt()
            / xn;
        let fd = pp
            .iter()
            .zip(&pm)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
            / xn;
        println!(
            "h {h:.0e}: |second difference| / |x| {sd:.3e}   |first difference| / |x| {fd:.3e}"
        );
    }
}
