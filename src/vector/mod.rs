//! Vector output: each bristle's sweep as one closed nonzero path, SVG and PDF (SPEC.md 9).
