//! Reshaping trajectories in time.

use ndarray::{Array2, ArrayView2};

use crate::error::try_filled;
use crate::validate::check_one;
use crate::Error;

/// `traj` (T, d) linearly resampled to `length` rows; the first and last rows are kept.
pub fn resample(traj: ArrayView2<f64>, length: usize) -> Result<Array2<f64>, Error> {
    check_one(&traj, || "traj".into())?;
    if length == 0 {
        return Err(Error::invalid("length", "must be at least 1"));
    }
    let (t, d) = traj.dim();
    let step = if length > 1 {
        (t - 1) as f64 / (length - 1) as f64
    } else {
        0.0
    };
    let mut cells = try_filled(length, d, 0.0, || format!("traj resampled to {length} rows"))?;
    for (r, row) in cells.chunks_exact_mut(d).enumerate() {
        let pos = r as f64 * step;
        let i = (pos.floor() as usize).min(t - 1);
        let frac = pos - i as f64;
        for (k, v) in row.iter_mut().enumerate() {
            *v = if i + 1 < t && frac > 0.0 {
                traj[[i, k]] * (1.0 - frac) + traj[[i + 1, k]] * frac
            } else {
                traj[[i, k]]
            };
        }
    }
    Ok(Array2::from_shape_vec((length, d), cells).expect("d values per row"))
}

/// The number of rows up to the point after which no joint moves more than
/// `tol` per step (a stationary trajectory has 1: its initial posture).
pub fn motion_steps(traj: ArrayView2<f64>, tol: f64) -> Result<usize, Error> {
    check_one(&traj, || "traj".into())?;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(Error::invalid("tol", format!("must be finite and >= 0, got {tol}")));
    }
    let moves = |t: usize| {
        traj.row(t)
            .iter()
            .zip(traj.row(t - 1))
            .any(|(a, b)| (a - b).abs() > tol)
    };
    Ok((1..traj.nrows()).rev().find(|&t| moves(t)).map_or(1, |t| t + 1))
}
