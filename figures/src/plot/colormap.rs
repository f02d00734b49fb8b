//! Colour maps: viridis (sequential) and a blue–white–red diverging map.

use plotters::style::RGBColor;

/// Matplotlib's `viridis` (van der Walt & Smith, 2015; CC0), sampled from its
/// 256-entry `_viridis_data` table at indices 0, 16, …, 240, 255, then
/// linearly interpolated in RGB. Max deviation from the full table < 1/255·2.
const VIRIDIS: [[f64; 3]; 17] = [
    [0.267004, 0.004874, 0.329415],
    [0.282327, 0.094955, 0.417331],
    [0.278826, 0.175490, 0.483397],
    [0.258965, 0.251537, 0.524736],
    [0.229739, 0.322361, 0.545706],
    [0.199430, 0.387607, 0.554642],
    [0.172719, 0.448791, 0.557885],
    [0.149039, 0.508051, 0.557250],
    [0.127568, 0.566949, 0.550556],
    [0.120638, 0.625828, 0.533488],
    [0.157851, 0.683765, 0.501686],
    [0.246070, 0.738910, 0.452024],
    [0.369214, 0.788888, 0.382914],
    [0.515992, 0.831158, 0.294279],
    [0.678489, 0.863742, 0.189503],
    [0.845561, 0.887322, 0.099702],
    [0.993248, 0.906157, 0.143936],
];

/// Table index (0..=255) of each viridis anchor.
const VIRIDIS_AT: [f64; 17] = [
    0.0, 16.0, 32.0, 48.0, 64.0, 80.0, 96.0, 112.0, 128.0, 144.0, 160.0, 176.0, 192.0, 208.0,
    224.0, 240.0, 255.0,
];

/// ColorBrewer `RdBu` (11 classes), reversed: dark blue (negative) → white
/// (zero) → dark red (positive).
const RDBU_R: [[u8; 3]; 11] = [
    [0x05, 0x30, 0x61],
    [0x21, 0x66, 0xac],
    [0x43, 0x93, 0xc3],
    [0x92, 0xc5, 0xde],
    [0xd1, 0xe5, 0xf0],
    [0xf7, 0xf7, 0xf7],
    [0xfd, 0xdb, 0xc7],
    [0xf4, 0xa5, 0x82],
    [0xd6, 0x60, 0x4d],
    [0xb2, 0x18, 0x2b],
    [0x67, 0x00, 0x1f],
];

/// Colour of non-finite (NaN/inf) cells.
pub const NAN_COLOR: RGBColor = RGBColor(200, 200, 200);

/// A colour map from a scalar to a colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Sequential, perceptually uniform (matplotlib default).
    #[default]
    Viridis,
    /// Diverging blue–white–red; meant for signed fields, with a range
    /// symmetric about 0 (white at 0).
    Diverging,
}

fn to_u8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn lerp3(a: [f64; 3], b: [f64; 3], f: f64) -> [f64; 3] {
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// Viridis at `s` in [0, 1] (clamped).
pub fn viridis(s: f64) -> RGBColor {
    let pos = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    } * 255.0;
    let k = VIRIDIS_AT
        .windows(2)
        .position(|w| pos <= w[1])
        .unwrap_or(VIRIDIS_AT.len() - 2);
    let f = (pos - VIRIDIS_AT[k]) / (VIRIDIS_AT[k + 1] - VIRIDIS_AT[k]);
    let c = lerp3(VIRIDIS[k], VIRIDIS[k + 1], f);
    RGBColor(to_u8(c[0]), to_u8(c[1]), to_u8(c[2]))
}

/// Blue–white–red at `s` in [0, 1] (clamped); `s = 0.5` is white-ish.
pub fn diverging(s: f64) -> RGBColor {
    let s = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let pos = s * (RDBU_R.len() - 1) as f64;
    let k = (pos.floor() as usize).min(RDBU_R.len() - 2);
    let f = pos - k as f64;
    let a = RDBU_R[k].map(|v| v as f64 / 255.0);
    let b = RDBU_R[k + 1].map(|v| v as f64 / 255.0);
    let c = lerp3(a, b, f);
    RGBColor(to_u8(c[0]), to_u8(c[1]), to_u8(c[2]))
}

impl Colormap {
    /// Colour at normalised position `s` in [0, 1].
    pub fn at(self, s: f64) -> RGBColor {
        match self {
            Colormap::Viridis => viridis(s),
            Colormap::Diverging => diverging(s),
        }
    }

    /// Colour of value `z` on the range `[lo, hi]`; NaN → [`NAN_COLOR`].
    pub fn map(self, z: f64, lo: f64, hi: f64) -> RGBColor {
        if !z.is_finite() {
            return NAN_COLOR;
        }
        let span = hi - lo;
        let s = if span > 0.0 { (z - lo) / span } else { 0.5 };
        self.at(s)
    }

    /// Default value range for data with finite extremes `(min, max)`:
    /// the data range for viridis, `±max|z|` for the diverging map.
    pub fn auto_range(self, min: f64, max: f64) -> (f64, f64) {
        let (lo, hi) = match self {
            Colormap::Viridis => (min, max),
            Colormap::Diverging => {
                let m = min.abs().max(max.abs());
                (-m, m)
            }
        };
        if !(lo.is_finite() && hi.is_finite()) {
            (0.0, 1.0)
        } else if hi > lo {
            (lo, hi)
        } else {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.01 };
            (lo - d, hi + d)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_endpoints_match_matplotlib() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84)); // #440154
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37)); // #fde725
                                                          // matplotlib viridis(0.5) = #21918c
        let RGBColor(r, g, b) = viridis(128.0 / 255.0);
        assert!(
            (r as i32 - 0x21).abs() <= 2
                && (g as i32 - 0x91).abs() <= 2
                && (b as i32 - 0x8c).abs() <= 2
        );
    }

    #[test]
    fn diverging_is_symmetric_and_white_at_zero() {
        let (lo, hi) = Colormap::Diverging.auto_range(-0.5, 2.0);
        assert_eq!((lo, hi), (-2.0, 2.0));
        assert_eq!(
            Colormap::Diverging.map(0.0, lo, hi),
            RGBColor(0xf7, 0xf7, 0xf7)
        );
        assert_eq!(Colormap::Viridis.map(f64::NAN, 0.0, 1.0), NAN_COLOR);
    }
}
