//! The elasticity table: orbit numbers from the implicit-function theorem
//! ([`super::ift`]), the linear-stability numbers by central differences of
//! the HSS eigenvalue problem.
//!
//! For an orbit number `q` with `dq/ds` known at `δ` and `2δ` (`s = ln p`),
//! `E = (dq/ds) / q(0)` (Richardson), with the error estimate
//! `|D(δ) − D(2δ)| / (3 |q(0)|)` plus `1.5 δq / |q(0)|`, `δq` the key
//! number's own accuracy ([`super::study::accuracy`]): a derivative taken at
//! a base orbit that is itself off by `δq` is off by about that much
//! relative. The transition time `t = n_* T_s + ln(1/A_0) / σ_as` follows
//! by the chain rule from `dT_s/ds` and `dσ_as/ds` at each step. `Pe_cr`
//! and the onset periods cost eigenvalue problems only: their elasticities
//! stay central differences of the stability problem in `ln p` at `h_1`
//! and `2 h_1` ([`super::study::central_differences`] with the stability
//! part alone), no orbit is solved for them.
//!
//! The tangents `dz/ds` of the three base orbits are kept: the root
//! searches predict every orbit from them ([`super::path::Path`]).

use super::hypothesis::{KeyNumbers, Param};
use super::ift::{self, Linearised, OrbitDerivative, Pair};
use super::keys::{OrbitSource, Part, Tangents, Which};
use super::study::{accuracy, central_differences, Elasticity, ELASTIC_KEYS};
use rayon::prelude::*;

/// The key numbers of linear stability among [`ELASTIC_KEYS`].
pub const STABILITY_KEYS: [&str; 4] = [
    "pe_cr_antisymmetric",
    "pe_cr_symmetric",
    "onset_period_antisymmetric_s",
    "onset_period_symmetric_s",
];

/// `dq/ds` of an orbit number from the orbits' derivatives.
fn pair_of(
    key: &str,
    d: &[Option<OrbitDerivative>],
    src: &OrbitSource,
    base: &KeyNumbers,
) -> Option<Pair> {
    let of = |w: Which| d[w as usize].as_ref();
    match key {
        "symmetric_period_s" => Some(of(Which::Symmetric)?.period),
        "antisymmetric_growth_1_s" => of(Which::Symmetric)?.growth,
        "transition_time_s" => {
            let ds = of(Which::Symmetric)?;
            let g = ds.growth?;
            let sigma = base.get("antisymmetric_growth_1_s");
            let (n, l0) = (src.offset_periods, src.log_seed());
            Some(Pair {
                d1: n * ds.period.d1 - l0 * g.d1 / (sigma * sigma),
                d2: n * ds.period.d2 - l0 * g.d2 / (sigma * sigma),
            })
        }
        "rest_growth_pe6.5_1_s" => of(Which::Rest)?.growth,
        "antisymmetric_period_s" => Some(of(Which::Antisymmetric)?.period),
        "position_amplitude_um" => of(Which::Antisymmetric)?.amplitude,
        "max_speed_um_s" => of(Which::Antisymmetric)?.max_speed,
        _ => None,
    }
}

/// The elasticities of [`ELASTIC_KEYS`] in every parameter of
/// [`Param::ALL`] (see the module doc), and the orbits' tangents; `h1` is
/// the stability keys' difference step.
pub fn elasticities(src: &OrbitSource, base: &KeyNumbers, h1: f64) -> (Vec<Elasticity>, Tangents) {
    let lins: Vec<Option<Linearised>> = Which::ALL
        .par_iter()
        .map(|&w| Linearised::new(src, w).ok())
        .collect();
    let jobs: Vec<(Param, Which)> = Param::ALL
        .iter()
        .flat_map(|&p| Which::ALL.map(|w| (p, w)))
        .collect();
    let ders: Vec<Option<OrbitDerivative>> = jobs
        .par_iter()
        .map(|&(p, w)| {
            let lin = lins[w as usize].as_ref()?;
            ift::orbit_derivative(src, lin, w, p).ok()
        })
        .collect();
    let stab = central_differences(
        src,
        base,
        h1,
        &Param::ALL,
        &STABILITY_KEYS,
        &[Part::Stability],
    );
    let mut out = Vec::new();
    let mut tangents = Vec::new();
    for (i, &p) in Param::ALL.iter().enumerate() {
        let d = &ders[3 * i..3 * i + 3];
        tangents.push([0, 1, 2].map(|k| d[k].as_ref().map(|o| o.tangent.clone())));
        for &key in ELASTIC_KEYS {
            if let Some(e) = stab.iter().find(|e| e.param == p && e.key == key) {
                out.push(e.clone());
                continue;
            }
            let q0 = base.get(key);
            let pair = pair_of(key, d, src, base).unwrap_or(Pair {
                d1: f64::NAN,
                d2: f64::NAN,
            });
            let round_off = 1.5 * accuracy(key, q0, base) / q0.abs();
            out.push(Elasticity {
                param: p,
                key,
                base: q0,
                d_h1: pair.d1 / q0,
                d_h2: pair.d2 / q0,
                elasticity: pair.value() / q0,
                error: pair.error() / q0.abs() + round_off,
            });
        }
    }
    (out, tangents)
}
