//! SPHERIC Test 2 (Kleefsman et al. 2005, `cases/spheric_test2_3d.toml`): the measures the
//! validation scores a run on against the experiment's gauges and sensor P1.
//!
//! A gauge's error is the mean over the run's samples (the validation runs to [`END`]) of
//! `|h − h_exp|`, `h_exp` the experiment's first reading at or after the sample's time (its last
//! past its end), divided by the experiment's largest reading up to `end`; a dry gauge (NaN) reads
//! 0, as the experiment's do. P1's impact is the first time its pressure exceeds [`IMPACT_PRESSURE`]
//! ([`crate::signal::impact_time`]).

/// The pressure P1's impact is timed at \[Pa\].
pub const IMPACT_PRESSURE: f64 = 1000.0;

/// The time the validation measures the gauges to \[s\].
pub const END: f64 = 1.5;

/// A series [`checked_gauge_error`] refuses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GaugeInputError {
    /// `times` and `heights` differ in length.
    #[error("times has {times} values, heights {heights}: they must be the same length")]
    Length {
        /// Values of `times`.
        times: usize,
        /// Values of `heights`.
        heights: usize,
    },
    /// A time of the series named is not finite, or earlier than the one before it.
    #[error("{0}[{1}] = {2}: times must be finite and in increasing order")]
    Time(&'static str, usize, f64),
    /// A reading of the experiment is not finite.
    #[error("reference[{0}] = ({1}, {2}): the experiment's readings must be finite")]
    Reference(usize, f64, f64),
    /// The run has no sample.
    #[error("times is empty: the error is a mean over the run's samples")]
    NoSample,
    /// The experiment has no reading up to `end`.
    #[error("reference has no reading at or before end = {0} s")]
    NoReading(f64),
    /// The experiment's largest reading up to `end` is not positive.
    #[error("the experiment's largest reading up to end is {0} m: the error is relative to it")]
    Dry(f64),
}

/// The sum over the samples of `|h − h_exp|` \[m\].
fn deviation_sum(times: &[f64], heights: &[f64], reference: &[(f64, f64)]) -> f64 {
    let experiment = |t: f64| {
        let k = (reference.partition_point(|r| r.0 < t)).min(reference.len() - 1);
        reference[k].1
    };
    (times.iter().zip(heights))
        .map(|(&t, &h)| (if h.is_nan() { 0.0 } else { h } - experiment(t)).abs())
        .sum()
}

/// A gauge's mean deviation \[m\]: the mean over the run's `heights` \[m\] at `times` \[s\] of
/// `|h − h_exp|` against the experiment's `(t, h)` readings `reference`.
pub fn gauge_deviation(times: &[f64], heights: &[f64], reference: &[(f64, f64)]) -> f64 {
    deviation_sum(times, heights, reference) / times.len() as f64
}

