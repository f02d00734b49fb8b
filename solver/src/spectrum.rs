//! Fourier-mode classification of a trajectory: the number `K` of *excited
//! Fourier modes* of the droplet position (the paper's Fig. 3 criterion).
//!
//! The paper says only "we decompose the position over time data in frequency
//! components and use the number of excited Fourier modes K". This module
//! fixes a precise, a-priori definition. Given a uniformly sampled signal
//! `y_n = y(t_0 + n Δt)`, `n = 0 .. M-1` (the caller has already discarded
//! the transient, e.g. with [`excited_modes_after`]):
//!
//! 1. **Does it move?** The amplitude `A = (max y - min y) / 2` over the
//!    window. If `A < rest_amplitude_um` (default `1e-3` µm, i.e. `8e-6 L`
//!    at `L = 125 µm`) the signal is *at rest*: `K = 0`, no spectrum needed.
//! 2. **Taper.** The periodic Hann window `h_n = (1 - cos(2π n / M)) / 2` is
//!    applied after subtracting the Hann-weighted mean
//!    `ȳ = Σ h_n y_n / Σ h_n`, so that the windowed signal has no DC part
//!    (bins 0 and ±1 of a constant vanish exactly).
//! 3. **Spectrum.** The one-sided power spectrum of the tapered signal,
//!    computed by an exact length-`M` DFT (no zero padding):
//!    `P_k = (c_k |X_k| / Σ h_n)^2` at `f_k = k / (M Δt)`, `k = 0 .. ⌊M/2⌋`,
//!    with `c_k = 2` for `0 < k < M/2` and 1 otherwise. A sine of amplitude
//!    `a` centred on a bin has `P_k = a²` (units: those of `y`, squared).
//!    The bin spacing is `δf = 1 / (M Δt)`.
//! 4. **Threshold.** A bin is *excited* if `P_k >= relative_power_threshold ·
//!    max_{k >= 1} P_k` (default `1e-3`, i.e. −30 dB, chosen a priori just
//!    above the Hann window's highest side lobe, −31.5 dB = `7.0e-4`, so a
//!    single tone can never count as more than one mode).
//! 5. **Modes.** A *mode* is a local maximum of `P_k` over `k >= 1`
//!    (`P_k > P_{k-1}` and `P_k >= P_{k+1}`) that is excited. Candidates
//!    are accepted from the strongest down; a candidate closer than
//!    `resolution_bins · δf` to an accepted mode is dropped. The default
//!    `resolution_bins = 2` is the half-width of the Hann main lobe, i.e. the
//!    spectral resolution of the tapered DFT: two tones closer than `2 δf`
//!    cannot be told apart.
//! 6. `K` = the number of accepted modes. The *dominant period* is
//!    `1 / f*` with `f*` the strongest mode's frequency refined by a
//!    parabola through `ln P` at the peak bin and its two neighbours (exact
//!    for a Gaussian, accurate to ~1e-2 δf for Hann).
//!
//! The classes of the paper then follow as: `K = 0` non-moving,
//! `1 <= K <= 4` regular, `K >= 5` irregular (see [`Motion`]).
//!
//! The DFT of arbitrary length `M` is realfft's real-to-complex FFT
//! (`O(M log M)` for every `M`); a signal is at least [`MIN_SAMPLES`] long.

use crate::error::{Error, Result};
use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fewest samples [`excited_modes`] accepts.
pub const MIN_SAMPLES: usize = 16;

/// The a-priori thresholds of the classifier (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// A bin is excited if its power is at least this fraction of the
    /// strongest bin's power (dimensionless; default `1e-3`).
    pub relative_power_threshold: f64,
    /// Below this half peak-to-peak amplitude (µm) the signal is at rest,
    /// `K = 0` (default `1e-3` µm).
    pub rest_amplitude_um: f64,
    /// Two modes must be more than this many bins apart (default 2, the
    /// Hann main-lobe half-width).
    pub resolution_bins: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            relative_power_threshold: 1e-3,
            rest_amplitude_um: 1e-3,
            resolution_bins: 2.0,
        }
    }
}

/// One excited mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Bin index `k` of the local maximum.
    pub bin: usize,
    /// Frequency `k / (M Δt)` of the bin (Hz).
    pub frequency_hz: f64,
    /// Power relative to the strongest bin (dimensionless, `<= 1`).
    pub relative_power: f64,
}

/// The one-sided power spectrum of a Hann-tapered signal (module docs, 2–3).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies `f_k = k / (M Δt)` (Hz), `k = 0 .. ⌊M/2⌋`.
    pub frequency_hz: Vec<f64>,
    /// Power `P_k` (units of the signal, squared).
    pub power: Vec<f64>,
    /// Bin spacing `1 / (M Δt)` (Hz).
    pub bin_hz: f64,
}

/// Broad class of motion from `K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// `K = 0`: the position is at rest.
    Rest,
    /// `1 <= K <= 4`.
    Regular,
    /// `K >= 5`.
    Irregular,
}

