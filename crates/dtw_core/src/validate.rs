use ndarray::ArrayView2;

use crate::{Error, Real};

/// A trajectory has rows, columns and only finite values.
pub(crate) fn check_one<T: Real>(x: &ArrayView2<T>, name: impl Fn() -> String) -> Result<(), Error> {
    if x.nrows() == 0 {
        return Err(Error::Empty { arg: name() });
    }
    if x.ncols() == 0 {
        return Err(Error::NoColumns { arg: name() });
    }
    if let Some(((row, col), v)) = x.indexed_iter().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            arg: name(),
            row,
            col,
            value: v.to_f64(),
        });
    }
    Ok(())
}

pub(crate) fn check_same_dim<T: Real>(
    x: &ArrayView2<T>,
    name: impl Fn() -> String,
    expected: usize,
    reference: &str,
) -> Result<(), Error> {
    if x.ncols() != expected {
        return Err(Error::DimMismatch {
            arg: name(),
            found: x.ncols(),
            reference: reference.to_string(),
            expected,
        });
    }
    Ok(())
}

/// Every trajectory of every list is valid and all share the first one's dimension.
pub(crate) fn check_lists<T: Real>(lists: &[(&str, &[ArrayView2<T>])]) -> Result<Option<usize>, Error> {
    let mut reference: Option<(usize, String)> = None;
    for (list, xs) in lists {
        for (k, x) in xs.iter().enumerate() {
            let name = || format!("{list}[{k}]");
            check_one(x, name)?;
            match &reference {
                None => reference = Some((x.ncols(), name())),
                Some((d, r)) => check_same_dim(x, name, *d, r)?,
            }
        }
    }
    Ok(reference.map(|(d, _)| d))
}
