//! The decoder against the model's definition (rprae_train.model.rprae.ActionRAE.decode) written out in f64 with
//! textbook sigmoids, from weights in PyTorch's layout converted to the graph's as the exporter converts them.

use action_decoder::{Arm, Decoder, Error, Shape, Weights};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// An action decoder in PyTorch's layout: LSTM cell (gates i, f, g, o), joints head, stop head on (h, z),
/// initial state from (z, image) through tanh, arm head on the initial h.
#[derive(Debug, Clone)]
struct Torch {
    shape: Shape,
    w_ih: Vec<f64>, // (4U, J + I)
    w_hh: Vec<f64>, // (4U, U)
    b: Vec<f64>,    // (4U,): b_ih + b_hh
    out: Vec<f64>,  // (J, U)
    out_b: Vec<f64>,
    stop: Vec<f64>, // (U + Z,)
    stop_b: f64,
    init: Vec<f64>, // (2U, Z + I)
    init_b: Vec<f64>,
    arm: Vec<f64>, // (2, U)
    arm_b: Vec<f64>,
    of_joint: Vec<usize>,
}

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Torch {
    fn decode(&self, z: &[f64], start: &[f64], image: &[f64], steps: usize, threshold: f64) -> Vec<Vec<f64>> {
        let Shape {
            joints: nj,
            image: ni,
            units: u,
            z: nz,
        } = self.shape;
        let zi: Vec<f64> = z.iter().chain(image).copied().collect();
        let state: Vec<f64> = (0..2 * u)
            .map(|o| (self.init_b[o] + dot(&self.init[o * (nz + ni)..(o + 1) * (nz + ni)], &zi)).tanh())
            .collect();
        let (mut h, mut c) = (state[..u].to_vec(), state[u..].to_vec());
        let logits: Vec<f64> = (0..2)
            .map(|a| self.arm_b[a] + dot(&self.arm[a * u..(a + 1) * u], &h))
            .collect();
        let p = [sigmoid(logits[0] - logits[1]), sigmoid(logits[1] - logits[0])];
        let gate: Vec<f64> = self.of_joint.iter().map(|&a| p[a]).collect();
        let mut prev = start.to_vec();
        let mut rows = vec![prev.clone()];
        for _ in 1..steps {
            let x: Vec<f64> = prev.iter().chain(image).copied().collect();
            let pre: Vec<f64> = (0..4 * u)
                .map(|r| {
                    self.b[r]
                        + dot(&self.w_ih[r * (nj + ni)..(r + 1) * (nj + ni)], &x)
                        + dot(&self.w_hh[r * u..(r + 1) * u], &h)
                })
                .collect();
            for k in 0..u {
                let (i, f, g, o) = (
                    sigmoid(pre[k]),
                    sigmoid(pre[u + k]),
                    pre[2 * u + k].tanh(),
                    sigmoid(pre[3 * u + k]),
                );
                c[k] = f * c[k] + i * g;
                h[k] = o * c[k].tanh();
            }
            prev = (0..nj)
                .map(|j| {
                    start[j] + gate[j] * ((self.out_b[j] + dot(&self.out[j * u..(j + 1) * u], &h)).tanh() - start[j])
                })
                .collect();
            rows.push(prev.clone());
            let hz: Vec<f64> = h.iter().chain(z).copied().collect();
            if sigmoid(self.stop_b + dot(&self.stop, &hz)) >= threshold {
                break;
            }
        }
        rows
    }

    /// The graph's layout, as rprae_train.bundle.export._ActionDecoder builds it.
    fn graph(&self) -> Weights {
        let Shape {
            joints: nj,
            image: ni,
            units: u,
            z: nz,
        } = self.shape;
        let half = |r: usize| if (2 * u..3 * u).contains(&r) { 1.0 } else { 0.5 };
        let width = nj + 1 + ni + u;
        let mut cell = vec![0f32; width * 4 * u]; // (J + 1 + I + U, 4U): row, a zero stop column, image, h
        for r in 0..4 * u {
            for k in 0..width {
                let v = if k < nj {
                    self.w_ih[r * (nj + ni) + k]
                } else if k == nj {
                    0.0
                } else if k < nj + 1 + ni {
                    self.w_ih[r * (nj + ni) + k - 1]
                } else {
                    self.w_hh[r * u + k - nj - 1 - ni]
                };
                cell[k * 4 * u + r] = (v * half(r)) as f32;
            }
        }
        let mut head = vec![0f32; u * (nj + 1)];
        for k in 0..u {
            for j in 0..nj {
                head[k * (nj + 1) + j] = self.out[j * u + k] as f32;
            }
            head[k * (nj + 1) + nj] = (0.5 * self.stop[k]) as f32;
        }
        let mut stop_z = vec![0f32; nz * (nj + 1)];
        for k in 0..nz {
            stop_z[k * (nj + 1) + nj] = (0.5 * self.stop[u + k]) as f32;
        }
        let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let mut head_bias = f32s(&self.out_b);
        head_bias.push((0.5 * self.stop_b) as f32);
        Weights {
            cell,
            cell_bias: (0..4 * u).map(|r| (self.b[r] * half(r)) as f32).collect(),
            scale: (0..4 * u).map(|r| half(r) as f32).collect(),
            shift: (0..4 * u).map(|r| if half(r) == 0.5 { 0.5 } else { 0.0 }).collect(),
            head,
            head_bias,
            stop_z,
            init: f32s(&self.init),
            init_bias: f32s(&self.init_b),
            init_image: true,
            arm: Some(Arm {
                weight: f32s(&self.arm),
                bias: f32s(&self.arm_b),
                of_joint: self.of_joint.clone(),
            }),
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn values(n: usize, scale: f64) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-scale..scale, n)
}

fn torch() -> impl Strategy<Value = (Torch, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..12, 0usize..5, 1usize..40, 1usize..9)
        .prop_flat_map(|(nj, ni, u, nz)| {
            let shape = Shape {
                joints: nj,
                image: ni,
                units: u,
                z: nz,
            };
            (
                Just(shape),
                (
                    values(4 * u * (nj + ni), 0.8),
                    values(4 * u * u, 0.8),
                    values(4 * u, 0.5),
                ),
                (values(nj * u, 0.8), values(nj, 0.3), values(u + nz, 1.0), -2.0..2.0f64),
                (
                    values(2 * u * (nz + ni), 0.8),
                    values(2 * u, 0.3),
                    values(2 * u, 1.0),
                    values(2, 0.3),
                ),
                proptest::collection::vec(0usize..2, nj),
                (values(nz, 1.0), values(nj, 0.8), values(ni, 1.0)),
            )
        })
        .prop_map(
            |(shape, (w_ih, w_hh, b), (out, out_b, stop, stop_b), (init, init_b, arm, arm_b), of_joint, inputs)| {
                let t = Torch {
                    shape,
                    w_ih,
                    w_hh,
                    b,
                    out,
                    out_b,
                    stop,
                    stop_b,
                    init,
                    init_b,
                    arm,
                    arm_b,
                    of_joint,
                };
                (t, inputs.0, inputs.1, inputs.2)
            },
        )
}

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

