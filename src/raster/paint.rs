//! The paint model (paper 4.2): bidirectional transfer between brush and canvas, stamp by
//! stamp.
//!
//! The brush carries two buffers aligned with the canvas pixel grid and at its resolution,
//! translated with the brush by whole pixels ([`BrushBuffers`]): a reservoir (how much of the
//! loaded paint is left, per pixel) and a pickup buffer (paint taken off the canvas: amount and
//! colour). At every stamp and every pixel under its mask:
//! 1. pickup: with `wetness > 0`, a share of the canvas paint there moves into the pickup
//!    buffer (taken off the canvas when it has a paint-amount channel, else the canvas is an
//!    infinite source, as in the paper); skipped where the canvas holds no paint;
//! 2. deposition: reservoir paint and pickup paint are mixed just before they are applied, in
//!    proportion to the reservoir level and `mixing` times the picked-up amount; what is put
//!    down is taken from the two buffers.
//!
//! A stroke's cover follows its coverage like the vector output: a pixel's paint is applied
//! once per amount of new coverage (coverage grows as the stamps pass, to the stroke's maximum
//! at that pixel), so a stroke at opacity 0.5 is half opaque however densely it is stamped,
//! and a dry brush leaves a permanently lighter mark. Deposits go into a stroke layer (f32,
//! lazily allocated tiles) that is composited onto the canvas once when the stroke ends: one
//! rounding per pixel per stroke, so 8, 16 and 32-bit canvases agree. Pickup reads the canvas
//! as it was before the stroke (a brush does not pick up its own fresh paint).

use super::canvas::{Canvas, Sample, Samples, TILE};
use super::stamp::{mask_coverage, rasterize_stamp_bristles, stamp_bounds, stamps_from_contacts};
use super::stamp::{Stamp, StampMask};
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::{BristleError, Result};
use crate::stats::Stats;
use crate::stroke::StrokeContacts;

/// Paint of a stroke. All values 0..1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaintSettings {
    /// Paint colour, RGB 0..1 (converted to the canvas model, see `ColorModel::from_rgb`).
    pub color_rgb: [f32; 3],
    /// Opacity (flow) of a fully covered pixel with a full brush.
    pub opacity: f32,
    /// Paint in the reservoir: 1 never runs dry, lower runs dry sooner, 0 carries none
    /// (a blender brush that only moves paint).
    pub load: f32,
    /// Share of the canvas paint under the brush picked up per mm of travel, scaled by
    /// [`PICKUP_RATE_PER_MM`]; 0 picks up nothing.
    pub wetness: f32,
    /// How strongly picked-up paint is mixed into what is deposited; 0 keeps it in the brush.
    pub mixing: f32,
}

impl Default for PaintSettings {
    fn default() -> Self {
        PaintSettings { color_rgb: [0.0; 3], opacity: 1.0, load: 1.0, wetness: 0.0, mixing: 0.5 }
    }
}

impl PaintSettings {
    /// Checks that every value is a number in 0..1.
    pub fn validate(&self) -> Result<()> {
        let named = [
            ("colour red", self.color_rgb[0]),
            ("colour green", self.color_rgb[1]),
            ("colour blue", self.color_rgb[2]),
            ("opacity", self.opacity),
            ("load", self.load),
            ("wetness", self.wetness),
            ("mixing", self.mixing),
        ];
        for (name, v) in named {
            if !(0.0..=1.0).contains(&v) {
                return Err(BristleError::usage(format!("{name} must be in 0..1, not {v}")));
            }
        }
        Ok(())
    }

    /// Every value clamped into 0..1 (NaN becomes 0).
    pub fn sanitized(&self) -> Self {
        let c = super::canvas::unit;
        PaintSettings {
            color_rgb: self.color_rgb.map(c),
            opacity: c(self.opacity),
            load: c(self.load),
            wetness: c(self.wetness),
            mixing: c(self.mixing),
        }
    }

    /// Stroke length (mm) over which the reservoir falls to 1/e when it paints a solid line:
    /// `DRY_LENGTH_MM * load / (1 - load)`; infinite for load 1, 0 for load 0.
    pub fn dry_length_mm(&self) -> f64 {
        let load = self.sanitized().load as f64;
        if load >= 1.0 {
            f64::INFINITY
        } else {
            DRY_LENGTH_MM * load / (1.0 - load)
        }
    }
}

