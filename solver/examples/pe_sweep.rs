//! A sweep over Pe written by a user, on the ensemble stepper: every Pe of
//! the command line is one column of one batch (`solver::ensemble`), all
//! else the default scene with the given γ, N, dt and span. Prints one line
//! per Pe: mean |U(0)| over the second half, or the blow-up.
//!
//! ```sh
//! cargo run --example pe_sweep -- GAMMA N DT T_END PE [PE ...]
//! ```

use solver::ensemble::run_batch;
use solver::Scene;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize| -> f64 {
        a.get(i).and_then(|s| s.parse().ok()).unwrap_or_else(|| {
            eprintln!("usage: pe_sweep GAMMA N DT T_END PE [PE ...] (argument {} is missing or not a number)", i + 1);
            std::process::exit(2)
        })
    };
    let (gamma, n, dt, t_end) = (num(0), num(1) as usize, num(2), num(3));
    let pes: Vec<f64> = (4..a.len().max(5)).map(num).collect();
    let scenes: Vec<Scene> = pes
        .iter()
        .map(|&pe| {
            let mut s = Scene::from_toml("").expect("the default scene");
            s.params.pe = pe;
            s.params.gamma = gamma;
            s.params.n = n;
            s.run.dt_s = dt;
            s.run.t_end_s = t_end;
            s.run.sample_s = 1.0;
            s
        })
        .collect();
    let out = run_batch(&scenes, None).unwrap_or_else(|e| {
        eprintln!("pe_sweep: {e}");
        std::process::exit(2)
    });
    for (pe, r) in pes.iter().zip(out) {
        match r {
            Ok(s) => {
                let half = &s.boundary_velocity_um_s[s.boundary_velocity_um_s.len() / 2..];
                let speed = half.iter().map(|v| v.abs()).sum::<f64>() / half.len() as f64;
                println!("Pe {pe}: mean |U(0)| {speed:.6} µm/s");
            }
            Err(e) => println!("Pe {pe}: {e}"),
        }
    }
}
