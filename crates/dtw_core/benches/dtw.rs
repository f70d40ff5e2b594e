//! Criterion benches of the DTW kernels on the real NAO trajectories.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use dtw_core::{distance, matrix, LocalCost, Options};
use ndarray::{s, Array2};

#[path = "../tests/support/nao_impl.rs"]
mod nao;

fn bench_pair(c: &mut Criterion) {
    let all = nao::behaviors();
    let long: Vec<&Array2<f64>> = all.iter().filter(|t| t.nrows() >= 39).collect();
    let (x, y) = (long[0].slice(s![..39, ..]), long[1].slice(s![..39, ..]));
    let mut g = c.benchmark_group("pair 39x39x10");
    for local in [LocalCost::Euclidean, LocalCost::SqEuclidean] {
        let opts = Options { local, window: None };
        g.bench_function(format!("{local:?}"), |b| b.iter(|| distance(x, y, &opts).unwrap()));
    }
    g.finish();
}

fn bench_matrix(c: &mut Criterion) {
    let all = nao::behaviors();
    assert_eq!(all.len(), 432);
    let f64s: Vec<_> = all.iter().map(|t| t.view()).collect();
    let owned32: Vec<Array2<f32>> = all.iter().map(|t| t.mapv(|v| v as f32)).collect();
    let f32s: Vec<_> = owned32.iter().map(|t| t.view()).collect();
    let mut g = c.benchmark_group("NAO matrix 432x432");
    g.sample_size(10);
    g.throughput(Throughput::Elements((432 * 431 / 2) as u64));
    eprintln!("SIMD level: {}", dtw_core::simd_level());
    for local in [LocalCost::Euclidean, LocalCost::SqEuclidean] {
        let opts = Options { local, window: None };
        g.bench_function(format!("{local:?} f64"), |b| {
            b.iter(|| matrix(&f64s, None, &opts).unwrap())
        });
        g.bench_function(format!("{local:?} f32"), |b| {
            b.iter(|| matrix(&f32s, None, &opts).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench_pair, bench_matrix);
criterion_main!(benches);
