//! The raster canvas: a pixel grid over a rectangle of document space, any size and dpi.
//!
//! Channels: gray, RGB or CMYK, each optionally with (straight, non-premultiplied) alpha,
//! stored at 8 or 16 bits or as 32-bit float per channel. All blending happens in f32 on
//! values 0..1; integers are converted with `v / max` and back with round-half-up of
//! `clamp(v) * max`, so a value read and written back unchanged stays bit-identical.
//! An optional paint-amount channel (f32, coats of paint per pixel) lets the paint model
//! conserve paint that is picked up and put down again (paper 4.2, the "F channel").
//!
//! Paint colours are given in RGB 0..1 and converted to the canvas model with simple,
//! documented formulas ([`ColorModel::from_rgb`]).

use crate::error::{BristleError, Result};

/// Colour channels of a canvas (alpha is separate, see [`CanvasSpec::alpha`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorModel {
    Gray,
    Rgb,
    Cmyk,
}

impl ColorModel {
    /// Number of colour channels (without alpha).
    pub fn channels(self) -> usize {
        match self {
            ColorModel::Gray => 1,
            ColorModel::Rgb => 3,
            ColorModel::Cmyk => 4,
        }
    }

    /// Parses `gray`, `rgb` or `cmyk` (any case).
    pub fn parse(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "gray" | "grey" => Ok(ColorModel::Gray),
            "rgb" => Ok(ColorModel::Rgb),
            "cmyk" => Ok(ColorModel::Cmyk),
            other => Err(BristleError::usage(format!(
                "unknown colour model `{other}` (expected gray, rgb or cmyk)"
            ))),
        }
    }

    /// Value of a colour channel on blank paper: white, i.e. 1 for gray and RGB, no ink (0)
    /// for CMYK.
    pub fn paper(self) -> f32 {
        match self {
            ColorModel::Gray | ColorModel::Rgb => 1.0,
            ColorModel::Cmyk => 0.0,
        }
    }

    /// Converts an RGB colour (0..1) to this model; unused trailing entries are 0.
    /// Gray is Rec. 709 luma of the values as given: `0.2126 R + 0.7152 G + 0.0722 B`.
    /// CMYK is the naive device conversion: `K = 1 - max(R, G, B)`, `C = (1 - R - K) / (1 - K)`
    /// (likewise M from G, Y from B), and `C = M = Y = 0` for black.
    pub fn from_rgb(self, rgb: [f32; 3]) -> [f32; 4] {
        let [r, g, b] = rgb.map(unit);
        match self {
            ColorModel::Gray => [0.2126 * r + 0.7152 * g + 0.0722 * b, 0.0, 0.0, 0.0],
            ColorModel::Rgb => [r, g, b, 0.0],
            ColorModel::Cmyk => {
                let k = 1.0 - r.max(g).max(b);
                if k >= 1.0 {
                    [0.0, 0.0, 0.0, 1.0]
                } else {
                    let s = 1.0 / (1.0 - k);
                    [(1.0 - r - k) * s, (1.0 - g - k) * s, (1.0 - b - k) * s, k]
                }
            }
        }
    }
}

/// Storage per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BitDepth {
    U8,
    U16,
    F32,
}

impl BitDepth {
    /// Parses `8`, `16` or `32` (32 is float).
    pub fn parse(name: &str) -> Result<Self> {
        match name.trim() {
            "8" => Ok(BitDepth::U8),
            "16" => Ok(BitDepth::U16),
            "32" | "32f" | "f32" | "float" => Ok(BitDepth::F32),
            other => Err(BristleError::usage(format!(
                "unknown bit depth `{other}` (expected 8, 16 or 32)"
            ))),
        }
    }

    /// Bytes per channel.
    pub fn bytes(self) -> usize {
        match self {
            BitDepth::U8 => 1,
            BitDepth::U16 => 2,
            BitDepth::F32 => 4,
        }
    }
}

/// What canvas to make: where it lies in the document, its pixels and channels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasSpec {
    /// Document position (mm, y down) of the canvas's top-left corner.
    pub origin_mm: [f64; 2],
    /// Width and height, px.
    pub size_px: [u32; 2],
    /// Pixels per inch.
    pub dpi: f64,
    pub color_model: ColorModel,
    pub alpha: bool,
    pub bit_depth: BitDepth,
    /// Keep a paint-amount channel so picked-up paint is conserved.
    pub paint_amount: bool,
}