impl Motion {
    /// The paper's grouping of `K`.
    pub fn of_k(k: usize) -> Motion {
        match k {
            0 => Motion::Rest,
            1..=4 => Motion::Regular,
            _ => Motion::Irregular,
        }
    }
}

/// Result of [`excited_modes`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Modes {
    /// Number of excited Fourier modes `K`.
    pub k: usize,
    /// The excited modes, strongest first (empty when at rest).
    pub peaks: Vec<Peak>,
    /// Half peak-to-peak amplitude of the signal over the window (µm).
    pub amplitude_um: f64,
    /// Whether the amplitude reaches `rest_amplitude_um`.
    pub moving: bool,
    /// Period of the strongest mode (s), refined by log-parabolic
    /// interpolation; `None` at rest.
    pub dominant_period_s: Option<f64>,
    /// Bin spacing `1 / (M Δt)` (Hz).
    pub bin_hz: f64,
    /// Number of samples `M` analysed.
    pub samples: usize,
}

impl Modes {
    /// The paper's grouping of `K`.
    pub fn motion(&self) -> Motion {
        Motion::of_k(self.k)
    }
}

/// `X_k = Σ_n x_n e^{-2πi kn/M}`, `k = 0 .. ⌊M/2⌋`, of a real signal of any
/// length `M` (realfft's real-to-complex transform on rustfft, which picks
/// mixed-radix, Rader or Bluestein by the factors of `M`; `O(M log M)`).
fn dft_real(mut x: Vec<f64>) -> Result<Vec<Complex<f64>>> {
    let r2c = RealFftPlanner::<f64>::new().plan_fft_forward(x.len());
    let mut out = r2c.make_output_vec();
    r2c.process(&mut x, &mut out)
        .map_err(|e| Error::Invalid(format!("FFT of {} samples: {e}", x.len())))?;
    Ok(out)
}

/// The one-sided power spectrum of `y` sampled every `sample_s` seconds,
/// Hann-tapered after removing the Hann-weighted mean (module docs, 2–3).
pub fn power_spectrum(y: &[f64], sample_s: f64) -> Result<Spectrum> {
    let m = y.len();
    if m < MIN_SAMPLES {
        return Err(Error::Invalid(format!(
            "spectrum needs at least {MIN_SAMPLES} samples, got {m}"
        )));
    }
    if !(sample_s.is_finite() && sample_s > 0.0) {
        return Err(Error::InvalidParameter {
            field: "sample_s",
            value: sample_s.to_string(),
            reason: "must be positive and finite",
        });
    }
    if let Some(bad) = y.iter().find(|v| !v.is_finite()) {
        return Err(Error::Invalid(format!("non-finite sample {bad} in signal")));
    }
    let h: Vec<f64> = (0..m)
        .map(|n| 0.5 * (1.0 - (2.0 * PI * n as f64 / m as f64).cos()))
        .collect();
    let hsum: f64 = h.iter().sum();
    let mean = h.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / hsum;
    let xw: Vec<f64> = h.iter().zip(y).map(|(a, b)| a * (b - mean)).collect();
    let x = dft_real(xw)?;
    let half = m / 2;
    let bin_hz = 1.0 / (m as f64 * sample_s);
    let power = (0..=half)
        .map(|k| {
            let ck = if k == 0 || 2 * k == m { 1.0 } else { 2.0 };
            let a = ck / hsum;
            a * a * x[k].norm_sqr()
        })
        .collect();
    Ok(Spectrum {
        frequency_hz: (0..=half).map(|k| k as f64 * bin_hz).collect(),
        power,
        bin_hz,
    })
}

/// The excited modes of a spectrum under `criteria` (module docs, 4–5),
/// strongest first. Ignores `rest_amplitude_um`.
pub fn spectral_peaks(s: &Spectrum, criteria: &Criteria) -> Vec<Peak> {
    let p = &s.power;
    let top = p.iter().skip(1).cloned().fold(0.0, f64::max);
    if top <= 0.0 || p.len() < 3 {
        return Vec::new();
    }
    let thr = criteria.relative_power_threshold * top;
    let last = p.len() - 1;
    let mut cand: Vec<usize> = (1..=last)
        .filter(|&k| {
            p[k] >= thr && p[k] > p[k - 1] && (k == last || p[k] >= p[k + 1]) && p[k] > 0.0
        })
        .collect();
    // Strongest first; ties broken by the lower frequency (deterministic).
    cand.sort_by(|&a, &b| p[b].total_cmp(&p[a]).then(a.cmp(&b)));
    let mut out: Vec<Peak> = Vec::new();
    for k in cand {
        let far = out
            .iter()
            .all(|q| (q.bin as f64 - k as f64).abs() > criteria.resolution_bins);
        if far {
            out.push(Peak {
                bin: k,
                frequency_hz: s.frequency_hz[k],
                relative_power: p[k] / top,
            });
        }
    }
    out
}

