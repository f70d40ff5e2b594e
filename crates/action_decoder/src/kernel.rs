//! One decode, written once over slices and compiled per instruction set (AVX2 with FMA where the CPU has it,
//! else portable), so that its loops vectorize; the level is picked once, at run time.

use std::sync::OnceLock;

use crate::panels::{layout, Panels};
use crate::{Decoder, Shape, Trajectory};

pub(crate) fn decode(d: &Decoder, z: &[f32], start: &[f32], image: &[f32], steps: usize, threshold: f32) -> Trajectory {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 and FMA (checked by `avx2`).
        return unsafe { decode_avx2(d, z, start, image, steps, threshold) };
    }
    #[cfg(target_arch = "x86_64")]
    return run::<Plain>(d, z, start, image, steps, threshold); // without FMA, mul_add is a slow library call
    #[cfg(not(target_arch = "x86_64"))]
    run::<Fused>(d, z, start, image, steps, threshold)
}

/// a * b + c, fused (one rounding, as onnxruntime's kernels compute) or not.
trait MulAdd {
    fn mul_add(a: f32, b: f32, c: f32) -> f32;
}

struct Fused;
impl MulAdd for Fused {
    #[inline(always)]
    fn mul_add(a: f32, b: f32, c: f32) -> f32 {
        a.mul_add(b, c)
    }
}

#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
struct Plain;
impl MulAdd for Plain {
    #[inline(always)]
    fn mul_add(a: f32, b: f32, c: f32) -> f32 {
        a * b + c
    }
}

#[cfg(target_arch = "x86_64")]
fn avx2() -> bool {
    static AVX2: OnceLock<bool> = OnceLock::new();
    *AVX2.get_or_init(|| {
        std::env::var("RPRAE_SIMD").ok().as_deref() != Some("portable")
            && std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("fma")
    })
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn decode_avx2(
    d: &Decoder,
    z: &[f32],
    start: &[f32],
    image: &[f32],
    steps: usize,
    threshold: f32,
) -> Trajectory {
    run::<Fused>(d, z, start, image, steps, threshold)
}

#[inline(always)]
fn run<M: MulAdd>(d: &Decoder, z: &[f32], start: &[f32], image: &[f32], steps: usize, threshold: f32) -> Trajectory {
    let Shape {
        joints: nj,
        image: ni,
        units: u,
        ..
    } = d.shape;
    let w = &d.w;
    let width = nj + 1;

    let mut state = initial_state::<M>(d, z, image);
    let (h, c) = state.split_at_mut(u);
    let mut head_bias = padded(&w.head_bias, d.head.cols); // the stop logit's part from z: the same every step
    gemv::<M>(&mut head_bias, z, &d.stop_z);
    let gate = w.arm.as_ref().map(|arm| joint_gate::<M>(arm, h, nj));
    // The cell's input, laid out as the graph concatenates it: row (J + 1), image (I), h (U).
    let mut x = [start, &[0.0], image, &*h].concat(); // the stop column of row 0: probability 0.5, unused
    let first = x[..width].to_vec();
    let (mut joints, mut stop) = (start.to_vec(), vec![0.5f32]);
    let cell_bias = padded(&w.cell_bias, d.cell.cols);
    let (mut gates, mut out) = (vec![0f32; d.cell.cols], vec![0f32; d.head.cols]);
    for _ in 1..steps {
        gates.copy_from_slice(&cell_bias);
        gemv::<M>(&mut gates, &x, &d.cell);
        tanh::<M>(&mut gates);
        for ((g, &s), &t) in gates.iter_mut().zip(&w.scale).zip(&w.shift) {
            *g = *g * s + t;
        }
        let (i, rest) = gates.split_at(u);
        let (f, rest) = rest.split_at(u);
        let (g, o) = rest.split_at(u);
        for k in 0..u {
            c[k] = f[k] * c[k] + i[k] * g[k];
        }
        h.copy_from_slice(c);
        tanh::<M>(h);
        for (hk, &ok) in h.iter_mut().zip(o) {
            *hk *= ok;
        }
        out.copy_from_slice(&head_bias);
        gemv::<M>(&mut out, h, &d.head);
        tanh::<M>(&mut out);
        let row = &mut x[..width];
        match &gate {
            Some(gate) => {
                for k in 0..width {
                    row[k] = first[k] + gate[k] * (out[k] - first[k]);
                }
            }
            None => row.copy_from_slice(&out[..width]),
        }
        x[width + ni..].copy_from_slice(h);
        joints.extend_from_slice(&x[..nj]);
        let p = x[nj] * 0.5 + 0.5;
        stop.push(p);
        if p >= threshold {
            break;
        }
    }
    let steps = stop.len();
    Trajectory { joints, stop, steps }
}

/// (h, c) of the first step, (2U): (z [, image]) init^T + bias [, then tanh].
#[inline(always)]
fn initial_state<M: MulAdd>(d: &Decoder, z: &[f32], image: &[f32]) -> Vec<f32> {
    let w = &d.w;
    let input = if w.init_image { [z, image].concat() } else { z.to_vec() };
    let mut state = padded(&w.init_bias, d.init.cols);
    gemv::<M>(&mut state, &input, &d.init);
    state.truncate(w.init_bias.len());
    if w.init_image {
        tanh::<M>(&mut state);
    }
    state
}

/// For each of the row's J + 1 columns, the probability that its arm moves (softmax of the arm head on the
/// initial h); 1 for the stop column, which passes ungated.
#[inline(always)]
fn joint_gate<M: MulAdd>(arm: &crate::Arm, h: &[f32], joints: usize) -> Vec<f32> {
    let logit = |a: usize| arm.bias[a] + dot::<M>(&arm.weight[a * h.len()..(a + 1) * h.len()], h);
    let (l0, l1) = (logit(0), logit(1));
    let top = l0.max(l1);
    let (e0, e1) = ((l0 - top).exp(), (l1 - top).exp());
    let p = [e0 / (e0 + e1), e1 / (e0 + e1)];
    let mut gate: Vec<f32> = arm.of_joint.iter().take(joints).map(|&a| p[a]).collect();
    gate.push(1.0);
    gate
}

/// acc += x W (`w`'s panels, (len(x), len(acc)), acc padded as `w`'s columns are); each output's product is
/// summed over x's index in order from 0 and then added, as onnxruntime's Gemm sums.
#[inline(always)]
fn gemv<M: MulAdd>(acc: &mut [f32], x: &[f32], w: &Panels) {
    debug_assert!(x.len() == w.rows && acc.len() == w.cols);
    let mut offset = 0;
    for (j0, width) in layout(w.cols) {
        let panel = &w.data[offset..offset + w.rows * width];
        match width {
            64 => panel_product::<M, 64>(&mut acc[j0..j0 + 64], x, panel),
            16 => panel_product::<M, 16>(&mut acc[j0..j0 + 16], x, panel),
            _ => panel_product::<M, 8>(&mut acc[j0..j0 + 8], x, panel),
        }
        offset += w.rows * width;
    }
}

#[inline(always)]
fn panel_product<M: MulAdd, const B: usize>(acc: &mut [f32], x: &[f32], panel: &[f32]) {
    let mut t = [0f32; B];
    for (&xk, row) in x.iter().zip(panel.chunks_exact(B)) {
        for b in 0..B {
            t[b] = M::mul_add(xk, row[b], t[b]);
        }
    }
    for (a, tb) in acc.iter_mut().zip(t) {
        *a += tb;
    }
}

/// `v` followed by zeros, `len` values in all.
fn padded(v: &[f32], len: usize) -> Vec<f32> {
    let mut out = v.to_vec();
    out.resize(len, 0.0);
    out
}

#[inline(always)]
fn dot<M: MulAdd>(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).fold(0f32, |s, (&x, &y)| M::mul_add(x, y, s))
}

