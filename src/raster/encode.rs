//! Image files for canvases: PNG (8/16-bit gray or RGB, with or without alpha) with the `png`
//! crate, TIFF (every model and depth, CMYK and float included) with the `tiff` crate, and PNG
//! backgrounds decoded into a canvas. Bytes in, bytes out: the CLI writes them.
//!
//! Both formats carry the canvas dpi. A float canvas written as PNG is rounded to 16 bits.
//! Alpha is straight (unassociated), as the canvas stores it.

use std::io::Cursor;

use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::{Rational, TiffEncoder};
use tiff::tags::{PhotometricInterpretation, ResolutionUnit, SampleFormat, Tag};

use super::canvas::{BitDepth, Canvas, CanvasSpec, ColorModel, Sample, Samples};
use crate::error::{BristleError, Result};

/// Largest PNG background accepted for decoding, bytes of decoded pixels.
const MAX_DECODED_BYTES: usize = 1 << 30;

/// Image file formats for canvases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Tiff,
}

impl ImageFormat {
    /// The format named by a file name's extension: `.png`, `.tif` or `.tiff` (any case).
    pub fn from_path(path: &str) -> Result<Self> {
        let ext = path.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase()).unwrap_or_default();
        match ext.as_str() {
            "png" => Ok(ImageFormat::Png),
            "tif" | "tiff" => Ok(ImageFormat::Tiff),
            _ => Err(BristleError::usage(
                "raster output must end in .png, .tif or .tiff".to_string(),
            )
            .in_file(path)),
        }
    }
}

impl Canvas {
    /// The canvas in `format` (see [`Canvas::encode_png`], [`Canvas::encode_tiff`]).
    pub fn encode(&self, format: ImageFormat) -> Result<Vec<u8>> {
        match format {
            ImageFormat::Png => self.encode_png(),
            ImageFormat::Tiff => self.encode_tiff(),
        }
    }

    /// The canvas as PNG: 8-bit canvases as 8-bit, 16-bit and float ones as 16-bit.
    /// CMYK cannot be stored in PNG: use [`Canvas::encode_tiff`].
    pub fn encode_png(&self) -> Result<Vec<u8>> {
        let spec = &self.spec;
        let color = match (spec.color_model, spec.alpha) {
            (ColorModel::Gray, false) => png::ColorType::Grayscale,
            (ColorModel::Gray, true) => png::ColorType::GrayscaleAlpha,
            (ColorModel::Rgb, false) => png::ColorType::Rgb,
            (ColorModel::Rgb, true) => png::ColorType::Rgba,
            (ColorModel::Cmyk, _) => {
                return Err(BristleError::usage("PNG cannot hold CMYK; write TIFF (.tif) instead"))
            }
        };
        let data: Vec<u8> = match &self.samples {
            Samples::U8(v) => v.clone(),
            Samples::U16(v) => v.iter().flat_map(|s| s.to_be_bytes()).collect(),
            Samples::F32(v) => v.iter().flat_map(|&f| u16::from_f32(f).to_be_bytes()).collect(),
        };
        let depth = match spec.bit_depth {
            BitDepth::U8 => png::BitDepth::Eight,
            BitDepth::U16 | BitDepth::F32 => png::BitDepth::Sixteen,
        };
        let mut out = Vec::new();
        let fail = |e: png::EncodingError| BristleError::internal(format!("PNG encoding: {e}"));
        {
            let mut enc = png::Encoder::new(&mut out, spec.size_px[0], spec.size_px[1]);
            enc.set_color(color);
            enc.set_depth(depth);
            let ppm = (spec.dpi / 0.0254).round() as u32;
            enc.set_pixel_dims(Some(png::PixelDimensions {
                xppu: ppm,
                yppu: ppm,
                unit: png::Unit::Meter,
            }));
            let mut writer = enc.write_header().map_err(fail)?;
            writer.write_image_data(&data).map_err(fail)?;
            writer.finish().map_err(fail)?;
        }
        Ok(out)
    }

