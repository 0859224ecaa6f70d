//! Raster preview: stamps rasterized from the same contact ellipses, with paint transfer
//! (SPEC.md 10).
