//! Is a cell's analysis window stationary? A test on the cached `X(0, t)`
//! and `U(0, t)` of a Fig. 3 run.
//!
//! The window `[t_a, t_b]` is cut into `m` equal sub-windows of length `W`.
//! In each: the half-amplitude `a_k` (half peak-to-peak of `X(0, t)`) and the
//! mean speed `s_k` (mean `|U(0, t)|` over the samples). A cell is
//! **switching** when the first and the last sub-window differ, in `a` or in
//! `s`, by more than
//!
//! ```text
//!   k σ + b,    σ = 1.4826 · median_j |q_j - median(q)|   (robust spread of the m values)
//! ```
//!
//! (`k` = `sigmas`, 5; `m` = `sub_windows`, 5, in `figures/scenes/attractors.toml`).
//!
//! `σ` is the fluctuation level a stationary but irregular signal shows
//! from sub-window to sub-window (the MAD is insensitive to the few
//! sub-windows before or after a switch; for `m = 5` and one changed
//! sub-window it is the spread of the other four). For a stationary normal
//! fluctuation the difference of two sub-windows (sd `√2 σ`) exceeds `5σ`
//! with probability 4e-4; but a MAD of 5 values can be off by a factor ~2,
//! so an irregular cell can still be flagged by chance (the weak point of
//! the test; the flagged cells are listed with their numbers to be judged).
//!
//! `b` bounds what a periodic signal of period `T` can show: a mean over `W = kT + r` differs
//! from the period mean by at most `r·max f / W < T·max|U| / W`, so two
//! sub-window speeds by `2 T max|U| / W`; a half-amplitude from samples `Δt`
//! apart misses an extremum by at most `max|U| Δt / 2`, so two by `max|U| Δt`.
//! `T` is the longest interval between upward crossings of the mean of `X`
//! in the last sub-window (`W` when there are fewer than two: then the speed
//! bound is large and only the amplitude can flag a switch).
//!
//! A change below the floors (`floor_amplitude_um`, `floor_speed_um_s`:
//! Fig. 3's rest amplitude 1e-3 µm and 1e-3 µm/s) is never a switch: a
//! resting cell's round-off (~1e-13) would otherwise pass `kσ + b = 0`.
//!
//! **Drifting, not switching.** A window whose statistics change although
//! the run left the symmetric orbit's level before the window starts (its
//! switch time, below, is earlier) is not a switch between the orbits
//! inside it: an irregular signal whose sub-window statistics drift beyond
//! the test's fluctuation level, or an irregular transient that settles on
//! some other motion inside the window (the last sub-windows then agree).
//! The caller (`super::build`, which knows the orbits) marks it `drifting`
//! instead of `switching`; the report lists its sub-window numbers.
//!
//! **The switch time** ([`switch_time`], the one definition used by the
//! window test and by the Pe 6.5 answer, [`super::pe65`]): the run leaves a
//! level `a_before` (the symmetric orbit's half-amplitude of `X(0, t)` where
//! that orbit was found, else the first sub-window's) for `a_after` (the
//! half-amplitude over the run's last sub-window, `[t_end - W, t_end]`). A
//! switch needs a change by a factor ≥ 2 and by more than the rest floor.
//! Its time is the centre of the first sliding window of length
//! `L = max(2 T, 100 s)` (moved by one sample; `T` the antisymmetric orbit's
//! period where found, else the last sub-window's period estimate) whose
//! half-range passes the midpoint `(a_before + a_after) / 2`: searched from
//! the run's start for a rise; for a fall, after the run first stood above
//! the midpoint.

use serde::{Deserialize, Serialize};

/// Settings of the test (`[transients]` of `figures/scenes/attractors.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Test {
    /// Sub-windows `m` (≥ 3).
    pub sub_windows: usize,
    /// Multiple of the robust spread `σ` a change must exceed.
    pub sigmas: f64,
    /// Changes below this half-amplitude (µm) are not a switch (Fig. 3's rest amplitude).
    pub floor_amplitude_um: f64,
    /// Changes below this mean speed (µm/s) are not a switch.
    pub floor_speed_um_s: f64,
}

