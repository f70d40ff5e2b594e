//! On the real NAO trajectories: the batched matrix against single pairs, float32 against float64, and normalization.

use dtw_core::normalize::{denormalize, normalize};
use dtw_core::{distance, matrix, LocalCost, Options};
use ndarray::Array2;

mod support;
use support::nao;

#[test]
fn batched_matrix_matches_single_pairs() {
    let all = nao::behaviors();
    assert_eq!(all.len(), 432);
    let sample: Vec<_> = all.iter().step_by(9).map(|t| t.view()).collect();
    for local in [LocalCost::Euclidean, LocalCost::SqEuclidean] {
        let opts = Options { local, window: None };
        let m = matrix(&sample, None, &opts).unwrap();
        for i in 0..sample.len() {
            for j in 0..sample.len() {
                let want = distance(sample[i], sample[j], &opts).unwrap();
                assert!(
                    (m[[i, j]] - want).abs() <= 1e-12 * want.max(1.0),
                    "{i} {j}: {} vs {want}",
                    m[[i, j]]
                );
            }
        }
        let owned: Vec<Array2<f32>> = sample.iter().map(|t| t.mapv(|v| v as f32)).collect();
        let single: Vec<_> = owned.iter().map(|t| t.view()).collect();
        let m32 = matrix(&single, None, &opts).unwrap();
        for (a, b) in m32.iter().zip(m.iter()) {
            assert!((a - b).abs() <= 1e-5 * b.max(1.0), "{a} vs {b}");
        }
    }
}

#[test]
fn normalization_round_trips_on_nao() {
    let lo = [
        -2.0857, -0.3142, -2.0857, -1.5446, -1.8238, -2.0857, -1.3265, -2.0857, 0.0349, -1.8238,
    ];
    let hi = [
        2.0857, 1.3265, 2.0857, -0.0349, 1.8238, 2.0857, 0.3142, 2.0857, 1.5446, 1.8238,
    ];
    for t in nao::behaviors().iter().take(20) {
        let raw = denormalize(t.view(), &lo, &hi, (-0.8, 0.8)).unwrap();
        let back = normalize(raw.view(), &lo, &hi, (-0.8, 0.8)).unwrap();
        for (a, b) in back.iter().zip(t.iter()) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
