//! A borrowed, validated view of an rgb8 camera image (the payload of a
//! `sensor_msgs/Image`): rows of `step` bytes, 3 bytes per pixel, red first.

use super::error::{EncodingName, ImageError};

/// Borrowed rgb8 image. Only [`ImageView::rgb8`] builds one, so every view in the pipeline
/// has a known encoding, non-zero size, `step ≥ 3·width` and `data` long enough for
/// all rows.
#[derive(Debug, Clone, Copy)]
pub struct ImageView<'a> {
    width: u32,
    height: u32,
    step: usize,
    data: &'a [u8],
}

impl<'a> ImageView<'a> {
    /// Validates the fields of a `sensor_msgs/Image`. The encoding must be `rgb8`
    /// (the 8-bit `is_bigendian` flag does not matter). `data` may be longer than
    /// `step·height` (ignored tail); the last row only needs `3·width` bytes.
    pub fn rgb8(encoding: &str, width: u32, height: u32, step: usize, data: &'a [u8]) -> Result<Self, ImageError> {
        if encoding != "rgb8" {
            return Err(ImageError::UnsupportedEncoding { found: EncodingName::new(encoding) });
        }
        if width == 0 || height == 0 {
            return Err(ImageError::Empty { width, height });
        }
        let min_step = (width as usize).checked_mul(3).ok_or(ImageError::SizeOverflow)?;
        if step < min_step {
            return Err(ImageError::StepTooSmall { step, width, min_step });
        }
        let needed = step
            .checked_mul(height as usize - 1)
            .and_then(|n| n.checked_add(min_step))
            .ok_or(ImageError::SizeOverflow)?;
        if data.len() < needed {
            return Err(ImageError::Truncated { len: data.len(), height, step, needed });
        }
        Ok(Self { width, height, step, data })
    }

    /// A tightly packed rgb8 buffer (`step = 3·width`).
    pub fn packed(width: u32, height: u32, data: &'a [u8]) -> Result<Self, ImageError> {
        Self::rgb8("rgb8", width, height, width as usize * 3, data)
    }

    /// Refuses a view whose size is not the one the pipeline was built for.
    pub fn expect_size(&self, width: u32, height: u32) -> Result<(), ImageError> {
        if self.width != width || self.height != height {
            return Err(ImageError::WrongSize {
                width: self.width,
                height: self.height,
                expected_width: width,
                expected_height: height,
            });
        }
        Ok(())
    }

    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }
    #[inline]
    pub fn step(&self) -> usize {
        self.step
    }
    #[inline]
    pub fn data(&self) -> &'a [u8] {
        self.data
    }

    /// The (r, g, b) of pixel (x, y); `None` outside the image.
    #[inline]
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 3]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = y as usize * self.step + x as usize * 3;
        Some([self.data[i], self.data[i + 1], self.data[i + 2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_packed_and_padded_rows() {
        let packed = vec![0u8; 4 * 3 * 2];
        assert!(ImageView::packed(4, 2, &packed).is_ok());
        // padded rows: last row needs no padding
        let padded = vec![0u8; 16 + 12];
        let v = ImageView::rgb8("rgb8", 4, 2, 16, &padded).expect("padded view");
        assert_eq!(v.pixel(3, 1), Some([0, 0, 0]));
        assert_eq!(v.pixel(4, 1), None);
    }

    #[test]
    fn names_each_fault() {
        let d = vec![0u8; 36];
        assert!(matches!(
            ImageView::rgb8("bgr8", 4, 3, 12, &d),
            Err(ImageError::UnsupportedEncoding { found }) if found.as_str() == "bgr8"
        ));
        assert!(matches!(ImageView::rgb8("rgb8", 0, 3, 12, &d), Err(ImageError::Empty { .. })));
        assert!(matches!(ImageView::rgb8("rgb8", 4, 3, 11, &d), Err(ImageError::StepTooSmall { min_step: 12, .. })));
        assert!(matches!(ImageView::rgb8("rgb8", 4, 3, 12, &d[..35]), Err(ImageError::Truncated { needed: 36, .. })));
        assert!(matches!(
            ImageView::rgb8("rgb8", u32::MAX, 3, usize::MAX, &d),
            Err(ImageError::SizeOverflow) | Err(ImageError::StepTooSmall { .. })
        ));
        let long = "a-very-long-encoding-name-that-does-not-fit-ü";
        let e = ImageView::rgb8(long, 4, 3, 12, &d).unwrap_err();
        assert!(e.to_string().contains("a-very-long"));
    }
}
