//! PNG plots of learned models and of runs (plotters, no GUI).

use std::sync::OnceLock;

use plotters::style::FontStyle;

pub mod dynamics;
pub mod reach;

/// The font family text is drawn in.
pub(crate) const FONT_FAMILY: &str = "sans-serif";
const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
];

/// Registers a font for plotters once per process; false when none is available (plots
/// are then drawn without text).
pub(crate) fn font_available() -> bool {
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(|| {
        for p in FONT_PATHS {
            if let Ok(bytes) = std::fs::read(p) {
                let leaked: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, leaked).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}
