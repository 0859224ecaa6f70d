//! Raster output files: PNG 8/16-bit, TIFF for CMYK and float, PNG backgrounds, read back by
//! the `png` and `tiff` decoders.

use std::io::Cursor;

use bristle::raster::synthetic::RoundBrush;
use bristle::raster::{BitDepth, Canvas, CanvasSpec, ColorModel, PaintSettings};
use bristle::stats::Stats;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;
use tiff::ColorType;

fn painted(model: ColorModel, alpha: bool, depth: BitDepth) -> Canvas {
    let mut c = Canvas::new(CanvasSpec::sized([120, 80], 300.0, model, alpha, depth)).unwrap();
    let brush = RoundBrush { diameter_mm: 3.0, bristles: 12, thickness: 1.0 };
    let stroke = brush.straight_stroke([1.5, 3.0], [8.5, 4.0], 0.05);
    let paint = PaintSettings { color_rgb: [0.8, 0.2, 0.1], ..Default::default() };
    let mut stats = Stats::default();
    c.paint_stroke(&stroke, &paint, &mut stats);
    assert!(stats.pixels_composited > 1000);
    c
}

fn decode_tiff(bytes: &[u8]) -> (ColorType, (u32, u32), DecodingResult) {
    let mut dec = Decoder::new(Cursor::new(bytes)).unwrap();
    let colortype = dec.colortype().unwrap();
    let dims = dec.dimensions().unwrap();
    (colortype, dims, dec.read_image().unwrap())
}

#[test]
fn cmyk_tiff_has_four_channels_and_opens() {
    for depth in [BitDepth::U8, BitDepth::U16, BitDepth::F32] {
        let c = painted(ColorModel::Cmyk, false, depth);
        let (colortype, dims, data) = decode_tiff(&c.encode_tiff().unwrap());
        assert_eq!(dims, (120, 80));
        // Centre of the stroke: red-orange ink, C 0, M 0.75, Y 0.875, K 0.2.
        let i = (41 * 120 + 59) * 4;
        let expect = ColorModel::Cmyk.from_rgb([0.8, 0.2, 0.1]);
        let got: Vec<f32> = match (&data, depth) {
            (DecodingResult::U8(v), BitDepth::U8) => {
                assert_eq!(colortype, ColorType::CMYK(8));
                v[i..i + 4].iter().map(|&s| s as f32 / 255.0).collect()
            }
            (DecodingResult::U16(v), BitDepth::U16) => {
                assert_eq!(colortype, ColorType::CMYK(16));
                v[i..i + 4].iter().map(|&s| s as f32 / 65535.0).collect()
            }
            (DecodingResult::F32(v), BitDepth::F32) => {
                assert_eq!(colortype, ColorType::CMYK(32));
                v[i..i + 4].to_vec()
            }
            _ => panic!("unexpected sample type for {depth:?}"),
        };
        assert_eq!(got.len(), 4);
        for (g, e) in got.iter().zip(expect) {
            assert!((g - e).abs() < 0.01, "{depth:?}: {got:?} vs {expect:?}");
        }
    }
}

#[test]
fn rgb_float_tiff_opens_with_values() {
    let c = painted(ColorModel::Rgb, false, BitDepth::F32);
    let (colortype, _, data) = decode_tiff(&c.encode_tiff().unwrap());
    assert_eq!(colortype, ColorType::RGB(32));
    let DecodingResult::F32(v) = data else { panic!("float samples expected") };
    assert_eq!(v.len(), 120 * 80 * 3);
    // Corner untouched: white paper.
    assert_eq!(&v[0..3], &[1.0, 1.0, 1.0]);
    assert!(v.iter().any(|&s| (s - 0.1).abs() < 0.01), "paint blue channel present");
}

#[test]
fn png_sixteen_bit_rgba_round_trips() {
    let c = painted(ColorModel::Rgb, true, BitDepth::U16);
    let bytes = c.encode_png().unwrap();
    let dec = png::Decoder::new(bytes.as_slice());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgba, png::BitDepth::Sixteen));
    let dims = reader.info().pixel_dims.unwrap();
    assert_eq!(dims.xppu, 11811, "300 dpi in pixels per metre");
    let spec = CanvasSpec::sized([1, 1], 300.0, ColorModel::Rgb, true, BitDepth::U16);
    let back = Canvas::from_png(&bytes, spec).unwrap();
    for (x, y) in [(0, 0), (60, 42), (30, 40), (100, 47)] {
        assert_eq!(back.pixel(x, y), c.pixel(x, y));
    }
}

#[test]
fn strokes_paint_onto_a_png_background_and_pick_it_up() {
    // A blue background image, opaque.
    let mut bg =
        Canvas::new(CanvasSpec::sized([120, 80], 300.0, ColorModel::Rgb, false, BitDepth::U8))
            .unwrap();
    bg.fill_rect_px([0, 0, 120, 80], [0.0, 0.0, 1.0]);
    let png = bg.encode_png().unwrap();
    let spec = CanvasSpec::sized([1, 1], 300.0, ColorModel::Rgb, true, BitDepth::U8);
    let mut c = Canvas::from_png(&png, spec).unwrap();
    assert_eq!(c.pixel(5, 5), vec![0.0, 0.0, 1.0, 1.0]);
    let brush = RoundBrush { diameter_mm: 3.0, bristles: 12, thickness: 1.0 };
    let stroke = brush.straight_stroke([1.5, 3.0], [8.5, 4.0], 0.05);
    let paint = PaintSettings { color_rgb: [1.0, 1.0, 0.0], wetness: 0.8, ..Default::default() };
    let mut stats = Stats::default();
    c.paint_stroke(&stroke, &paint, &mut stats);
    assert!(stats.pickup_pixels > 1000, "the background is wet paint");
    // Yellow dirtied by the blue it picked up: both inside the stroke.
    let p = c.pixel(59, 41);
    assert!(p[2] > 0.05 && p[0] > 0.1, "{p:?}");
    // A dry brush covers the background with clean yellow.
    let mut c = Canvas::from_png(&png, spec).unwrap();
    let dry = PaintSettings { wetness: 0.0, ..paint };
    c.paint_stroke(&stroke, &dry, &mut Stats::default());
    assert_eq!(c.pixel(59, 41), vec![1.0, 1.0, 0.0, 1.0]);
}

#[test]
fn gray_and_cmyk_alpha_tiffs_carry_an_alpha_extra_sample() {
    // The tiff crate's decoder reads no gray+alpha or CMYK+alpha images; check the tags.
    for (model, channels) in [(ColorModel::Gray, 2), (ColorModel::Cmyk, 5)] {
        let bytes = painted(model, true, BitDepth::U16).encode_tiff().unwrap();
        let mut dec = Decoder::new(Cursor::new(bytes)).unwrap();
        assert_eq!(dec.dimensions().unwrap(), (120, 80));
        assert_eq!(dec.get_tag_u32(Tag::SamplesPerPixel).unwrap(), channels);
        assert_eq!(dec.get_tag_u32(Tag::ExtraSamples).unwrap(), 2, "unassociated alpha");
        assert_eq!(dec.get_tag_u32_vec(Tag::BitsPerSample).unwrap(), vec![16; channels as usize]);
    }
}
