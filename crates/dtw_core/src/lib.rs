//! Dynamic time warping and trajectory normalization for rPRAE.
//!
//! The definitions are exact and documented in [`dtw`]; [`distance`] and
//! [`warping_path`] score one pair, [`pairs`] and [`matrix`] score many pairs
//! at once with one pair per SIMD lane (chosen at run time by CPU feature
//! detection) and rayon across batches. [`normalize`] and [`trajectory`] map
//! robot joint ranges to the model's range and reshape trajectories in time.
//!
//! Every function validates its input and returns [`Error`] instead of
//! panicking: the Python binding relies on that.

mod batch;
pub mod dtw;
mod error;
pub mod normalize;
mod real;
mod simd;
pub mod trajectory;
mod validate;

pub use batch::{matrix, matrix_with_cancel, pairs, pairs_with_cancel, Cancel};
pub use dtw::{distance, warping_path, LocalCost, Options};
pub use error::Error;
pub use real::Real;
pub use simd::Lanes;

/// Which SIMD instruction set the batched forms use on this CPU.
pub fn simd_level() -> &'static str {
    simd::Level::detect().name()
}
