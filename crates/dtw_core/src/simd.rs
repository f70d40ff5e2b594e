//! The batched DTW kernel: one pair per SIMD lane.
//!
//! A single DTW is a chain (each cell waits on its left neighbour), so one
//! pair cannot use vector units well. `L` independent pairs can: their frames
//! are interleaved so that lane `l` of every vector belongs to pair `l`, and
//! each cell of the dynamic program is computed for all `L` pairs at once.
//! Pairs of different lengths share a padded grid; a lane's result is read at
//! its own `(n, m)`, which cells beyond it cannot influence.
//!
//! The kernel is written once over `[T; L]` arrays and compiled per
//! instruction set; [`Level::detect`] picks one at run time.

use std::sync::OnceLock;

use ndarray::ArrayView2;

use crate::dtw::{reset_edges, Options};
use crate::real::{min, Real};

/// An instruction set the kernel is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    Avx512,
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    Avx2,
    Portable,
}

impl Level {
    /// The level to use, decided once: the best this CPU supports, or a lower
    /// one named by `RPRAE_SIMD` (`avx2`, `portable`) to compare them.
    pub(crate) fn detect() -> Self {
        static LEVEL: OnceLock<Level> = OnceLock::new();
        *LEVEL.get_or_init(|| {
            let supported = Self::supported();
            let wanted = std::env::var("RPRAE_SIMD").ok();
            supported
                .iter()
                .copied()
                .find(|l| wanted.as_deref() == Some(l.name()))
                .unwrap_or(supported[0])
        })
    }

    /// Every level this CPU can run, best first.
    pub(crate) fn supported() -> Vec<Level> {
        let mut levels = Vec::new();
        #[cfg(target_arch = "x86_64")]
        {
            let fma = std::is_x86_feature_detected!("fma");
            if fma && std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512vl") {
                levels.push(Level::Avx512);
            }
            if fma && std::is_x86_feature_detected!("avx2") {
                levels.push(Level::Avx2);
            }
        }
        levels.push(Level::Portable);
        levels
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Level::Avx512 => "avx512",
            Level::Avx2 => "avx2",
            Level::Portable => "portable",
        }
    }
}

/// Scratch buffers reused across calls by one thread.
#[derive(Default)]
pub struct Workspace<T> {
    x: Vec<T>,
    y: Vec<T>,
    prev: Vec<T>,
    cur: Vec<T>,
}

/// The float types the batched forms compute in (`f32`, `f64`), each with its lane count.
pub trait Lanes: Real {
    const LANES: usize;
    /// `out[k] = dtw(pairs[k])` for up to `LANES` pairs.
    fn solve_pairs(
        level: Level,
        ws: &mut Workspace<Self>,
        pairs: &[(ArrayView2<Self>, ArrayView2<Self>)],
        opts: &Options,
        out: &mut [f64],
    );
    /// `out[j * LANES + l] = dtw(xs[l], ys[j])` for up to `LANES` xs, packed once for all ys.
    fn solve_group(
        level: Level,
        ws: &mut Workspace<Self>,
        xs: &[ArrayView2<Self>],
        ys: &[ArrayView2<Self>],
        opts: &Options,
        out: &mut [f64],
    );
}

macro_rules! impl_lanes {
    ($t:ty, $lanes:expr) => {
        impl Lanes for $t {
            const LANES: usize = $lanes;
            fn solve_pairs(
                level: Level,
                ws: &mut Workspace<Self>,
                pairs: &[(ArrayView2<Self>, ArrayView2<Self>)],
                opts: &Options,
                out: &mut [f64],
            ) {
                match level {
                    // SAFETY: `Level::detect` returns these levels only after checking the CPU features.
                    #[cfg(target_arch = "x86_64")]
                    Level::Avx512 => unsafe { x86::pairs_avx512::<$t, $lanes>(ws, pairs, opts, out) },
                    #[cfg(target_arch = "x86_64")]
                    Level::Avx2 => unsafe { x86::pairs_avx2::<$t, $lanes>(ws, pairs, opts, out) },
                    _ => pairs_kernel::<$t, $lanes, false>(ws, pairs, opts, out),
                }
            }
            fn solve_group(
                level: Level,
                ws: &mut Workspace<Self>,
                xs: &[ArrayView2<Self>],
                ys: &[ArrayView2<Self>],
                opts: &Options,
                out: &mut [f64],
            ) {
                match level {
                    // SAFETY: as above.
                    #[cfg(target_arch = "x86_64")]
                    Level::Avx512 => unsafe { x86::group_avx512::<$t, $lanes>(ws, xs, ys, opts, out) },
                    #[cfg(target_arch = "x86_64")]
                    Level::Avx2 => unsafe { x86::group_avx2::<$t, $lanes>(ws, xs, ys, opts, out) },
                    _ => group_kernel::<$t, $lanes, false>(ws, xs, ys, opts, out),
                }
            }
        }
    };
}
// One 512-bit vector of lanes; AVX2 and SSE2 run them as two or four narrower vectors.
impl_lanes!(f64, 8);
impl_lanes!(f32, 16);

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::*;

    macro_rules! compiled_for {
        ($features:literal, $pairs:ident, $group:ident) => {
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $pairs<T: Real, const L: usize>(
                ws: &mut Workspace<T>,
                pairs: &[(ArrayView2<T>, ArrayView2<T>)],
                opts: &Options,
                out: &mut [f64],
            ) {
                pairs_kernel::<T, L, true>(ws, pairs, opts, out)
            }
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $group<T: Real, const L: usize>(
                ws: &mut Workspace<T>,
                xs: &[ArrayView2<T>],
                ys: &[ArrayView2<T>],
                opts: &Options,
                out: &mut [f64],
            ) {
                group_kernel::<T, L, true>(ws, xs, ys, opts, out)
            }
        };
    }
    compiled_for!("avx512f,avx512vl,fma", pairs_avx512, group_avx512);
    compiled_for!("avx2,fma", pairs_avx2, group_avx2);
}

