//! Dynamic time warping of two trajectories, defined exactly.
//!
//! A trajectory is a `(T, d)` array: `T` frames of dimension `d`. With
//! `D(0, 0) = 0` and `D(i, 0) = D(0, j) = inf` otherwise,
//!
//! ```text
//! D(i, j) = c(x_i, y_j) + min(D(i-1, j-1), D(i-1, j), D(i, j-1))
//! ```
//!
//! (steps (1,1), (1,0), (0,1), each adding the local cost once: dtw-python's
//! `symmetric1`, the textbook form in Müller's book).
//!
//! - [`LocalCost::Euclidean`] (default): `c = |x_i - y_j|`, result `D(n, m)`.
//! - [`LocalCost::SqEuclidean`]: `c = |x_i - y_j|^2`, result `sqrt(D(n, m))`,
//!   the definition of dtaidistance and tslearn.
//!
//! A Sakoe-Chiba window `w` keeps only cells with `|i - j| <= w`; where no
//! warping path fits inside it the distance is `inf`.

use std::str::FromStr;

use ndarray::ArrayView2;

use crate::error::try_filled;
use crate::real::{min, Real};
use crate::validate::{check_one, check_same_dim};
use crate::Error;

/// The local cost between two frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LocalCost {
    /// Euclidean distance; the accumulated cost is the result.
    #[default]
    Euclidean,
    /// Squared Euclidean distance; the result is the square root of the accumulated cost.
    SqEuclidean,
}

impl LocalCost {
    pub(crate) fn is_squared(self) -> bool {
        self == LocalCost::SqEuclidean
    }
}

impl FromStr for LocalCost {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "euclidean" => Ok(LocalCost::Euclidean),
            "sqeuclidean" => Ok(LocalCost::SqEuclidean),
            other => Err(Error::UnknownLocal(other.to_string())),
        }
    }
}

/// How to compute DTW: the local cost and an optional Sakoe-Chiba window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    pub local: LocalCost,
    /// The largest allowed `|i - j|`; `None` for no window.
    pub window: Option<usize>,
}

impl Options {
    /// The columns `lo..=hi` (1-based) of row `i` inside the window; empty when `lo > hi`.
    #[inline(always)]
    pub(crate) fn columns(&self, i: usize, m: usize) -> (usize, usize) {
        match self.window {
            None => (1, m),
            Some(w) => (i.saturating_sub(w).max(1), i.saturating_add(w).min(m)),
        }
    }
}

/// Before row `i` reuses a buffer, its cells just outside `lo..=hi` must read
/// as unreachable: the next row looks at `lo - 1 ..= hi + 1`, and a
/// two-rows-old value may linger there. Cells further out are never read,
/// so a window costs O(width) per row, not O(m).
#[inline(always)]
pub(crate) fn reset_edges<V: Copy>(row: &mut [V], lo: usize, hi: usize, inf: V) {
    row[lo - 1] = inf;
    if let Some(v) = row.get_mut(hi + 1) {
        *v = inf;
    }
}

#[inline(always)]
pub(crate) fn local_cost<T: Real>(x: &[T], y: &[T], squared: bool) -> T {
    let mut acc = T::ZERO;
    for (&a, &b) in x.iter().zip(y) {
        let t = a - b;
        acc += t * t;
    }
    if squared {
        acc
    } else {
        acc.sqrt()
    }
}

fn validate<T: Real>(x: &ArrayView2<T>, y: &ArrayView2<T>) -> Result<(), Error> {
    check_one(x, || "x".into())?;
    check_one(y, || "y".into())?;
    check_same_dim(y, || "y".into(), x.ncols(), "x")
}

/// The frames of `x` as one contiguous row-major slice (copied only if `x` is strided).
fn frames<'a, T: Real>(x: &'a ArrayView2<'a, T>) -> std::borrow::Cow<'a, [T]> {
    match x.as_slice() {
        Some(s) => std::borrow::Cow::Borrowed(s),
        None => std::borrow::Cow::Owned(x.iter().copied().collect()),
    }
}

fn finish<T: Real>(acc: T, opts: &Options) -> f64 {
    let acc = acc.to_f64();
    if opts.local.is_squared() {
        acc.sqrt()
    } else {
        acc
    }
}

