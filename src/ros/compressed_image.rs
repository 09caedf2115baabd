//! `sensor_msgs/CompressedImage` as image_transport's `compressed` plugin writes it: a
//! lossless PNG (or a JPEG) of the raw image, `format` = `"<raw encoding>; png compressed
//! <colour order>"` (`jpeg` for a JPEG; `bgr8` for colour images, whose file holds the pixels
//! in RGB order as OpenCV's encoder writes them, `mono8` for grey ones). A 320×240 `rgb8`
//! frame is 230 400 B raw, over Fast DDS's default 212 992 B socket buffer; its PNG is a
//! fraction of that.

use thiserror::Error;

use crate::msgs::sensor_msgs::{CompressedImage, Image};

/// Why an image could not be compressed or decompressed.
#[derive(Debug, Error, PartialEq)]
pub enum CompressedImageError {
    #[error("encoding '{0}' is not supported (rgb8, bgr8, mono8)")]
    UnsupportedEncoding(String),
    #[error("format '{0}' is not a PNG compressed image of image_transport (\"<encoding>; png compressed <order>\")")]
    UnsupportedFormat(String),
    #[error("image {width}×{height}, step {step}: {len} data bytes (expected {expected})")]
    Shape { width: u32, height: u32, step: u32, len: usize, expected: usize },
    #[error("PNG: {0}")]
    Png(String),
    #[error("JPEG: {0}")]
    Jpeg(String),
    #[error("the compressed image declares {width}×{height} pixels, more than the {max_width}×{max_height} this node decodes (refused before decoding)")]
    TooLarge { width: u32, height: u32, max_width: u32, max_height: u32 },
}

/// The largest image a decoder may make. A compressed frame's header says how big the image
/// is, and a few bytes can declare any size (a 74-byte PNG declaring 100 000 × 100 000 pixels
/// would take 30 GB): a frame declaring more than this is refused before a pixel is allocated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecodeLimits {
    pub max_width: u32,
    pub max_height: u32,
}

impl DecodeLimits {
    /// Room for frames up to twice the expected size along each side (a node that knows its
    /// camera's image size).
    pub fn for_expected(width: u32, height: u32) -> Self {
        DecodeLimits { max_width: width.saturating_mul(2).max(1), max_height: height.saturating_mul(2).max(1) }
    }

    fn check(&self, width: u32, height: u32) -> Result<(), CompressedImageError> {
        if width > self.max_width || height > self.max_height {
            return Err(CompressedImageError::TooLarge {
                width,
                height,
                max_width: self.max_width,
                max_height: self.max_height,
            });
        }
        Ok(())
    }
}

impl Default for DecodeLimits {
    /// 4096 × 4096 (64 MB of colour pixels), for readers that do not know the camera.
    fn default() -> Self {
        DecodeLimits { max_width: 4096, max_height: 4096 }
    }
}

/// How `icub_sim` compresses its frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Codec {
    /// Lossless.
    Png,
    /// Lossy, quality 1–100.
    Jpeg { quality: u8 },
}

impl Codec {
    /// `png`, or `jpeg` with `quality` (clamped to 1–100).
    pub fn parse(name: &str, quality: i64) -> Result<Self, CompressedImageError> {
        match name {
            "png" => Ok(Codec::Png),
            "jpeg" => Ok(Codec::Jpeg { quality: quality.clamp(1, 100) as u8 }),
            other => Err(CompressedImageError::UnsupportedFormat(other.into())),
        }
    }
}

/// The `CompressedImage` of `image` with `codec`.
pub fn compress(image: &Image, codec: Codec) -> Result<CompressedImage, CompressedImageError> {
    match codec {
        Codec::Png => compress_png(image),
        Codec::Jpeg { quality } => compress_jpeg(image, quality),
    }
}

/// The raw `Image` of a PNG or JPEG `CompressedImage`, no larger than `limits`.
pub fn decompress(compressed: &CompressedImage, limits: DecodeLimits) -> Result<Image, CompressedImageError> {
    if split_format(&compressed.format).1.starts_with("jpeg") {
        decompress_jpeg(compressed, limits)
    } else {
        decompress_png(compressed, limits)
    }
}

/// `format`'s raw encoding (if named) and the compression part.
fn split_format(format: &str) -> (Option<&str>, &str) {
    let format = format.trim();
    match format.split_once(';') {
        Some((enc, rest)) => (Some(enc.trim()), rest.trim()),
        None => (None, format),
    }
}