/// Dry length at load 0.5, mm (see [`PaintSettings::dry_length_mm`]).
pub const DRY_LENGTH_MM: f64 = 20.0;
/// Share of the canvas paint picked up per mm of travel at wetness 1 and full coverage.
pub const PICKUP_RATE_PER_MM: f32 = 2.0;
/// Share of a pixel's stroke paint replaced by picked-up paint per mm of travel, at mixing 1
/// and a pickup pixel holding at least one coat.
pub const SMEAR_RATE_PER_MM: f32 = 1.0;
/// Most paint one pickup-buffer pixel holds, coats (a full coat of one pixel is 1).
pub const PICKUP_CAPACITY_COATS: f32 = 16.0;
/// Stamps rasterized ahead of compositing at a time.
const PIPELINE_CHUNK: usize = 16;

/// Longest travel between stamps that still counts for pickup and smearing, mm.
const MAX_STEP_MM: f64 = 0.25;

/// The brush's paint buffers, aligned with the canvas grid: buffer pixel (i, j) lies over
/// canvas pixel `anchor + offset + (i, j)` at a stamp whose brush anchor is `anchor`.
#[derive(Debug, Clone)]
pub struct BrushBuffers {
    offset: [i64; 2],
    w: usize,
    h: usize,
    /// Reservoir level, 0..1 of a full load.
    reservoir: Vec<f32>,
    /// Picked-up paint, coats.
    pickup: Vec<f32>,
    /// Picked-up colour times amount, `colours` per pixel.
    pickup_colour: Vec<f32>,
    /// Coats a full reservoir pixel holds (infinite at load 1).
    capacity_coats: f32,
}

impl BrushBuffers {
    /// Buffers over `extent` = `[x0, y0, x1, y1)` px relative to the brush anchor, for a canvas
    /// with `colours` colour channels at `px_per_mm`, filled according to `paint.load`.
    pub fn new(extent: [i64; 4], colours: usize, paint: &PaintSettings, px_per_mm: f64) -> Self {
        let w = (extent[2] - extent[0]).max(0) as usize;
        let h = (extent[3] - extent[1]).max(0) as usize;
        let paint = paint.sanitized();
        let level = if paint.load > 0.0 { 1.0 } else { 0.0 };
        BrushBuffers {
            offset: [extent[0], extent[1]],
            w,
            h,
            reservoir: vec![level; w * h],
            pickup: vec![0.0; w * h],
            pickup_colour: vec![0.0; w * h * colours],
            capacity_coats: (paint.dry_length_mm() * px_per_mm) as f32,
        }
    }

    /// Paint held in the pickup buffer, coats.
    pub fn pickup_held(&self) -> f64 {
        self.pickup.iter().map(|&v| v as f64).sum()
    }

    /// Paint held in the reservoir, coats (infinite for a full load).
    pub fn reservoir_held(&self) -> f64 {
        if self.capacity_coats <= 0.0 {
            return 0.0;
        }
        self.reservoir.iter().map(|&v| v as f64).sum::<f64>() * self.capacity_coats as f64
    }
}

/// What painting a stroke did, for callers and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrokeReport {
    pub stamps: u32,
    /// Paint in the brush (reservoir + pickup), coats, before and after the stroke; the
    /// reservoir counts only when finite (load < 1).
    pub brush_paint_before: f64,
    pub brush_paint_after: f64,
}

/// Per-pixel stroke layer, allocated in TILE x TILE tiles as stamps reach them: the sample
/// mask the stroke covered so far, and per pixel layer alpha, coats deposited and
/// premultiplied colour.
#[derive(Debug)]
struct StrokeLayer {
    tiles_x: usize,
    slot_of: Vec<u32>,
    slots: Vec<LayerTile>,
    tile_ids: Vec<usize>,
    stride: usize,
}

#[derive(Debug)]
struct LayerTile {
    values: Vec<f32>,
}

/// Layer alpha.
const A: usize = 0;
/// Coats deposited.
const FD: usize = 1;
/// Alpha the stroke's coverage allows with a full brush: `1 - prod_b (1 - opacity * c_b)`
/// over the bristles b so far (each bristle's coverage `c_b` counted once, however often it
/// passes), what the vector output's one path per bristle composites to.
const SA: usize = 2;
/// Premultiplied colour, from here.
const L: usize = 3;

/// Side of the tiles of per-bristle sample masks, px.
const COVER_TILE: usize = 16;

/// Per bristle, the sample mask it covered so far in this stroke, in lazily allocated
/// COVER_TILE x COVER_TILE tiles keyed by (bristle id, tile).
#[derive(Debug, Default)]
struct BristleCover {
    slot_of: HashMap<u64, u32, BuildHasherDefault<KeyHasher>>,
    tiles: Vec<[u64; COVER_TILE * COVER_TILE]>,
    /// The last tile looked up, (key, slot): consecutive rows mostly stay in one tile.
    last: Option<(u64, u32)>,
}

