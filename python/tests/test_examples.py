"""The examples run and say what they claim (short runs; skipped without Open3D or matplotlib)."""
import importlib.util
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "python" / "examples"


def run_example(name, *args):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, str(EXAMPLES / name), *args], check=True, capture_output=True,
                          text=True, env=env, timeout=300).stdout


@pytest.mark.skipif(importlib.util.find_spec("matplotlib") is None, reason="needs python3-matplotlib")
def test_filters_plot_writes_its_plot_and_table(outdoor_paths, tmp_path):
    out = tmp_path / "filters.png"
    text = run_example("filters_plot.py", *map(str, outdoor_paths), "--starts", "2", "--out", str(out))
    assert out.stat().st_size > 10000 and out.read_bytes()[:4] == b"\x89PNG"
    rows = [line.split()[0] for line in text.splitlines() if line.split() and line.split()[-1].endswith("/2")]
    assert len(rows) == 14 and rows[0] == "L2"


@pytest.mark.skipif(importlib.util.find_spec("open3d") is None, reason="needs python3-open3d")
def test_open3d_compare_runs_both_libraries(outdoor_paths):
    text = run_example("open3d_compare.py", *map(str, outdoor_paths), "--starts", "2")
    assert "robicp Cauchy MAD" in text and "Open3D point-to-plane" in text