/// Interleave up to `L` trajectories frame-major into `buf`: `buf[(t*d + k)*L + l] = seqs[l][t, k]`.
/// Missing lanes repeat the first trajectory; rows past a trajectory's end are zero.
#[inline(always)]
fn pack<T: Real, const L: usize>(buf: &mut Vec<T>, seqs: &[&ArrayView2<T>], rows: usize, d: usize) {
    buf.clear();
    buf.resize(rows * d * L, T::ZERO);
    for l in 0..L {
        let s = seqs[if l < seqs.len() { l } else { 0 }].as_standard_layout();
        let flat = s.as_slice().expect("standard layout is contiguous");
        for (e, &v) in flat.iter().enumerate() {
            buf[e * L + l] = v;
        }
    }
}

/// Row lengths per lane; missing lanes repeat lane 0 as `pack` does.
#[inline(always)]
fn lane_rows<T, const L: usize>(seqs: &[&ArrayView2<T>]) -> [usize; L] {
    std::array::from_fn(|l| seqs[if l < seqs.len() { l } else { 0 }].nrows())
}

#[inline(always)]
fn pairs_kernel<T: Real, const L: usize, const FMA: bool>(
    ws: &mut Workspace<T>,
    pairs: &[(ArrayView2<T>, ArrayView2<T>)],
    opts: &Options,
    out: &mut [f64],
) {
    let xs: Vec<_> = pairs.iter().map(|p| &p.0).collect();
    let ys: Vec<_> = pairs.iter().map(|p| &p.1).collect();
    let (xr, yr) = (lane_rows::<T, L>(&xs), lane_rows::<T, L>(&ys));
    let (n, m, d) = (max(&xr), max(&yr), xs[0].ncols());
    pack::<T, L>(&mut ws.x, &xs, n, d);
    pack::<T, L>(&mut ws.y, &ys, m, d);
    let y = std::mem::take(&mut ws.y);
    let (yl, _) = y.as_chunks::<L>();
    let result = dp::<T, L, FMA, [T; L]>(ws, n, m, d, yl, &xr, &yr, opts);
    ws.y = y;
    write(out, &result, opts);
}

#[inline(always)]
fn group_kernel<T: Real, const L: usize, const FMA: bool>(
    ws: &mut Workspace<T>,
    xs: &[ArrayView2<T>],
    ys: &[ArrayView2<T>],
    opts: &Options,
    out: &mut [f64],
) {
    let xs: Vec<_> = xs.iter().collect();
    let xr = lane_rows::<T, L>(&xs);
    let (n, d) = (max(&xr), xs[0].ncols());
    pack::<T, L>(&mut ws.x, &xs, n, d);
    for (y, out) in ys.iter().zip(out.chunks_mut(L)) {
        let y = y.as_standard_layout();
        let flat = y.as_slice().expect("standard layout is contiguous");
        let m = y.nrows();
        let result = dp::<T, L, FMA, T>(ws, n, m, d, flat, &xr, &[m; L], opts);
        write(&mut out[..xs.len()], &result, opts);
    }
}

fn max<const L: usize>(rows: &[usize; L]) -> usize {
    rows.iter().copied().max().unwrap_or(0)
}

#[inline(always)]
fn write<T: Real, const L: usize>(out: &mut [f64], result: &[T; L], opts: &Options) {
    for (o, r) in out.iter_mut().zip(result) {
        let r = r.to_f64();
        *o = if opts.local.is_squared() { r.sqrt() } else { r };
    }
}