impl BristleCover {
    fn tile(&mut self, id: u32, tx: usize, ty: usize) -> &mut [u64; COVER_TILE * COVER_TILE] {
        // Canvas sides are at most 100000 px: tile indices fit 16 bits.
        let key = (id as u64) << 32 | (ty as u64) << 16 | tx as u64;
        let slot = match self.last {
            Some((k, slot)) if k == key => slot,
            _ => {
                let next = self.tiles.len() as u32;
                let slot = *self.slot_of.entry(key).or_insert(next);
                if slot == next {
                    self.tiles.push([0; COVER_TILE * COVER_TILE]);
                }
                self.last = Some((key, slot));
                slot
            }
        };
        &mut self.tiles[slot as usize]
    }
}

/// Multiplicative hash of the u64 keys of [`BristleCover`] (SipHash would cost more than
/// the pixels of a small bristle mask).
#[derive(Debug, Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(self.0 ^ b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        let h = (v ^ self.0).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = h ^ (h >> 29);
    }
}

/// Folds one bristle's stamp mask `part` into its stroke coverage, multiplying `factor`
/// (the stamp's per-pixel transmission change, over `mask`'s box) by
/// `(1 - opacity * c_new) / (1 - opacity * c_old)` where the bristle's coverage grows.
fn fold_bristle(
    cover: &mut BristleCover,
    id: u32,
    part: &StampMask,
    mask: &StampMask,
    opacity: f32,
    factor: &mut [f32],
) {
    let inside = part.x0 >= mask.x0
        && part.y0 >= mask.y0
        && part.x0 + part.w as i64 <= mask.x0 + mask.w as i64
        && part.y0 + part.h as i64 <= mask.y0 + mask.h as i64
        && part.samples.len() == part.w * part.h
        && part.row_spans.len() == part.h;
    if !inside || part.w == 0 {
        return;
    }
    for row in 0..part.h {
        let (s0, s1) = part.row_spans[row];
        if s0 >= s1 || s1 as usize > part.w {
            continue;
        }
        // Inside the mask, which is inside the canvas: non-negative.
        let y = (part.y0 + row as i64) as usize;
        let (ty, ly) = (y / COVER_TILE, y % COVER_TILE);
        let prow = &part.samples[row * part.w..(row + 1) * part.w];
        let frow = &mut factor[(y - mask.y0 as usize) * mask.w..][..mask.w];
        let (px0, mx0) = (part.x0 as usize, mask.x0 as usize);
        let mut x = px0 + s0 as usize;
        let x_end = px0 + s1 as usize;
        while x < x_end {
            let tx = x / COVER_TILE;
            let seg_end = x_end.min((tx + 1) * COVER_TILE);
            let tile = cover.tile(id, tx, ty);
            for xi in x..seg_end {
                let bits = prow[xi - px0];
                if bits == 0 {
                    continue;
                }
                let cell = &mut tile[ly * COVER_TILE + xi % COVER_TILE];
                let (old, new) = (*cell, *cell | bits);
                if new != old {
                    *cell = new;
                    let t_old = 1.0 - opacity * mask_coverage(old);
                    if t_old > 1e-6 {
                        frow[xi - mx0] *= (1.0 - opacity * mask_coverage(new)) / t_old;
                    }
                }
            }
            x = seg_end;
        }
    }
}

impl StrokeLayer {
    fn new(canvas: &Canvas) -> Self {
        StrokeLayer {
            tiles_x: canvas.tiles_x,
            slot_of: vec![0; canvas.painted_tiles.len()],
            slots: Vec::new(),
            tile_ids: Vec::new(),
            stride: L + canvas.spec.color_model.channels(),
        }
    }

    fn tile(&mut self, tx: usize, ty: usize) -> &mut LayerTile {
        let id = ty * self.tiles_x + tx;
        if self.slot_of[id] == 0 {
            self.slots.push(LayerTile { values: vec![0.0; TILE * TILE * self.stride] });
            self.tile_ids.push(id);
            self.slot_of[id] = self.slots.len() as u32;
        }
        &mut self.slots[self.slot_of[id] as usize - 1]
    }
}

/// Paints one stroke stamp by stamp; [`Canvas::paint_stroke`] drives it, benchmarks and
/// callers with their own stamps may too.
#[derive(Debug)]
pub struct StrokePainter {
    paint: PaintSettings,
    colour: [f32; 4],
    brush: BrushBuffers,
    layer: StrokeLayer,
    cover: BristleCover,
    /// Per stamp, per pixel of its mask: factor of the stroke's transmission.
    factor: Vec<f32>,
    brush_paint_before: f64,
    stamps: u32,
}

