//! Bundled DejaVu Sans, registered once with plotters' `ab_glyph` text backend.
//!
//! No system fonts (fontconfig/freetype) are needed: the font bytes are
//! compiled in from the `dejavu` crate.

use std::sync::Once;

use plotters::style::{register_font, FontStyle};

/// Font family name used by every plot in this crate.
pub const FONT: &str = "sans-serif";

static REGISTER: Once = Once::new();

/// Registers DejaVu Sans (normal, bold, oblique, bold-oblique) as the
/// `"sans-serif"` family. Idempotent and thread-safe; every render entry point
/// calls it, so callers rarely need to.
pub fn ensure_fonts() {
    REGISTER.call_once(|| {
        let faces: [(FontStyle, &'static [u8]); 4] = [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
            (FontStyle::Italic, dejavu::sans::oblique()),
        ];
        for (style, bytes) in faces {
            // The bundled TTFs are known-good; a failure here is a build defect.
            if register_font(FONT, style, bytes).is_err() {
                panic!("bundled DejaVu font failed to parse");
            }
        }
    });
}
