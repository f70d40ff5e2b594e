//! Every bad input is an `Err` whose message names the argument; none panics.

use dtw_core::normalize::{denormalize, normalize};
use dtw_core::trajectory::{motion_steps, resample};
use dtw_core::{
    distance, matrix, matrix_with_cancel, pairs, pairs_with_cancel, warping_path, Cancel, Error, LocalCost, Options,
};
use ndarray::{array, Array2};

fn msg<T>(r: Result<T, Error>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn single_pair() {
    let ok = Array2::<f64>::zeros((3, 2));
    let o = Options::default();
    assert_eq!(
        msg(distance(Array2::<f64>::zeros((0, 2)).view(), ok.view(), &o)),
        "x is empty: a trajectory needs at least one row"
    );
    assert_eq!(
        msg(distance(ok.view(), Array2::<f64>::zeros((2, 0)).view(), &o)),
        "y has no columns: a frame needs at least one value"
    );
    assert_eq!(
        msg(warping_path(ok.view(), Array2::<f64>::zeros((3, 5)).view(), &o)),
        "y has 5 columns but x has 2: all frames must have the same dimension"
    );
    let nan = array![[0.0, 1.0], [f64::NAN, 0.0]];
    assert_eq!(
        msg(distance(nan.view(), ok.view(), &o)),
        "x has NaN at row 1, column 0: values must be finite"
    );
    let inf = array![[0.0f32, f32::NEG_INFINITY]];
    assert_eq!(
        msg(distance(inf.view(), inf.view(), &o)),
        "x has -inf at row 0, column 1: values must be finite"
    );
}

#[test]
fn lists() {
    let a = Array2::<f64>::zeros((3, 2));
    let bad = Array2::<f64>::zeros((3, 4));
    let o = Options::default();
    assert_eq!(
        msg(pairs(&[a.view()], &[a.view(), a.view()], &o)),
        "xs has 1 trajectories but ys has 2: pairs needs two lists of the same length"
    );
    assert_eq!(
        msg(matrix(&[a.view(), a.view(), bad.view()], None, &o)),
        "xs[2] has 4 columns but xs[0] has 2: all frames must have the same dimension"
    );
    assert_eq!(
        msg(matrix(&[a.view()], Some(&[a.view(), bad.view()]), &o)),
        "ys[1] has 4 columns but xs[0] has 2: all frames must have the same dimension"
    );
    assert!(matrix::<f64>(&[], None, &o).unwrap().is_empty());
}

#[test]
fn local_cost_names() {
    assert_eq!("sqeuclidean".parse::<LocalCost>().unwrap(), LocalCost::SqEuclidean);
    assert_eq!(
        msg("manhattan".parse::<LocalCost>()),
        "local must be 'euclidean' or 'sqeuclidean', got \"manhattan\""
    );
}

#[test]
fn trajectory_tools() {
    let t = Array2::<f64>::zeros((4, 2));
    assert_eq!(
        msg(normalize(t.view(), &[0.0], &[1.0, 1.0], (-0.8, 0.8))),
        "lo: has 1 values but traj has 2 columns"
    );
    assert_eq!(
        msg(normalize(t.view(), &[0.0, 1.0], &[1.0, 1.0], (-0.8, 0.8))),
        "hi: joint 1 has hi 1 <= lo 1"
    );
    assert_eq!(
        msg(denormalize(t.view(), &[0.0, 0.0], &[1.0, 1.0], (1.0, 1.0))),
        "out: (1, 1) must be finite with out[0] < out[1]"
    );
    assert_eq!(msg(resample(t.view(), 0)), "length: must be at least 1");
    assert_eq!(
        msg(motion_steps(t.view(), f64::NAN)),
        "tol: must be finite and >= 0, got NaN"
    );
    assert_eq!(
        msg(resample(Array2::<f64>::zeros((0, 2)).view(), 3)),
        "traj is empty: a trajectory needs at least one row"
    );
}

#[test]
fn results_too_large_to_allocate_are_errors_not_aborts() {
    let long = Array2::<f64>::zeros((200_000, 1));
    let e = warping_path(long.view(), long.view(), &Options::default()).unwrap_err();
    assert!(matches!(e, Error::TooLarge { .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "the warping path of a 200000 x 200000 pair needs 40000000001 values, more memory than can be allocated"
    );
    assert_eq!(
        distance(
            long.view(),
            long.view(),
            &Options {
                window: Some(0),
                ..Options::default()
            }
        )
        .unwrap(),
        0.0
    );
    let tiny = Array2::<f64>::zeros((1, 1));
    let many = vec![tiny.view(); 150_000];
    let e = matrix(&many, None, &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "a 150000 x 150000 distance matrix needs 22500000000 values, more memory than can be allocated"
    );
}

#[test]
fn resampling_to_more_rows_than_memory_holds_is_an_error() {
    let t = Array2::<f64>::zeros((4, 10));
    assert_eq!(
        msg(resample(t.view(), 1 << 60)),
        "traj resampled to 1152921504606846976 rows needs 11529215046068469760 values, more memory than can be allocated"
    );
}

#[test]
fn a_windowed_warping_path_needs_memory_for_the_band_only() {
    // 200,000 x 200,000 needs 4e10 cells without a window; the band of 10 needs about 4.2e6.
    let long = Array2::<f64>::zeros((200_000, 1));
    let w = Options {
        window: Some(10),
        ..Options::default()
    };
    let (d, path) = warping_path(long.view(), long.view(), &w).unwrap();
    assert_eq!(d, 0.0);
    assert_eq!(path.len(), 200_000);
    assert!(path.iter().all(|&[i, j]| i == j));
}

#[test]
fn costs_that_overflow_are_errors_not_infinite_distances() {
    let big = array![[1e200, -1e200], [0.0, 1e200]];
    let small = array![[-1e200, 1e200], [0.0, -1e200]];
    let o = Options {
        local: LocalCost::SqEuclidean,
        ..Options::default()
    };
    let expected = "x and y: their DTW cost overflows f64 (largest |value| 1e200); scale the trajectories down";
    assert_eq!(msg(distance(big.view(), small.view(), &o)), expected);
    assert_eq!(msg(warping_path(big.view(), small.view(), &o)), expected);
    assert_eq!(
        msg(pairs(&[small.view(), big.view()], &[small.view(), small.view()], &o)),
        "xs[1] and ys[1]: their DTW cost overflows f64 (largest |value| 1e200); scale the trajectories down"
    );
    assert_eq!(
        msg(matrix(&[small.view(), big.view()], None, &o)),
        "xs[0] and xs[1]: their DTW cost overflows f64 (largest |value| 1e200); scale the trajectories down"
    );
    let big32 = array![[1e20f32], [-1e20]];
    assert!(msg(distance(
        big32.view(),
        big32.slice(ndarray::s![..;-1, ..]),
        &Options::default()
    ))
    .contains("overflows f32"));
    // Where no path fits the window, inf is the answer, not an overflow.
    let short = array![[0.0, 0.0]];
    let w = Options {
        window: Some(0),
        ..Options::default()
    };
    assert_eq!(distance(big.view(), short.view(), &w).unwrap(), f64::INFINITY);
}

#[test]
fn a_requested_cancel_ends_batched_calls_with_interrupted() {
    let a = Array2::<f64>::zeros((5, 2));
    let cancel = Cancel::default();
    cancel.request();
    let o = Options::default();
    assert_eq!(
        pairs_with_cancel(&[a.view()], &[a.view()], &o, &cancel).unwrap_err(),
        Error::Interrupted
    );
    assert_eq!(
        matrix_with_cancel(&[a.view()], None, &o, &cancel).unwrap_err(),
        Error::Interrupted
    );
    assert_eq!(
        matrix_with_cancel(&[a.view()], None, &o, &Cancel::default()).unwrap()[[0, 0]],
        0.0
    );
}
