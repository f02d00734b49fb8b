//! The key numbers of one parameter set ("hypothesis"), from linear
//! stability and from short simulations.
//!
//! A [`Hypothesis`] is a model variant plus a factor on one Appendix C
//! parameter, applied *everywhere the paper states that parameter*: the
//! nominal `(Pe, γ)` of each scenario (Pe 6 for Fig. 1, Pe 6.5 for the rest
//! claim, γ 1e-5, 5e-4, 1e-2) are set first, then the factor multiplies the
//! parameter. Critical Péclet numbers are reported in nominal units, so a
//! factor `f` on Pe divides them by `f` (the paper's Pe labels would be `1/f`
//! of ours).
//!
//! [`KeySource`] is the seam where a periodic-orbit solver (shooting,
//! Floquet multipliers) can replace the simulation estimates: everything
//! downstream (elasticities, roots, tables) only calls
//! [`KeySource::key_numbers`].

use super::measure::{growth_on_symmetric_orbit, orbit_numbers, OrbitNumbers};
use super::StudySpec;
use solver::model::Model;
use solver::params::Params;
use solver::stability::{leading, modes, Symmetry};
use solver::variant::Variant;

/// The Appendix C parameters a factor can act on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// Regulator diffusion `D_c`.
    D,
    /// Length `L`.
    L,
    /// Gel fraction `ρ_g` (`ρ_f = 1 - ρ_g` follows).
    RhoG,
    /// Gel viscosity `η_g`.
    EtaG,
    /// Fluid viscosity `η_f`.
    EtaF,
    /// Interphase friction `β` (ξ = Pe D β follows).
    Beta,
    /// Young's modulus `E`.
    E,
    /// Substrate friction `γ`.
    Gamma,
    /// Péclet number `Pe`.
    Pe,
    /// Homogeneous regulator `c_0`.
    C0,
}

impl Param {
    /// All, in the order of Appendix C.
    pub const ALL: [Param; 10] = [
        Param::D,
        Param::L,
        Param::RhoG,
        Param::EtaG,
        Param::EtaF,
        Param::Beta,
        Param::E,
        Param::Gamma,
        Param::Pe,
        Param::C0,
    ];

    /// Short name (column/row label).
    pub fn name(self) -> &'static str {
        match self {
            Param::D => "D",
            Param::L => "L",
            Param::RhoG => "rho_g",
            Param::EtaG => "eta_g",
            Param::EtaF => "eta_f",
            Param::Beta => "beta",
            Param::E => "E",
            Param::Gamma => "gamma",
            Param::Pe => "Pe",
            Param::C0 => "c0",
        }
    }

    /// Multiply this parameter of `p` by `f`.
    pub fn scale(self, p: &mut Params, f: f64) {
        match self {
            Param::D => p.diffusion_um2_s *= f,
            Param::L => p.length_um *= f,
            Param::RhoG => p.rho_g *= f,
            Param::EtaG => p.eta_g *= f,
            Param::EtaF => p.eta_f *= f,
            Param::Beta => p.beta *= f,
            Param::E => p.youngs_modulus *= f,
            Param::Gamma => p.gamma *= f,
            Param::Pe => p.pe *= f,
            Param::C0 => p.c0 *= f,
        }
    }
}

/// A model variant with at most one parameter scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hypothesis {
    /// Reading of the equations.
    pub variant: Variant,
    /// `(parameter, factor)`; `None` = the nominal parameters.
    pub scale: Option<(Param, f64)>,
}

impl Hypothesis {
    /// The paper's model at the nominal parameters.
    pub const BASE: Hypothesis = Hypothesis {
        variant: Variant::Paper,
        scale: None,
    };

    /// The paper's model with `param` multiplied by `factor`.
    pub fn scaled(param: Param, factor: f64) -> Self {
        Hypothesis {
            variant: Variant::Paper,
            scale: Some((param, factor)),
        }
    }

    /// The parameters of the scenario with nominal `pe` and `gamma`.
    pub fn params(&self, base: &Params, pe: f64, gamma: f64) -> Params {
        let mut p = base.clone();
        p.pe = pe;
        p.gamma = gamma;
        p.variant = self.variant;
        if let Some((param, f)) = self.scale {
            param.scale(&mut p, f);
        }
        p
    }
}

/// Which groups of key numbers to compute (the cost differs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// `Pe_cr` and onset periods of both classes at γ = 1e-5 (eigenvalues only).
    Stability,
    /// `T_s` and the antisymmetric growth exponent on the symmetric orbit (Pe 6).
    Symmetric,
    /// The growth exponent on the symmetric orbit at the rest claim's Pe 6.5.
    Rest,
    /// Fig. 1's protocol run: transition, `T_as`, amplitude, `v_drop`.
    Orbit,
    /// The Fig. 3 statements checked by linear stability (γ 5e-4, 1e-2).
    Fig3,
}

