//! A curve of orbit events traced in γ: the events of a whole branch at
//! the first γ of the grid that has any ([`points_at`]), each then tracked
//! to the next γ by `solver::orbit::continuation::track_event` (from the
//! event's orbit, a short march along the branch watching only that
//! event), with the Pe shift and the orbit (state and period) predicted by
//! a secant in ln γ through the piece's last two points.
//!
//! A piece ends where tracking fails (no such event within the march, an
//! event of another kind, or a fold of the other orientation: the march met
//! a neighbouring turn of a snaking branch). At such a γ the whole branch
//! is continued once more, and its events that no surviving piece already
//! holds start new pieces; so an event lost by tracking is found again,
//! and a curve that truly ends (the event leaves the branch between two
//! γ: a codimension-two point) ends there with a note. Events that appear
//! between two values of γ while every piece tracks (a new pair of folds)
//! are found only at the next whole branch: `whole_every` sets a whole
//! branch at least every that many γ, a check of the tracked points as well
//! (a tracked point and the whole branch's agree to their error estimates).
//!
//! A curve may hold several kinds of crossing of one branch (the symmetric
//! orbit's torus and period-doubling points): one whole branch locates them
//! all, each classified by its multiplier, and each piece tracks its own
//! kind. γ = 0, the paper's frictionless case, is off the logarithmic grid:
//! it is the tracing's last step, from the smallest positive γ
//! ([`at_zero`]).

use super::ends::{refine_end, torus_end, End, Resonance};
use super::points::{
    crossing_kind, curve_options, points_at, refine_rows, refined, CurveKind, CurveRow, CurveSpec,
};
use super::read::kind_of;
use crate::figs::common::FigError;
use rayon::prelude::*;
use solver::orbit::continuation::{track_event, Seed, TrackOptions, CROSSING_TOL_PE};
use solver::Params;

/// Arclength `h` behind the predicted point the tracking march starts at
/// (the continuation's metric: state coordinates, `T / T_ref`, Pe).
const TRACK_H: f64 = 0.1;

/// Steps of a tracking march past its start.
const TRACK_POINTS: usize = 12;

/// Half-width of the tracking march's Pe window around the predicted Pe.
const TRACK_PE_WINDOW: f64 = 1.0;

/// The tracking settings of a curve at step `dt_s` (s): the curve's
/// continuation settings, at most `TRACK_POINTS` steps, `h` = `TRACK_H`,
/// a Pe window of ± `TRACK_PE_WINDOW`.
pub fn track_options(dt_s: f64) -> TrackOptions {
    TrackOptions {
        continuation: solver::orbit::continuation::ContinuationOptions {
            max_points: TRACK_POINTS,
            ..curve_options(dt_s)
        },
        h: TRACK_H,
        pe_window: TRACK_PE_WINDOW,
    }
}

/// A piece of a curve: its points, in γ order.
struct Piece {
    rows: Vec<CurveRow>,
}

impl Piece {
    /// The secant fraction `(ln γ − ln γ_b) / (ln γ_b − ln γ_a)` to `gamma`
    /// through the last two points `a`, `b` (`None` with one point).
    fn secant(&self, gamma: f64) -> Option<f64> {
        match self.rows.as_slice() {
            [.., a, b] if a.gamma_kg_s > 0.0 => {
                let (la, lb) = (a.gamma_kg_s.ln(), b.gamma_kg_s.ln());
                Some((gamma.ln() - lb) / (lb - la))
            }
            _ => None,
        }
    }

    /// The Pe shift to `gamma` predicted by the secant in ln γ through the
    /// last two points (0 with one point).
    fn predicted_shift(&self, gamma: f64) -> f64 {
        match (self.secant(gamma), self.rows.as_slice()) {
            (Some(r), [.., a, b]) => r * (b.pe - a.pe),
            _ => 0.0,
        }
    }

