"""Clouds from and to numpy, and every reader through write_cloud / read_cloud."""
import numpy as np
import pytest

import robicp

POINTS = np.array([[0.5, -1.25, 2.0], [3.0, 4.5, -6.75], [1e-3, 2e3, 7.0]])


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("order", ["C", "F"])
def test_cloud_from_numpy_in_both_dtypes_and_orders(dtype, order):
    points = np.asarray(POINTS, dtype=dtype, order=order)
    normals = np.asarray([[0, 0, 1]] * 3, dtype=dtype, order=order)
    c = robicp.Cloud(points, normals=normals)
    assert len(c) == 3
    np.testing.assert_array_equal(c.points, POINTS.astype(np.float32))
    np.testing.assert_array_equal(c.normals, normals.astype(np.float32))


def test_cloud_from_a_strided_view():
    big = np.arange(36, dtype=np.float64).reshape(6, 6)
    c = robicp.Cloud(big[::2, 1:4])
    np.testing.assert_array_equal(c.points, big[::2, 1:4].astype(np.float32))


def test_points_are_a_view_without_copy():
    c = robicp.Cloud(POINTS)
    p = c.points
    assert p.dtype == np.float32 and p.shape == (3, 3) and p.flags["C_CONTIGUOUS"]
    assert np.shares_memory(p, c.points)  # two reads see the same memory
    p[0, 0] = 42
    assert c.points[0, 0] == 42


def test_view_keeps_the_cloud_alive():
    p = robicp.Cloud(POINTS).points
    np.testing.assert_array_equal(p, POINTS.astype(np.float32))


def test_cloud_without_normals_has_none():
    assert robicp.Cloud(POINTS).normals is None


def test_descriptors_round_trip():
    c = robicp.Cloud(POINTS, descriptors={"intensity": np.array([1.0, 2.0, 3.0]), "rgb": np.ones((3, 3))})
    d = c.descriptors
    np.testing.assert_array_equal(d["intensity"], [1, 2, 3])
    assert d["rgb"].shape == (3, 3)


@pytest.mark.parametrize("bad, message", [
    (np.zeros((4, 2)), r"points must be an \(N, 3\) array; got shape \(4, 2\)"),
    (np.zeros(3), r"points must be an \(N, 3\) array; got shape \(3,\)"),
    (np.zeros((4, 3), dtype=np.int64), r"float32 or float64; got dtype int64"),
    (np.zeros((4, 3), dtype=np.float16), r"float32 or float64; got dtype float16"),
])
def test_wrong_points_raise_value_error(bad, message):
    with pytest.raises(ValueError, match=message):
        robicp.Cloud(bad)


def test_normals_of_another_length_raise_value_error():
    with pytest.raises(ValueError, match=r"normals must be an \(3, 3\) array; got shape \(2, 3\)"):
        robicp.Cloud(POINTS, normals=np.zeros((2, 3)))


def test_descriptor_of_another_length_raises_value_error():
    with pytest.raises(ValueError, match=r"descriptor 'intensity' must be an \(3,\) or \(3, d\) array"):
        robicp.Cloud(POINTS, descriptors={"intensity": np.zeros(5)})


def test_transformed_moves_points_and_normals():
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    T[:3, 3] = [1, 2, 3]
    c = robicp.Cloud(POINTS, normals=np.array([[1.0, 0, 0]] * 3)).transformed(T)
    np.testing.assert_allclose(c.points, POINTS @ T[:3, :3].T + T[:3, 3], rtol=1e-6)
    np.testing.assert_allclose(c.normals, [[0, 1, 0]] * 3, atol=1e-7)


# Every format the CLI reads: written by robicp, read back.
@pytest.mark.parametrize("ext", [".ply", ".pcd", ".vtk", ".csv", ".bin", ".xyz", ".txt"])
def test_every_reader_reads_what_write_cloud_wrote(tmp_path, ext):
    path = tmp_path / f"cloud{ext}"
    robicp.write_cloud(path, robicp.Cloud(POINTS))
    back = robicp.read_cloud(path)
    np.testing.assert_allclose(back.points, POINTS, rtol=1e-6)


def test_reads_a_real_vtk_scan(outdoor):
    reference, reading = outdoor
    assert len(reference) > 20000 and len(reading) > 20000
    assert np.isfinite(reference.points).all()


def test_reads_foreign_text_formats(tmp_path):
    (tmp_path / "a.csv").write_text("x,y,z,intensity\n1,2,3,0.5\n4,5,6,0.25\n")
    c = robicp.read_cloud(str(tmp_path / "a.csv"))
    np.testing.assert_array_equal(c.points, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(c.descriptors["intensity"], [0.5, 0.25])
    (tmp_path / "b.xyz").write_text("1 2 3\n4 5 6\n")
    np.testing.assert_array_equal(robicp.read_cloud(tmp_path / "b.xyz").points, [[1, 2, 3], [4, 5, 6]])


def test_kitti_bin_is_read_as_float32_quadruples(tmp_path):
    rows = np.array([[1.5, 2.5, 3.5, 0.1], [4, 5, 6, 0.2]], dtype=np.float32)
    rows.tofile(tmp_path / "scan.bin")
    c = robicp.read_cloud(tmp_path / "scan.bin")
    np.testing.assert_array_equal(c.points, rows[:, :3])
