//! The private native module `rprae_rt._native`: thin pyo3 wrappers over
//! `dtw_core` (here) and `action_decoder` (`decoder`). Each wrapper converts its arguments, runs the core with the
//! GIL released, and turns errors into Python exceptions in one place
//! (`run`). Dtype dispatch, defaults and argument checks that need Python
//! objects live in `rprae_rt.dtw` and `rprae_rt.trajectory`.

mod decoder;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use dtw_core::{Cancel, Error, Lanes, LocalCost, Options};
use ndarray::{Array1, Array2, ArrayView2};
use numpy::{Element, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// How often a long batched call looks for Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

type Caught<R> = std::thread::Result<Result<R, Error>>;

/// Run `f` without the GIL; see `raise` for what its outcome becomes.
fn run<R: Send>(py: Python<'_>, f: impl FnOnce() -> Result<R, Error> + Send) -> PyResult<R> {
    raise(py.detach(|| catch_unwind(AssertUnwindSafe(f))))
}

/// `run` for the batched calls: `f` runs on a scoped thread while this one
/// checks for signals, so Ctrl-C cancels it between packs instead of after it.
fn run_interruptible<R: Send>(py: Python<'_>, f: impl FnOnce(&Cancel) -> Result<R, Error> + Send) -> PyResult<R> {
    let cancel = Cancel::default();
    std::thread::scope(|s| {
        let (tx, mut rx) = mpsc::channel::<Caught<R>>();
        let cancel = &cancel;
        s.spawn(move || tx.send(catch_unwind(AssertUnwindSafe(|| f(cancel)))));
        loop {
            let (back, got) = py.detach(move || {
                let got = rx.recv_timeout(SIGNAL_POLL);
                (rx, got)
            });
            rx = back;
            match got {
                Ok(outcome) => return raise(outcome),
                Err(RecvTimeoutError::Disconnected) => return raise(Err(Box::new("worker ended"))),
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(signal) = py.check_signals() {
                        cancel.request();
                        let _ = py.detach(move || rx.recv());
                        return Err(signal);
                    }
                }
            }
        }
    })
}

/// A core error becomes ValueError (MemoryError when too large), and a panic
/// (a bug: inputs are validated) becomes RuntimeError instead of reaching Python.
fn raise<R>(outcome: Caught<R>) -> PyResult<R> {
    outcome
        .map_err(|_| PyRuntimeError::new_err("internal error in dtw_core (please report it)"))?
        .map_err(|e| match e {
            Error::TooLarge { .. } => PyMemoryError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        })
}

fn options(local: &str, window: Option<usize>) -> PyResult<Options> {
    let local: LocalCost = local.parse().map_err(|e: Error| PyValueError::new_err(e.to_string()))?;
    Ok(Options { local, window })
}

fn views<'a, T: Element>(arrays: &'a [PyReadonlyArray2<'_, T>]) -> Vec<ArrayView2<'a, T>> {
    arrays.iter().map(|a| a.as_array()).collect()
}

fn distance<T: Lanes + Element>(
    py: Python<'_>,
    x: PyReadonlyArray2<T>,
    y: PyReadonlyArray2<T>,
    local: &str,
    window: Option<usize>,
) -> PyResult<f64> {
    let opts = options(local, window)?;
    let (x, y) = (x.as_array(), y.as_array());
    run(py, || dtw_core::distance(x, y, &opts))
}

fn warping_path<'py, T: Lanes + Element>(
    py: Python<'py>,
    x: PyReadonlyArray2<T>,
    y: PyReadonlyArray2<T>,
    local: &str,
    window: Option<usize>,
) -> PyResult<(f64, Bound<'py, PyArray2<i64>>)> {
    let opts = options(local, window)?;
    let (x, y) = (x.as_array(), y.as_array());
    let (dist, path) = run(py, || dtw_core::warping_path(x, y, &opts))?;
    let flat: Vec<i64> = path.iter().flat_map(|&[i, j]| [i as i64, j as i64]).collect();
    let path = Array2::from_shape_vec((path.len(), 2), flat).expect("two indices per step");
    Ok((dist, path.into_pyarray(py)))
}

fn pairs<'py, T: Lanes + Element>(
    py: Python<'py>,
    xs: Vec<PyReadonlyArray2<T>>,
    ys: Vec<PyReadonlyArray2<T>>,
    local: &str,
    window: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let opts = options(local, window)?;
    let (xs, ys) = (views(&xs), views(&ys));
    let values = run_interruptible(py, |c| dtw_core::pairs_with_cancel(&xs, &ys, &opts, c))?;
    Ok(Array1::from(values).into_pyarray(py))
}

