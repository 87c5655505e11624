"""register(..., iterations=True): every ICP iteration's transform, weights and pairs."""
import numpy as np

import robicp


def test_one_record_per_iteration_ending_at_the_result(room_pair):
    reference, reading, _ = room_pair
    r = robicp.Pipeline.default().register(reference, reading, iterations=True)
    trace = r.iterations_trace
    assert len(trace) == r.iterations
    np.testing.assert_array_equal(trace[-1][0], r.transform)  # the last estimate is the result
    for T, w, pairs in trace:
        assert T.shape == (4, 4) and w.dtype == np.float32 and pairs.dtype == np.int32
        assert pairs.shape == (len(w), 2)
        assert pairs[:, 0].max() < len(r.reading) and pairs[:, 1].max() < r.reference_points
    assert r.weights is None  # weights=True is not asked for


def test_last_record_is_what_weights_true_keeps(room_pair):
    reference, reading, _ = room_pair
    r = robicp.Pipeline.paper("Trim", 0.6).register(reference, reading, weights=True, iterations=True)
    _, w, pairs = r.iterations_trace[-1]
    np.testing.assert_array_equal(w, r.weights)
    np.testing.assert_array_equal(pairs, r.pairs)


def test_weights_change_across_iterations_from_a_far_start(room_pair):
    reference, reading, T = room_pair
    start = np.linalg.inv(T)  # twice the motion away from the truth
    r = robicp.Pipeline.paper("Cauchy MAD").register(reference, reading, start, iterations=True)
    first, last = r.iterations_trace[0][1], r.iterations_trace[-1][1]
    assert abs(float(np.mean(first)) - float(np.mean(last))) > 1e-3
    transforms = [t for t, _, _ in r.iterations_trace]
    assert np.linalg.norm(transforms[0][:3, 3] - transforms[-1][:3, 3]) > 1e-3  # the estimate moves


def test_tracing_does_not_change_the_result(room_pair):
    reference, reading, _ = room_pair
    p = robicp.Pipeline.default()
    np.testing.assert_array_equal(p.register(reference, reading, iterations=True).transform,
                                  p.register(reference, reading).transform)


def test_align_traces_too(room_pair):
    reference, reading, _ = room_pair
    p = robicp.Pipeline.default()
    r = p.align(p.filter_reading(reading), p.prepare_reference(reference), iterations=True)
    assert len(r.iterations_trace) == r.iterations
    assert len(r.reading) == r.reading_points
    assert robicp.Pipeline.default().register(reference, reading).iterations_trace is None
