//! Bristle physics: a torsion-free discrete elastic rod (SPEC.md 6), no I/O.
