//! DTW properties on generated inputs: 6 properties x 1,500 cases.

use dtw_core::{distance, matrix, pairs, warping_path, LocalCost, Options};
use ndarray::Array2;
use proptest::prelude::*;

const CASES: u32 = 1500;

/// The definition with the whole accumulated-cost matrix, written independently of the crate.
fn brute_force(x: &Array2<f64>, y: &Array2<f64>, opts: &Options) -> f64 {
    let (n, m) = (x.nrows(), y.nrows());
    let mut acc = vec![vec![f64::INFINITY; m + 1]; n + 1];
    acc[0][0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            if opts.window.is_some_and(|w| i.abs_diff(j) > w) {
                continue;
            }
            let sq: f64 = x
                .row(i - 1)
                .iter()
                .zip(y.row(j - 1))
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            let c = if opts.local == LocalCost::SqEuclidean {
                sq
            } else {
                sq.sqrt()
            };
            acc[i][j] = c + acc[i - 1][j - 1].min(acc[i - 1][j]).min(acc[i][j - 1]);
        }
    }
    let total = acc[n][m];
    if opts.local == LocalCost::SqEuclidean {
        total.sqrt()
    } else {
        total
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a.is_infinite() && b.is_infinite()) || (a - b).abs() <= rel * b.abs().max(1e-9)
}

fn trajectory(d: usize) -> impl Strategy<Value = Array2<f64>> {
    (1usize..12).prop_flat_map(move |n| {
        proptest::collection::vec(-100.0f64..100.0, n * d).prop_map(move |v| Array2::from_shape_vec((n, d), v).unwrap())
    })
}

fn pair() -> impl Strategy<Value = (Array2<f64>, Array2<f64>)> {
    (1usize..5).prop_flat_map(|d| (trajectory(d), trajectory(d)))
}

fn options() -> impl Strategy<Value = Options> {
    let local = prop_oneof![Just(LocalCost::Euclidean), Just(LocalCost::SqEuclidean)];
    (local, proptest::option::of(0usize..12)).prop_map(|(local, window)| Options { local, window })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn self_distance_is_zero((x, _) in pair(), opts in options()) {
        prop_assert_eq!(distance(x.view(), x.view(), &opts).unwrap(), 0.0);
    }

    #[test]
    fn symmetric_and_non_negative((x, y) in pair(), opts in options()) {
        let a = distance(x.view(), y.view(), &opts).unwrap();
        let b = distance(y.view(), x.view(), &opts).unwrap();
        prop_assert!(a >= 0.0);
        prop_assert!(close(a, b, 1e-12), "{} vs {}", a, b);
    }

    #[test]
    fn agrees_with_brute_force((x, y) in pair(), opts in options()) {
        let got = distance(x.view(), y.view(), &opts).unwrap();
        let want = brute_force(&x, &y, &opts);
        prop_assert!(close(got, want, 1e-12), "{} vs {}", got, want);
    }

    #[test]
    fn unbounded_window_equals_no_window((x, y) in pair(), opts in options()) {
        let wide = Options { window: Some(x.nrows().max(y.nrows())), ..opts };
        let none = Options { window: None, ..opts };
        prop_assert_eq!(distance(x.view(), y.view(), &wide).unwrap(), distance(x.view(), y.view(), &none).unwrap());
    }

    #[test]
    fn path_cost_sums_to_the_distance((x, y) in pair(), opts in options()) {
        let (dist, path) = warping_path(x.view(), y.view(), &opts).unwrap();
        prop_assert_eq!(dist, distance(x.view(), y.view(), &opts).unwrap());
        if dist.is_infinite() {
            prop_assert!(path.is_empty());
        } else {
            prop_assert_eq!(path[0], [0, 0]);
            prop_assert_eq!(*path.last().unwrap(), [x.nrows() - 1, y.nrows() - 1]);
            let sq: Vec<f64> = path.iter().map(|&[i, j]| x.row(i).iter().zip(y.row(j)).map(|(a, b)| (a - b) * (a - b)).sum()).collect();
            let total = if opts.local == LocalCost::SqEuclidean { sq.iter().sum::<f64>().sqrt() } else { sq.iter().map(|s| s.sqrt()).sum() };
            prop_assert!(close(total, dist, 1e-9), "{} vs {}", total, dist);
        }
    }

    #[test]
    fn batched_forms_equal_single_pairs(ps in proptest::collection::vec(pair(), 1..20), opts in options()) {
        let d = ps[0].0.ncols();
        let ps: Vec<_> = ps.into_iter().filter(|p| p.0.ncols() == d).collect();
        let xs: Vec<_> = ps.iter().map(|p| p.0.view()).collect();
        let ys: Vec<_> = ps.iter().map(|p| p.1.view()).collect();
        let want: Vec<f64> = ps.iter().map(|p| distance(p.0.view(), p.1.view(), &opts).unwrap()).collect();
        let got = pairs(&xs, &ys, &opts).unwrap();
        let full = matrix(&xs, Some(&ys), &opts).unwrap();
        let sym = matrix(&xs, None, &opts).unwrap();
        for k in 0..want.len() {
            prop_assert!(close(got[k], want[k], 1e-12), "pair {}: {} vs {}", k, got[k], want[k]);
            prop_assert!(close(full[[k, k]], want[k], 1e-12));
            prop_assert_eq!(sym[[k, k]], 0.0);
            for j in 0..want.len() {
                prop_assert_eq!(sym[[k, j]], sym[[j, k]]);
                prop_assert!(close(sym[[k, j]], distance(xs[k], xs[j], &opts).unwrap(), 1e-12));
            }
        }
    }
}
