//! The key numbers of one parameter set ("hypothesis"), from linear
//! stability and from periodic orbits.
//!
//! A [`Hypothesis`] (a model variant plus a factor on one Appendix C
//! parameter) and the [`KeyNumbers`] record are in `super::hypothesis`.
//! Critical Péclet numbers are reported in nominal units, so a factor `f`
//! on Pe divides them by `f` (the paper's Pe labels would be `1/f` of
//! ours).
//!
//! [`OrbitSource`] holds the base orbits (from [`solver::orbit::solve`]) and
//! finds a hypothesis's orbits by Newton from them ([`super::orbits`]);
//! [`super::path::Path`] continues them along one parameter (elasticities and root
//! searches). Orbit numbers: `T_s` and `σ_as` of the symmetric orbit at
//! Pe 6, `σ_as` of the symmetric orbit at Pe 6.5, and `T_as`, the position
//! amplitude and `v_drop = max |U(0, t)|` of the antisymmetric orbit at
//! Pe 6; the transition time is predicted from `T_s` and `σ_as`
//! ([`OrbitSource::transition_time`]).

use super::hss::{fig3, stability};
use super::hypothesis::{Hypothesis, KeyNumbers, Param};
use super::measure::orbit_numbers;
use super::orbits::{Point, Tracker};
use super::StudySpec;
use crate::figs::common::FigError;
use rayon::prelude::*;
use solver::model::Model;
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve, Branch};
use solver::stability::{leading, modes, Symmetry};
use solver::variant::Variant;

/// Longest simulated approach of a fresh orbit solve (s).
pub const FRESH_T_MAX_S: f64 = 20000.0;

/// Which groups of key numbers to compute (the cost differs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// `Pe_cr` and onset periods of both classes at γ = 1e-5 (eigenvalues only).
    Stability,
    /// `T_s`, `σ_as` and the predicted transition time (symmetric orbit, Pe 6).
    Symmetric,
    /// `T_s` alone (the symmetric orbit without its multipliers: cheaper).
    SymmetricPeriod,
    /// `σ_as` of the symmetric orbit at the rest claim's Pe 6.5.
    Rest,
    /// `T_as`, amplitude and `v_drop` of the antisymmetric orbit (Pe 6).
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

/// The three orbits of a hypothesis, in [`Orbits::NAMES`] order.
pub type Orbits = [Option<Point>; 3];

/// The tangents `(dx_0/ds, dT/ds)` of the three base orbits ([`Orbits`]
/// order) for each parameter of [`Param::ALL`], `s = ln p` (`None` where not
/// found; [`super::derivatives`]).
pub type Tangents = Vec<Orbits>;

/// Which orbit: the symmetric one at Pe 6, at the rest claim's Pe 6.5, the antisymmetric one at Pe 6.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    /// Symmetric orbit at the nominal Pe (T_s, σ_as, transition).
    Symmetric,
    /// Symmetric orbit at `rest_pe` (σ_as there).
    Rest,
    /// Antisymmetric orbit at the nominal Pe (T_as, amplitude, v_drop).
    Antisymmetric,
}

impl Which {
    /// All three, in [`Orbits`] order.
    pub const ALL: [Which; 3] = [Which::Symmetric, Which::Rest, Which::Antisymmetric];

    /// Whether `parts` ask for this orbit.
    pub(super) fn wanted(self, parts: &[Part]) -> bool {
        match self {
            Which::Symmetric => {
                parts.contains(&Part::Symmetric) || parts.contains(&Part::SymmetricPeriod)
            }
            Which::Rest => parts.contains(&Part::Rest),
            Which::Antisymmetric => parts.contains(&Part::Orbit),
        }
    }
}

/// The base orbits and the transition model (see the module doc of
/// [`super::orbits`] and [`OrbitSource::transition_time`]).
pub struct OrbitSource {
    /// Nominal parameters and protocols.
    pub spec: StudySpec,
    trackers: [Tracker; 3],
    /// The transition's offset `t_* / T_s` (symmetric periods), from the base.
    pub offset_periods: f64,
    /// The base transition time measured on Fig. 1's protocol run (s).
    pub measured_transition_s: f64,
    /// The measured base orbit numbers of Fig. 1's protocol run (for the
    /// consistency test): `(T_as, amplitude, v_drop)`.
    pub simulated: (f64, f64, f64),
    /// Time spent on the base (s).
    pub setup_s: f64,
}