    /// The seed the tracking to `gamma` starts from: the last point's, with
    /// its orbit (state and period) extrapolated by the same secant in ln γ
    /// where the point before it has a seed too (same N; the two orbits'
    /// phases agree, each tracked point's phase condition being relative to
    /// the seed it came from). Pe is the last point's: its shift is
    /// [`Self::predicted_shift`].
    fn predicted_seed(&self, gamma: f64) -> Option<Seed> {
        let b = self.rows.last()?.seed.as_ref()?;
        let (Some(r), [.., a, _]) = (self.secant(gamma), self.rows.as_slice()) else {
            return Some(b.clone());
        };
        match a.seed.as_ref() {
            Some(a) if a.x0.len() == b.x0.len() => Some(Seed {
                x0: b
                    .x0
                    .iter()
                    .zip(&a.x0)
                    .map(|(q, p)| q + r * (q - p))
                    .collect(),
                period_s: b.period_s + r * (b.period_s - a.period_s),
                ..b.clone()
            }),
            _ => Some(b.clone()),
        }
    }
}

/// Whether two rows are the same event (kind, class, fold orientation, and
/// Pe within their error estimates plus 1e-6).
fn same_event(a: &CurveRow, b: &CurveRow) -> bool {
    a.kind == b.kind
        && a.class == b.class
        && a.maximum == b.maximum
        && (a.pe - b.pe).abs() <= a.pe_error + b.pe_error + 1e-6
}

/// Track the piece's last point to `gamma`; where that fails, through the
/// geometric mean of the two γ first (the tracking's corrector starts from
/// the seed's orbit, so a shorter step in γ starts it closer), up to
/// `halvings` times. Points at the intermediate γ are not kept.
fn track_halving(
    spec: &CurveSpec,
    piece: &Piece,
    gamma: f64,
    n: usize,
    dt_s: f64,
    halvings: usize,
) -> Result<CurveRow, String> {
    let first = track(spec, piece, gamma, n, dt_s);
    let Err(e) = first else { return first };
    let g0 = piece.rows.last().map_or(0.0, |l| l.gamma_kg_s);
    if halvings == 0 || g0 <= 0.0 {
        return Err(e);
    }
    let mid = (g0 * gamma).sqrt();
    let r = track_halving(spec, piece, mid, n, dt_s, halvings - 1)
        .map_err(|m| format!("{e}; through γ = {mid:e}: {m}"))?;
    let mut rows = piece.rows.clone();
    rows.push(r);
    track_halving(spec, &Piece { rows }, gamma, n, dt_s, halvings - 1)
        .map_err(|m| format!("{e}; from γ = {mid:e}: {m}"))
}

/// Most halvings of a γ step ([`track_halving`]).
const TRACK_HALVINGS: usize = 2;

/// [`track`] as a function of a piece's points, at `n` nodes and step
/// `dt_s` (s): what [`super::ends`] bisects with.
fn tracker(
    spec: &CurveSpec,
    n: usize,
    dt_s: f64,
) -> impl Fn(&[CurveRow], f64) -> Result<CurveRow, String> + Sync + '_ {
    move |rows: &[CurveRow], gamma: f64| {
        let piece = Piece {
            rows: rows.to_vec(),
        };
        track(spec, &piece, gamma, n, dt_s)
    }
}

/// Track the piece's last point to `gamma`: the located point, or why not.
fn track(
    spec: &CurveSpec,
    piece: &Piece,
    gamma: f64,
    n: usize,
    dt_s: f64,
) -> Result<CurveRow, String> {
    let last = piece.rows.last().ok_or("the piece has no point")?;
    let kind = kind_of(last.kind).ok_or("the point has no kind")?;
    let seed = piece.predicted_seed(gamma).ok_or("the point has no seed")?;
    follow(
        spec,
        kind,
        &seed,
        gamma,
        n,
        dt_s,
        piece.predicted_shift(gamma),
    )
}

/// The event of `seed`, a point of kind `kind` (its orbit, at another γ or
/// carried to `n` nodes), followed to `gamma` at `n` nodes and step `dt_s`
/// (s), with the predicted Pe shift `shift`: the located point (the same
/// kind of event, and for a fold the same orientation, `track_event`), or
/// why not.
fn follow(
    spec: &CurveSpec,
    kind: CurveKind,
    seed: &Seed,
    gamma: f64,
    n: usize,
    dt_s: f64,
    shift: f64,
) -> Result<CurveRow, String> {
    let branch = spec.branch.ok_or("a Hopf curve is not tracked")?;
    let base = Params {
        gamma,
        n,
        ..Params::default()
    };
    let opts = track_options(dt_s);
    let run = track_event(&base, branch, seed, shift, &opts).map_err(|e| e.to_string())?;
    if kind == CurveKind::Fold {
        Ok(CurveRow::of_fold(branch, gamma, n, dt_s, &run.folds[0]))
    } else {
        let c = &run.crossings[0];
        if c.pe_error > CROSSING_TOL_PE {
            return Err(format!(
                "the crossing met near Pe {:.6} is not bracketed by |μ| − 1 (its place known to {:.2e} only)",
                c.pe, c.pe_error
            ));
        }
        if crossing_kind(c) != Some(kind) {
            return Err(format!(
                "the first crossing met (Pe {:.6}, argument {:.4} rad) is not a {}",
                c.pe,
                c.argument_rad,
                kind.name()
            ));
        }
        Ok(CurveRow::of_crossing(kind, branch, gamma, n, dt_s, c))
    }
}

