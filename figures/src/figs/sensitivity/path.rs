//! Orbits continued along one parameter: the elasticities' and the root
//! searches' evaluations.
//!
//! A [`Path`] holds the hypotheses `param × e^x` (one variant) whose orbits
//! are known. Each new point's guess is the linear inter-/extrapolation in
//! `x` from the two nearest points already converged (at two different
//! `x`), or, while the base (`x = 0`) is the only one, the base orbit moved
//! along its tangent ([`Path::with_tangents`]). The orbit is found in three
//! tries, each only when the one before fails:
//!
//! 1. Newton from the guess with the base orbit's tracker (its Jacobian and
//!    section, [`super::orbits::Tracker`]): a few plain period maps. It
//!    reaches changes of about 10 % of a parameter.
//! 2. Continuation from the nearest converged point ([`Path::continued`]):
//!    a tracker *at that point* (its own Jacobian and section, one
//!    tangent-block map), Newton toward the new point; where that fails,
//!    half the way, and so on ([`MAX_SUBSTEPS`] tries in all). Every point
//!    reached becomes the next anchor (a new tracker) and a known point of
//!    the path. The steps per period stay the base orbit's, so the discrete
//!    orbit is the same smooth function of the parameter as in 1.
//! 3. A simulated approach at the point itself ([`guess::from_simulation`],
//!    at most 20000 s, then [`solver::orbit::solve`] with its own steps per
//!    period), as for the model variants.
//!
//! Only then is the orbit reported missing (no stationary oscillation of
//! its class there). None is sought where the linear stability says the
//! class is stable at the orbit's Pe (no orbit nearby).
//!
//! [`guess::from_simulation`]: solver::orbit::guess::from_simulation

use super::hypothesis::{Hypothesis, KeyNumbers, Param, KEYS};
use super::keys::{own_part, record, wants_growth, Fresh, OrbitSource, Orbits, Part, Which};
use super::orbits::{Numbers, Point, Tracker};
use solver::model::Model;

/// Most Newton runs of one continuation between the nearest converged
/// point and a new one ([`Path::continued`]): a failure halves the step, so
/// the last try goes a quarter of the way. Each run keeps its anchor's
/// Jacobian (no refresh: the anchor is the nearest point already). Where
/// the continuation fails at every step the branch usually ends between
/// the two points (it turns back in the parameter), and only the simulated
/// approach can find an orbit there.
pub const MAX_SUBSTEPS: usize = 3;

/// A path of hypotheses `param × e^x` along which orbits are continued
/// (module doc).
pub struct Path<'s> {
    src: &'s OrbitSource,
    param: Param,
    known: Vec<(f64, Orbits)>,
    tangent: Orbits,
}

impl<'s> Path<'s> {
    /// The path of `param` from the base.
    pub fn new(src: &'s OrbitSource, param: Param) -> Self {
        let base = Which::ALL.map(|w| Some(src.base(w).clone()));
        Path {
            src,
            param,
            known: vec![(0.0, base)],
            tangent: [None, None, None],
        }
    }

    /// The path with the base orbits' tangents `dz/dx` ([`Which::ALL`]
    /// order; from [`super::derivatives`]): while the base is the only
    /// point known of an orbit, its guess at `x` is `z_0 + x dz/dx`.
    pub fn with_tangents(mut self, tangent: Orbits) -> Self {
        self.tangent = tangent;
        self
    }