impl OrbitSource {
    /// Solve the base orbits with [`solver::orbit::solve`] (from simulated
    /// guesses), assemble their Jacobians, and fix the transition offset
    /// from one run of Fig. 1's protocol.
    pub fn new(spec: &StudySpec) -> Result<Self, FigError> {
        let start = std::time::Instant::now();
        let s = spec;
        let opts = ShootingOptions {
            dt_s: s.orbit_dt_s,
            ..ShootingOptions::default()
        };
        let jobs: Vec<(Which, f64, Branch)> = vec![
            (Which::Symmetric, s.params.pe, Branch::Symmetric),
            (Which::Rest, s.rest_pe, Branch::Symmetric),
            (Which::Antisymmetric, s.params.pe, Branch::Antisymmetric),
        ];
        let solved: Vec<Result<Tracker, FigError>> = jobs
            .par_iter()
            .map(|&(w, pe, br)| {
                let p = Hypothesis::BASE.params(&s.params, pe, s.params.gamma);
                let model = Model::new(p)?;
                let g = guess::from_simulation(&model, br, s.orbit_dt_s, 20000.0)?;
                let o = solve(&model, br, &g.x, g.period_s, &opts)?;
                let _ = w;
                Ok(Tracker::new(
                    &model,
                    br == Branch::Symmetric,
                    Point {
                        x: o.x0.clone(),
                        period_s: o.period_s,
                    },
                    o.steps,
                )?)
            })
            .collect();
        let mut it = solved.into_iter();
        let trackers = [
            it.next().unwrap()?,
            it.next().unwrap()?,
            it.next().unwrap()?,
        ];
        let p = Hypothesis::BASE.params(&s.params, s.params.pe, s.params.gamma);
        let sim = orbit_numbers(&p, s).ok_or_else(|| {
            FigError::Other("sensitivity: Fig. 1's protocol run did not saturate".into())
        })?;
        let mut src = OrbitSource {
            spec: s.clone(),
            trackers,
            offset_periods: 0.0,
            measured_transition_s: sim.transition_time_s,
            simulated: (
                sim.antisymmetric_period_s,
                sim.position_amplitude_um,
                sim.max_speed_um_s,
            ),
            setup_s: 0.0,
        };
        let model = Model::new(p)?;
        let base = src.trackers[0].base.clone();
        let n = src.trackers[0].converge(&model, &base, true)?;
        let sigma = n.growth_1_s.unwrap_or(f64::NAN);
        src.offset_periods = (sim.transition_time_s - src.log_seed() / sigma) / n.point.period_s;
        src.setup_s = start.elapsed().as_secs_f64();
        Ok(src)
    }

    /// `ln(1 / A_0)` of the scene's antisymmetric seed `A_0`.
    pub(super) fn log_seed(&self) -> f64 {
        (1.0 / self.spec.initial.antisymmetric_amplitude).ln()
    }

    /// The predicted transition time `t_tr = n_* T_s + ln(1/A_0) / σ_as`
    /// (`NaN` unless `σ_as > 0`): the seed grows at the orbit's Floquet
    /// exponent (as the `transition` target shows: slope 163.8 s per e-fold
    /// predicted, 163.7 s simulated), and the offset — the approach to the
    /// symmetric orbit, the projection of the seed on the Floquet mode and
    /// the saturation — is taken as a fixed number `n_*` of symmetric
    /// periods, measured once at the base (so the prediction equals the
    /// measured base transition and scales as a time). The offset's own
    /// parameter dependence beyond `T_s` is neglected: a model assumption,
    /// not a differencing error.
    pub fn transition_time(&self, period_s: f64, sigma: f64) -> f64 {
        if sigma > 0.0 {
            self.offset_periods * period_s + self.log_seed() / sigma
        } else {
            f64::NAN
        }
    }

    /// The base orbit of `w`.
    pub fn base(&self, w: Which) -> &Point {
        &self.trackers[w as usize].base
    }

