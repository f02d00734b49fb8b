//! Smoothness of the period map at a state near an orbit: second
//! differences `|Φ(x + h d) + Φ(x - h d) - 2 Φ(x)|` against `h` (smooth:
//! ∝ h², a kink: ∝ h, round-off: flat). `cargo run -p porodrop-solver
//! --example smooth_probe -- PE GAMMA N DT T_SIM T_MAP`.
use solver::initial::Perturbation;
use solver::orbit::period_map::FlowMap;
use solver::scheme::tableau::ars443;
use solver::{Model, Params};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (pe, gamma, n, dt) = (
        arg(1, 11.5),
        arg(2, 0.0),
        arg(3, 64.0) as usize,
        arg(4, 0.05),
    );
    let (t_sim, t_map) = (arg(5, 2000.0), arg(6, 26.0));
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
    map.advance(&mut x, dt, (t_sim / dt) as usize, None, |_, _| {})
        .unwrap();
    let steps = (t_map / dt) as usize;
    let phi = |map: &mut FlowMap, x0: &[f64]| {
        let mut y = x0.to_vec();
        map.advance(&mut y, dt, steps, None, |_, _| {}).unwrap();
        y
    };
    let p0 = phi(&mut map, &x);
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
        let (pp, pm) = (phi(&mut map, &xp), phi(&mut map, &xm));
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
