//! The render pipeline as one pure function: recording and settings in, drawings out.
