//! Compare two Fig. 3 phase diagrams cell by cell: the cells whose class
//! changed (with `K` under both), and over the cells regular in both the
//! largest differences of mean speed, amplitude and dominant period.
//!
//! ```sh
//! cargo run --example fig3_compare -- A/fig3/phase_diagram.parquet B/fig3/phase_diagram.parquet
//! ```

use figures::figs::fig3::{frame_rows, Class};
use figures::io::read_parquet;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 2 {
        eprintln!("usage: fig3_compare A.parquet B.parquet");
        std::process::exit(2);
    }
    let load = |p: &str| {
        let (df, _) = read_parquet(std::path::Path::new(p)).unwrap_or_else(|e| {
            eprintln!("{p}: {e}");
            std::process::exit(2)
        });
        frame_rows(&df).unwrap_or_else(|e| {
            eprintln!("{p}: {e}");
            std::process::exit(2)
        })
    };
    let (a, b) = (load(&args[0]), load(&args[1]));
    assert_eq!(a.len(), b.len(), "different grids");
    let k = |k: Option<u32>| k.map_or("-".to_string(), |k| k.to_string());
    let mut changed = 0;
    let (mut ds, mut da, mut dp) = (
        (0.0f64, String::new()),
        (0.0f64, String::new()),
        (0.0f64, String::new()),
    );
    let mut regular = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            (x.gamma_kg_s, x.pe),
            (y.gamma_kg_s, y.pe),
            "different grids"
        );
        let at = format!("γ {:e} Pe {}", x.gamma_kg_s, x.pe);
        if x.class != y.class {
            changed += 1;
            println!(
                "class change {at}: {} (K {}) -> {} (K {})",
                x.class.label(),
                k(x.k_modes),
                y.class.label(),
                k(y.k_modes)
            );
        }
        if x.class == Class::Regular && y.class == Class::Regular {
            regular += 1;
            let rel = |p: Option<f64>, q: Option<f64>| match (p, q) {
                (Some(p), Some(q)) => (p - q).abs() / q.abs().max(1e-12),
                _ => 0.0,
            };
            for (slot, v) in [
                (&mut ds, rel(x.mean_speed_um_s, y.mean_speed_um_s)),
                (&mut da, rel(x.amplitude_um, y.amplitude_um)),
                (&mut dp, rel(x.dominant_period_s, y.dominant_period_s)),
            ] {
                if v > slot.0 {
                    *slot = (v, at.clone());
                }
            }
            if x.k_modes != y.k_modes {
                println!(
                    "K change {at} (both regular): {} -> {}",
                    k(x.k_modes),
                    k(y.k_modes)
                );
            }
        }
    }
    println!("{changed} class changes of {} cells", a.len());
    println!("over {regular} cells regular in both, largest relative differences:");
    println!("  mean speed {:.3e} ({})", ds.0, ds.1);
    println!("  amplitude {:.3e} ({})", da.0, da.1);
    println!("  dominant period {:.3e} ({})", dp.0, dp.1);
}