impl StrokePainter {
    /// A painter for `canvas` whose brush buffers span `extent` px around the brush anchor.
    pub fn new(canvas: &Canvas, paint: &PaintSettings, extent: [i64; 4]) -> Self {
        let paint = paint.sanitized();
        let colours = canvas.spec.color_model.channels();
        let brush = BrushBuffers::new(extent, colours, &paint, canvas.spec.px_per_mm());
        let brush_paint_before = brush_paint(&brush);
        StrokePainter {
            paint,
            colour: canvas.spec.color_model.from_rgb(paint.color_rgb),
            brush,
            layer: StrokeLayer::new(canvas),
            cover: BristleCover::default(),
            factor: Vec::new(),
            brush_paint_before,
            stamps: 0,
        }
    }

    pub fn brush(&self) -> &BrushBuffers {
        &self.brush
    }

    /// Applies one stamp's mask with the brush anchored at canvas pixel `anchor`, after the
    /// brush travelled `step_px` since the previous stamp. The mask must have been rasterized
    /// with the canvas bounds as clip (others are skipped).
    pub fn composite(
        &mut self,
        canvas: &mut Canvas,
        mask: &StampMask,
        anchor: [i64; 2],
        step_px: f64,
        stats: &mut Stats,
    ) {
        self.stamps += 1;
        let [w, h] = canvas.spec.size_px.map(|v| v as i64);
        let inside = mask.x0 >= 0
            && mask.y0 >= 0
            && mask.x0 + mask.w as i64 <= w
            && mask.y0 + mask.h as i64 <= h
            && mask.samples.len() == mask.w * mask.h
            && mask.row_spans.len() == mask.h;
        if !inside || mask.w == 0 {
            // Not rasterized with this canvas as the clip: nothing of it can be painted.
            return;
        }
        // Each bristle's coverage is composited on its own and bristles compound, in bristle
        // order (the product does not depend on it; the float rounding does).
        self.factor.clear();
        self.factor.resize(mask.w * mask.h, 1.0);
        let opacity = self.paint.opacity;
        if mask.bristles.is_empty() {
            fold_bristle(&mut self.cover, u32::MAX, mask, mask, opacity, &mut self.factor);
        }
        for (id, part) in &mask.bristles {
            fold_bristle(&mut self.cover, *id, part, mask, opacity, &mut self.factor);
        }
        let pickup_on = self.paint.wetness > 0.0 && any_painted(canvas, mask);
        let step_mm = (step_px / canvas.spec.px_per_mm()).clamp(0.0, MAX_STEP_MM) as f32;
        let k = Coeffs {
            mixing: self.paint.mixing,
            wet_step: if pickup_on {
                self.paint.wetness * PICKUP_RATE_PER_MM * step_mm
            } else {
                0.0
            },
            smear_step: SMEAR_RATE_PER_MM * step_mm,
            colour: self.colour,
        };
        let Canvas { spec, samples, amount, painted_tiles, tiles_x } = canvas;
        let mut target = Target {
            width: spec.size_px[0] as usize,
            paper: spec.color_model.paper(),
            alpha: spec.alpha,
            amount: amount.as_deref_mut(),
            painted_tiles,
            tiles_x: *tiles_x,
        };
        let job = Job {
            mask,
            factor: &self.factor,
            brush: &mut self.brush,
            layer: &mut self.layer,
            anchor,
            k: &k,
        };
        let (done, picked) = match (samples, spec.color_model.channels()) {
            (Samples::U8(px), 1) => composite::<u8, 1>(px, &mut target, job),
            (Samples::U8(px), 3) => composite::<u8, 3>(px, &mut target, job),
            (Samples::U8(px), _) => composite::<u8, 4>(px, &mut target, job),
            (Samples::U16(px), 1) => composite::<u16, 1>(px, &mut target, job),
            (Samples::U16(px), 3) => composite::<u16, 3>(px, &mut target, job),
            (Samples::U16(px), _) => composite::<u16, 4>(px, &mut target, job),
            (Samples::F32(px), 1) => composite::<f32, 1>(px, &mut target, job),
            (Samples::F32(px), 3) => composite::<f32, 3>(px, &mut target, job),
            (Samples::F32(px), _) => composite::<f32, 4>(px, &mut target, job),
        };
        stats.pixels_composited += done;
        stats.pickup_pixels += picked;
    }

