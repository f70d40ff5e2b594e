//! Between a robot's joint ranges and the model's range.
//!
//! `normalize` maps each joint `k` linearly from `[lo[k], hi[k]]` (robot
//! units, e.g. radians) onto `[out.0, out.1]` (the model's units, `-0.8..0.8`
//! for the NAO data); `denormalize` is its inverse. Values outside the range
//! map linearly outside it: nothing is clipped.

use ndarray::{Array2, ArrayView2, Axis};

use crate::validate::check_one;
use crate::Error;

/// `traj` (T, d) in robot units to the model's range.
pub fn normalize(traj: ArrayView2<f64>, lo: &[f64], hi: &[f64], out: (f64, f64)) -> Result<Array2<f64>, Error> {
    let (scale, offset) = affine(&traj, lo, hi, out)?;
    Ok(apply(traj, &scale, &offset))
}

/// `traj` (T, d) in the model's range back to robot units.
pub fn denormalize(traj: ArrayView2<f64>, lo: &[f64], hi: &[f64], out: (f64, f64)) -> Result<Array2<f64>, Error> {
    let (scale, offset) = affine(&traj, lo, hi, out)?;
    let inv_scale: Vec<f64> = scale.iter().map(|s| 1.0 / s).collect();
    let inv_offset: Vec<f64> = offset.iter().zip(&scale).map(|(o, s)| -o / s).collect();
    Ok(apply(traj, &inv_scale, &inv_offset))
}

/// Per joint `(scale, offset)` with `normalized = raw * scale + offset`.
fn affine(traj: &ArrayView2<f64>, lo: &[f64], hi: &[f64], out: (f64, f64)) -> Result<(Vec<f64>, Vec<f64>), Error> {
    check_one(traj, || "traj".into())?;
    let d = traj.ncols();
    for (name, v) in [("lo", lo), ("hi", hi)] {
        if v.len() != d {
            return Err(Error::invalid(
                name,
                format!("has {} values but traj has {d} columns", v.len()),
            ));
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::invalid(
                name,
                format!("value {} at joint {k} is not finite", v[k]),
            ));
        }
    }
    if let Some(k) = (0..d).find(|&k| hi[k] <= lo[k]) {
        return Err(Error::invalid(
            "hi",
            format!("joint {k} has hi {} <= lo {}", hi[k], lo[k]),
        ));
    }
    if !(out.0.is_finite() && out.1.is_finite() && out.1 > out.0) {
        return Err(Error::invalid(
            "out",
            format!("({}, {}) must be finite with out[0] < out[1]", out.0, out.1),
        ));
    }
    let scale: Vec<f64> = (0..d).map(|k| (out.1 - out.0) / (hi[k] - lo[k])).collect();
    let offset: Vec<f64> = (0..d).map(|k| out.0 - lo[k] * scale[k]).collect();
    Ok((scale, offset))
}

fn apply(traj: ArrayView2<f64>, scale: &[f64], offset: &[f64]) -> Array2<f64> {
    let mut res = traj.to_owned();
    for mut row in res.axis_iter_mut(Axis(0)) {
        for ((v, s), o) in row.iter_mut().zip(scale).zip(offset) {
            *v = *v * s + o;
        }
    }
    res
}
