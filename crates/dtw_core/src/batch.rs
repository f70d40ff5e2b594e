//! Many DTW distances at once, one pair per SIMD lane (see `simd`), with the
//! packs spread over rayon's threads.
//!
//! `pairs` sorts its pairs by length so that a pack wastes few padded cells.
//! `matrix` sorts the xs by length, packs `LANES` of them once and runs that
//! pack against every y (broadcast to all lanes), so packing costs nothing
//! per pair.

use std::sync::atomic::{AtomicBool, Ordering};

use ndarray::{Array2, ArrayView2};
use rayon::prelude::*;

use crate::dtw::{check_overflow, Options};
use crate::error::try_filled;
use crate::simd::{Lanes, Level, Workspace};
use crate::validate::check_lists;
use crate::Error;

/// How many ys one task runs against one pack of xs: enough to amortize the
/// packing, few enough to balance the threads ...
const YS_PER_TASK: usize = 32;
/// ... and fewer where the trajectories are long, so that a task takes
/// milliseconds and a cancel (Ctrl-C) takes effect soon.
const CELLS_PER_TASK: usize = 1 << 22;

/// A request to stop a batched call early, checked before each pack of pairs
/// (the Python binding sets it when Ctrl-C arrives).
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

impl Cancel {
    pub fn request(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    fn check(&self) -> Result<(), Error> {
        if self.0.load(Ordering::Relaxed) {
            Err(Error::Interrupted)
        } else {
            Ok(())
        }
    }
}

/// `dtw(xs[k], ys[k])` for every `k`.
pub fn pairs<T: Lanes>(xs: &[ArrayView2<T>], ys: &[ArrayView2<T>], opts: &Options) -> Result<Vec<f64>, Error> {
    pairs_with_cancel(xs, ys, opts, &Cancel::default())
}

/// `pairs`, ending with `Error::Interrupted` soon after `cancel` is requested.
pub fn pairs_with_cancel<T: Lanes>(
    xs: &[ArrayView2<T>],
    ys: &[ArrayView2<T>],
    opts: &Options,
    cancel: &Cancel,
) -> Result<Vec<f64>, Error> {
    if xs.len() != ys.len() {
        return Err(Error::PairCount {
            xs: xs.len(),
            ys: ys.len(),
        });
    }
    check_lists(&[("xs", xs), ("ys", ys)])?;
    let level = Level::detect();
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_unstable_by_key(|&k| (xs[k].nrows(), ys[k].nrows()));
    let packs: Vec<Vec<f64>> = order
        .par_chunks(T::LANES)
        .map_init(Workspace::default, |ws, chunk| {
            cancel.check()?;
            let pairs: Vec<_> = chunk.iter().map(|&k| (xs[k].view(), ys[k].view())).collect();
            let mut out = vec![0.0; chunk.len()];
            T::solve_pairs(level, ws, &pairs, opts, &mut out);
            Ok(out)
        })
        .collect::<Result<_, Error>>()?;
    let mut values = vec![0.0; xs.len()];
    for (&k, v) in order.iter().zip(packs.into_iter().flatten()) {
        check_overflow(v, &xs[k], &ys[k], opts, || (format!("xs[{k}]"), format!("ys[{k}]")))?;
        values[k] = v;
    }
    Ok(values)
}

/// The `(len(xs), len(ys))` matrix of `dtw(xs[i], ys[j])`; with `ys = None`
/// the symmetric matrix of `xs` against itself, each pair computed once.
pub fn matrix<T: Lanes>(
    xs: &[ArrayView2<T>],
    ys: Option<&[ArrayView2<T>]>,
    opts: &Options,
) -> Result<Array2<f64>, Error> {
    matrix_with_cancel(xs, ys, opts, &Cancel::default())
}

/// `matrix`, ending with `Error::Interrupted` soon after `cancel` is requested.
pub fn matrix_with_cancel<T: Lanes>(
    xs: &[ArrayView2<T>],
    ys: Option<&[ArrayView2<T>]>,
    opts: &Options,
    cancel: &Cancel,
) -> Result<Array2<f64>, Error> {
    let symmetric = ys.is_none();
    match ys {
        Some(ys) => check_lists(&[("xs", xs), ("ys", ys)])?,
        None => check_lists(&[("xs", xs)])?,
    };
    let n_ys = ys.map_or(xs.len(), |ys| ys.len());
    let cells = try_filled(xs.len(), n_ys, 0.0, || {
        format!("a {} x {n_ys} distance matrix", xs.len())
    })?;
    let mut out = Array2::from_shape_vec((xs.len(), n_ys), cells).expect("one value per cell");
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by_key(|&i| xs[i].nrows());
    let packs: Vec<&[usize]> = order.chunks(T::LANES).collect();
    // For the symmetric case the ys are the xs in sorted order, and pack g only
    // meets the ys from its own first member on.
    let ys_of: Vec<usize> = match ys {
        Some(ys) => (0..ys.len()).collect(),
        None => order.clone(),
    };
    let ys = ys.unwrap_or(xs);
    let first_y = |g: usize| if symmetric { g * T::LANES } else { 0 };
    let mut tasks: Vec<(usize, usize, usize)> = Vec::new();
    for (g, pack) in packs.iter().enumerate() {
        let rows = pack.iter().map(|&i| xs[i].nrows()).max().unwrap_or(1);
        let (mut start, mut cells) = (first_y(g), 0usize);
        for j in first_y(g)..n_ys {
            cells = cells.saturating_add(rows.saturating_mul(ys[ys_of[j]].nrows()));
            if j + 1 - start >= YS_PER_TASK || cells >= CELLS_PER_TASK || j + 1 == n_ys {
                tasks.push((g, start, j + 1));
                (start, cells) = (j + 1, 0);
            }
        }
    }
    let level = Level::detect();
    let results: Vec<Vec<f64>> = tasks
        .par_iter()
        .map_init(Workspace::default, |ws, &(g, start, end)| {
            cancel.check()?;
            let pack: Vec<_> = packs[g].iter().map(|&i| xs[i].view()).collect();
            let task_ys: Vec<_> = ys_of[start..end].iter().map(|&j| ys[j].view()).collect();
            let mut out = vec![0.0; task_ys.len() * T::LANES];
            T::solve_group(level, ws, &pack, &task_ys, opts, &mut out);
            Ok(out)
        })
        .collect::<Result<_, Error>>()?;
    for (&(g, start, end), values) in tasks.iter().zip(&results) {
        for (row, &j) in values.chunks(T::LANES).zip(&ys_of[start..end]) {
            for (&v, &i) in row.iter().zip(packs[g]) {
                check_overflow(v, &xs[i], &ys[j], opts, || match symmetric {
                    true => (format!("xs[{}]", i.min(j)), format!("xs[{}]", i.max(j))),
                    false => (format!("xs[{i}]"), format!("ys[{j}]")),
                })?;
                out[[i, j]] = v;
                if symmetric {
                    out[[j, i]] = v;
                }
            }
        }
    }
    Ok(out)
}