impl Part {
    /// Every part.
    pub const ALL: [Part; 5] = [
        Part::Stability,
        Part::Symmetric,
        Part::Rest,
        Part::Orbit,
        Part::Fig3,
    ];
}

/// Names of the key numbers, in table order.
pub const KEYS: [&str; 15] = [
    "pe_cr_antisymmetric",
    "pe_cr_symmetric",
    "onset_period_antisymmetric_s",
    "onset_period_symmetric_s",
    "symmetric_period_s",
    "antisymmetric_growth_1_s",
    "transition_time_s",
    "antisymmetric_period_s",
    "position_amplitude_um",
    "max_speed_um_s",
    "rest_growth_pe6.5_1_s",
    "max_growth_pe6.5_gamma_5e-4_1_s",
    "max_growth_gamma_1e-2_1_s",
    "symmetric_growth_error_1_s",
    "rest_growth_error_1_s",
];

/// The key numbers of one hypothesis (`NaN` where not computed or not
/// measurable; see [`super::measure`] for when a measurement is refused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyNumbers {
    /// Values in the order of [`KEYS`].
    pub values: [f64; KEYS.len()],
}

impl KeyNumbers {
    /// All `NaN`.
    pub fn empty() -> Self {
        KeyNumbers {
            values: [f64::NAN; KEYS.len()],
        }
    }

    /// Value of `key` (`NaN` if unknown).
    pub fn get(&self, key: &str) -> f64 {
        KEYS.iter()
            .position(|k| *k == key)
            .map_or(f64::NAN, |i| self.values[i])
    }

    fn set(&mut self, key: &str, v: f64) {
        if let Some(i) = KEYS.iter().position(|k| *k == key) {
            self.values[i] = v;
        }
    }
}

/// Where key numbers come from; a periodic-orbit solver can implement this.
pub trait KeySource: Sync {
    /// The key numbers of `h`, only the groups in `parts`.
    fn key_numbers(&self, h: &Hypothesis, parts: &[Part]) -> KeyNumbers;
}

/// Key numbers from linear stability and short simulations.
#[derive(Debug, Clone)]
pub struct SimulationSource {
    /// Nominal parameters and protocols.
    pub spec: StudySpec,
}