impl CanvasSpec {
    /// An RGBA 8-bit canvas covering `size_mm` from `origin_mm` at `dpi` (size rounded up).
    pub fn for_area(origin_mm: [f64; 2], size_mm: [f64; 2], dpi: f64) -> Self {
        let px = |mm: f64| (mm * dpi / 25.4).ceil().clamp(1.0, u32::MAX as f64) as u32;
        CanvasSpec {
            origin_mm,
            size_px: [px(size_mm[0]), px(size_mm[1])],
            dpi,
            color_model: ColorModel::Rgb,
            alpha: true,
            bit_depth: BitDepth::U8,
            paint_amount: false,
        }
    }

    /// A canvas of `size_px` at `dpi` from the document origin, without paint amount.
    pub fn sized(
        size_px: [u32; 2],
        dpi: f64,
        color_model: ColorModel,
        alpha: bool,
        bit_depth: BitDepth,
    ) -> Self {
        let paint_amount = false;
        CanvasSpec {
            origin_mm: [0.0; 2],
            size_px,
            dpi,
            color_model,
            alpha,
            bit_depth,
            paint_amount,
        }
    }

    pub fn px_per_mm(&self) -> f64 {
        self.dpi / 25.4
    }

    /// Channels per pixel, alpha included.
    pub fn channels(&self) -> usize {
        self.color_model.channels() + self.alpha as usize
    }
}

/// Longest side accepted, px.
pub const MAX_SIDE_PX: u32 = 100_000;
/// Largest pixel storage accepted (channels plus paint amount), bytes.
pub const MAX_BYTES: u64 = 2 << 30;

/// Side of the square tiles used to track where the canvas holds paint, px.
pub(crate) const TILE: usize = 64;

/// `v` clamped to 0..1, NaN to 0.
#[inline]
pub(crate) fn unit(v: f32) -> f32 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(0.0, 1.0)
    }
}

/// Per-channel sample storage: conversion to and from f32 0..1.
pub(crate) trait Sample: Copy + Default + 'static {
    fn to_f32(self) -> f32;
    fn from_f32(v: f32) -> Self;
}

impl Sample for u8 {
    #[inline]
    fn to_f32(self) -> f32 {
        self as f32 / 255.0
    }
    #[inline]
    fn from_f32(v: f32) -> Self {
        (unit(v) * 255.0 + 0.5) as u8
    }
}

impl Sample for u16 {
    #[inline]
    fn to_f32(self) -> f32 {
        self as f32 / 65535.0
    }
    #[inline]
    fn from_f32(v: f32) -> Self {
        (unit(v) * 65535.0 + 0.5) as u16
    }
}

impl Sample for f32 {
    #[inline]
    fn to_f32(self) -> f32 {
        self
    }
    #[inline]
    fn from_f32(v: f32) -> Self {
        unit(v)
    }
}

/// The pixel samples, interleaved per pixel, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Samples {
    U8(Vec<u8>),
    U16(Vec<u16>),
    F32(Vec<f32>),
}

/// A raster canvas. Create with [`Canvas::new`] or [`Canvas::from_png`]; paint with
/// [`Canvas::paint_stroke`]; write with [`Canvas::encode_png`] / [`Canvas::encode_tiff`].
#[derive(Debug, Clone)]
pub struct Canvas {
    pub(crate) spec: CanvasSpec,
    pub(crate) samples: Samples,
    /// Coats of paint per pixel, when the spec asks for the channel.
    pub(crate) amount: Option<Vec<f32>>,
    /// Per TILE x TILE tile: whether it may hold paint (pickup is skipped elsewhere).
    pub(crate) painted_tiles: Vec<bool>,
    pub(crate) tiles_x: usize,
}

impl Canvas {
    /// A blank canvas: white paper (no ink for CMYK), fully transparent when it has alpha.
    pub fn new(spec: CanvasSpec) -> Result<Canvas> {
        validate(&spec)?;
        let [w, h] = spec.size_px;
        let n = w as usize * h as usize * spec.channels();
        let mut blank = vec![0.0f32; spec.channels()];
        blank[..spec.color_model.channels()].fill(spec.color_model.paper());
        let pixels = n / spec.channels();
        let samples = match spec.bit_depth {
            BitDepth::U8 => Samples::U8(
                blank.iter().map(|&v| u8::from_f32(v)).collect::<Vec<_>>().repeat(pixels),
            ),
            BitDepth::U16 => Samples::U16(
                blank.iter().map(|&v| u16::from_f32(v)).collect::<Vec<_>>().repeat(pixels),
            ),
            BitDepth::F32 => Samples::F32(blank.repeat(pixels)),
        };
        let tiles_x = (w as usize).div_ceil(TILE);
        let tiles_y = (h as usize).div_ceil(TILE);
        Ok(Canvas {
            spec,
            samples,
            amount: spec.paint_amount.then(|| vec![0.0; w as usize * h as usize]),
            painted_tiles: vec![false; tiles_x * tiles_y],
            tiles_x,
        })
    }