/// A value of the ys as the kernel sees it: one per lane (`[T; L]`, packed
/// pairs) or one broadcast to every lane (`T`, a pack of xs against one y).
trait Lane<T, const L: usize>: Copy {
    fn lanes(self) -> [T; L];
}
impl<T: Real, const L: usize> Lane<T, L> for T {
    #[inline(always)]
    fn lanes(self) -> [T; L] {
        [self; L]
    }
}
impl<T: Real, const L: usize> Lane<T, L> for [T; L] {
    #[inline(always)]
    fn lanes(self) -> [T; L] {
        self
    }
}

/// The dynamic program over an `n x m` grid for `L` lanes at once: `ws.x`
/// holds the packed xs, `y[t*d + k]` frame `t`, value `k` of the ys.
/// Lane `l` reads its accumulated cost at `(x_rows[l], y_rows[l])`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn dp<T: Real, const L: usize, const FMA: bool, Y: Lane<T, L>>(
    ws: &mut Workspace<T>,
    n: usize,
    m: usize,
    d: usize,
    y: &[Y],
    x_rows: &[usize; L],
    y_rows: &[usize; L],
    opts: &Options,
) -> [T; L] {
    let inf = [T::INFINITY; L];
    for buf in [&mut ws.prev, &mut ws.cur] {
        buf.clear();
        buf.resize((m + 1) * L, T::INFINITY);
    }
    let (xs, _) = ws.x.as_chunks::<L>();
    let (mut prev, _) = ws.prev.as_chunks_mut::<L>();
    let (mut cur, _) = ws.cur.as_chunks_mut::<L>();
    prev[0] = [T::ZERO; L];
    let squared = opts.local.is_squared();
    let mut result = inf;
    for i in 1..=n {
        let (lo, hi) = opts.columns(i, m);
        if lo > hi {
            break; // the window has left the grid: lanes not yet read have no path
        }
        reset_edges(cur, lo, hi, inf);
        let xi = &xs[(i - 1) * d..i * d];
        // One pass: the local costs of later cells are independent of the
        // min-add chain, so the CPU computes them while the chain waits.
        let mut left = inf;
        for j in lo..=hi {
            let mut c = [T::ZERO; L];
            for (a, b) in xi.iter().zip(&y[(j - 1) * d..j * d]) {
                let b = b.lanes();
                for l in 0..L {
                    let t = a[l] - b[l];
                    c[l] = if FMA { t.mul_add(t, c[l]) } else { c[l] + t * t };
                }
            }
            if !squared {
                for v in c.iter_mut() {
                    *v = v.sqrt();
                }
            }
            let (diag, up) = (prev[j - 1], prev[j]);
            for l in 0..L {
                left[l] = c[l] + min(min(diag[l], up[l]), left[l]);
            }
            cur[j] = left;
        }
        for l in 0..L {
            if x_rows[l] == i && (lo..=hi).contains(&y_rows[l]) {
                result[l] = cur[y_rows[l]][l];
            }
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dtw::{distance, LocalCost};
    use ndarray::Array2;

    fn walk(n: usize, d: usize, seed: u64) -> Array2<f64> {
        let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        Array2::from_shape_fn((n, d), |_| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
    }

    fn close(got: f64, want: f64, what: &str) {
        let ok = (want.is_infinite() && got.is_infinite()) || (got - want).abs() <= 1e-12 * want.max(1.0);
        assert!(ok, "{what}: {got} vs {want}");
    }

    #[test]
    fn every_level_matches_the_scalar_definition() {
        let seqs: Vec<_> = (0..11).map(|k| walk(3 + 2 * k, 4, k as u64)).collect();
        for level in Level::supported() {
            for local in [LocalCost::Euclidean, LocalCost::SqEuclidean] {
                for window in [None, Some(0), Some(3), Some(50)] {
                    let opts = Options { local, window };
                    let pairs: Vec<_> = seqs
                        .iter()
                        .zip(seqs.iter().rev())
                        .map(|(a, b)| (a.view(), b.view()))
                        .collect();
                    let mut ws = Workspace::default();
                    let mut out = vec![0.0; 5];
                    f64::solve_pairs(level, &mut ws, &pairs[..5], &opts, &mut out);
                    for (k, (a, b)) in pairs[..5].iter().enumerate() {
                        close(
                            out[k],
                            distance(a.view(), b.view(), &opts).unwrap(),
                            &format!("{level:?} {opts:?} pair {k}"),
                        );
                    }
                    let views: Vec<_> = seqs.iter().map(|s| s.view()).collect();
                    let mut out = vec![0.0; 11 * 8];
                    f64::solve_group(level, &mut ws, &views[..6], &views, &opts, &mut out);
                    for (j, y) in views.iter().enumerate() {
                        for (l, x) in views[..6].iter().enumerate() {
                            close(
                                out[j * 8 + l],
                                distance(x.view(), y.view(), &opts).unwrap(),
                                &format!("{level:?} {opts:?} group {l} {j}"),
                            );
                        }
                    }
                }
            }
        }
    }
}