/// The leading growth rate and period of `sym` at `p` (`-inf` if the class is empty).
fn class_growth(p: &Params, sym: Symmetry) -> (f64, f64) {
    let ok = Model::new(p.clone()).and_then(|m| modes(&m));
    match ok {
        Ok(ms) => leading(&ms, sym)
            .map(|m| (m.growth_rate_1_s, m.period_s))
            .unwrap_or((f64::NEG_INFINITY, f64::INFINITY)),
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// The critical nominal Péclet number of `sym` and the onset period there:
/// the first sign change of the leading growth rate on the scan
/// `step, 2 step, …, pe_max`, then Illinois regula falsi to `|ΔPe| ≤ tol`.
pub fn pe_critical(
    h: &Hypothesis,
    base: &Params,
    gamma: f64,
    sym: Symmetry,
    step: f64,
    pe_max: f64,
    tol: f64,
) -> (f64, f64) {
    let g = |pe: f64| class_growth(&h.params(base, pe, gamma), sym);
    let (mut a, mut ga) = (step, g(step).0);
    if ga.is_nan() || ga >= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let mut b = a;
    let mut gb = ga;
    while b < pe_max {
        b = (b + step).min(pe_max);
        gb = g(b).0;
        if gb.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        if gb > 0.0 {
            break;
        }
        a = b;
        ga = gb;
    }
    if gb.is_nan() || gb <= 0.0 {
        return (f64::INFINITY, f64::NAN);
    }
    let mut it = Illinois::new(a, ga, b, gb);
    for _ in 0..100 {
        if it.b - it.a <= tol {
            break;
        }
        let m = it.propose();
        let gm = g(m).0;
        it.update(m, gm, gm > 0.0);
    }
    let (a, b) = (it.a, it.b);
    let pe = 0.5 * (a + b);
    (pe, g(pe).1)
}

impl SimulationSource {
    fn stability(&self, h: &Hypothesis, k: &mut KeyNumbers) {
        let s = &self.spec;
        for (sym, name) in [
            (Symmetry::Antisymmetric, "antisymmetric"),
            (Symmetry::Symmetric, "symmetric"),
        ] {
            let (pe, per) = pe_critical(h, &s.params, s.params.gamma, sym, 0.5, 40.0, 1e-9);
            k.set(&format!("pe_cr_{name}"), pe);
            k.set(&format!("onset_period_{name}_s"), per);
        }
    }

    fn fig3(&self, h: &Hypothesis, k: &mut KeyNumbers) {
        let s = &self.spec;
        let p = h.params(&s.params, s.rest_pe, 5e-4);
        k.set("max_growth_pe6.5_gamma_5e-4_1_s", max_growth(&p));
        // The paper's Pe grid 0.5, 1, …, 13 at γ = 1e-2: the largest leading
        // growth rate (negative = HSS stable on the whole grid).
        let worst = (1..=26)
            .map(|i| max_growth(&h.params(&s.params, 0.5 * i as f64, 1e-2)))
            .fold(f64::NEG_INFINITY, f64::max);
        k.set("max_growth_gamma_1e-2_1_s", worst);
    }
}

/// The largest growth rate of any non-trivial HSS mode at `p` (`NaN` if invalid).
fn max_growth(p: &Params) -> f64 {
    match Model::new(p.clone()).and_then(|m| modes(&m)) {
        Ok(ms) => ms
            .iter()
            .map(|m| m.growth_rate_1_s)
            .fold(f64::NEG_INFINITY, f64::max),
        Err(_) => f64::NAN,
    }
}

impl KeySource for SimulationSource {
    fn key_numbers(&self, h: &Hypothesis, parts: &[Part]) -> KeyNumbers {
        let s = &self.spec;
        let mut k = KeyNumbers::empty();
        for part in parts {
            match part {
                Part::Stability => self.stability(h, &mut k),
                Part::Fig3 => self.fig3(h, &mut k),
                Part::Symmetric => {
                    let p = h.params(&s.params, s.params.pe, s.params.gamma);
                    if let Some(g) = growth_on_symmetric_orbit(&p, s) {
                        k.set("symmetric_period_s", g.symmetric_period_s);
                        k.set("antisymmetric_growth_1_s", g.growth_1_s);
                        k.set("symmetric_growth_error_1_s", g.growth_error_1_s);
                    }
                }
                Part::Rest => {
                    let p = h.params(&s.params, s.rest_pe, s.params.gamma);
                    if let Some(g) = growth_on_symmetric_orbit(&p, s) {
                        k.set("rest_growth_pe6.5_1_s", g.growth_1_s);
                        k.set("rest_growth_error_1_s", g.growth_error_1_s);
                    }
                }
                Part::Orbit => {
                    let p = h.params(&s.params, s.params.pe, s.params.gamma);
                    if let Some(OrbitNumbers {
                        transition_time_s,
                        antisymmetric_period_s,
                        position_amplitude_um,
                        max_speed_um_s,
                    }) = orbit_numbers(&p, s)
                    {
                        k.set("transition_time_s", transition_time_s);
                        k.set("antisymmetric_period_s", antisymmetric_period_s);
                        k.set("position_amplitude_um", position_amplitude_um);
                        k.set("max_speed_um_s", max_speed_um_s);
                    }
                }
            }
        }
        k
    }
}

/// Illinois regula falsi on a bracket `[a, b]` whose values `ga`, `gb` have
/// opposite signs: secant steps, and the value of an end kept twice in a row
/// is halved (so the bracket shrinks from both sides).
pub(super) struct Illinois {
    /// One end of the bracket.
    pub a: f64,
    /// The other end.
    pub b: f64,
    /// The function's value at `a`.
    pub ga: f64,
    /// The function's value at `b`.
    pub gb: f64,
    /// Which end was replaced last (1: `b`, -1: `a`, 0: none yet).
    side: i8,
}

impl Illinois {
    /// The bracket `[a, b]` with its values.
    pub fn new(a: f64, ga: f64, b: f64, gb: f64) -> Self {
        Illinois {
            a,
            b,
            ga,
            gb,
            side: 0,
        }
    }

    /// The next point: the secant root, or the midpoint where that root
    /// falls outside the bracket (or is not finite).
    pub fn propose(&self) -> f64 {
        let (a, b) = (self.a, self.b);
        let m = (a * self.gb - b * self.ga) / (self.gb - self.ga);
        if (m - a) * (m - b) < 0.0 {
            m
        } else {
            0.5 * (a + b)
        }
    }

    /// Put `(m, gm)` in place of `b` (`replaces_b`, `gm` has `b`'s sign) or
    /// of `a`, halving the other end's value if it was kept last time too.
    pub fn update(&mut self, m: f64, gm: f64, replaces_b: bool) {
        if replaces_b {
            self.b = m;
            self.gb = gm;
            if self.side == 1 {
                self.ga *= 0.5;
            }
            self.side = 1;
        } else {
            self.a = m;
            self.ga = gm;
            if self.side == -1 {
                self.gb *= 0.5;
            }
            self.side = -1;
        }
    }
}