    /// The canvas as a Deflate-compressed TIFF in its own model and depth (float as IEEE
    /// 32-bit samples), alpha as an unassociated extra sample, with the dpi.
    pub fn encode_tiff(&self) -> Result<Vec<u8>> {
        use ColorModel::*;
        let (w, h) = (self.spec.size_px[0], self.spec.size_px[1]);
        let dpi = self.spec.dpi;
        let alpha = self.spec.alpha;
        let mut out = Cursor::new(Vec::new());
        let result = match (&self.samples, self.spec.color_model, alpha) {
            (Samples::U8(v), Gray, false) => {
                write_tiff::<colortype::Gray8>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U8(v), Gray, true) => write_tiff::<GrayA8>(&mut out, w, h, dpi, true, v),
            (Samples::U8(v), Rgb, false) => {
                write_tiff::<colortype::RGB8>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U8(v), Rgb, true) => {
                write_tiff::<colortype::RGBA8>(&mut out, w, h, dpi, true, v)
            }
            (Samples::U8(v), Cmyk, false) => {
                write_tiff::<colortype::CMYK8>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U8(v), Cmyk, true) => write_tiff::<CmykA8>(&mut out, w, h, dpi, true, v),
            (Samples::U16(v), Gray, false) => {
                write_tiff::<colortype::Gray16>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U16(v), Gray, true) => write_tiff::<GrayA16>(&mut out, w, h, dpi, true, v),
            (Samples::U16(v), Rgb, false) => {
                write_tiff::<colortype::RGB16>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U16(v), Rgb, true) => {
                write_tiff::<colortype::RGBA16>(&mut out, w, h, dpi, true, v)
            }
            (Samples::U16(v), Cmyk, false) => {
                write_tiff::<colortype::CMYK16>(&mut out, w, h, dpi, false, v)
            }
            (Samples::U16(v), Cmyk, true) => write_tiff::<CmykA16>(&mut out, w, h, dpi, true, v),
            (Samples::F32(v), Gray, false) => {
                write_tiff::<colortype::Gray32Float>(&mut out, w, h, dpi, false, v)
            }
            (Samples::F32(v), Gray, true) => {
                write_tiff::<GrayA32Float>(&mut out, w, h, dpi, true, v)
            }
            (Samples::F32(v), Rgb, false) => {
                write_tiff::<colortype::RGB32Float>(&mut out, w, h, dpi, false, v)
            }
            (Samples::F32(v), Rgb, true) => {
                write_tiff::<colortype::RGBA32Float>(&mut out, w, h, dpi, true, v)
            }
            (Samples::F32(v), Cmyk, false) => {
                write_tiff::<colortype::CMYK32Float>(&mut out, w, h, dpi, false, v)
            }
            (Samples::F32(v), Cmyk, true) => {
                write_tiff::<CmykA32Float>(&mut out, w, h, dpi, true, v)
            }
        };
        result.map_err(|e| BristleError::internal(format!("TIFF encoding: {e}")))?;
        Ok(out.into_inner())
    }

    /// A canvas holding a PNG image (any PNG colour type and depth), to paint onto. The image
    /// sets the size; the rest comes from `spec` (its `size_px` is ignored). Pixels are
    /// converted to the spec's model with the paint-colour formulas, and an image with alpha
    /// is put over white paper when the spec has none. The image counts as wet paint (one
    /// coat per opaque pixel in the paint-amount channel), so strokes can pick it up.
    pub fn from_png(bytes: &[u8], spec: CanvasSpec) -> Result<Canvas> {
        let bad = |e: png::DecodingError| BristleError::input(format!("cannot read PNG: {e}"));
        let mut dec = png::Decoder::new(bytes);
        dec.set_limits(png::Limits { bytes: MAX_DECODED_BYTES });
        dec.set_transformations(png::Transformations::EXPAND);
        let mut reader = dec.read_info().map_err(bad)?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).map_err(bad)?;
        let (src_ch, src_alpha) = match info.color_type {
            png::ColorType::Grayscale => (1, false),
            png::ColorType::GrayscaleAlpha => (2, true),
            png::ColorType::Rgb => (3, false),
            png::ColorType::Rgba => (4, true),
            png::ColorType::Indexed => {
                return Err(BristleError::input("cannot read PNG: unexpanded palette image"))
            }
        };
        let sixteen = info.bit_depth == png::BitDepth::Sixteen;
        let mut spec = spec;
        spec.size_px = [info.width, info.height];
        let mut canvas = Canvas::new(spec)?;
        let colours = spec.color_model.channels();
        let sample = |i: usize| -> f32 {
            if sixteen {
                u16::from_be_bytes([buf[2 * i], buf[2 * i + 1]]) as f32 / 65535.0
            } else {
                buf[i] as f32 / 255.0
            }
        };
        let mut px = vec![0.0f32; spec.channels()];
        for y in 0..info.height {
            for x in 0..info.width {
                let i = (y as usize * info.width as usize + x as usize) * src_ch;
                let rgb = if src_ch <= 2 {
                    let g = sample(i);
                    [g, g, g]
                } else {
                    [sample(i), sample(i + 1), sample(i + 2)]
                };
                let a = if src_alpha { sample(i + src_ch - 1) } else { 1.0 };
                let converted = match spec.color_model {
                    // Gray from a gray image stays exact.
                    ColorModel::Gray if src_ch <= 2 => [rgb[0], 0.0, 0.0, 0.0],
                    model => model.from_rgb(rgb),
                };
                let paper = spec.color_model.paper();
                for j in 0..colours {
                    px[j] = if spec.alpha {
                        converted[j]
                    } else {
                        a * converted[j] + (1.0 - a) * paper
                    };
                }
                if spec.alpha {
                    px[colours] = a;
                }
                canvas.set_pixel(x, y, &px);
                if let Some(am) = canvas.amount.as_mut() {
                    am[y as usize * info.width as usize + x as usize] = a;
                }
            }
        }
        canvas.mark_all_painted();
        Ok(canvas)
    }
}

