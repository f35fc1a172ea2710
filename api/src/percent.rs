//! Shares in percent, as every report of the benchmark and the agent gives them.

/// `100 · part / whole`, and 0 when `whole` is not positive (an empty split, say).
pub fn percent(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        100.0 * part / whole
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_of_nothing_are_zero() {
        assert_eq!(percent(1.0, 4.0), 25.0);
        assert_eq!(percent(3.0, 0.0), 0.0);
    }
}