/// The test's numbers for one series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stationarity {
    /// Half-amplitude of `X(0, t)` per sub-window (µm).
    pub amplitude_um: Vec<f64>,
    /// Mean `|U(0, t)|` per sub-window (µm/s).
    pub speed_um_s: Vec<f64>,
    /// Robust spread of the half-amplitudes (µm).
    pub sigma_amplitude_um: f64,
    /// Robust spread of the speeds (µm/s).
    pub sigma_speed_um_s: f64,
    /// Periodic-signal bound `b` for the half-amplitudes (µm).
    pub bound_amplitude_um: f64,
    /// Periodic-signal bound `b` for the speeds (µm/s).
    pub bound_speed_um_s: f64,
    /// Longest interval between upward mean crossings of `X` in the last sub-window (s).
    pub period_estimate_s: f64,
    /// First and last sub-window differ beyond `kσ + b`, and the run does
    /// not leave the symmetric orbit's level before the window (the caller
    /// clears it then and sets `drifting`; module docs).
    pub switching: bool,
    /// First and last sub-window differ beyond `kσ + b`, but the run left
    /// the symmetric orbit's level before the window (its switch time is
    /// before the window's start): a drifting, not a switching, window.
    #[serde(default)]
    pub drifting: bool,
    /// The switch time ([`switch_time`], s), filled by the caller (it needs
    /// the orbits); `None` where the run did not switch.
    pub switch_time_s: Option<f64>,
}

impl Stationarity {
    /// A change whose switch time ([`switch_time`], filled in) lies before
    /// the window's start `t_a` (s) is drifting, not switching (module docs).
    pub fn drifting_if_switched_before(&mut self, t_a: f64) {
        if self.switching && self.switch_time_s.is_some_and(|t| t < t_a) {
            self.switching = false;
            self.drifting = true;
        }
    }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let k = s.len();
    if k == 0 {
        return f64::NAN;
    }
    if k % 2 == 1 {
        s[k / 2]
    } else {
        0.5 * (s[k / 2 - 1] + s[k / 2])
    }
}

/// `1.4826 · MAD` (the standard deviation for normal data).
pub fn robust_spread(v: &[f64]) -> f64 {
    let m = median(v);
    let dev: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
    1.4826 * median(&dev)
}

/// Half peak-to-peak of `x`.
pub fn half_range(x: &[f64]) -> f64 {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() {
        0.5 * (hi - lo)
    } else {
        f64::NAN
    }
}

/// Longest interval between upward crossings of the mean of `x` (s); the
/// span of `t` if there are fewer than two crossings.
fn period_estimate(t: &[f64], x: &[f64]) -> f64 {
    let span = t.last().unwrap_or(&0.0) - t.first().unwrap_or(&0.0);
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    let mut ups = Vec::new();
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mean, x[k] - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    if ups.len() < 2 {
        return span;
    }
    ups.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
}

/// The first time (window centre, s) at or after `t_from` where the half
/// range of `x` over a sliding window of `len_s` passes `level` (from below
/// if `rising`, else from above).
pub fn crossing_time(
    t: &[f64],
    x: &[f64],
    t_from: f64,
    len_s: f64,
    level: f64,
    rising: bool,
) -> Option<f64> {
    let a0 = t.iter().position(|&v| v >= t_from)?;
    let mut b = a0;
    for a in a0..t.len() {
        while b < t.len() && t[b] - t[a] < len_s {
            b += 1;
        }
        if b >= t.len() {
            return None;
        }
        let h = half_range(&x[a..=b]);
        if (rising && h >= level) || (!rising && h <= level) {
            return Some(0.5 * (t[a] + t[b]));
        }
    }
    None
}

