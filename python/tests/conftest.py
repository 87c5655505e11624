"""Shared fixtures: the CLI beside the package, the real scans in ../shared/data, a synthetic room."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import robicp

SOURCE_DIR = pathlib.Path(os.environ.get("ROBICP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA_DIR = SOURCE_DIR.parent / "shared" / "data"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("ROBICP_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("ROBICP_CLI (the robicp tool) is not set; ctest sets it")
    return path


def run_cli(cli, *args, **kwargs):
    return subprocess.run([cli, *map(str, args)], check=True, capture_output=True, text=True, **kwargs)


@pytest.fixture(scope="session")
def outdoor_paths():
    d = DATA_DIR / "libpointmatcher"
    paths = (d / "outdoor-cloud.00000.vtk", d / "outdoor-cloud.00001.vtk")
    if not all(p.exists() for p in paths):
        pytest.skip(f"the outdoor pair is not in {d}")
    return paths


@pytest.fixture(scope="session")
def outdoor(outdoor_paths):
    return tuple(robicp.read_cloud(p) for p in outdoor_paths)


def rotation_z(degrees):
    a = np.radians(degrees)
    T = np.eye(4)
    T[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    return T


def room(seed=3, n=6000):
    """Points on a floor and two walls of a 6 x 5 x 3 m room, 5 mm noise: a well-constrained scan."""
    rng = np.random.default_rng(seed)
    u, v = rng.uniform(0, 1, (2, n))
    side = rng.integers(0, 3, n)
    p = np.where(side[:, None] == 0, np.c_[6 * u, 5 * v, 0 * u],
                 np.where(side[:, None] == 1, np.c_[6 * u, 0 * u, 3 * v], np.c_[0 * u, 5 * u, 3 * v]))
    return p + rng.normal(0, 0.005, p.shape)


def true_motion():
    """Reading -> reference: 4 degrees about z and (0.10, -0.05, 0.02) m."""
    T = rotation_z(4.0)
    T[:3, 3] = [0.10, -0.05, 0.02]
    return T


@pytest.fixture(scope="session")
def room_pair():
    """(reference, reading, T) with reading = T^-1 reference: registering recovers T."""
    ref = room()
    T = true_motion()
    Tinv = np.linalg.inv(T)
    reading = ref @ Tinv[:3, :3].T + Tinv[:3, 3]
    return robicp.Cloud(ref), robicp.Cloud(reading), T
