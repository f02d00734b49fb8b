//! Only the sweep section of the bench (`figures/src/sweep_bench.rs`), into
//! a directory of its own: `cargo run --example sweep_bench -- DIR [--quick]`.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(dir) = args.first() else {
        eprintln!("usage: sweep_bench DIR [--quick]");
        std::process::exit(2);
    };
    let dir = std::path::Path::new(dir);
    std::fs::create_dir_all(dir).expect("create DIR");
    let quick = args.iter().any(|a| a == "--quick");
    match figures::sweep_bench::run(quick, dir, dir) {
        Ok(v) => println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default()),
        Err(e) => {
            eprintln!("sweep bench: {e}");
            std::process::exit(1);
        }
    }
}
