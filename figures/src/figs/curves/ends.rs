//! Where a torus curve ends between two values of γ of its grid: a
//! codimension-two point, as far as the curve shows it.
//!
//! A torus piece that is not tracked to the next γ, where the whole branch
//! has no torus point of its class either, ends in between. The end is
//! bracketed `[γ_lo, γ_hi]` by [`END_BISECTIONS`] bisections in ln γ, each a
//! tracking from the piece's last point (to the midpoint where it tracks,
//! else the midpoint is the new `γ_hi`), and classified by the piece's last
//! two points. Where the pair's argument `θ` grows towards π, the pair is
//! about to meet −1 and split into two real multipliers: a 1:2 resonance
//! (Kuznetsov, *Elements of Applied Bifurcation Theory*, §9.5), where the
//! torus curve ends on a period-doubling curve. Near it `π − |θ|` vanishes
//! like a square root of the distance in γ (the pair's discriminant is
//! linear in the parameter), so the root of `(π − |θ|)²`, extrapolated
//! linearly in γ through the last two points, estimates where; it is named
//! a 1:2 resonance only where that root lies inside the bracket. Otherwise
//! the end is not classified (the tracking may have failed for its own
//! reasons).
//!
//! **Error estimate.** With refinement, the same bisection runs at the
//! refined resolution (`N + 16`, `dt / 2`) from the refined points of the
//! piece's last grid values of γ (at most two), towards the same next γ; the
//! resonance's error estimate from the resolution is the difference of the
//! two estimates. The extrapolation's own error is not estimated beyond
//! its bracket, which the note gives beside it.

use super::points::{CurveKind, CurveRow, CurveSpec};
use serde::{Deserialize, Serialize};
use solver::stability::Symmetry;
use std::f64::consts::PI;

/// A tracking of a piece (its points, in γ order) to a γ (kg/s), at one
/// resolution: the located point, or why not (`super::chain`'s tracking).
pub type Track<'a> = dyn Fn(&[CurveRow], f64) -> Result<CurveRow, String> + Sync + 'a;

/// Bisections in ln γ of the bracket where a torus curve ends.
pub const END_BISECTIONS: usize = 6;

/// The prefix of a note that gives a codimension-two point of a curve.
pub const CODIM2_NOTE: &str = "codimension two:";

/// Where a torus piece ends (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    /// The orbit whose torus curve it is.
    pub orbit: &'static str,
    /// The class of the torus pair.
    pub class: Symmetry,
    /// Nodes.
    pub n: usize,
    /// Target step (s).
    pub dt_s: f64,
    /// The grid γ the piece was not tracked to (kg/s).
    pub gamma_next: f64,
    /// Largest γ tracked (kg/s).
    pub gamma_lo: f64,
    /// Smallest γ found not tracked (kg/s).
    pub gamma_hi: f64,
    /// Why not at `gamma_hi`.
    pub why: String,
    /// Pe of the torus point at `gamma_lo`.
    pub pe_lo: f64,
    /// `|θ|` of the pair at `gamma_lo` (rad).
    pub arg_lo: f64,
    /// The γ of the point before (kg/s).
    pub gamma_before: f64,
    /// `|θ|` there (rad).
    pub arg_before: f64,
    /// The root of the square-root extrapolation (kg/s), wherever it lies
    /// (NaN where `|θ|` does not grow).
    pub root: f64,
    /// `(γ kg/s, Pe)` of the piece's last points on the grid (two, or one
    /// where the piece has one): the points the refinement starts from.
    pub from: Vec<(f64, f64)>,
}

/// A 1:2 resonance where a torus curve ends, as drawn over the figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Resonance {
    /// The orbit whose torus curve ends there.
    pub orbit: String,
    /// Friction γ (kg/s): the square-root extrapolation's estimate.
    pub gamma_kg_s: f64,
    /// Pe of the last torus point tracked before it.
    pub pe: f64,
    /// `|γ(N, dt) − γ(N + 16, dt / 2)|` (kg/s); `None` where not refined.
    pub gamma_error_kg_s: Option<f64>,
    /// Nodes.
    pub n: usize,
}

impl End {
    /// The 1:2 resonance's γ (kg/s): the extrapolation's root where it lies
    /// in the bracket, else `None`.
    pub fn resonance(&self) -> Option<f64> {
        (self.root >= self.gamma_lo && self.root <= self.gamma_hi).then_some(self.root)
    }

    /// The 1:2 resonance it is, with the refined estimate's difference
    /// where `refined` has one; `None` for an end not classified.
    pub fn resonance_point(&self, refined: Option<&Result<End, String>>) -> Option<Resonance> {
        let g = self.resonance()?;
        let err = match refined {
            Some(Ok(f)) => f.resonance().map(|h| (h - g).abs()),
            _ => None,
        };
        Some(Resonance {
            orbit: self.orbit.to_string(),
            gamma_kg_s: g,
            pe: self.pe_lo,
            gamma_error_kg_s: err,
            n: self.n,
        })
    }