/// tanh by the rational approximation onnxruntime's MLAS uses (Eigen's), in its order: within a few float32
/// ulps, and without branches, so that it vectorizes.
#[inline(always)]
fn tanh<M: MulAdd>(xs: &mut [f32]) {
    const A: [f32; 7] = [
        4.893_524_6e-3,
        6.372_619_3e-4,
        1.485_722_4e-5,
        5.122_297e-8,
        -8.604_672e-11,
        2.000_188e-13,
        -2.760_768_5e-16,
    ];
    const B: [f32; 4] = [4.893_525e-3, 2.268_434_6e-3, 1.185_347_1e-4, 1.198_258_4e-6];
    for v in xs.iter_mut() {
        let x = v.clamp(-9.0, 9.0);
        let x2 = x * x;
        let mut p = M::mul_add(x2, A[6], A[5]);
        for &a in A[..5].iter().rev() {
            p = M::mul_add(p, x2, a);
        }
        let mut q = M::mul_add(x2, B[3], B[2]);
        for &b in B[..2].iter().rev() {
            q = M::mul_add(q, x2, b);
        }
        *v = p * x / q;
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tanh_is_within_float32_rounding() {
        let mut xs: Vec<f32> = (-2000..=2000).map(|k| k as f32 / 100.0).collect();
        let want: Vec<f64> = xs.iter().map(|&x| (x as f64).tanh()).collect();
        super::tanh::<super::Plain>(&mut xs);
        let worst = xs
            .iter()
            .zip(&want)
            .map(|(&a, &b)| (a as f64 - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "{worst}");
    }
}
