//! A fresh run as `Study.runFresh` hands it to the page and the page hands
//! it back (`refineFeed`, the pick-freeze design's runs): the encoding both
//! sides of the boundary read.

use crate::error::Error;

/// `[T, t_0..t_{T-1}, y_0..y_{T-1}]` of `runFresh`: the output's values.
pub(super) fn decode_series(flat: &[f64]) -> Result<Vec<f64>, Error> {
    let n = flat.first().copied().unwrap_or(0.0);
    if !(n.is_finite() && n >= 1.0 && n.fract() == 0.0 && flat.len() == 1 + 2 * n as usize) {
        return Err(Error::new(
            "runs",
            "not a fresh run from Study.runFresh (wrong length or header)",
        ));
    }
    Ok(flat[1 + n as usize..].to_vec())
}