/// The JPEG `CompressedImage` of `image` (same header) at `quality`.
pub fn compress_jpeg(image: &Image, quality: u8) -> Result<CompressedImage, CompressedImageError> {
    let n = channels(&image.encoding)?;
    let pixels = rgb_rows(image, n)?;
    let mut data = Vec::with_capacity(pixels.len() / 8);
    let colour = if n == 3 { jpeg_codec::ColorType::Rgb8 } else { jpeg_codec::ColorType::L8 };
    jpeg_codec::codecs::jpeg::JpegEncoder::new_with_quality(&mut data, quality.clamp(1, 100))
        .encode(&pixels, image.width, image.height, colour)
        .map_err(|e| CompressedImageError::Jpeg(e.to_string()))?;
    Ok(compressed_message(image, "jpeg", n, data))
}

/// The raw `Image` of a JPEG `CompressedImage` (`rgb8` unless `format` names `bgr8` or `mono8`).
pub fn decompress_jpeg(compressed: &CompressedImage, limits: DecodeLimits) -> Result<Image, CompressedImageError> {
    let (encoding, kind) = split_format(&compressed.format);
    if !kind.starts_with("jpeg") {
        return Err(CompressedImageError::UnsupportedFormat(compressed.format.clone()));
    }
    let jpeg_error = |e: jpeg_codec::ImageError| CompressedImageError::Jpeg(e.to_string());
    let reader = || {
        jpeg_codec::io::Reader::with_format(std::io::Cursor::new(&compressed.data[..]), jpeg_codec::ImageFormat::Jpeg)
    };
    // the header alone first: the declared size
    let (w, h) = reader().into_dimensions().map_err(jpeg_error)?;
    limits.check(w, h)?;
    let mut decoder = reader();
    let mut bounds = jpeg_codec::io::Limits::default();
    bounds.max_image_width = Some(limits.max_width);
    bounds.max_image_height = Some(limits.max_height);
    decoder.limits(bounds);
    let decoded = decoder.decode().map_err(jpeg_error)?;
    let encoding = encoding.unwrap_or("rgb8").to_string();
    let (w, h) = (decoded.width(), decoded.height());
    let grey = encoding == "mono8";
    let pixels = if grey { decoded.to_luma8().into_raw() } else { decoded.to_rgb8().into_raw() };
    let data = in_encoding(pixels, grey, &encoding, &compressed.format)?;
    let n = channels(&encoding)? as u32;
    Ok(Image { header: compressed.header.clone(), height: h, width: w, encoding, is_bigendian: 0, step: w * n, data })
}

/// Bytes per pixel of the encodings this transport carries.
fn channels(encoding: &str) -> Result<usize, CompressedImageError> {
    match encoding {
        "rgb8" | "bgr8" => Ok(3),
        "mono8" => Ok(1),
        other => Err(CompressedImageError::UnsupportedEncoding(other.into())),
    }
}

/// The raw image's rows without padding, colour as RGB (the PNG's order).
fn rgb_rows(image: &Image, n: usize) -> Result<Vec<u8>, CompressedImageError> {
    let (w, h) = (image.width as usize, image.height as usize);
    let step = image.step as usize;
    let needed = if h == 0 { 0 } else { step * (h - 1) + w * n };
    if step < w * n || image.data.len() < needed {
        return Err(CompressedImageError::Shape {
            width: image.width,
            height: image.height,
            step: image.step,
            len: image.data.len(),
            expected: needed,
        });
    }
    let mut out = Vec::with_capacity(w * h * n);
    for r in 0..h {
        let row = &image.data[r * step..r * step + w * n];
        if image.encoding == "bgr8" {
            out.extend(row.chunks_exact(3).flat_map(|p| [p[2], p[1], p[0]]));
        } else {
            out.extend_from_slice(row);
        }
    }
    Ok(out)
}

/// The PNG `CompressedImage` of `image` (same header), compressed with the `png` crate's
/// fast setting.
pub fn compress_png(image: &Image) -> Result<CompressedImage, CompressedImageError> {
    let n = channels(&image.encoding)?;
    let pixels = rgb_rows(image, n)?;
    let mut data = Vec::with_capacity(pixels.len() / 4);
    {
        let mut encoder = png::Encoder::new(&mut data, image.width, image.height);
        encoder.set_color(if n == 3 { png::ColorType::Rgb } else { png::ColorType::Grayscale });
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        let png_error = |e: png::EncodingError| CompressedImageError::Png(e.to_string());
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(&pixels).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
    }
    Ok(compressed_message(image, "png", n, data))
}

