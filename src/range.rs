//! The range a scalar parameter must lie in, for the typed out-of-range errors of the library's
//! stages (generation, segmentation).

use std::fmt;

/// The range a scalar parameter must lie in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Finite.
    Finite,
    /// Finite and > 0.
    Positive,
    /// `[low, high]` with each end open or closed.
    Interval {
        /// Lower end.
        low: f64,
        /// Whether `low` itself is allowed.
        low_closed: bool,
        /// Upper end.
        high: f64,
        /// Whether `high` itself is allowed.
        high_closed: bool,
    },
}

impl Range {
    /// `(low, high]`.
    pub fn open_closed(low: f64, high: f64) -> Self {
        Range::Interval { low, low_closed: false, high, high_closed: true }
    }

    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(self, v: f64) -> bool {
        match self {
            Range::Finite => v.is_finite(),
            Range::Positive => v.is_finite() && v > 0.0,
            Range::Interval { low, low_closed, high, high_closed } => {
                (if low_closed { v >= low } else { v > low }) && (if high_closed { v <= high } else { v < high })
            }
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Range::Finite => f.write_str("finite"),
            Range::Positive => f.write_str("finite and > 0"),
            Range::Interval { low, low_closed, high, high_closed } => write!(
                f,
                "in {}{low}, {high}{}",
                if low_closed { '[' } else { '(' },
                if high_closed { ']' } else { ')' }
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_print_their_ends_and_refuse_nan() {
        let r = Range::open_closed(0.0, 0.5);
        assert_eq!(r.to_string(), "in (0, 0.5]");
        assert!(r.contains(0.5) && !r.contains(0.0) && !r.contains(f64::NAN));
        assert!(!Range::Positive.contains(f64::INFINITY));
    }
}