    pub fn spec(&self) -> &CanvasSpec {
        &self.spec
    }

    pub fn width(&self) -> u32 {
        self.spec.size_px[0]
    }

    pub fn height(&self) -> u32 {
        self.spec.size_px[1]
    }

    /// All channels of pixel (x, y) as f32 0..1 (colour channels, then alpha if any).
    /// Panics when (x, y) is outside the canvas (a caller bug, not user input).
    pub fn pixel(&self, x: u32, y: u32) -> Vec<f32> {
        let ch = self.spec.channels();
        let i = (y as usize * self.width() as usize + x as usize) * ch;
        match &self.samples {
            Samples::U8(v) => v[i..i + ch].iter().map(|s| s.to_f32()).collect(),
            Samples::U16(v) => v[i..i + ch].iter().map(|s| s.to_f32()).collect(),
            Samples::F32(v) => v[i..i + ch].to_vec(),
        }
    }

    /// Sets all channels of pixel (x, y) from f32 0..1 (rounded to the storage).
    pub fn set_pixel(&mut self, x: u32, y: u32, values: &[f32]) {
        let ch = self.spec.channels();
        let i = (y as usize * self.width() as usize + x as usize) * ch;
        let n = ch.min(values.len());
        match &mut self.samples {
            Samples::U8(v) => {
                v[i..i + n].iter_mut().zip(values).for_each(|(s, &f)| *s = u8::from_f32(f))
            }
            Samples::U16(v) => {
                v[i..i + n].iter_mut().zip(values).for_each(|(s, &f)| *s = u16::from_f32(f))
            }
            Samples::F32(v) => {
                v[i..i + n].iter_mut().zip(values).for_each(|(s, &f)| *s = f32::from_f32(f))
            }
        }
        self.mark_painted(x as usize, y as usize);
    }

    /// Coats of paint at pixel (x, y), when the canvas has the paint-amount channel.
    pub fn paint_amount(&self, x: u32, y: u32) -> Option<f32> {
        let i = y as usize * self.width() as usize + x as usize;
        self.amount.as_ref().map(|a| a[i])
    }

    /// Total coats of paint on the canvas, when it has the paint-amount channel.
    pub fn total_paint_amount(&self) -> Option<f64> {
        self.amount.as_ref().map(|a| a.iter().map(|&v| v as f64).sum())
    }

    /// How far each pixel is from blank paper, row-major, 0..1: alpha when the canvas has it,
    /// else the largest difference of a colour channel from the paper value.
    pub fn coverage(&self) -> Vec<f32> {
        let ch = self.spec.channels();
        let colours = self.spec.color_model.channels();
        let paper = self.spec.color_model.paper();
        let alpha = self.spec.alpha;
        let of = |px: &[f32]| -> f32 {
            if alpha {
                px[colours]
            } else {
                px[..colours].iter().map(|&v| (v - paper).abs()).fold(0.0, f32::max)
            }
        };
        let mut out = Vec::with_capacity(self.width() as usize * self.height() as usize);
        let mut buf = vec![0.0f32; ch];
        let mut push = |px: &[f32]| out.push(of(px));
        match &self.samples {
            Samples::U8(v) => v.chunks_exact(ch).for_each(|p| {
                p.iter().zip(buf.iter_mut()).for_each(|(s, b)| *b = s.to_f32());
                push(&buf)
            }),
            Samples::U16(v) => v.chunks_exact(ch).for_each(|p| {
                p.iter().zip(buf.iter_mut()).for_each(|(s, b)| *b = s.to_f32());
                push(&buf)
            }),
            Samples::F32(v) => v.chunks_exact(ch).for_each(push),
        }
        out
    }

    /// Fills the pixel rectangle `[x0, y0, x1, y1)` (clipped) with an opaque RGB colour, one
    /// coat of paint: a simple way to put wet paint on a canvas.
    pub fn fill_rect_px(&mut self, rect: [u32; 4], rgb: [f32; 3]) {
        let colour = self.spec.color_model.from_rgb(rgb);
        let colours = self.spec.color_model.channels();
        let mut px = colour[..colours].to_vec();
        if self.spec.alpha {
            px.push(1.0);
        }
        let (x1, y1) = (rect[2].min(self.width()), rect[3].min(self.height()));
        for y in rect[1]..y1 {
            for x in rect[0]..x1 {
                self.set_pixel(x, y, &px);
                if let Some(a) = self.amount.as_mut() {
                    a[y as usize * self.spec.size_px[0] as usize + x as usize] = 1.0;
                }
            }
        }
    }

