"""Registration through Python: the CLI's result bit for bit, known motions recovered, prepared references,
the 14 paper filters, weights."""
import numpy as np
import pytest

import robicp
from conftest import rotation_z, run_cli

SEEDS = [1, 7]


def motion_error(T, truth):
    """Translation (m) and rotation (deg) of T^-1 truth."""
    E = np.linalg.inv(T) @ truth
    angle = np.degrees(np.arccos(np.clip((np.trace(E[:3, :3]) - 1) / 2, -1, 1)))
    return np.linalg.norm(E[:3, 3]), angle


@pytest.mark.parametrize("seed", SEEDS)
def test_same_transform_as_the_cli_bit_for_bit(cli, outdoor, outdoor_paths, tmp_path, seed):
    out = tmp_path / "T.txt"
    run_cli(cli, "register", "-r", outdoor_paths[0], "-p", outdoor_paths[1], "--seed", seed, "-o", out)
    result = robicp.Pipeline.default().register(*outdoor, seed=seed)
    np.testing.assert_array_equal(result.transform, np.loadtxt(out))


def test_same_transform_as_the_cli_with_a_config_and_a_start(cli, outdoor, outdoor_paths, tmp_path):
    config = tmp_path / "var_trim.yaml"
    yaml = robicp.default_config().replace(
        "RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}",
        "VarTrimmedDistOutlierFilter: {minRatio: 0.4, maxRatio: 1, lambda: 1.91}")
    config.write_text(yaml.replace("errorMinimizer: PointToPlaneErrorMinimizer", "errorMinimizer: PointToPointErrorMinimizer"))
    start = rotation_z(5.0)
    start[:3, 3] = [0.3, -0.2, 0.1]
    np.savetxt(tmp_path / "start.txt", start)
    out = tmp_path / "T.txt"
    run_cli(cli, "register", "-r", outdoor_paths[0], "-p", outdoor_paths[1], "-c", config,
            "-i", tmp_path / "start.txt", "-o", out)
    result = robicp.Pipeline.from_yaml(config.read_text()).register(*outdoor, start)
    np.testing.assert_array_equal(result.transform, np.loadtxt(out))


def test_recovers_a_known_motion(room_pair):
    reference, reading, truth = room_pair
    result = robicp.Pipeline.default().register(reference, reading)
    dt, dtheta = motion_error(result.transform, truth)
    assert result.status == "converged" and result.ok
    assert dt < 0.005 and dtheta < 0.1


def test_result_fields(room_pair):
    reference, reading, _ = room_pair
    r = robicp.Pipeline.default().register(reference, reading)
    assert r.transform.shape == (4, 4) and r.transform.dtype == np.float64
    assert 1 <= r.iterations <= 150 and 0 < r.inlier_ratio <= 1 and r.scale == 1
    assert 0 < r.reading_points < len(reading) and r.reference_points == len(reference)
    stages = ["filter_reading", "filter_reference", "kdtree", "matching", "outliers", "minimization", "checking"]
    assert set(r.times) == set(stages + ["total"])
    assert r.times["total"] >= sum(r.times[s] for s in stages) * 0.99
    assert r.weights is None and r.pairs is None and r.reading is None and r.covariance is None


def test_prepared_reference_gives_the_same_result(outdoor):
    pipeline = robicp.Pipeline.default()
    prepared = pipeline.prepare_reference(outdoor[0], seed=3)
    once = pipeline.register(prepared, outdoor[1], seed=3)
    again = pipeline.register(prepared, outdoor[1], seed=3)
    direct = pipeline.register(outdoor[0], outdoor[1], seed=3)
    np.testing.assert_array_equal(once.transform, direct.transform)
    np.testing.assert_array_equal(again.transform, direct.transform)
    assert once.times["filter_reference"] == 0 and direct.times["filter_reference"] > 0
    assert len(prepared) == direct.reference_points
    assert prepared.cloud.normals is not None  # Table II keeps the reference's normals


def test_prepared_reference_is_shared_by_pipelines(outdoor):
    """The paper pipelines filter the reference alike: one Reference serves all 14."""
    prepared = robicp.Pipeline.default().prepare_reference(outdoor[0])
    for name in ["L1", "Var. Trim."]:
        p = robicp.Pipeline.paper(name)
        np.testing.assert_array_equal(p.register(prepared, outdoor[1]).transform,
                                      p.register(outdoor[0], outdoor[1]).transform)


def test_the_fourteen_paper_filters():
    names = robicp.paper_filters()
    assert len(names) == 14 and names[0] == "L2" and names[-1] == "Var. Trim."
    modules = {n: robicp.Pipeline.paper(n).modules["outlierFilters"] for n in names}
    assert modules["L2"] == ["NullOutlierFilter"]
    assert modules["Var. Trim."] == ["VarTrimmedDistOutlierFilter"]
    assert modules["Cauchy MAD"] == ["RobustOutlierFilter"]
    assert robicp.paper_parameter("Var. Trim.") == 1.91 and robicp.paper_parameter("L2") is None


def test_paper_without_parameter_is_table_iii(room_pair):
    reference, reading, _ = room_pair
    a = robicp.Pipeline.paper("Welsch MAD").register(reference, reading)
    b = robicp.Pipeline.paper("Welsch MAD", 1.59).register(reference, reading)
    c = robicp.Pipeline.paper("Welsch MAD", 0.5).register(reference, reading)
    np.testing.assert_array_equal(a.transform, b.transform)
    assert not np.array_equal(a.transform, c.transform)