/// `data` (a `kind` file of `image`'s `n`-channel pixels) with image_transport's `format`.
fn compressed_message(image: &Image, kind: &str, n: usize, data: Vec<u8>) -> CompressedImage {
    let order = if n == 3 { "bgr8" } else { "mono8" };
    CompressedImage {
        header: image.header.clone(),
        format: format!("{}; {kind} compressed {order}", image.encoding),
        data,
    }
}

/// Decoded pixels (RGB, or grey if `grey`) in `encoding`; `format` names the message in the error.
fn in_encoding(pixels: Vec<u8>, grey: bool, encoding: &str, format: &str) -> Result<Vec<u8>, CompressedImageError> {
    match (encoding, grey) {
        ("rgb8", false) | ("mono8", true) => Ok(pixels),
        ("bgr8", false) => Ok(pixels.chunks_exact(3).flat_map(|p| [p[2], p[1], p[0]]).collect()),
        _ => Err(CompressedImageError::UnsupportedFormat(format.into())),
    }
}

/// The raw `Image` of a PNG `CompressedImage` in the encoding its `format` names (a bare
/// `"png"` decodes to `rgb8` or `mono8`), `step` = width × channels.
pub fn decompress_png(compressed: &CompressedImage, limits: DecodeLimits) -> Result<Image, CompressedImageError> {
    let (encoding, kind) = split_format(&compressed.format);
    if !kind.starts_with("png") {
        return Err(CompressedImageError::UnsupportedFormat(compressed.format.clone()));
    }
    let png_error = |e: png::DecodingError| CompressedImageError::Png(e.to_string());
    let mut decoder = png::Decoder::new(std::io::Cursor::new(&compressed.data[..]));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(png_error)?;
    limits.check(reader.info().width, reader.info().height)?;
    let size = reader.output_buffer_size().ok_or_else(|| CompressedImageError::Png("image too large".into()))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(png_error)?;
    buf.truncate(info.buffer_size());
    let rgb = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
        png::ColorType::Grayscale => buf,
        png::ColorType::GrayscaleAlpha => buf.chunks_exact(2).map(|p| p[0]).collect(),
        png::ColorType::Indexed => return Err(CompressedImageError::Png("palette left after expansion".into())),
    };
    let grey = matches!(info.color_type, png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha);
    let encoding = encoding.map(str::to_string).unwrap_or_else(|| if grey { "mono8" } else { "rgb8" }.into());
    let data = in_encoding(rgb, grey, &encoding, &compressed.format)?;
    let n = channels(&encoding)?;
    Ok(Image {
        header: compressed.header.clone(),
        height: info.height,
        width: info.width,
        encoding,
        is_bigendian: 0,
        step: info.width * n as u32,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gradient(encoding: &str, width: u32, height: u32, pad: u32) -> Image {
        let n = channels(encoding).unwrap() as u32;
        let step = width * n + pad;
        let data = (0..step * height).map(|i| ((i * 7) % 251) as u8).collect();
        Image { height, width, encoding: encoding.into(), step, data, ..Default::default() }
    }

    /// The pixels without the row padding.
    fn pixels(image: &Image) -> Vec<u8> {
        let n = channels(&image.encoding).unwrap();
        (0..image.height as usize)
            .flat_map(|r| {
                let s = r * image.step as usize;
                image.data[s..s + image.width as usize * n].to_vec()
            })
            .collect()
    }

    #[test]
    fn every_pixel_comes_back_in_its_encoding() {
        for (encoding, pad) in [("rgb8", 0), ("bgr8", 2), ("mono8", 3)] {
            let image = gradient(encoding, 32, 24, pad);
            let c = compress_png(&image).unwrap();
            assert!(c.format.starts_with(&format!("{encoding}; png compressed")), "{}", c.format);
            let back = decompress_png(&c, DecodeLimits::default()).unwrap();
            assert_eq!((back.width, back.height, back.encoding.as_str()), (32, 24, encoding));
            assert_eq!(pixels(&back), pixels(&image), "{encoding}");
        }
    }

    #[test]
    fn a_jpeg_comes_back_close_in_its_encoding_and_smaller() {
        // smooth content, as a camera frame: JPEG's error stays small
        let (w, h) = (64u32, 48u32);
        let data = (0..h).flat_map(|r| (0..w).flat_map(move |c| [(c * 3) as u8, (r * 4) as u8, 128u8])).collect();
        let image = Image { height: h, width: w, encoding: "rgb8".into(), step: w * 3, data, ..Default::default() };
        let c = compress(&image, Codec::parse("jpeg", 90).unwrap()).unwrap();
        assert!(c.format.starts_with("rgb8; jpeg compressed"), "{}", c.format);
        assert!(c.data.len() < image.data.len() / 3, "{} bytes", c.data.len());
        let back = decompress(&c, DecodeLimits::default()).unwrap();
        assert_eq!((back.width, back.height, back.encoding.as_str()), (w, h, "rgb8"));
        let worst = back.data.iter().zip(&image.data).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(worst <= 16, "largest channel error {worst}");
    }

    #[test]
    fn a_bgr_image_is_written_in_rgb_order_as_opencv_writes_it() {
        let image = Image {
            height: 1,
            width: 1,
            encoding: "bgr8".into(),
            step: 3,
            data: vec![10, 20, 30],
            ..Default::default()
        };
        let c = compress_png(&image).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&c.data[..])).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        assert_eq!(&buf[..3], &[30, 20, 10]);
    }

    #[test]
    fn bad_images_and_formats_are_refused_with_what_is_wrong() {
        let mut short = gradient("rgb8", 8, 8, 0);
        short.data.truncate(100);
        assert!(matches!(compress_png(&short), Err(CompressedImageError::Shape { len: 100, .. })));
        let yuv = Image { encoding: "yuv422".into(), ..gradient("rgb8", 4, 4, 0) };
        assert_eq!(compress_png(&yuv), Err(CompressedImageError::UnsupportedEncoding("yuv422".into())));
        let jpeg = CompressedImage { format: "rgb8; jpeg compressed bgr8".into(), ..Default::default() };
        assert!(matches!(
            decompress_png(&jpeg, DecodeLimits::default()),
            Err(CompressedImageError::UnsupportedFormat(_))
        ));
        assert!(
            matches!(decompress(&jpeg, DecodeLimits::default()), Err(CompressedImageError::Jpeg(_))),
            "an empty JPEG"
        );
        let tiff = CompressedImage { format: "rgb8; tiff compressed bgr8".into(), ..Default::default() };
        assert!(matches!(decompress(&tiff, DecodeLimits::default()), Err(CompressedImageError::UnsupportedFormat(_))));
        assert!(Codec::parse("webp", 90).is_err());
        let garbage =
            CompressedImage { format: "rgb8; png compressed bgr8".into(), data: vec![1, 2, 3], ..Default::default() };
        assert!(matches!(decompress_png(&garbage, DecodeLimits::default()), Err(CompressedImageError::Png(_))));
    }

    /// A PNG of `width` × `height` colour pixels whose one data chunk holds nothing (an
    /// empty zlib stream).
    fn png_header(width: u32, height: u32) -> CompressedImage {
        let mut data = Vec::new();
        let mut encoder = png::Encoder::new(&mut data, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().unwrap();
        writer.write_chunk(png::chunk::IDAT, &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]).unwrap();
        drop(writer);
        CompressedImage { format: "rgb8; png compressed rgb8".into(), data, ..Default::default() }
    }

    /// A JPEG start of frame declaring `width` × `height` grey pixels, and no image.
    fn jpeg_header(width: u16, height: u16) -> CompressedImage {
        let [h0, h1] = height.to_be_bytes();
        let [w0, w1] = width.to_be_bytes();
        let data = vec![0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x0B, 0x08, h0, h1, w0, w1, 0x01, 0x01, 0x11, 0x00, 0xFF, 0xD9];
        CompressedImage { format: "mono8; jpeg compressed mono8".into(), data, ..Default::default() }
    }

    #[test]
    fn a_frame_declaring_more_pixels_than_the_limits_is_refused_before_decoding() {
        let limits = DecodeLimits::for_expected(320, 240);
        // the confirmed crash: 100 000 × 100 000 declared in a few bytes
        let bomb = png_header(100_000, 100_000);
        assert!(bomb.data.len() < 100, "{} bytes", bomb.data.len());
        let err = decompress(&bomb, limits).unwrap_err();
        assert!(
            matches!(
                err,
                CompressedImageError::TooLarge { width: 100_000, height: 100_000, max_width: 640, max_height: 480 }
            ),
            "{err}"
        );
        assert!(matches!(decompress(&png_header(641, 10), limits), Err(CompressedImageError::TooLarge { .. })));
        // within the limits, the missing pixel data is an ordinary decoding error
        assert!(matches!(decompress(&png_header(640, 480), limits), Err(CompressedImageError::Png(_))));
        let jpeg = decompress(&jpeg_header(60_000, 60_000), limits).unwrap_err();
        assert!(matches!(jpeg, CompressedImageError::TooLarge { width: 60_000, height: 60_000, .. }), "{jpeg}");
        // the default limits still refuse the bomb
        assert!(matches!(decompress(&bomb, DecodeLimits::default()), Err(CompressedImageError::TooLarge { .. })));
    }
}