/// The test on samples `t` (s, increasing, uniform), `x` = `X(0, t)` (µm),
/// `v` = `U(0, t)` (µm/s) over `[t_a, t_b]`. `None` if the window holds
/// fewer than `2 m` samples.
pub fn stationarity(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    t_a: f64,
    t_b: f64,
    test: &Test,
) -> Option<Stationarity> {
    let idx: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= t_a && t[k] <= t_b)
        .collect();
    let m = test.sub_windows.max(3);
    if idx.len() < 2 * m {
        return None;
    }
    let (i0, i1) = (idx[0], idx[idx.len() - 1] + 1);
    let (tw, xw, vw) = (&t[i0..i1], &x[i0..i1], &v[i0..i1]);
    let w = (t_b - t_a) / m as f64;
    let (mut amp, mut spd) = (Vec::new(), Vec::new());
    for k in 0..m {
        let (lo, hi) = (t_a + k as f64 * w, t_a + (k + 1) as f64 * w);
        let sel: Vec<usize> = (0..tw.len())
            .filter(|&j| tw[j] >= lo && (tw[j] < hi || (k + 1 == m && tw[j] <= hi)))
            .collect();
        let xs: Vec<f64> = sel.iter().map(|&j| xw[j]).collect();
        let vs: Vec<f64> = sel.iter().map(|&j| vw[j].abs()).collect();
        amp.push(half_range(&xs));
        spd.push(vs.iter().sum::<f64>() / vs.len().max(1) as f64);
    }
    let dt = if tw.len() > 1 { tw[1] - tw[0] } else { 0.0 };
    let vmax = vw.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let last: Vec<usize> = (0..tw.len()).filter(|&j| tw[j] >= t_b - w).collect();
    let period = period_estimate(
        &last.iter().map(|&j| tw[j]).collect::<Vec<f64>>(),
        &last.iter().map(|&j| xw[j]).collect::<Vec<f64>>(),
    );
    let (sa, ss) = (robust_spread(&amp), robust_spread(&spd));
    let (ba, bs) = (vmax * dt, 2.0 * period * vmax / w);
    let da = (amp[m - 1] - amp[0]).abs();
    let ds = (spd[m - 1] - spd[0]).abs();
    let switching = (da > test.sigmas * sa + ba && da > test.floor_amplitude_um)
        || (ds > test.sigmas * ss + bs && ds > test.floor_speed_um_s);
    Some(Stationarity {
        amplitude_um: amp,
        speed_um_s: spd,
        sigma_amplitude_um: sa,
        sigma_speed_um_s: ss,
        bound_amplitude_um: ba,
        bound_speed_um_s: bs,
        period_estimate_s: period,
        switching,
        drifting: false,
        switch_time_s: None,
    })
}

/// The one switch time of a run (module docs): samples `t` (s), `x` =
/// `X(0, t)` (µm), the level left `a_before_um`, the last sub-window's
/// length `tail_s`, the period `period_s` (s) setting the sliding window
/// `max(2 T, 100 s)`, and the rest floor `floor_um`. `None` when the
/// last sub-window's half-amplitude is within a factor 2 of `a_before_um`
/// (or within the floor of it), or the midpoint is never passed.
pub fn switch_time(
    t: &[f64],
    x: &[f64],
    a_before_um: f64,
    tail_s: f64,
    period_s: f64,
    floor_um: f64,
) -> Option<f64> {
    let t_end = *t.last()?;
    let tail: Vec<f64> = t
        .iter()
        .zip(x)
        .filter(|(s, _)| **s >= t_end - tail_s)
        .map(|(_, v)| *v)
        .collect();
    let a_after = half_range(&tail);
    if !(a_after.is_finite() && a_before_um.is_finite())
        || (a_after - a_before_um).abs() <= floor_um
    {
        return None;
    }
    let rising = a_after >= 2.0 * a_before_um;
    if !rising && a_after > 0.5 * a_before_um {
        return None;
    }
    let len = (2.0 * period_s).max(100.0);
    let level = 0.5 * (a_before_um + a_after);
    if rising {
        return crossing_time(t, x, t[0], len, level, true);
    }
    let above = crossing_time(t, x, t[0], len, level, true)?;
    crossing_time(t, x, above, len, level, false)
}