fn write_tiff<C>(
    out: &mut Cursor<Vec<u8>>,
    w: u32,
    h: u32,
    dpi: f64,
    alpha: bool,
    data: &[C::Inner],
) -> tiff::TiffResult<()>
where
    C: ColorType,
    [C::Inner]: tiff::encoder::TiffValue,
{
    let mut enc = TiffEncoder::new(out)?;
    let compression = tiff::encoder::compression::Deflate::default();
    let mut image = enc.new_image_with_compression::<C, _>(w, h, compression)?;
    // Resolution as a rational with 1/100 dpi precision.
    let n = (dpi * 100.0).round().clamp(1.0, u32::MAX as f64) as u32;
    image.resolution(ResolutionUnit::Inch, Rational { n, d: 100 });
    if alpha {
        // 2 = unassociated alpha.
        image.encoder().write_tag(Tag::ExtraSamples, 2u16)?;
    }
    image.write_data(data)
}

macro_rules! color_type {
    ($name:ident, $inner:ty, $photo:ident, $bits:expr, $format:ident, $n:expr) => {
        /// A TIFF colour type the `tiff` crate lacks (colour plus an alpha extra sample).
        struct $name;
        impl ColorType for $name {
            type Inner = $inner;
            const TIFF_VALUE: PhotometricInterpretation = PhotometricInterpretation::$photo;
            const BITS_PER_SAMPLE: &'static [u16] = &[$bits; $n];
            const SAMPLE_FORMAT: &'static [SampleFormat] = &[SampleFormat::$format; $n];
        }
    };
}

color_type!(GrayA8, u8, BlackIsZero, 8, Uint, 2);
color_type!(GrayA16, u16, BlackIsZero, 16, Uint, 2);
color_type!(GrayA32Float, f32, BlackIsZero, 32, IEEEFP, 2);
color_type!(CmykA8, u8, CMYK, 8, Uint, 5);
color_type!(CmykA16, u16, CMYK, 16, Uint, 5);
color_type!(CmykA32Float, f32, CMYK, 32, IEEEFP, 5);

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(model: ColorModel, alpha: bool, depth: BitDepth) -> CanvasSpec {
        CanvasSpec::sized([9, 5], 150.0, model, alpha, depth)
    }

    #[test]
    fn png_round_trips_through_from_png() {
        for depth in [BitDepth::U8, BitDepth::U16] {
            let mut c = Canvas::new(spec(ColorModel::Rgb, true, depth)).unwrap();
            c.fill_rect_px([2, 1, 5, 4], [1.0, 0.25, 0.0]);
            let bytes = c.encode_png().unwrap();
            let back = Canvas::from_png(&bytes, spec(ColorModel::Rgb, true, depth)).unwrap();
            assert_eq!(back.pixel(3, 2), c.pixel(3, 2));
            assert_eq!(back.pixel(0, 0), c.pixel(0, 0));
            assert_eq!((back.width(), back.height()), (9, 5));
        }
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(ImageFormat::from_path("a/b.PNG").unwrap(), ImageFormat::Png);
        assert_eq!(ImageFormat::from_path("x.tiff").unwrap(), ImageFormat::Tiff);
        let e = ImageFormat::from_path("out.jpg").unwrap_err();
        assert_eq!(e.to_string(), "out.jpg: raster output must end in .png, .tif or .tiff");
    }

    #[test]
    fn cmyk_refuses_png() {
        let c = Canvas::new(spec(ColorModel::Cmyk, false, BitDepth::U8)).unwrap();
        assert!(c.encode_png().unwrap_err().to_string().contains("TIFF"));
    }

    #[test]
    fn bad_png_is_an_input_error() {
        let e = Canvas::from_png(b"not a png", spec(ColorModel::Rgb, true, BitDepth::U8));
        assert_eq!(e.unwrap_err().kind, crate::error::ErrorKind::Input);
    }
}