/// The experiment's largest reading up to `end` \[s\] (−∞ when none).
fn largest_reading(reference: &[(f64, f64)], end: f64) -> f64 {
    (reference.iter())
        .filter(|r| r.0 <= end)
        .map(|r| r.1)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A gauge's error in % of the experiment's largest reading: [`gauge_deviation`] over the
/// experiment's largest reading up to `end` \[s\].
pub fn gauge_error(times: &[f64], heights: &[f64], reference: &[(f64, f64)], end: f64) -> f64 {
    let max = largest_reading(reference, end);
    100.0 * deviation_sum(times, heights, reference) / times.len() as f64 / max
}

fn increasing(name: &'static str, times: impl Iterator<Item = f64>) -> Result<(), GaugeInputError> {
    let mut last = f64::NEG_INFINITY;
    for (k, t) in times.enumerate() {
        if !t.is_finite() || t < last {
            return Err(GaugeInputError::Time(name, k, t));
        }
        last = t;
    }
    Ok(())
}

/// [`gauge_error`] after checking its input: equal lengths, finite increasing times in both
/// series, finite readings of the experiment, a sample of the run, a reading up to `end` and a
/// positive largest one (the run's heights may be NaN: a dry gauge).
pub fn checked_gauge_error(
    times: &[f64],
    heights: &[f64],
    reference: &[(f64, f64)],
    end: f64,
) -> Result<f64, GaugeInputError> {
    if times.len() != heights.len() {
        return Err(GaugeInputError::Length {
            times: times.len(),
            heights: heights.len(),
        });
    }
    increasing("times", times.iter().copied())?;
    increasing("reference", reference.iter().map(|r| r.0))?;
    if let Some((k, r)) = (reference.iter().enumerate()).find(|(_, r)| !r.1.is_finite()) {
        return Err(GaugeInputError::Reference(k, r.0, r.1));
    }
    if times.is_empty() {
        return Err(GaugeInputError::NoSample);
    }
    if !reference.first().is_some_and(|r| r.0 <= end) {
        return Err(GaugeInputError::NoReading(end));
    }
    let max = largest_reading(reference, end);
    if max <= 0.0 {
        return Err(GaugeInputError::Dry(max));
    }
    Ok(gauge_error(times, heights, reference, end))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_error_compares_each_sample_with_the_next_reading_over_the_largest() {
        let reference = [(0.0, 0.0), (0.5, 0.2), (1.0, 0.1), (2.0, 0.4)];
        // Samples at 0.25 (against 0.2), 0.5 (0.2), 0.75 (0.1), 1.0 (0.1), 1.5 (0.4); the
        // largest reading up to `end` = 1 s is 0.2.
        let times = [0.25, 0.5, 0.75, 1.0, 1.5];
        let heights = [0.1, f64::NAN, 0.1, 0.3, 0.0];
        let e = gauge_error(&times, &heights, &reference, 1.0);
        let expected = 100.0 * (0.1 + 0.2 + 0.0 + 0.2 + 0.4) / 5.0 / 0.2;
        assert!((e - expected).abs() < 1e-12, "{e} against {expected}");
        let d = gauge_deviation(&times, &heights, &reference);
        assert!((d - 0.9 / 5.0).abs() < 1e-12, "{d}");
        // Past the experiment's last reading the last one is the reference.
        let e = gauge_error(&[3.0], &[0.5], &reference, 3.0);
        assert!((e - 100.0 * 0.1 / 0.4).abs() < 1e-12, "{e}");
    }

    #[test]
    fn bad_input_is_refused_naming_it() {
        let reference = [(0.0, 0.0), (1.0, 0.2)];
        let refused = |times: &[f64], heights: &[f64], reference: &[(f64, f64)]| {
            checked_gauge_error(times, heights, reference, END)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            refused(&[0.0, 0.1], &[0.0], &reference),
            "times has 2 values, heights 1: they must be the same length"
        );
        assert_eq!(
            refused(&[0.1, 0.0], &[0.0, 0.0], &reference),
            "times[1] = 0: times must be finite and in increasing order"
        );
        assert_eq!(
            refused(&[0.0], &[0.0], &[(1.0, 0.2), (0.5, 0.1)]),
            "reference[1] = 0.5: times must be finite and in increasing order"
        );
        assert_eq!(
            refused(&[0.0], &[0.0], &[(0.0, f64::NAN)]),
            "reference[0] = (0, NaN): the experiment's readings must be finite"
        );
        assert_eq!(
            refused(&[], &[], &reference),
            "times is empty: the error is a mean over the run's samples"
        );
        assert_eq!(
            refused(&[0.0], &[0.0], &[(2.0, 0.2)]),
            "reference has no reading at or before end = 1.5 s"
        );
        assert_eq!(
            refused(&[0.0], &[0.0], &[(0.0, 0.0)]),
            "the experiment's largest reading up to end is 0 m: the error is relative to it"
        );
        let ok = checked_gauge_error(&[0.0, 1.0], &[f64::NAN, 0.2], &reference, END);
        assert_eq!(ok, Ok(0.0));
    }
}