    /// Composites the stroke layer onto the canvas (one rounding per pixel) and reports.
    pub fn finish(self, canvas: &mut Canvas) -> StrokeReport {
        let StrokePainter { brush, layer, brush_paint_before, stamps, .. } = self;
        let Canvas { spec, samples, amount, painted_tiles, .. } = canvas;
        let mut dst = FlushTarget {
            size: [spec.size_px[0] as usize, spec.size_px[1] as usize],
            alpha: spec.alpha,
            amount: amount.as_deref_mut(),
            painted_tiles,
        };
        match (samples, spec.color_model.channels()) {
            (Samples::U8(px), 1) => flush::<u8, 1>(px, &mut dst, &layer),
            (Samples::U8(px), 3) => flush::<u8, 3>(px, &mut dst, &layer),
            (Samples::U8(px), _) => flush::<u8, 4>(px, &mut dst, &layer),
            (Samples::U16(px), 1) => flush::<u16, 1>(px, &mut dst, &layer),
            (Samples::U16(px), 3) => flush::<u16, 3>(px, &mut dst, &layer),
            (Samples::U16(px), _) => flush::<u16, 4>(px, &mut dst, &layer),
            (Samples::F32(px), 1) => flush::<f32, 1>(px, &mut dst, &layer),
            (Samples::F32(px), 3) => flush::<f32, 3>(px, &mut dst, &layer),
            (Samples::F32(px), _) => flush::<f32, 4>(px, &mut dst, &layer),
        }
        StrokeReport { stamps, brush_paint_before, brush_paint_after: brush_paint(&brush) }
    }
}

fn brush_paint(b: &BrushBuffers) -> f64 {
    let r = b.reservoir_held();
    b.pickup_held() + if r.is_finite() { r } else { 0.0 }
}

/// Whether any tile under the mask may hold paint from before this stroke.
fn any_painted(canvas: &Canvas, mask: &StampMask) -> bool {
    if mask.w == 0 || mask.h == 0 {
        return false;
    }
    let (x0, y0) = (mask.x0 as usize / TILE, mask.y0 as usize / TILE);
    let x1 = (mask.x0 as usize + mask.w - 1) / TILE;
    let y1 = (mask.y0 as usize + mask.h - 1) / TILE;
    (y0..=y1).any(|ty| (x0..=x1).any(|tx| canvas.painted_tiles[ty * canvas.tiles_x + tx]))
}

struct Coeffs {
    mixing: f32,
    wet_step: f32,
    smear_step: f32,
    colour: [f32; 4],
}

struct Target<'a> {
    width: usize,
    /// Colour-channel value of blank paper.
    paper: f32,
    alpha: bool,
    amount: Option<&'a mut [f32]>,
    painted_tiles: &'a [bool],
    tiles_x: usize,
}

struct Job<'a> {
    mask: &'a StampMask,
    factor: &'a [f32],
    brush: &'a mut BrushBuffers,
    layer: &'a mut StrokeLayer,
    anchor: [i64; 2],
    k: &'a Coeffs,
}

