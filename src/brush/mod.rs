//! Brushes: tip shapes, presets, bristle placement and the stylus-to-brush pose (SPEC.md 5).