    /// What the end is, in one line (without the refinement).
    fn describe(&self) -> String {
        format!(
            "the torus curve of the {} orbit is tracked to γ = {:.6e} kg/s (Pe {:.4}, N {}, dt {} s) and not to {:.6e} ({}); its pair's argument is {:.4} rad at {:.6e}, {:.4} at {:.6e}",
            self.orbit,
            self.gamma_lo,
            self.pe_lo,
            self.n,
            self.dt_s,
            self.gamma_hi,
            self.why,
            self.arg_lo,
            self.gamma_lo,
            self.arg_before,
            self.gamma_before,
        )
    }

    /// The note: a 1:2 resonance ([`CODIM2_NOTE`]) with its estimate and,
    /// where refined, the refined estimate and their difference; or an end
    /// not classified.
    pub fn note(&self, refined: Option<&Result<End, String>>) -> String {
        let Some(g) = self.resonance() else {
            return format!(
                "{}: its end is not classified (the square-root extrapolation of π − |θ| gives γ {:.4e}, outside the bracket; the tracking may have failed for its own reasons)",
                self.describe(),
                self.root
            );
        };
        let err = match refined {
            None => String::new(),
            Some(Ok(f)) => match f.resonance() {
                Some(h) => format!(
                    "; at N {}, dt {} s: γ ≈ {h:.4e}, so the resolution's error estimate is {:.1e} kg/s (the extrapolation's bracket is {:.1e} wide)",
                    f.n,
                    f.dt_s,
                    (h - g).abs(),
                    self.gamma_hi - self.gamma_lo
                ),
                None => format!(
                    "; at N {}, dt {} s not classified ({}), so its error is unknown",
                    f.n,
                    f.dt_s,
                    f.describe()
                ),
            },
            Some(Err(e)) => {
                format!("; not located at the refined resolution ({e}), so its error is unknown")
            }
        };
        format!(
            "{CODIM2_NOTE} {}: it ends in between at a 1:2 resonance (the pair meets −1), at γ ≈ {g:.4e} kg/s by the square-root extrapolation{err}",
            self.describe()
        )
    }
}

/// Where the torus piece `piece` (its points), not tracked to the grid's
/// `gamma`, ends (module docs), at `n` nodes and step `dt_s`, tracked by
/// `track` at that resolution; `None` where it has fewer than two points at
/// the end or starts at γ = 0.
pub fn torus_end(
    spec: &CurveSpec,
    piece: &[CurveRow],
    gamma: f64,
    (n, dt_s): (usize, f64),
    track: &Track,
) -> Option<End> {
    let from: Vec<(f64, f64)> = piece
        .iter()
        .rev()
        .take(2)
        .rev()
        .map(|r| (r.gamma_kg_s, r.pe))
        .collect();
    let mut rows = piece.to_vec();
    let mut hi = gamma;
    let mut why = String::from("not tracked");
    for _ in 0..END_BISECTIONS {
        let lo = rows.last()?.gamma_kg_s;
        if lo <= 0.0 {
            return None;
        }
        let mid = (lo * hi).sqrt();
        match track(&rows, mid) {
            Ok(r) => rows.push(r),
            Err(e) => (hi, why) = (mid, e),
        }
    }
    let [.., a, b] = rows.as_slice() else {
        return None;
    };
    let lo = b.gamma_kg_s;
    let gap = |r: &CurveRow| (PI - r.multiplier_argument_rad.abs()).powi(2);
    let (ga, gb) = (gap(a), gap(b));
    let root = if ga > gb {
        b.gamma_kg_s + (b.gamma_kg_s - a.gamma_kg_s) * gb / (ga - gb)
    } else {
        f64::NAN
    };
    Some(End {
        orbit: spec.branch.map_or("", |b| b.name()),
        class: b.class,
        n,
        dt_s,
        gamma_next: gamma,
        gamma_lo: lo,
        gamma_hi: hi,
        why,
        pe_lo: b.pe,
        arg_lo: b.multiplier_argument_rad.abs(),
        gamma_before: a.gamma_kg_s,
        arg_before: a.multiplier_argument_rad.abs(),
        root,
        from,
    })
}

/// The end `end` at the refined resolution `(n, dt_s)`: the refined points
/// (`fine`, in the order of `coarse`, all of the curve's points) of the
/// piece's last grid points (`End::from`), bisected towards the same next
/// γ with `track` at that resolution.
pub fn refine_end(
    spec: &CurveSpec,
    end: &End,
    coarse: &[CurveRow],
    fine: &[Result<CurveRow, String>],
    resolution: (usize, f64),
    track: &Track,
) -> Result<End, String> {
    let refined_of = |&(g, pe): &(f64, f64)| -> Result<CurveRow, String> {
        let i = coarse
            .iter()
            .position(|c| {
                c.kind == CurveKind::Torus.name()
                    && c.class == end.class
                    && c.gamma_kg_s == g
                    && c.pe == pe
            })
            .ok_or_else(|| format!("the point at γ {g:e}, Pe {pe} is not on the curve"))?;
        fine[i]
            .clone()
            .map_err(|e| format!("the point at γ {g:e} is not refined: {e}"))
    };
    let rows = end
        .from
        .iter()
        .map(refined_of)
        .collect::<Result<Vec<CurveRow>, String>>()?;
    if rows.is_empty() {
        return Err("no point of the torus curve before it".into());
    }
    torus_end(spec, &rows, end.gamma_next, resolution, track)
        .ok_or_else(|| "no end located".to_string())
}