    /// The tracker of the base orbit `w`.
    pub(super) fn tracker(&self, w: Which) -> &Tracker {
        &self.trackers[w as usize]
    }

    /// The nominal Pe of the orbit `w`.
    pub(super) fn pe_of(&self, w: Which) -> f64 {
        match w {
            Which::Rest => self.spec.rest_pe,
            _ => self.spec.params.pe,
        }
    }

    /// The orbit `w` of `h` from `guess` (with `σ_as` if `growth`).
    pub fn orbit(
        &self,
        h: &Hypothesis,
        w: Which,
        guess: &Point,
        growth: bool,
    ) -> Result<super::orbits::Numbers, FigError> {
        let p = h.params(&self.spec.params, self.pe_of(w), self.spec.params.gamma);
        let model = Model::new(p)?;
        Ok(self.trackers[w as usize].converge(&model, guess, growth)?)
    }

    /// The orbit `w` of `h` by [`solver::orbit::solve`] from a simulated
    /// guess (`None` when the simulation settles on no oscillation of the
    /// class within [`FRESH_T_MAX_S`], or the shooting fails).
    ///
    /// Not attempted where it cannot settle in time: near a supercritical
    /// Hopf point the class's leading HSS growth rate `σ` is small, the
    /// orbit's amplitude mode decays at `2σ` (normal form `ṙ = σr − ℓr³`,
    /// linearised at `r*`), and the guess needs its amplitude settled to
    /// 1e-5 relative ([`guess::from_simulation`]), i.e. about
    /// `ln(1e5) / (2σ)` s; beyond `FRESH_T_MAX_S` (σ < 2.9e-4 1/s) the run
    /// would only spend that time and fail. `σ ≤ 0`: no orbit grows from
    /// the HSS.
    fn solved_orbit(
        &self,
        h: &Hypothesis,
        w: Which,
        growth: bool,
    ) -> Option<super::orbits::Numbers> {
        let s = &self.spec;
        let p = h.params(&s.params, self.pe_of(w), s.params.gamma);
        let model = Model::new(p).ok()?;
        let (br, sym) = if w == Which::Antisymmetric {
            (Branch::Antisymmetric, Symmetry::Antisymmetric)
        } else {
            (Branch::Symmetric, Symmetry::Symmetric)
        };
        let sigma = leading(&modes(&model).ok()?, sym)?.growth_rate_1_s;
        if sigma <= 0.0 || 1e5f64.ln() / (2.0 * sigma) > FRESH_T_MAX_S {
            return None;
        }

        let g = guess::from_simulation(&model, br, s.orbit_dt_s, FRESH_T_MAX_S).ok()?;
        let opts = ShootingOptions {
            dt_s: s.orbit_dt_s,
            ..ShootingOptions::default()
        };
        let o = solve(&model, br, &g.x, g.period_s, &opts).ok()?;
        // The solved orbit's own tracker (its own steps per period and
        // section): Newton from the orbit itself converges at once and
        // yields the observables (and σ_as) as for every other orbit.
        let t = Tracker::new(
            &model,
            br == Branch::Symmetric,
            Point {
                x: o.x0,
                period_s: o.period_s,
            },
            o.steps,
        )
        .ok()?;
        let base = t.base.clone();
        t.converge(&model, &base, growth).ok()
    }

    /// The base orbit `w` as a guess for `h`: `u` scaled by a factor on `L`
    /// (the grid scales with `L`).
    pub fn scaled_guess(&self, h: &Hypothesis, w: Which) -> Point {
        let mut g = self.base(w).clone();
        if let Some((Param::L, f)) = h.scale {
            let n = g.x.len() / 2;
            g.x[..n].iter_mut().for_each(|u| *u *= f);
        }
        g
    }

    /// Key numbers of `h` in `parts`, the orbits from `guesses` (`None`:
    /// the scaled base orbit); returns the orbits found. An orbit is not
    /// sought when the stability part says its class is stable at its Pe
    /// (supercritical Hopf points: no orbit nearby).
    pub fn key_numbers_from(
        &self,
        h: &Hypothesis,
        parts: &[Part],
        guesses: &Orbits,
    ) -> (KeyNumbers, Orbits) {
        let fresh = if h.variant != Variant::Paper {
            Fresh::AfterNewton
        } else {
            Fresh::No
        };
        self.key_numbers_inner(h, parts, guesses, fresh)
    }