/// Frequency of the peak at `bin`, refined by a parabola through `ln P`
/// at `bin - 1, bin, bin + 1` (Hz).
pub fn refined_frequency(s: &Spectrum, bin: usize) -> f64 {
    let p = &s.power;
    if bin == 0 || bin + 1 >= p.len() || p[bin - 1] <= 0.0 || p[bin + 1] <= 0.0 {
        return s.frequency_hz[bin];
    }
    let (a, b, c) = (p[bin - 1].ln(), p[bin].ln(), p[bin + 1].ln());
    let den = a - 2.0 * b + c;
    let delta = if den < 0.0 {
        (0.5 * (a - c) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    (bin as f64 + delta) * s.bin_hz
}

/// `K` and the dominant period of `y` (µm) sampled every `sample_s` (s),
/// by the definition in the module docs.
pub fn excited_modes(y: &[f64], sample_s: f64, criteria: &Criteria) -> Result<Modes> {
    let m = y.len();
    if m < MIN_SAMPLES {
        return Err(Error::Invalid(format!(
            "mode analysis needs at least {MIN_SAMPLES} samples, got {m}"
        )));
    }
    let hi = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let lo = y.iter().cloned().fold(f64::INFINITY, f64::min);
    let amplitude_um = 0.5 * (hi - lo);
    let bin_hz = 1.0 / (m as f64 * sample_s);
    if !amplitude_um.is_finite() {
        return Err(Error::Invalid("non-finite signal".into()));
    }
    if amplitude_um < criteria.rest_amplitude_um {
        return Ok(Modes {
            k: 0,
            peaks: Vec::new(),
            amplitude_um,
            moving: false,
            dominant_period_s: None,
            bin_hz,
            samples: m,
        });
    }
    let s = power_spectrum(y, sample_s)?;
    let peaks = spectral_peaks(&s, criteria);
    let dominant_period_s = peaks.first().map(|p| 1.0 / refined_frequency(&s, p.bin));
    Ok(Modes {
        k: peaks.len(),
        peaks,
        amplitude_um,
        moving: true,
        dominant_period_s,
        bin_hz,
        samples: m,
    })
}

/// [`excited_modes`] of the samples with `t_s >= t_cut_s` of a uniformly
/// sampled series `(t_s, y)`. Errors if the kept samples are not uniform
/// (relative spacing error above 1e-6).
pub fn excited_modes_after(
    t_s: &[f64],
    y: &[f64],
    t_cut_s: f64,
    criteria: &Criteria,
) -> Result<Modes> {
    if t_s.len() != y.len() {
        return Err(Error::Invalid(format!(
            "time ({}) and signal ({}) lengths differ",
            t_s.len(),
            y.len()
        )));
    }
    let first = t_s.iter().position(|&t| t >= t_cut_s).unwrap_or(t_s.len());
    let (t, y) = (&t_s[first..], &y[first..]);
    if t.len() < MIN_SAMPLES {
        return Err(Error::Invalid(format!(
            "only {} samples after the cut at {t_cut_s} s",
            t.len()
        )));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if t.windows(2).any(|w| ((w[1] - w[0]) - dt).abs() > 1e-6 * dt) {
        return Err(Error::Invalid("samples are not uniformly spaced".into()));
    }
    excited_modes(y, dt, criteria)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The FFT against the DFT's definition, summed directly, at lengths
    /// that are a power of two, prime, and composite. Bound: each of the
    /// `M` terms carries a relative rounding error of a few ulp and the
    /// inputs are `O(1)`, so the direct sum is good to `~M ε` and the FFT to
    /// `~ε log M`; `1e-12 M` is far above both and far below any error that
    /// would change a bin's power at the classifier's `1e-3` threshold.
    #[test]
    fn fft_matches_direct_dft() {
        for n in [16usize, 17, 30, 101, 1024, 2000] {
            let x: Vec<f64> = (0..n).map(|i| ((i * i) as f64 * 0.37).sin()).collect();
            let fast = dft_real(x.clone()).unwrap();
            assert_eq!(fast.len(), n / 2 + 1);
            for (k, xk) in fast.iter().enumerate() {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, v) in x.iter().enumerate() {
                    let a = -2.0 * PI * (k * j % n) as f64 / n as f64;
                    re += v * a.cos();
                    im += v * a.sin();
                }
                let tol = 1e-12 * n as f64;
                assert!((xk.re - re).abs() < tol, "n={n} k={k}");
                assert!((xk.im - im).abs() < tol, "n={n} k={k}");
            }
        }
    }

    #[test]
    fn bin_centred_sine_has_power_a_squared() {
        let m = 1000;
        let y: Vec<f64> = (0..m)
            .map(|n| 3.0 * (2.0 * PI * 50.0 * n as f64 / m as f64).sin())
            .collect();
        let s = power_spectrum(&y, 0.5).unwrap();
        assert!((s.power[50] - 9.0).abs() < 1e-9, "{}", s.power[50]);
        let modes = excited_modes(&y, 0.5, &Criteria::default()).unwrap();
        assert_eq!(modes.k, 1);
        assert!((modes.dominant_period_s.unwrap() - 10.0).abs() < 1e-9);
    }
}
