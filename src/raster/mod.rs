//! Raster preview: stamps rasterized from the same contact ellipses as the vector output, with
//! the paper's bidirectional paint transfer (SPEC.md 10, paper 4.1 and 4.2).
//!
//! - [`stamp`]: contact poses regrouped into stamps; analytic anti-aliased coverage masks.
//! - [`canvas`]: the canvas (gray / RGB / CMYK, optional alpha, 8 / 16 / 32-bit float, optional
//!   paint-amount channel), colour conversion of the paint colour, pixel access.
//! - [`paint`]: reservoir and pickup buffers, deposition and pickup per stamp, strokes.
//! - [`encode`]: PNG (8/16-bit) and TIFF (any model, float) output; PNG backgrounds.
//! - [`synthetic`]: round-brush contact poses for benchmarks and tests.
//!
//! Nothing here reads or writes files. See docs/RASTER.md for the model and its constants.

pub mod canvas;
pub mod encode;
pub mod paint;
pub mod stamp;
pub mod synthetic;

pub use canvas::{BitDepth, Canvas, CanvasSpec, ColorModel};
pub use encode::ImageFormat;
pub use paint::{BrushBuffers, PaintSettings, StrokePainter, StrokeReport};
pub use stamp::{
    rasterize_stamp, rasterize_stamp_bristles, stamps_from_contacts, EllipsePx, Stamp, StampMask,
};

/// Soft intersection over union of two coverage masks (values 0..1, same length):
/// `sum(min) / sum(max)`. 1 for identical masks, also for two empty ones.
pub fn coverage_iou(a: &[f32], b: &[f32]) -> f64 {
    let (mut inter, mut union) = (0.0f64, 0.0f64);
    for (&x, &y) in a.iter().zip(b) {
        inter += x.min(y) as f64;
        union += x.max(y) as f64;
    }
    if union > 0.0 {
        inter / union
    } else {
        1.0
    }
}

/// Intersection over union of the pixels whose coverage exceeds `threshold` in each mask.
pub fn painted_iou(a: &[f32], b: &[f32], threshold: f32) -> f64 {
    let (mut inter, mut union) = (0u64, 0u64);
    for (&x, &y) in a.iter().zip(b) {
        let (px, py) = (x > threshold, y > threshold);
        inter += (px && py) as u64;
        union += (px || py) as u64;
    }
    if union > 0 {
        inter as f64 / union as f64
    } else {
        1.0
    }
}

/// Coverage (alpha, 0..1) of an RGBA8 buffer such as a resvg / tiny-skia pixmap's data.
pub fn coverage_from_rgba8(rgba: &[u8]) -> Vec<f32> {
    rgba.chunks_exact(4).map(|p| p[3] as f32 / 255.0).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iou_of_known_masks() {
        let a = [1.0, 1.0, 0.5, 0.0];
        let b = [1.0, 0.0, 1.0, 0.0];
        assert!((coverage_iou(&a, &b) - 1.5 / 3.0).abs() < 1e-12);
        assert!((painted_iou(&a, &b, 0.0) - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(coverage_iou(&[0.0], &[0.0]), 1.0);
    }
}