/// The per-pixel loop of a stamp: returns (pixels composited, pixels with pickup).
fn composite<S: Sample, const N: usize>(px: &mut [S], t: &mut Target, job: Job) -> (u64, u64) {
    let Job { mask, factor, brush, layer, anchor, k } = job;
    let ch = N + t.alpha as usize;
    let stride = layer.stride;
    let (mut done, mut picked) = (0u64, 0u64);
    let capacity = brush.capacity_coats;
    let finite_reservoir = capacity.is_finite() && capacity > 0.0;
    for row in 0..mask.h {
        let (s0, s1) = mask.row_spans[row];
        if s0 >= s1 {
            continue;
        }
        let y = mask.y0 as usize + row;
        let by = y as i64 - anchor[1] - brush.offset[1];
        if by < 0 || by as usize >= brush.h {
            continue;
        }
        let brow = by as usize * brush.w;
        let ty = y / TILE;
        let mrow = &mask.samples[row * mask.w..(row + 1) * mask.w];
        let frow = &factor[row * mask.w..(row + 1) * mask.w];
        let mut x = mask.x0 as usize + s0 as usize;
        let x_end = mask.x0 as usize + s1 as usize;
        while x < x_end {
            let tx = x / TILE;
            let seg_end = x_end.min((tx + 1) * TILE);
            let pickup_here = k.wet_step > 0.0 && t.painted_tiles[ty * t.tiles_x + tx];
            let tile = layer.tile(tx, ty);
            for xi in x..seg_end {
                let bits = mrow[xi - mask.x0 as usize];
                if bits == 0 {
                    continue;
                }
                let c = mask_coverage(bits);
                let bx = xi as i64 - anchor[0] - brush.offset[0];
                if bx < 0 || bx as usize >= brush.w {
                    continue;
                }
                done += 1;
                let bi = brow + bx as usize;
                let ci = y * t.width + xi;
                if pickup_here {
                    let cpx = &px[ci * ch..ci * ch + ch];
                    // Paint present: the amount channel, else alpha, else any ink off paper.
                    let avail = match &t.amount {
                        Some(am) => am[ci],
                        None if t.alpha => cpx[N].to_f32(),
                        None if cpx.iter().all(|s| s.to_f32() == t.paper) => 0.0,
                        None => 1.0,
                    };
                    if avail > 0.0 {
                        let q = brush.pickup[bi];
                        let room = (1.0 - q / PICKUP_CAPACITY_COATS).max(0.0);
                        let take = k.wet_step * c * room * avail;
                        if take > 0.0 {
                            let pc = &mut brush.pickup_colour[bi * N..bi * N + N];
                            for (p, s) in pc.iter_mut().zip(cpx) {
                                *p += take * s.to_f32();
                            }
                            brush.pickup[bi] = q + take;
                            if let Some(am) = t.amount.as_deref_mut() {
                                am[ci] = (am[ci] - take).max(0.0);
                            }
                            picked += 1;
                        }
                    }
                }
                let ti = (y % TILE) * TILE + xi % TILE;
                let fi = frow[xi - mask.x0 as usize];
                let cell = &mut tile.values[ti * stride..(ti + 1) * stride];
                let pc = &mut brush.pickup_colour[bi * N..bi * N + N];
                let q = brush.pickup[bi];
                let wq = k.mixing * q.min(1.0);
                if fi < 1.0 {
                    // New cover: reservoir and pickup paint mixed just before it is applied.
                    // The layer's alpha grows by the brush's paint level times the growth of
                    // the full-brush alpha: a full brush follows the vector output exactly, a
                    // dry one stays light however many bristles pass.
                    let sa_old = cell[SA];
                    cell[SA] = 1.0 - (1.0 - sa_old) * fi;
                    let grown = cell[SA] - sa_old;
                    let room = 1.0 - cell[A];
                    let wr = brush.reservoir[bi];
                    let sum = wr + wq;
                    if grown > 0.0 && sum > 0.0 && room > 1e-6 {
                        let alpha = (grown * sum.min(1.0) / room).min(1.0);
                        let inv = 1.0 / sum;
                        let pick_scale = if q > 0.0 { wq / q } else { 0.0 };
                        for j in 0..N {
                            let d = (wr * k.colour[j] + pick_scale * pc[j]) * inv;
                            cell[L + j] = alpha * d + (1.0 - alpha) * cell[L + j];
                        }
                        cell[A] = alpha + (1.0 - alpha) * cell[A];
                        cell[FD] += alpha;
                        if finite_reservoir {
                            brush.reservoir[bi] = (wr - alpha * wr * inv / capacity).max(0.0);
                        }
                        let dq = alpha * wq * inv;
                        if dq > 0.0 {
                            let keep = (1.0 - dq / q).max(0.0);
                            brush.pickup[bi] = q * keep;
                            pc.iter_mut().for_each(|p| *p *= keep);
                        }
                    }
                }
                // Smear: picked-up paint keeps being laid over the stroke's paint under the
                // brush as it travels (never beyond the stroke's cover there), so a pickup
                // streak lasts as long as its paint.
                let q = brush.pickup[bi];
                let share = k.smear_step * c * k.mixing * q.min(1.0);
                if share > 0.0 {
                    let pick_scale = share / q;
                    let a_new = share + (1.0 - share) * cell[A];
                    let cap = cell[SA];
                    let fit = if a_new > cap { cap / a_new } else { 1.0 };
                    for j in 0..N {
                        cell[L + j] = fit * ((1.0 - share) * cell[L + j] + pick_scale * pc[j]);
                    }
                    cell[A] = fit * a_new;
                    cell[FD] += share;
                    let keep = (1.0 - share / q).max(0.0);
                    brush.pickup[bi] = q * keep;
                    pc.iter_mut().for_each(|p| *p *= keep);
                }
            }
            x = seg_end;
        }
    }
    (done, picked)
}

struct FlushTarget<'a> {
    size: [usize; 2],
    alpha: bool,
    amount: Option<&'a mut [f32]>,
    painted_tiles: &'a mut [bool],
}