/// The point `row` at the refined resolution `(n, dt_s)`: its seed carried
/// to `n` nodes (`Seed::resampled`, exact for a finer grid) and the event
/// followed from there at the same γ, as a γ step is followed; the located
/// point, or why not.
pub fn refine_point(
    spec: &CurveSpec,
    row: &CurveRow,
    n: usize,
    dt_s: f64,
) -> Result<CurveRow, String> {
    let seed = row.seed.as_ref().ok_or("the point has no seed")?;
    let to = Params {
        gamma: row.gamma_kg_s,
        n,
        ..Params::default()
    };
    let seed = seed.resampled(&to).map_err(|e| e.to_string())?;
    let kind = kind_of(row.kind).ok_or("the point has no kind")?;
    follow(spec, kind, &seed, row.gamma_kg_s, n, dt_s, 0.0)
}

/// Every point of `spec`'s orbit curve over its γ grid (γ > 0, ascending)
/// at `n` nodes and step `dt_s`, traced by tracking (module docs), with a
/// whole branch at least every `whole_every` γ; and the notes.
pub fn chain_rows(
    spec: &CurveSpec,
    gammas: &[f64],
    n: usize,
    dt_s: f64,
    whole_every: usize,
) -> (Vec<CurveRow>, Vec<String>, Vec<End>) {
    let in_range = |pe: f64| pe >= spec.pe_min && pe <= spec.pe_max;
    let mut ends: Vec<End> = Vec::new();
    let mut done: Vec<Piece> = Vec::new();
    let mut active: Vec<Piece> = Vec::new();
    let mut notes = Vec::new();
    let mut since_whole = usize::MAX;
    for &g in gammas {
        let mut survivors: Vec<Piece> = Vec::new();
        let mut lost = false;
        // Torus pieces not tracked to `g`: where the whole branch at `g`
        // has no torus point of their class either, the curve ends between.
        let mut lost_tori: Vec<Piece> = Vec::new();
        for mut p in std::mem::take(&mut active) {
            match track_halving(spec, &p, g, n, dt_s, TRACK_HALVINGS) {
                Ok(r) if in_range(r.pe) => {
                    if survivors
                        .iter()
                        .any(|q| q.rows.last().is_some_and(|l| same_event(l, &r)))
                    {
                        notes.push(format!(
                            "γ = {g:e} kg/s, N {n}: two pieces of the {} curve met at Pe {:.6}; one ends",
                            r.kind,
                            r.pe
                        ));
                        done.push(p);
                        lost = true;
                    } else {
                        p.rows.push(r);
                        survivors.push(p);
                    }
                }
                Ok(r) => {
                    notes.push(format!(
                        "γ = {g:e} kg/s, N {n}: the {} point tracked from Pe {:.6} left the range at Pe {:.6}",
                        r.kind,
                        p.rows.last().map_or(f64::NAN, |l| l.pe),
                        r.pe
                    ));
                    done.push(p);
                    lost = true;
                }
                Err(e) => {
                    notes.push(format!(
                        "γ = {g:e} kg/s, N {n}: the {} point at Pe {:.6} (γ = {:e}) not tracked: {e}",
                        p.rows.last().map_or("", |l| l.kind),
                        p.rows.last().map_or(f64::NAN, |l| l.pe),
                        p.rows.last().map_or(f64::NAN, |l| l.gamma_kg_s),
                    ));
                    if p.rows
                        .last()
                        .is_some_and(|l| l.kind == CurveKind::Torus.name())
                    {
                        lost_tori.push(Piece {
                            rows: p.rows.clone(),
                        });
                    }
                    done.push(p);
                    lost = true;
                }
            }
        }
        let whole = survivors.is_empty() || lost || since_whole + 1 >= whole_every;
        if whole {
            since_whole = 0;
            let (rows, more) = points_at(spec, g, n, dt_s);
            notes.extend(more);
            for p in &lost_tori {
                let class = p.rows.last().map(|l| l.class);
                let again = rows
                    .iter()
                    .any(|r| r.kind == CurveKind::Torus.name() && Some(r.class) == class);
                if !again {
                    let t = tracker(spec, n, dt_s);
                    ends.extend(torus_end(spec, &p.rows, g, (n, dt_s), &t));
                }
            }
            for r in rows {
                let held = survivors
                    .iter()
                    .find(|q| q.rows.last().is_some_and(|l| same_event(l, &r)));
                match held {
                    Some(q) => {
                        let t = q.rows.last().map_or(f64::NAN, |l| l.pe);
                        notes.push(format!(
                            "γ = {g:e} kg/s, N {n}: {} at Pe {:.8} tracked, {:.8} on the whole branch",
                            r.kind,
                            t,
                            r.pe
                        ));
                    }
                    None => survivors.push(Piece { rows: vec![r] }),
                }
            }
        } else {
            since_whole += 1;
        }
        active = survivors;
    }
    done.extend(active);
    let mut rows: Vec<CurveRow> = done.into_iter().flat_map(|p| p.rows).collect();
    rows.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
    (rows, notes, ends)
}

