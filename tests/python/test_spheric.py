"""SPHERIC Test 2's gauge error from Python (`mps.spheric_gauge_error`): the core's measure of the
validation matrix, against numpy's reading of its definition on the experiment's own series."""

import numpy as np
import pytest

import mps
from conftest import ROOT

EXPERIMENT = ROOT / "tests" / "data" / "spheric_test2_kleefsman2005.csv"


def error_by_numpy(times, heights, reference, end):
    """Mean |h − h_exp| over the samples, h_exp the first reading at or after each sample's time
    (the last past the end of the readings), over the largest reading up to `end`, in %."""
    t_ref, h_ref = reference[:, 0], reference[:, 1]
    k = np.minimum(np.searchsorted(t_ref, times, side="left"), len(t_ref) - 1)
    h = np.where(np.isnan(heights), 0.0, heights)
    return 100.0 * np.mean(np.abs(h - h_ref[k])) / h_ref[t_ref <= end].max()


def test_the_error_is_the_definition_on_a_displaced_copy_of_the_experiment():
    series = mps.read_series_csv(EXPERIMENT)
    for gauge in ("H2_m", "H4_m"):
        reference = np.column_stack([series["time_s"], series[gauge]])
        assert mps.spheric_gauge_error(reference[:, 0], reference[:, 1], reference) == 0.0
        times = np.arange(0.0, 1.5 + 1e-9, 0.002)  # the run's samples, off the experiment's times
        heights = np.interp(times - 0.01, reference[:, 0], reference[:, 1]) * 1.05
        heights[:50] = np.nan  # dry at the start: read as 0
        got = mps.spheric_gauge_error(times, heights, reference)
        assert got == pytest.approx(error_by_numpy(times, heights, reference, 1.5), rel=1e-12)
        assert 1.0 < got < 20.0, got
        early = mps.spheric_gauge_error(times, heights, reference, end=0.5)  # the largest reading up to 0.5 s
        assert early == pytest.approx(error_by_numpy(times, heights, reference, 0.5), rel=1e-12)
        assert (early != got) == (gauge == "H2_m")  # H2 peaks after 0.5 s, H4 at the start


def test_bad_input_is_refused_naming_it():
    reference = np.array([[0.0, 0.0], [1.0, 0.2]])
    with pytest.raises(ValueError, match="times has 2 values, heights 1"):
        mps.spheric_gauge_error(np.array([0.0, 0.1]), np.array([0.0]), reference)
    with pytest.raises(ValueError, match=r"times\[1\] = 0: times must be finite and in increasing order"):
        mps.spheric_gauge_error(np.array([0.1, 0.0]), np.zeros(2), reference)
    with pytest.raises(ValueError, match=r"reference: expected shape \(K, 2\)"):
        mps.spheric_gauge_error(np.zeros(1), np.zeros(1), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="largest reading up to end is 0 m"):
        mps.spheric_gauge_error(np.zeros(1), np.zeros(1), np.zeros((2, 2)) + [[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="times is empty"):
        mps.spheric_gauge_error(np.zeros(0), np.zeros(0), reference)