/// Composites the stroke layer over the canvas and adds its paint amounts.
fn flush<S: Sample, const N: usize>(px: &mut [S], t: &mut FlushTarget, layer: &StrokeLayer) {
    let [width, height] = t.size;
    let ch = N + t.alpha as usize;
    let stride = layer.stride;
    for (slot, &id) in layer.slots.iter().zip(&layer.tile_ids) {
        let (tx, ty) = (id % layer.tiles_x, id / layer.tiles_x);
        let mut touched = false;
        for ly in 0..TILE.min(height - ty * TILE) {
            let y = ty * TILE + ly;
            for lx in 0..TILE.min(width - tx * TILE) {
                let x = tx * TILE + lx;
                let cell = &slot.values[(ly * TILE + lx) * stride..(ly * TILE + lx + 1) * stride];
                if cell[A] <= 0.0 && cell[FD] <= 0.0 {
                    continue;
                }
                touched = true;
                let ci = y * width + x;
                if let Some(am) = t.amount.as_deref_mut() {
                    am[ci] += cell[FD];
                }
                let p = &mut px[ci * ch..ci * ch + ch];
                let a = cell[A];
                if t.alpha {
                    let ca = p[N].to_f32();
                    // Round alpha first and divide by the stored value, so the colour
                    // times the alpha actually stored is the composited premultiplied colour.
                    let stored_a = S::from_f32(a + (1.0 - a) * ca);
                    let out_a = stored_a.to_f32();
                    if out_a > 0.0 {
                        for j in 0..N {
                            let prem = cell[L + j] + (1.0 - a) * ca * p[j].to_f32();
                            p[j] = S::from_f32(prem / out_a);
                        }
                    }
                    p[N] = stored_a;
                } else {
                    for j in 0..N {
                        p[j] = S::from_f32(cell[L + j] + (1.0 - a) * p[j].to_f32());
                    }
                }
            }
        }
        if touched {
            t.painted_tiles[id] = true;
        }
    }
}

/// Brush anchor of a stamp (canvas px) and the travel since the previous stamp (px).
pub type Anchor = ([f64; 2], f64);

/// Brush anchors per stamp (canvas px) and the travel since the previous stamp (px).
///
/// The brush position is not part of the contact contract, so it is tracked from the poses:
/// the anchor moves by the mean displacement of the bristles in contact at both stamps
/// (bristles touching down or lifting off do not jerk it); a stamp sharing no bristle with
/// the previous one restarts at its area-weighted centroid.
pub fn brush_anchors(stamps: &[Stamp]) -> Vec<Anchor> {
    let mut out: Vec<Anchor> = Vec::with_capacity(stamps.len());
    let mut prev: Option<&Stamp> = None;
    for s in stamps {
        let centroid = {
            let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
            for e in &s.ellipses {
                let w = e.area();
                sx += w * e.center[0];
                sy += w * e.center[1];
                sw += w;
            }
            if sw > 0.0 {
                [sx / sw, sy / sw]
            } else {
                s.ellipses.first().map(|e| e.center).unwrap_or([0.0; 2])
            }
        };
        let entry = match (prev, out.last()) {
            (Some(p), Some(&(last, _))) => {
                let (mut dx, mut dy, mut n) = (0.0, 0.0, 0usize);
                // Both id lists are in bristle order; match them with a merge-free lookup.
                for (id, e) in s.bristle_ids.iter().zip(&s.ellipses) {
                    if let Some(j) = p.bristle_ids.iter().position(|pid| pid == id) {
                        dx += e.center[0] - p.ellipses[j].center[0];
                        dy += e.center[1] - p.ellipses[j].center[1];
                        n += 1;
                    }
                }
                let next = if n > 0 {
                    [last[0] + dx / n as f64, last[1] + dy / n as f64]
                } else {
                    centroid
                };
                (next, ((next[0] - last[0]).powi(2) + (next[1] - last[1]).powi(2)).sqrt())
            }
            _ => (centroid, 1.0),
        };
        out.push(entry);
        prev = Some(s);
    }
    out
}

fn round_px(p: [f64; 2]) -> [i64; 2] {
    [(p[0] + 0.5).floor() as i64, (p[1] + 0.5).floor() as i64]
}