    pub(crate) fn mark_painted(&mut self, x: usize, y: usize) {
        self.painted_tiles[(y / TILE) * self.tiles_x + x / TILE] = true;
    }

    /// Marks every tile as possibly holding paint (e.g. a background image).
    pub(crate) fn mark_all_painted(&mut self) {
        self.painted_tiles.fill(true);
    }
}

fn validate(spec: &CanvasSpec) -> Result<()> {
    let [w, h] = spec.size_px;
    if !(spec.dpi.is_finite() && spec.dpi > 0.0 && spec.dpi <= 100_000.0) {
        return Err(BristleError::usage(format!(
            "dpi must be a number above 0 and at most 100000, not {}",
            spec.dpi
        )));
    }
    if !(spec.origin_mm[0].is_finite() && spec.origin_mm[1].is_finite()) {
        return Err(BristleError::usage("canvas origin must be finite"));
    }
    if w == 0 || h == 0 || w > MAX_SIDE_PX || h > MAX_SIDE_PX {
        return Err(BristleError::usage(format!(
            "canvas of {w} x {h} px: each side must be 1 to {MAX_SIDE_PX} px (lower --dpi or \
             the drawing size)"
        )));
    }
    let per_px = spec.channels() * spec.bit_depth.bytes() + if spec.paint_amount { 4 } else { 0 };
    let bytes = w as u64 * h as u64 * per_px as u64;
    if bytes > MAX_BYTES {
        return Err(BristleError::usage(format!(
            "canvas of {w} x {h} px needs {:.1} GiB, more than the {} GiB limit (lower --dpi, \
             the bit depth or the drawing size)",
            bytes as f64 / (1u64 << 30) as f64,
            MAX_BYTES >> 30
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(model: ColorModel, alpha: bool, depth: BitDepth) -> CanvasSpec {
        CanvasSpec::sized([10, 7], 300.0, model, alpha, depth)
    }

    #[test]
    fn blank_canvas_is_paper() {
        let c = Canvas::new(spec(ColorModel::Rgb, true, BitDepth::U16)).unwrap();
        assert_eq!(c.pixel(3, 4), vec![1.0, 1.0, 1.0, 0.0]);
        let c = Canvas::new(spec(ColorModel::Cmyk, false, BitDepth::U8)).unwrap();
        assert_eq!(c.pixel(9, 6), vec![0.0; 4]);
        assert!(c.coverage().iter().all(|&v| v == 0.0));
    }

    #[test]
    fn rounding_round_trips_and_rounds_half_up() {
        for v in 0..=255u8 {
            assert_eq!(u8::from_f32(v.to_f32()), v);
        }
        assert_eq!(u8::from_f32(0.5 / 255.0), 1);
        assert_eq!(u8::from_f32(0.49 / 255.0), 0);
        assert_eq!(u8::from_f32(f32::NAN), 0);
        assert_eq!(u16::from_f32(2.0), 65535);
    }

    #[test]
    fn colour_conversions() {
        let c = ColorModel::Cmyk.from_rgb([1.0, 0.0, 0.0]);
        assert_eq!(c, [0.0, 1.0, 1.0, 0.0]);
        let c = ColorModel::Cmyk.from_rgb([0.5, 0.5, 0.25]);
        assert!((c[3] - 0.5).abs() < 1e-6 && c[0].abs() < 1e-6 && (c[2] - 0.5).abs() < 1e-6);
        assert_eq!(ColorModel::Cmyk.from_rgb([0.0; 3]), [0.0, 0.0, 0.0, 1.0]);
        let g = ColorModel::Gray.from_rgb([1.0, 1.0, 1.0])[0];
        assert!((g - 1.0).abs() < 1e-6);
    }

    #[test]
    fn absurd_sizes_are_refused_with_a_reason() {
        let mut s = spec(ColorModel::Rgb, true, BitDepth::F32);
        s.size_px = [90_000, 90_000];
        let e = Canvas::new(s).unwrap_err();
        assert!(e.to_string().contains("GiB"), "{e}");
        s.size_px = [0, 5];
        assert!(Canvas::new(s).is_err());
        s.size_px = [5, 5];
        s.dpi = f64::NAN;
        assert!(Canvas::new(s).is_err());
    }
}
