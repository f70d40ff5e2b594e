//! One decode of the NAO model's size (10 joints, 10 image features, 100 units, latent 100), every step run
//! (the stop head never fires): `cargo bench -p action_decoder`. Weights are random: the cost does not depend
//! on their values.
use std::hint::black_box;

use action_decoder::{Arm, Decoder, Shape, Weights};
use criterion::{criterion_group, criterion_main, Criterion};

fn random(n: usize, seed: &mut u64) -> Vec<f32> {
    (0..n)
        .map(|_| {
            *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((*seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.2
        })
        .collect()
}

fn nao_sized() -> Decoder {
    let (j, i, u, z) = (10, 10, 100, 100);
    let seed = &mut 7u64;
    let w = Weights {
        cell: random((j + 1 + i + u) * 4 * u, seed),
        cell_bias: random(4 * u, seed),
        scale: vec![0.5; 4 * u],
        shift: vec![0.5; 4 * u],
        head: random(u * (j + 1), seed),
        head_bias: vec![-5.0; j + 1], // a stop probability far below any threshold
        stop_z: vec![0.0; z * (j + 1)],
        init: random(2 * u * (z + i), seed),
        init_bias: random(2 * u, seed),
        init_image: true,
        arm: Some(Arm {
            weight: random(2 * u, seed),
            bias: vec![0.0; 2],
            of_joint: [0, 0, 0, 0, 0, 1, 1, 1, 1, 1].to_vec(),
        }),
    };
    Decoder::new(
        Shape {
            joints: j,
            image: i,
            units: u,
            z,
        },
        w,
    )
    .expect("valid weights")
}

fn bench(c: &mut Criterion) {
    let d = nao_sized();
    let seed = &mut 11u64;
    let (z, start, image) = (random(100, seed), random(10, seed), random(10, seed));
    for steps in [26, 50] {
        c.bench_function(&format!("decode {steps} steps"), |b| {
            b.iter(|| {
                d.decode(black_box(&z), black_box(&start), black_box(&image), steps, 0.999)
                    .expect("decodes")
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