impl Canvas {
    /// Paints one stroke: its poses regrouped into stamps (in stamp order), each rasterized
    /// within its bounds and composited with the paint model. Strokes painted one after
    /// another interact: a later stroke picks up the paint of earlier ones.
    /// Adds `pixels_composited` and `pickup_pixels` to `stats`.
    pub fn paint_stroke(
        &mut self,
        contacts: &StrokeContacts,
        paint: &PaintSettings,
        stats: &mut Stats,
    ) -> StrokeReport {
        let spec = self.spec;
        let stamps = stamps_from_contacts(contacts, spec.origin_mm, spec.px_per_mm());
        let clip = [0, 0, spec.size_px[0] as i64, spec.size_px[1] as i64];
        let anchors = brush_anchors(&stamps);
        let mut extent = [i64::MAX, i64::MAX, i64::MIN, i64::MIN];
        for (s, (anchor, _)) in stamps.iter().zip(&anchors) {
            let b = stamp_bounds(&s.shapes, clip);
            if b[0] >= b[2] || b[1] >= b[3] {
                continue;
            }
            let a = round_px(*anchor);
            extent = [
                extent[0].min(b[0] - a[0]),
                extent[1].min(b[1] - a[1]),
                extent[2].max(b[2] - a[0]),
                extent[3].max(b[3] - a[1]),
            ];
        }
        if extent[0] >= extent[2] {
            // Nothing of the stroke lands on the canvas.
            return StrokeReport::default();
        }
        let mut painter = StrokePainter::new(self, paint, extent);
        // Pipelined: the next chunk of stamps is rasterized (in parallel, each mask a pure
        // function of its stamp) while the current one is composited in stamp order, so the
        // result is the same on any number of threads.
        let rasterize = |chunk: &[Stamp], masks: &mut Vec<StampMask>| {
            masks.resize_with(chunk.len(), StampMask::default);
            masks.par_iter_mut().zip(chunk).for_each(|(m, s)| rasterize_stamp_bristles(s, clip, m));
        };
        let chunks: Vec<(&[Stamp], &[Anchor])> =
            stamps.chunks(PIPELINE_CHUNK).zip(anchors.chunks(PIPELINE_CHUNK)).collect();
        let (mut current, mut next) = (Vec::new(), Vec::new());
        if let Some(first) = chunks.first() {
            rasterize(first.0, &mut current);
        }
        for k in 0..chunks.len() {
            let upcoming = chunks.get(k + 1).map(|c| c.0);
            let canvas = &mut *self;
            let painter = &mut painter;
            let done = &current;
            let ahead = &mut next;
            rayon::join(
                || {
                    for (mask, (anchor, step)) in done.iter().zip(chunks[k].1) {
                        painter.composite(canvas, mask, round_px(*anchor), *step, stats);
                    }
                },
                || {
                    if let Some(chunk) = upcoming {
                        rasterize(chunk, ahead);
                    }
                },
            );
            std::mem::swap(&mut current, &mut next);
        }
        painter.finish(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::stamp::EllipsePx;
    use crate::raster::CanvasSpec;

    fn disc(x: f64) -> (u32, EllipsePx) {
        (0, EllipsePx { center: [x, 20.0], radii: [6.0, 6.0], angle_rad: 0.0 })
    }

    /// Alpha at pixel (20, 20) after painting `stamps` (each a list of (bristle id, ellipse))
    /// at opacity 0.4 with a full brush on a 50 x 50 px RGBA canvas.
    fn alpha_after(stamps: &[Vec<(u32, EllipsePx)>]) -> f32 {
        let spec = CanvasSpec::for_area([0.0; 2], [5.0; 2], 254.0);
        let mut canvas = Canvas::new(spec).unwrap();
        let paint = PaintSettings { opacity: 0.4, ..PaintSettings::default() };
        let mut painter = StrokePainter::new(&canvas, &paint, [-50, -50, 50, 50]);
        let (mut mask, mut stats) = (StampMask::default(), Stats::default());
        for (k, s) in stamps.iter().enumerate() {
            let ellipses: Vec<EllipsePx> = s.iter().map(|b| b.1).collect();
            let stamp = Stamp {
                index: k as u32,
                bristle_ids: s.iter().map(|b| b.0).collect(),
                shapes: ellipses.clone(),
                ellipses,
                shape_ends: (1..=s.len() as u32).collect(),
            };
            rasterize_stamp_bristles(&stamp, [0, 0, 50, 50], &mut mask);
            painter.composite(&mut canvas, &mask, [0, 0], 1.0, &mut stats);
        }
        painter.finish(&mut canvas);
        canvas.pixel(20, 20)[3]
    }

    #[test]
    fn bristles_compound_and_a_bristle_does_not_darken_itself() {
        let step = 1.0 / 255.0;
        let one = alpha_after(&[vec![disc(20.0)]]);
        assert!((one - 0.4).abs() <= step, "{one}");
        // The same bristle at the next stamp, a little further: still one layer of paint.
        let again = alpha_after(&[vec![disc(20.0)], vec![disc(21.0)]]);
        assert_eq!(again, one);
        // Two bristles over the pixel compound like two translucent paths: 1 - 0.6^2.
        let other = (1, disc(21.0).1);
        let two = alpha_after(&[vec![disc(20.0), other]]);
        assert!((two - 0.64).abs() <= step, "{two}");
        // Whether they pass in one stamp or in two.
        assert_eq!(alpha_after(&[vec![disc(20.0)], vec![other]]), two);
    }
}