proptest! {
    #[test]
    fn decodes_as_the_model_defines_it((t, z, start, image) in torch(), threshold in 0.2..0.95f64) {
        let d = Decoder::new(t.shape, t.graph()).expect("valid weights");
        let got = d.decode(&f32s(&z), &f32s(&start), &f32s(&image), 30, threshold as f32).expect("decodes");
        let want = t.decode(&z, &start, &image, 30, threshold);
        prop_assume!(got.stop.iter().all(|&p| (p as f64 - threshold).abs() > 1e-4)); // a stop this close may flip
        prop_assert_eq!(got.steps, want.len());
        prop_assert_eq!(got.joints.len(), got.steps * t.shape.joints);
        for (row, want_row) in got.joints.chunks(t.shape.joints).zip(&want) {
            for (&a, &b) in row.iter().zip(want_row) {
                prop_assert!((a as f64 - b).abs() < 1e-4, "{} vs {}", a, b);
            }
        }
        prop_assert!(got.stop[..got.steps - 1].iter().skip(1).all(|&p| (p as f64) < threshold));
    }
}

fn small() -> (Shape, Weights) {
    let t = torch()
        .new_tree(&mut proptest::test_runner::TestRunner::deterministic())
        .expect("a tree")
        .current()
        .0;
    (t.shape, t.graph())
}

#[test]
fn weights_of_the_wrong_length_or_not_finite_are_named() {
    let (shape, mut w) = small();
    w.cell.pop();
    assert!(matches!(
        Decoder::new(shape, w.clone()),
        Err(Error::Length { name: "cell", .. })
    ));
    let (_, mut w) = small();
    w.head_bias[0] = f32::NAN;
    let err = Decoder::new(shape, w).unwrap_err();
    assert_eq!(err.to_string(), "head_bias has NaN at index 0: values must be finite");
}

#[test]
fn inputs_of_the_wrong_length_or_not_finite_are_named() {
    let (shape, w) = small();
    let d = Decoder::new(shape, w).expect("valid weights");
    let (z, start, image) = (vec![0.0; shape.z], vec![0.0; shape.joints], vec![0.0; shape.image]);
    let err = d.decode(&z[1..], &start, &image, 10, 0.5).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "z has {} values where the decoder's shape needs {}",
            shape.z - 1,
            shape.z
        )
    );
    let mut bad = start.clone();
    bad[0] = f32::INFINITY;
    assert!(matches!(
        d.decode(&z, &bad, &image, 10, 0.5),
        Err(Error::NonFinite { name: "start", .. })
    ));
    assert!(matches!(d.decode(&z, &start, &image, 1, 0.5), Err(Error::Invalid(_))));
    assert!(matches!(d.decode(&z, &start, &image, 10, 1.0), Err(Error::Invalid(_))));
}

#[test]
fn a_stop_that_never_fires_runs_every_step_and_one_at_once_stops_after_one() {
    let (shape, mut w) = small();
    w.head_bias[shape.joints] = -30.0; // half the stop logit: probability ~0
    let d = Decoder::new(shape, w.clone()).expect("valid weights");
    let (z, start, image) = (vec![0.0; shape.z], vec![0.1; shape.joints], vec![0.0; shape.image]);
    assert_eq!(d.decode(&z, &start, &image, 17, 0.5).expect("decodes").steps, 17);
    w.head_bias[shape.joints] = 30.0;
    let t = Decoder::new(shape, w)
        .expect("valid weights")
        .decode(&z, &start, &image, 17, 0.5)
        .expect("decodes");
    assert_eq!((t.steps, &t.joints[..shape.joints]), (2, &start[..]));
}
