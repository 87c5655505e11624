"""Every error path: robicp's messages as Python exceptions."""
import numpy as np
import pytest

import robicp


def test_exception_hierarchy():
    assert issubclass(robicp.FileError, robicp.Error) and issubclass(robicp.FileError, OSError)
    assert issubclass(robicp.ConfigError, robicp.Error) and issubclass(robicp.ConfigError, ValueError)
    assert issubclass(robicp.Error, RuntimeError)


def test_malformed_file_names_file_and_line(tmp_path):
    path = tmp_path / "broken.xyz"
    path.write_text("1 2 3\n4 five 6\n")
    with pytest.raises(robicp.FileError, match=r"broken.xyz: line 2: ") as e:
        robicp.read_cloud(path)
    assert e.value.file.endswith("broken.xyz") and e.value.where == "line 2"


def test_truncated_binary_names_the_byte(tmp_path):
    path = tmp_path / "cut.ply"
    path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
                     b"property float y\nproperty float z\nend_header\n" + b"\0" * 20)
    with pytest.raises(robicp.FileError, match=r"cut.ply: byte \d+"):
        robicp.read_cloud(path)


def test_missing_file_is_a_file_error(tmp_path):
    with pytest.raises(robicp.FileError, match="missing.pcd"):
        robicp.read_cloud(tmp_path / "missing.pcd")


def test_unknown_extension_on_write(tmp_path):
    with pytest.raises(robicp.FileError, match="cloud.foo"):
        robicp.write_cloud(tmp_path / "cloud.foo", robicp.Cloud(np.zeros((2, 3))))


def test_parameter_out_of_range_names_parameter_and_range():
    text = "outlierFilters:\n  - TrimmedDistOutlierFilter: {ratio: 1.5}\n"
    with pytest.raises(robicp.ConfigError, match=r"<yaml text>:2: TrimmedDistOutlierFilter: parameter 'ratio' = '1.5'") as e:
        robicp.Pipeline.from_yaml(text)
    assert str(e.value).endswith("expected a number in (0, 1]")


def test_unknown_module_lists_valid_names():
    with pytest.raises(robicp.ConfigError, match=r"NoSuchFilter.*TrimmedDistOutlierFilter"):
        robicp.Pipeline.from_yaml("outlierFilters:\n  - NoSuchFilter\n")


def test_bad_config_file_is_named(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("errorMinimizer:\n  PointToPlaneErrorMinimizer: {force2D: maybe}\n")
    with pytest.raises(robicp.ConfigError, match=r"bad.yaml:2: PointToPlaneErrorMinimizer: parameter 'force2D'"):
        robicp.Pipeline.from_yaml(str(path))


def test_missing_config_file():
    with pytest.raises(robicp.ConfigError, match="nowhere.yaml: cannot open config file"):
        robicp.Pipeline.from_yaml("nowhere.yaml")


def test_unknown_paper_filter_lists_the_names():
    with pytest.raises(robicp.ConfigError, match=r"unknown paper outlier filter 'Cauchy MAX'.*Var\. Trim\."):
        robicp.Pipeline.paper("Cauchy MAX")


def test_paper_parameter_out_of_range():
    with pytest.raises(robicp.ConfigError, match="ratio"):
        robicp.Pipeline.paper("Trim", 2.0)


@pytest.mark.parametrize("initial, message", [
    (np.eye(3), r"initial must be a \(4, 4\) array; got shape \(3, 3\)"),
    (np.array([["a"] * 4] * 4), r"initial must be a \(4, 4\) array of numbers"),
    (np.diag([2.0, 1, 1, 1]), "rigid transform"),
])
def test_bad_initial_raises_value_error(room_pair, initial, message):
    reference, reading, _ = room_pair
    with pytest.raises(ValueError, match=message):
        robicp.Pipeline.default().register(reference, reading, initial)


def test_reference_of_wrong_type_raises_type_error(room_pair):
    _, reading, _ = room_pair
    with pytest.raises(TypeError, match="reference must be a robicp.Cloud or a robicp.Reference"):
        robicp.Pipeline.default().register(np.zeros((10, 3)), reading)


def test_empty_reference_is_an_error():
    with pytest.raises(robicp.Error, match="empty"):
        robicp.Pipeline.default().prepare_reference(robicp.Cloud(np.zeros((0, 3))))