    /// [`Self::key_numbers_from`]; with `fresh`, an orbit that Newton does
    /// not find from its guess is solved afresh ([`Self::solved_orbit`]).
    pub(super) fn key_numbers_inner(
        &self,
        h: &Hypothesis,
        parts: &[Part],
        guesses: &Orbits,
        fresh: Fresh,
    ) -> (KeyNumbers, Orbits) {
        let s = &self.spec;
        let mut k = KeyNumbers::empty();
        let mut found: Orbits = [None, None, None];
        if parts.contains(&Part::Stability) {
            stability(s, h, &mut k);
        }
        if parts.contains(&Part::Fig3) {
            fig3(s, h, &mut k);
        }
        for w in Which::ALL {
            if !w.wanted(parts) {
                continue;
            }
            let growth = wants_growth(w, parts);
            let pe_cr = k.get(match w {
                Which::Antisymmetric => "pe_cr_antisymmetric",
                _ => "pe_cr_symmetric",
            });
            if pe_cr.is_finite() && self.pe_of(w) <= pe_cr || pe_cr == f64::INFINITY {
                continue;
            }
            let g = guesses[w as usize]
                .clone()
                .unwrap_or_else(|| self.scaled_guess(h, w));
            let newton = match fresh {
                Fresh::Only => Err(FigError::Other("no Newton from a guess".into())),
                _ => self.orbit(h, w, &g, growth),
            };
            let o = match newton {
                Ok(o) => o,
                // A model variant (or a point where continuation failed)
                // can be far from the base: its orbit from the solver's own
                // simulated guess and shooting.
                Err(_) if fresh != Fresh::No => match self.solved_orbit(h, w, growth) {
                    Some(o) => o,
                    None => continue,
                },
                Err(_) => continue,
            };
            record(self, &mut k, w, &o);
            found[w as usize] = Some(o.point);
        }
        (k, found)
    }
}

/// When an orbit is solved afresh from a simulated approach
/// ([`OrbitSource::solved_orbit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Fresh {
    /// Never.
    No,
    /// When Newton from the guess fails.
    AfterNewton,
    /// At once (Newton from the guess failed already).
    Only,
}

/// The part that asks for orbit `w` alone (with `σ_as` when `parts` ask for it).
pub(super) fn own_part(w: Which, parts: &[Part]) -> Part {
    match w {
        Which::Symmetric if parts.contains(&Part::Symmetric) => Part::Symmetric,
        Which::Symmetric => Part::SymmetricPeriod,
        Which::Rest => Part::Rest,
        Which::Antisymmetric => Part::Orbit,
    }
}

/// Whether `parts` ask for `σ_as` of orbit `w` (a tangent-block map): not
/// when only `T_s` is asked for, never for the antisymmetric orbit.
pub(super) fn wants_growth(w: Which, parts: &[Part]) -> bool {
    match w {
        Which::Symmetric => parts.contains(&Part::Symmetric),
        Which::Rest => true,
        Which::Antisymmetric => false,
    }
}

/// Enter the key numbers of orbit `w` from its converged numbers `o` into
/// `k` (the transition time by `src`'s model).
pub(super) fn record(src: &OrbitSource, k: &mut KeyNumbers, w: Which, o: &super::orbits::Numbers) {
    match w {
        Which::Symmetric => {
            k.set("symmetric_period_s", o.point.period_s);
            if let Some(sg) = o.growth_1_s {
                k.set("antisymmetric_growth_1_s", sg);
                k.set(
                    "transition_time_s",
                    src.transition_time(o.point.period_s, sg),
                );
            }
        }
        Which::Rest => k.set("rest_growth_pe6.5_1_s", o.growth_1_s.unwrap_or(f64::NAN)),
        Which::Antisymmetric => {
            k.set("antisymmetric_period_s", o.point.period_s);
            k.set("position_amplitude_um", o.position_amplitude_um);
            k.set("max_speed_um_s", o.max_speed_um_s);
        }
    }
}