/// The DTW distance between `x` (n, d) and `y` (m, d).
pub fn distance<T: Real>(x: ArrayView2<T>, y: ArrayView2<T>, opts: &Options) -> Result<f64, Error> {
    validate(&x, &y)?;
    let (xf, yf) = (frames(&x), frames(&y));
    let (m, d) = y.dim();
    let squared = opts.local.is_squared();
    let mut prev = vec![T::INFINITY; m + 1];
    let mut cur = vec![T::INFINITY; m + 1];
    prev[0] = T::ZERO;
    for (i, xi) in xf.chunks_exact(d).enumerate().map(|(i, r)| (i + 1, r)) {
        let (lo, hi) = opts.columns(i, m);
        if lo > hi {
            return Ok(f64::INFINITY); // the window has left the grid: no path
        }
        reset_edges(&mut cur, lo, hi, T::INFINITY);
        let mut left = T::INFINITY;
        for j in lo..=hi {
            let best = min(min(prev[j - 1], prev[j]), left);
            left = local_cost(xi, &yf[(j - 1) * d..j * d], squared) + best;
            cur[j] = left;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    if !fits(x.nrows(), m, opts) {
        return Ok(f64::INFINITY);
    }
    check_overflow(prev[m].to_f64(), &x, &y, opts, || ("x".into(), "y".into()))?;
    Ok(finish(prev[m], opts))
}

/// The accumulated costs of the cells inside the window, row by row: memory
/// follows the band, `O(n * (2w + 1))`, not `O(n * m)`.
struct Band<T> {
    cells: Vec<T>,
    /// Row `i` holds columns `cols[i].0..=cols[i].1` from `start[i]` on.
    start: Vec<usize>,
    cols: Vec<(usize, usize)>,
}

impl<T: Real> Band<T> {
    fn new(n: usize, m: usize, opts: &Options) -> Result<Self, Error> {
        let mut cols = vec![(0, 0)];
        cols.extend((1..=n).map(|i| opts.columns(i, m)));
        let mut start = Vec::with_capacity(cols.len());
        let mut len: u128 = 0;
        for &(lo, hi) in &cols {
            start.push(len as usize);
            len += (hi + 1).saturating_sub(lo) as u128;
        }
        let too_large = || Error::TooLarge {
            what: format!("the warping path of a {n} x {m} pair"),
            cells: len,
        };
        let len = usize::try_from(len).map_err(|_| too_large())?;
        let cells = try_filled(len, 1, T::INFINITY, || format!("the warping path of a {n} x {m} pair"))?;
        Ok(Band { cells, start, cols })
    }

    #[inline(always)]
    fn get(&self, i: usize, j: usize) -> T {
        let (lo, hi) = self.cols[i];
        if (lo..=hi).contains(&j) {
            self.cells[self.start[i] + j - lo]
        } else {
            T::INFINITY
        }
    }

    #[inline(always)]
    fn set(&mut self, i: usize, j: usize, v: T) {
        let k = self.start[i] + j - self.cols[i].0;
        self.cells[k] = v;
    }
}

/// Whether a warping path from `(1, 1)` to `(n, m)` fits inside the window.
pub(crate) fn fits(n: usize, m: usize, opts: &Options) -> bool {
    opts.window.is_none_or(|w| n.abs_diff(m) <= w)
}

/// `Overflow` where the accumulated cost is infinite although a path fits: the values are too large.
pub(crate) fn check_overflow<T: Real>(
    result: f64,
    x: &ArrayView2<T>,
    y: &ArrayView2<T>,
    opts: &Options,
    names: impl Fn() -> (String, String),
) -> Result<(), Error> {
    if result.is_finite() || !fits(x.nrows(), y.nrows(), opts) {
        return Ok(());
    }
    let largest = x.iter().chain(y.iter()).fold(0.0f64, |a, v| a.max(v.to_f64().abs()));
    let (x, y) = names();
    Err(Error::Overflow {
        x,
        y,
        largest,
        dtype: T::NAME,
    })
}

/// The DTW distance and one optimal warping path, as `(i, j)` index pairs from
/// `(0, 0)` to `(n-1, m-1)`; empty where no path fits the window.
///
/// Ties prefer the diagonal step, then the step in `x` alone.
pub fn warping_path<T: Real>(
    x: ArrayView2<T>,
    y: ArrayView2<T>,
    opts: &Options,
) -> Result<(f64, Vec<[usize; 2]>), Error> {
    validate(&x, &y)?;
    let (xf, yf) = (frames(&x), frames(&y));
    let ((n, d), m) = (x.dim(), y.nrows());
    if !fits(n, m, opts) {
        return Ok((f64::INFINITY, Vec::new()));
    }
    let squared = opts.local.is_squared();
    let mut acc = Band::new(n, m, opts)?;
    acc.set(0, 0, T::ZERO);
    for i in 1..=n {
        let (lo, hi) = opts.columns(i, m);
        for j in lo..=hi {
            let best = min(min(acc.get(i - 1, j - 1), acc.get(i - 1, j)), acc.get(i, j - 1));
            acc.set(
                i,
                j,
                local_cost(&xf[(i - 1) * d..i * d], &yf[(j - 1) * d..j * d], squared) + best,
            );
        }
    }
    let total = acc.get(n, m);
    check_overflow(total.to_f64(), &x, &y, opts, || ("x".into(), "y".into()))?;
    let mut path = vec![[n - 1, m - 1]];
    let (mut i, mut j) = (n, m);
    while (i, j) != (1, 1) {
        let diag = acc.get(i - 1, j - 1);
        let up = acc.get(i - 1, j);
        let left = acc.get(i, j - 1);
        if diag <= up && diag <= left {
            (i, j) = (i - 1, j - 1);
        } else if up <= left {
            i -= 1;
        } else {
            j -= 1;
        }
        path.push([i - 1, j - 1]);
    }
    path.reverse();
    Ok((finish(total, opts), path))
}