/// The points of `spec`'s curve at `n` nodes and step `dt_s` (s), the
/// notes and where its torus curves end ([`super::ends`]), on the current
/// rayon pool. Hopf points: each γ on its own, in
/// parallel. Orbit events: the positive γ traced by [`chain_rows`] (a whole
/// branch at least every `whole_every` γ), then γ = 0 by [`at_zero`].
pub fn trace(
    spec: &CurveSpec,
    n: usize,
    dt_s: f64,
    whole_every: usize,
) -> (Vec<CurveRow>, Vec<String>, Vec<End>) {
    if spec.branch.is_none() {
        let per: Vec<(Vec<CurveRow>, Vec<String>)> = spec
            .gammas
            .par_iter()
            .map(|&g| points_at(spec, g, n, dt_s))
            .collect();
        let (mut r, mut m) = (Vec::new(), Vec::new());
        for (a, b) in per {
            r.extend(a);
            m.extend(b);
        }
        return (r, m, Vec::new());
    }
    let positive: Vec<f64> = spec.gammas.iter().copied().filter(|&g| g > 0.0).collect();
    let (mut r, mut m, ends) = chain_rows(spec, &positive, n, dt_s, whole_every);
    if spec.gammas.contains(&0.0) {
        let (r0, m0) = at_zero(spec, &r, positive.first().copied(), n, dt_s);
        r.extend(r0);
        m.extend(m0);
    }
    (r, m, ends)
}

/// The points at γ = 0 of a curve traced over the positive γ (`rows`,
/// smallest γ `first`): each point at `first` followed to γ = 0 from its
/// own orbit, without a predicted shift (the last step of the tracing in
/// γ, towards 0); where one is not followed, or `first` has no point, the
/// whole branch at γ = 0, whose events that no followed point holds are
/// kept too. So an event at γ = 0 is missed only if it is absent at
/// `first` and the tracking to 0 succeeds for every other point (with
/// Fig. 3's `first` = 1e-9 kg/s, the events move by about 1e-5 in Pe
/// between the two).
fn at_zero(
    spec: &CurveSpec,
    rows: &[CurveRow],
    first: Option<f64>,
    n: usize,
    dt_s: f64,
) -> (Vec<CurveRow>, Vec<String>) {
    let from: Vec<&CurveRow> = rows
        .iter()
        .filter(|r| Some(r.gamma_kg_s) == first)
        .collect();
    let followed: Vec<Result<CurveRow, String>> = from
        .par_iter()
        .map(|r| {
            let kind = kind_of(r.kind).ok_or("the point has no kind")?;
            let seed = r.seed.as_ref().ok_or("the point has no seed")?;
            follow(spec, kind, seed, 0.0, n, dt_s, 0.0)
        })
        .collect();
    let (mut out, mut notes) = (Vec::new(), Vec::new());
    let mut whole = from.is_empty();
    for (r, f) in from.iter().zip(followed) {
        match f {
            Ok(f) => out.push(f),
            Err(e) => {
                notes.push(format!(
                    "γ = 0 kg/s, N {n}: the {} point at Pe {:.6} (γ = {:e}) not tracked: {e}",
                    r.kind, r.pe, r.gamma_kg_s
                ));
                whole = true;
            }
        }
    }
    if whole {
        let (more, m) = points_at(spec, 0.0, n, dt_s);
        notes.extend(m);
        for r in more {
            if !out.iter().any(|q| same_event(q, &r)) {
                out.push(r);
            }
        }
    }
    (out, notes)
}