def test_paper_on_a_base_pipeline():
    base = robicp.Pipeline.from_yaml(robicp.default_config().replace("PointToPlaneErrorMinimizer",
                                                                     "PointToPointErrorMinimizer"))
    p = robicp.Pipeline.paper("Trim", 0.7, base=base)
    assert p.modules["errorMinimizer"] == "PointToPointErrorMinimizer"
    assert p.modules["outlierFilters"] == ["TrimmedDistOutlierFilter"]


def test_weights_of_the_last_iteration(room_pair):
    reference, reading, _ = room_pair
    pipeline = robicp.Pipeline.paper("Trim", 0.6)
    r = pipeline.register(reference, reading, weights=True)
    pairs, w = r.pairs, r.weights
    assert pairs.shape == (len(w), 2) and pairs.dtype == np.int32
    assert pairs[:, 0].max() < len(r.reading) and pairs[:, 1].max() < r.reference_points
    assert len(r.reading) == r.reading_points
    assert set(np.unique(w)) <= {0.0, 1.0}  # Trim keeps or rejects
    assert abs(np.mean(w > 0) - 0.6) < 0.01
    assert abs(np.mean(w > 0) - r.inlier_ratio) < 1e-9


def test_weights_follow_table_i_for_l2_and_cauchy(room_pair):
    reference, reading, _ = room_pair
    l2 = robicp.Pipeline.paper("L2").register(reference, reading, weights=True)
    assert (l2.weights == 1).all()  # Table I: L2's weight is 1
    cauchy = robicp.Pipeline.paper("Cauchy", 0.01).register(reference, reading, weights=True)
    ref_cloud = robicp.Pipeline.paper("Cauchy").prepare_reference(reference).cloud
    T = cauchy.transform
    p = cauchy.reading.points.astype(np.float64)[cauchy.pairs[:, 0]] @ T[:3, :3].T + T[:3, 3]
    q = ref_cloud.points.astype(np.float64)[cauchy.pairs[:, 1]]
    # The weights are those of the last iteration's pairs, before its step: e from the previous estimate,
    # which differs from T by less than the convergence threshold.
    e = np.linalg.norm(p - q, axis=1) / 0.01
    np.testing.assert_allclose(cauchy.weights, 1 / (1 + e ** 2), atol=0.05)  # Table I: Cauchy


def test_weights_do_not_change_the_result(outdoor):
    p = robicp.Pipeline.default()
    np.testing.assert_array_equal(p.register(*outdoor, weights=True).transform, p.register(*outdoor).transform)


def test_filter_reading_and_align_are_register_in_two_steps(outdoor):
    pipeline = robicp.Pipeline.paper("Cauchy MAD")
    start = robicp.random_perturbation(5, 0.3, 5.0)
    prepared = pipeline.prepare_reference(outdoor[0], seed=4)
    filtered = pipeline.filter_reading(outdoor[1], seed=4)
    assert len(filtered) < len(outdoor[1])  # RandomSampling 0.75 and MaxDensity
    a = pipeline.align(filtered, prepared, start)
    b = pipeline.register(outdoor[0], outdoor[1], start, seed=4)
    np.testing.assert_array_equal(a.transform, b.transform)
    assert a.times["filter_reading"] == 0 and a.reading_points == len(filtered)


def test_align_on_a_reference_without_the_normals_it_needs(room_pair):
    reference, reading, _ = room_pair
    bare = robicp.Pipeline.from_yaml(robicp.default_config().replace("PointToPlaneErrorMinimizer",
                                                                     "PointToPointErrorMinimizer").replace(
        "keepNormals: 1", "keepNormals: 0"))
    prepared = bare.prepare_reference(reference)
    assert prepared.cloud.normals is None
    with pytest.raises(robicp.Error, match="PointToPlaneErrorMinimizer needs reference normals"):
        robicp.Pipeline.default().register(prepared, reading)


def test_integer_identity_is_a_start(room_pair):
    reference, reading, _ = room_pair
    p = robicp.Pipeline.default()
    np.testing.assert_array_equal(p.register(reference, reading, np.eye(4, dtype=int)).transform,
                                  p.register(reference, reading).transform)


def test_random_perturbation_within_its_bounds_and_seeded():
    for seed in range(50):
        T = robicp.random_perturbation(seed, 0.5, 10.0)
        dt, dtheta = robicp.transform_errors(np.eye(4), T)
        assert dt <= 0.5 and np.degrees(dtheta) <= 10.0
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(robicp.random_perturbation(3), robicp.random_perturbation(3))
    assert not np.array_equal(robicp.random_perturbation(3), robicp.random_perturbation(4))


def test_transform_errors_closed_form():
    T = rotation_z(30.0)
    T[:3, 3] = [3, 4, 0]
    dt, dtheta = robicp.transform_errors(np.eye(4), T)
    assert dt == pytest.approx(5.0) and dtheta == pytest.approx(np.radians(30.0))


def test_version():
    assert robicp.__version__.count(".") == 2


def test_threads_give_the_same_bits(outdoor):
    one = robicp.Pipeline.default()
    two = robicp.Pipeline.default()
    two.threads = 2
    assert one.threads == 1 and two.threads == 2
    np.testing.assert_array_equal(one.register(*outdoor).transform, two.register(*outdoor).transform)