    /// The known converged points of orbit `w`, nearest to `x` first.
    fn nearest(&self, w: Which, x: f64) -> Vec<(f64, &Point)> {
        let mut pts: Vec<(f64, &Point)> = self
            .known
            .iter()
            .filter_map(|(xk, o)| o[w as usize].as_ref().map(|p| (*xk, p)))
            .collect();
        pts.sort_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs()));
        pts
    }

    fn guess(&self, w: Which, x: f64) -> Option<Point> {
        let pts = self.nearest(w, x);
        let (x1, p1) = *pts.first()?;
        // The nearest point at another x (a point evaluated twice is no
        // second point for the line).
        match pts.iter().find(|(xk, _)| *xk != x1) {
            Some((x0, p0)) => Some(p1.towards(p0, (x - x1) / (x0 - x1))),
            None => Some(match &self.tangent[w as usize] {
                Some(t) if x1 == 0.0 => Point {
                    x: p1.x.iter().zip(&t.x).map(|(a, b)| a + x * b).collect(),
                    period_s: p1.period_s + x * t.period_s,
                },
                _ => p1.clone(),
            }),
        }
    }

    /// The model of orbit `w` at `x`.
    fn model(&self, w: Which, x: f64) -> Option<Model> {
        let s = &self.src.spec;
        let h = Hypothesis::scaled(self.param, x.exp());
        Model::new(h.params(&s.params, self.src.pe_of(w), s.params.gamma)).ok()
    }

    /// Orbit `w` at `x` by continuation from the nearest converged point
    /// (try 2 of the module doc), with `σ_as` if `growth`. Every
    /// intermediate point reached is added to the path.
    fn continued(&mut self, w: Which, x: f64, growth: bool) -> Option<Numbers> {
        let src = self.src;
        let (symmetric, steps) = (src.tracker(w).symmetric, src.tracker(w).steps);
        let mut xa = self.nearest(w, x).first()?.0;
        // The anchor: the base's own tracker at the base, else a new one.
        let mut own: Option<Tracker> = None;
        if xa != 0.0 {
            let pa = self.nearest(w, x).first()?.1.clone();
            own = Some(Tracker::new(&self.model(w, xa)?, symmetric, pa, steps).ok()?);
        }
        // From the base, its tracker has just failed on the whole way.
        let mut frac: f64 = if xa == 0.0 { 0.5 } else { 1.0 };
        for _ in 0..MAX_SUBSTEPS {
            let xn = if frac == 1.0 { x } else { xa + frac * (x - xa) };
            let model = self.model(w, xn)?;
            let guess = self.guess(w, xn)?;
            let anchor = own.as_ref().unwrap_or(src.tracker(w));
            match anchor.converge_refreshing(&model, &guess, growth && frac == 1.0, 0) {
                Ok(o) if frac == 1.0 => return Some(o),
                Ok(o) => {
                    let mut found: Orbits = [None, None, None];
                    found[w as usize] = Some(o.point.clone());
                    self.known.push((xn, found));
                    own = Some(Tracker::new(&model, symmetric, o.point, steps).ok()?);
                    xa = xn;
                    frac = 1.0;
                }
                Err(_) => frac *= 0.5,
            }
        }
        None
    }

    /// Key numbers at `x = ln f` in `parts` (orbits continued along the path).
    pub fn eval(&mut self, x: f64, parts: &[Part]) -> KeyNumbers {
        let h = Hypothesis::scaled(self.param, x.exp());
        let mut guesses: Orbits = [None, None, None];
        for w in Which::ALL {
            if w.wanted(parts) {
                guesses[w as usize] = self.guess(w, x);
            }
        }
        let (mut k, mut found) = self.src.key_numbers_from(&h, parts, &guesses);
        for w in Which::ALL {
            if !w.wanted(parts) || found[w as usize].is_some() {
                continue;
            }
            if !self.known.iter().any(|(_, o)| o[w as usize].is_some()) {
                continue;
            }
            let stab_says_none = {
                let key = if w == Which::Antisymmetric {
                    "pe_cr_antisymmetric"
                } else {
                    "pe_cr_symmetric"
                };
                let v = k.get(key);
                v == f64::INFINITY || (v.is_finite() && self.src.pe_of(w) <= v)
            };
            if stab_says_none {
                continue;
            }
            if let Some(o) = self.continued(w, x, wants_growth(w, parts)) {
                record(self.src, &mut k, w, &o);
                found[w as usize] = Some(o.point);
                continue;
            }
            // A simulated approach to the orbit at this parameter set and
            // shooting, then the tracker's map from there.
            let own = own_part(w, parts);
            let (k2, f2) = self
                .src
                .key_numbers_inner(&h, &[own], &[None, None, None], Fresh::Only);
            if f2[w as usize].is_some() {
                for (i, key) in KEYS.iter().enumerate() {
                    if k2.values[i].is_finite() {
                        k.set(key, k2.values[i]);
                    }
                }
                found[w as usize] = f2[w as usize].clone();
            }
        }
        self.known.push((x, found));
        k
    }
}
