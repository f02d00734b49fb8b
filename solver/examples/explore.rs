use solver::diagnostics::Observables;
use solver::driver::{run, RunConfig};
use solver::initial::Perturbation;
use solver::stability::{critical_pe, leading, modes, Symmetry};
use solver::{Model, Params};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(|s| s.as_str()).unwrap_or("stab");
    let mut p = Params::default();
    if let Some(n) = args.get(2) {
        p.n = n.parse().unwrap();
    }
    if let Some(pe) = args.get(3) {
        p.pe = pe.parse().unwrap();
    }
    if let Some(g) = args.get(4) {
        p.gamma = g.parse().unwrap();
    }
    let model = Model::new(p.clone()).unwrap();
    match what {
        "stab" => {
            let t = std::time::Instant::now();
            let ms = modes(&model).unwrap();
            println!("eig time {:?}", t.elapsed());
            for m in ms.iter().take(8) {
                println!("{m:?}");
            }
            println!("sym {:?}", leading(&ms, Symmetry::Symmetric));
            println!("anti {:?}", leading(&ms, Symmetry::Antisymmetric));
            for s in [Symmetry::Symmetric, Symmetry::Antisymmetric] {
                println!("{:?}", critical_pe(&p, s, 0.5, 20.0, 0.5, 1e-4).unwrap());
            }
        }
        _ => {
            let dt: f64 = args.get(5).map(|s| s.parse().unwrap()).unwrap_or(0.05);
            let tend: f64 = args.get(6).map(|s| s.parse().unwrap()).unwrap_or(4000.0);
            let scheme = args.get(7).cloned().unwrap_or("ars443".into());
            let mut st = Perturbation::default().state(&model);
            let cfg = RunConfig {
                scheme,
                dt_s: dt,
                t_end_s: tend,
                sample_s: 1.0,
            };
            let mut obs = Vec::new();
            let stats = run(&model, &mut st, &cfg, |m, s| {
                obs.push(Observables::of(m, s)?);
                Ok(())
            });
            println!("{stats:?}");
            for o in obs.iter().step_by(((tend as usize) / 80).max(1)) {
                println!("t {:7.1} X {:9.4} U {:9.5} cL {:8.5} cC {:8.5} cR {:8.5} com {:.2e} tot {:.15}", o.t_s, o.position_um, o.boundary_velocity_um_s, o.c_left, o.c_centre, o.c_right, o.com_velocity_um_s, o.total_regulator_um);
            }
            let t: Vec<f64> = obs.iter().map(|o| o.t_s).collect();
            let x: Vec<f64> = obs.iter().map(|o| o.position_um).collect();
            let cc: Vec<f64> = obs.iter().map(|o| o.c_centre).collect();
            let u: Vec<f64> = obs.iter().map(|o| o.boundary_velocity_um_s).collect();
            use solver::diagnostics::*;
            println!(
                "sym period (c centre, 200-800) {:?}",
                period(&t, &cc, 200.0, 800.0)
            );
            println!(
                "late period X {:?} amp {:?} vmax {:?}",
                period(&t, &x, tend * 0.75, tend),
                amplitude(&t, &x, tend * 0.75, tend),
                max_abs(&t, &u, tend * 0.75, tend)
            );
            let drift = (obs.last().unwrap().total_regulator_um - obs[0].total_regulator_um)
                / obs[0].total_regulator_um;
            println!("drift {drift:e}");
        }
    }
}