fn matrix<'py, T: Lanes + Element>(
    py: Python<'py>,
    xs: Vec<PyReadonlyArray2<T>>,
    ys: Option<Vec<PyReadonlyArray2<T>>>,
    local: &str,
    window: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let opts = options(local, window)?;
    let xs = views(&xs);
    let ys = ys.as_deref().map(views);
    Ok(run_interruptible(py, |c| dtw_core::matrix_with_cancel(&xs, ys.as_deref(), &opts, c))?.into_pyarray(py))
}

macro_rules! typed {
    ($t:ty, $distance:ident, $path:ident, $pairs:ident, $matrix:ident) => {
        /// DTW distance of one pair of (T, d) arrays.
        #[pyfunction]
        fn $distance(
            py: Python<'_>,
            x: PyReadonlyArray2<$t>,
            y: PyReadonlyArray2<$t>,
            local: &str,
            window: Option<usize>,
        ) -> PyResult<f64> {
            distance(py, x, y, local, window)
        }
        /// DTW distance and warping path (k, 2) of one pair.
        #[pyfunction]
        fn $path<'py>(
            py: Python<'py>,
            x: PyReadonlyArray2<$t>,
            y: PyReadonlyArray2<$t>,
            local: &str,
            window: Option<usize>,
        ) -> PyResult<(f64, Bound<'py, PyArray2<i64>>)> {
            warping_path(py, x, y, local, window)
        }
        /// DTW distances of xs[k] and ys[k], one per k.
        #[pyfunction]
        fn $pairs<'py>(
            py: Python<'py>,
            xs: Vec<PyReadonlyArray2<$t>>,
            ys: Vec<PyReadonlyArray2<$t>>,
            local: &str,
            window: Option<usize>,
        ) -> PyResult<Bound<'py, PyArray1<f64>>> {
            pairs(py, xs, ys, local, window)
        }
        /// DTW distance matrix of xs against ys (or xs itself when ys is None).
        #[pyfunction]
        #[pyo3(signature = (xs, ys, local, window))]
        fn $matrix<'py>(
            py: Python<'py>,
            xs: Vec<PyReadonlyArray2<$t>>,
            ys: Option<Vec<PyReadonlyArray2<$t>>>,
            local: &str,
            window: Option<usize>,
        ) -> PyResult<Bound<'py, PyArray2<f64>>> {
            matrix(py, xs, ys, local, window)
        }
    };
}
typed!(f64, distance_f64, warping_path_f64, pairs_f64, matrix_f64);
typed!(f32, distance_f32, warping_path_f32, pairs_f32, matrix_f32);

/// Map traj (T, d) from per-joint [lo, hi] onto [out_lo, out_hi].
#[pyfunction]
fn normalize<'py>(
    py: Python<'py>,
    traj: PyReadonlyArray2<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    out: (f64, f64),
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let traj = traj.as_array();
    Ok(run(py, || dtw_core::normalize::normalize(traj, &lo, &hi, out))?.into_pyarray(py))
}

/// Inverse of normalize.
#[pyfunction]
fn denormalize<'py>(
    py: Python<'py>,
    traj: PyReadonlyArray2<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    out: (f64, f64),
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let traj = traj.as_array();
    Ok(run(py, || dtw_core::normalize::denormalize(traj, &lo, &hi, out))?.into_pyarray(py))
}

/// traj (T, d) linearly resampled to length rows.
#[pyfunction]
fn resample<'py>(py: Python<'py>, traj: PyReadonlyArray2<f64>, length: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let traj = traj.as_array();
    Ok(run(py, || dtw_core::trajectory::resample(traj, length))?.into_pyarray(py))
}

/// Rows up to the last step where some joint moves more than tol.
#[pyfunction]
fn motion_steps(py: Python<'_>, traj: PyReadonlyArray2<f64>, tol: f64) -> PyResult<usize> {
    let traj = traj.as_array();
    run(py, || dtw_core::trajectory::motion_steps(traj, tol))
}

/// The SIMD instruction set the batched DTW forms use on this CPU.
#[pyfunction]
fn simd_level() -> &'static str {
    dtw_core::simd_level()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(distance_f64, m)?)?;
    m.add_function(wrap_pyfunction!(distance_f32, m)?)?;
    m.add_function(wrap_pyfunction!(warping_path_f64, m)?)?;
    m.add_function(wrap_pyfunction!(warping_path_f32, m)?)?;
    m.add_function(wrap_pyfunction!(pairs_f64, m)?)?;
    m.add_function(wrap_pyfunction!(pairs_f32, m)?)?;
    m.add_function(wrap_pyfunction!(matrix_f64, m)?)?;
    m.add_function(wrap_pyfunction!(matrix_f32, m)?)?;
    m.add_function(wrap_pyfunction!(normalize, m)?)?;
    m.add_function(wrap_pyfunction!(denormalize, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(motion_steps, m)?)?;
    m.add_function(wrap_pyfunction!(simd_level, m)?)?;
    m.add_class::<decoder::ActionDecoder>()?;
    Ok(())
}