/// Every point of `spec`'s curve at its resolution ([`trace`]) and, with
/// `refine`, each point's error estimate `pe_error = |Pe(N, dt) − Pe(N + 16,
/// dt / 2)|`, on the current rayon pool; sorted by γ then Pe, and the notes.
///
/// An orbit event is refined where it is: [`refine_point`] follows it from
/// its own seed to the refined resolution at the same γ, so each coarse
/// point is paired with the refined point of the same event by
/// construction, and the refined resolution pays for one short march a
/// point, not for a curve of its own. A point whose refinement fails (no
/// such event within the march: it moved by more than the march covers, or
/// is not there at the finer resolution) has no error estimate: its
/// `pe_error` is NaN, with a note. Hopf points are cheap at any
/// resolution: the refined grid is traced whole and each point paired with
/// its twin of the same class ([`refine_rows`]).
pub fn refined_trace(spec: &CurveSpec, whole_every: usize) -> Traced {
    let (mut rows, mut notes, ends) = trace(spec, spec.n, spec.dt_s, whole_every);
    let mut resonances = Vec::new();
    if !spec.refine {
        notes.extend(ends.iter().map(|e| e.note(None)));
        resonances.extend(ends.iter().filter_map(|e| e.resonance_point(None)));
    } else {
        let (n2, dt2) = refined(spec.n, spec.dt_s);
        if spec.branch.is_none() {
            let (fine, fnotes, _) = trace(spec, n2, dt2, whole_every);
            notes.extend(fnotes);
            refine_rows(&mut rows, &fine, &mut notes);
        } else {
            let fine: Vec<Result<CurveRow, String>> = rows
                .par_iter()
                .map(|r| refine_point(spec, r, n2, dt2))
                .collect();
            // A classified end is bisected again at the refined resolution
            // from the refined points before it (`ends::refine_end`).
            let refined_ends: Vec<Option<Result<End, String>>> = ends
                .par_iter()
                .map(|e| {
                    e.resonance().map(|_| {
                        refine_end(spec, e, &rows, &fine, (n2, dt2), &tracker(spec, n2, dt2))
                    })
                })
                .collect();
            for (e, f) in ends.iter().zip(&refined_ends) {
                notes.push(e.note(f.as_ref()));
                resonances.extend(e.resonance_point(f.as_ref()));
            }
            for (r, f) in rows.iter_mut().zip(fine) {
                match f {
                    Ok(f) => r.pe_error = (r.pe - f.pe).abs(),
                    Err(e) => {
                        notes.push(format!(
                            "γ = {:e} kg/s: the {} point at Pe {:.6} not refined to N {n2}, dt {dt2}: {e}; its error is unknown (NaN)",
                            r.gamma_kg_s, r.kind, r.pe
                        ));
                        r.pe_error = f64::NAN;
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
    Traced {
        rows,
        notes,
        resonances,
    }
}

/// A traced curve: its points, the notes of its tracing, and the 1:2
/// resonances where its torus curves end ([`super::ends`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Traced {
    /// The points, sorted by γ then Pe.
    pub rows: Vec<CurveRow>,
    /// The notes.
    pub notes: Vec<String>,
    /// The 1:2 resonances.
    pub resonances: Vec<Resonance>,
}

/// Every point of the curve, the notes and the resonances
/// ([`refined_trace`]) over `spec.jobs` threads.
pub fn curve_rows(spec: &CurveSpec, whole_every: usize) -> Result<Traced, FigError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(spec.jobs)
        .build()
        .map_err(|e| FigError::Other(e.to_string()))?;
    Ok(pool.install(|| refined_trace(spec, whole_every)))
}
