//! Per-stamp cost of rasterization (R) and compositing with paint transfer (C) for the
//! paper's table 1 settings: round point brush, 300 dpi RGBA 8-bit canvas, single thread.
//!
//! Stamps are synthetic (`raster::synthetic::RoundBrush`: bristles on a Vogel spiral over the
//! brush disc, diameter `thickness * D / sqrt(n)`, pressed contact length 0.15 D).
//! Compositing runs the full paint model (load 0.5, wetness 0.5, mixing 0.5) over a canvas
//! that is wet paint everywhere, so pickup, deposition and smearing all do their work, on a
//! stroke whose stamps advance 1 px each.
//!
//! Times are the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), not wall time:
//! the machine is shared, and waiting for a core is not work done.
//!
//! Run: `cargo bench --bench raster_stamp -- --warm-up-time 1 --measurement-time 3`

use bristle::raster::synthetic::RoundBrush;
use bristle::raster::{
    rasterize_stamp_bristles, stamps_from_contacts, BitDepth, Canvas, CanvasSpec, ColorModel,
    PaintSettings, StampMask, StrokePainter,
};
use bristle::stats::Stats;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};

/// CPU time of the calling thread, ns.
fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Criterion measurement of thread CPU time, formatted like wall time.
struct ThreadCpuTime(WallTime);

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.0.formatter()
    }
}

const DPI: f64 = 300.0;
const PX_PER_MM: f64 = DPI / 25.4;
/// Stamps of the benchmark stroke, 1 px apart.
const STROKE_STAMPS: usize = 120;

/// (diameter mm, bristles, thickness %) of the paper's table 1.
const SETTINGS: [(f64, u32, f64); 6] = [
    (2.5, 50, 1.0),
    (5.0, 50, 1.0),
    (10.0, 50, 1.0),
    (10.0, 50, 50.0),
    (10.0, 50, 100.0),
    (10.0, 25, 1.0),
];

fn label(d: f64, n: u32, t: f64) -> String {
    format!("{d}mm_{n}b_{t}pct")
}

fn canvas_for(d: f64) -> Canvas {
    let w = ((2.0 * d) * PX_PER_MM) as u32 + STROKE_STAMPS as u32 + 8;
    let h = ((2.0 * d) * PX_PER_MM) as u32 + 8;
    let mut c =
        Canvas::new(CanvasSpec::sized([w, h], DPI, ColorModel::Rgb, true, BitDepth::U8)).unwrap();
    c.fill_rect_px([0, 0, w, h], [0.2, 0.4, 0.9]);
    c
}

fn bench(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("raster_stamp");
    for (d, n, t) in SETTINGS {
        let brush = RoundBrush { diameter_mm: d, bristles: n, thickness: t / 100.0 };
        let start = [d, d];
        let end = [d + STROKE_STAMPS as f64 / PX_PER_MM, d];
        let contacts = brush.straight_stroke(start, end, 1.0 / PX_PER_MM);
        let canvas = canvas_for(d);
        let stamps = stamps_from_contacts(&contacts, [0.0; 2], PX_PER_MM);
        let clip = [0, 0, canvas.width() as i64, canvas.height() as i64];
        let id = label(d, n, t);

        let mut mask = StampMask::default();
        group.bench_function(BenchmarkId::new("rasterize", &id), |b| {
            let mut k = 0;
            b.iter(|| {
                rasterize_stamp_bristles(black_box(&stamps[k % stamps.len()]), clip, &mut mask);
                k += 1;
            })
        });

        let masks: Vec<StampMask> = stamps
            .iter()
            .map(|s| {
                let mut m = StampMask::default();
                rasterize_stamp_bristles(s, clip, &mut m);
                m
            })
            .collect();
        let covered: usize =
            masks.iter().map(|m| m.samples.iter().filter(|&&s| s != 0).count()).sum();
        eprintln!("{id}: {:.0} px per stamp covered", covered as f64 / masks.len() as f64);
        let anchor =
            |k: usize| [(start[0] * PX_PER_MM) as i64 + k as i64, (start[1] * PX_PER_MM) as i64];
        let r = (d * PX_PER_MM) as i64 + 2;
        let extent = [-r, -r, r + 1, r + 1];
        let paint = PaintSettings {
            color_rgb: [0.9, 0.3, 0.1],
            opacity: 1.0,
            load: 0.5,
            wetness: 0.5,
            mixing: 0.5,
        };
        group.bench_function(BenchmarkId::new("composite", &id), |b| {
            let mut canvas = canvas.clone();
            let mut painter = StrokePainter::new(&canvas, &paint, extent);
            let mut stats = Stats::default();
            let mut k = 0;
            b.iter(|| {
                if k == masks.len() {
                    // A new stroke over the same wet canvas.
                    painter = StrokePainter::new(&canvas, &paint, extent);
                    k = 0;
                }
                painter.composite(&mut canvas, black_box(&masks[k]), anchor(k), 1.0, &mut stats);
                k += 1;
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(ThreadCpuTime(WallTime)).sample_size(20);
    targets = bench
}
criterion_main!(benches);
