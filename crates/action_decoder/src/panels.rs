//! A weight matrix repacked for its product with a vector: in panels of columns (64 wide, then 16, then 8),
//! each panel's rows contiguous, so that one product streams the matrix once, in order, and keeps a panel's
//! outputs in registers while it runs down the rows. Columns are padded with zeros to a multiple of 8.

/// The panel widths, widest first: 64 is eight 8-lane vectors of accumulators, enough to hide an FMA's latency.
pub(crate) const WIDTHS: [usize; 3] = [64, 16, 8];

#[derive(Debug, Clone)]
pub(crate) struct Panels {
    pub(crate) rows: usize,
    /// The columns with their padding: the length of the outputs a product writes.
    pub(crate) cols: usize,
    pub(crate) data: Vec<f32>,
}

impl Panels {
    /// `w` (rows, cols), row-major.
    pub(crate) fn new(w: &[f32], rows: usize, cols: usize) -> Self {
        let padded = padded(cols);
        let mut data = Vec::with_capacity(rows * padded);
        for (j0, width) in layout(padded) {
            for k in 0..rows {
                data.extend((j0..j0 + width).map(|j| if j < cols { w[k * cols + j] } else { 0.0 }));
            }
        }
        Panels {
            rows,
            cols: padded,
            data,
        }
    }

    /// `w` (cols, rows), row-major: its transpose's panels.
    pub(crate) fn transposed(w: &[f32], rows: usize, cols: usize) -> Self {
        let t: Vec<f32> = (0..rows)
            .flat_map(|k| (0..cols).map(move |j| w[j * rows + k]))
            .collect();
        Self::new(&t, rows, cols)
    }
}

/// `cols` rounded up to a multiple of the narrowest panel.
pub(crate) fn padded(cols: usize) -> usize {
    cols.div_ceil(WIDTHS[2]) * WIDTHS[2]
}

/// (first column, width) of each panel of a matrix with `cols` columns, a multiple of 8.
pub(crate) fn layout(cols: usize) -> impl Iterator<Item = (usize, usize)> {
    let mut j0 = 0;
    WIDTHS.into_iter().flat_map(move |width| {
        let n = (cols - j0) / width;
        let first = j0;
        j0 += n * width;
        (0..n).map(move |p| (first + p * width, width))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_cover_every_column_once_widest_first() {
        let spans: Vec<_> = layout(padded(400 + 11)).collect();
        assert_eq!(padded(411), 416);
        assert_eq!(spans.iter().map(|s| s.1).sum::<usize>(), 416);
        assert_eq!(spans.first(), Some(&(0, 64)));
        assert_eq!(spans[6], (384, 16));
        assert_eq!(spans.last(), Some(&(400, 16)));
        assert!(spans.windows(2).all(|w| w[0].0 + w[0].1 == w[1].0));
    }
}
