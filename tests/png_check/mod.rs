#![allow(dead_code)] // each test file uses part of it
//! What a plot PNG shows, read back: its size and how many pixels carry a series' colour
//! (a plot that lost a series, or came out blank, fails; a byte count would not).

use std::path::Path;

/// The decoded plot.
pub struct Plot {
    pub image: image::RgbImage,
}

impl Plot {
    pub fn open(path: &Path) -> Plot {
        let image =
            image::open(path).unwrap_or_else(|e| panic!("{}: not a readable PNG: {e}", path.display())).to_rgb8();
        Plot { image }
    }

    pub fn size(&self) -> (u32, u32) {
        self.image.dimensions()
    }

    /// Pixels of exactly this colour.
    pub fn pixels_of(&self, rgb: [u8; 3]) -> usize {
        self.image.pixels().filter(|p| p.0 == rgb).count()
    }

    /// Share of pixels that are not white (the background).
    pub fn inked_share(&self) -> f64 {
        let inked = self.image.pixels().filter(|p| p.0 != [255, 255, 255]).count();
        inked as f64 / (self.image.width() * self.image.height()).max(1) as f64
    }
}
