"""robicp and Open3D side by side on one pair of scans, from the same perturbed starts.

The clouds go through Open3D (open3d.geometry.PointCloud) and back to robicp through numpy. Each start is
registered with robicp's Cauchy MAD, Open3D's point-to-plane ICP, and Open3D's point-to-plane ICP with a
robust kernel; each method's translation and rotation errors against a reference transform and its times
are printed. The reference transform of the default pair (the outdoor scans of ../shared/data) is
libpointmatcher's regression result; for other pairs it is robicp's registration from the identity.
Open3D runs on one OpenMP thread, as robicp does, unless OMP_NUM_THREADS is set.

Run from the project root:
    PYTHONPATH=build/python /usr/bin/python3 python/examples/open3d_compare.py
    PYTHONPATH=build/python /usr/bin/python3 python/examples/open3d_compare.py REF.ply READ.ply --starts 16
"""
import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # Open3D's OpenMP on one core, as robicp runs (read at import)

import numpy as np
import open3d as o3d
import robicp

REG = o3d.pipelines.registration
DATA = (Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "libpointmatcher").resolve()
DEFAULT_REFERENCE = DATA / "outdoor-cloud.00000.vtk"
DEFAULT_READING = DATA / "outdoor-cloud.00001.vtk"
# libpointmatcher's transform for this pair with its default point-to-plane config (not a surveyed truth).
DEFAULT_TRUTH = DATA / "icp_data" / "defaultIdentityDataPointsFilter.ref_trans"

# Open3D needs a gate on match distances: the starts are up to 1 m and 25 deg off, so far points move by
# more than 1 m, while a wider gate lets in more outliers; 1.5 m is the middle of that 1-2 m range.
MAX_CORRESPONDENCE = 1.5
KERNELS = {"cauchy": REG.CauchyLoss, "tukey": REG.TukeyLoss}
# Cauchy: the paper's fixed-scale k (Table III); Tukey: the value of Open3D's robust-kernel tutorial.
KERNEL_K = {"cauchy": 0.20, "tukey": 0.1}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("reference", nargs="?", default=str(DEFAULT_REFERENCE), help="default: outdoor-cloud.00000.vtk")
    p.add_argument("reading", nargs="?", default=str(DEFAULT_READING), help="default: outdoor-cloud.00001.vtk")
    p.add_argument("--starts", type=int, default=8, help="perturbed starts (default 8)")
    p.add_argument("--seed", type=int, default=1, help="seed of the starts (default 1)")
    p.add_argument("--max-translation", type=float, default=1.0, help="m (default 1, the paper's)")
    p.add_argument("--max-angle", type=float, default=25.0, help="deg (default 25, the paper's)")
    p.add_argument("--max-correspondence", type=float, default=MAX_CORRESPONDENCE, help="Open3D's gate, m")
    p.add_argument("--kernel", choices=sorted(KERNELS), default="cauchy", help="Open3D's robust kernel")
    return p.parse_args()


def errors(truth, T):
    """The paper's metrics on truth^-1 T: translation (m) and rotation (deg)."""
    dt, dtheta = robicp.transform_errors(truth, T)
    return dt, np.degrees(dtheta)


def to_open3d(points):
    cloud = o3d.geometry.PointCloud()
    cloud.points = o3d.utility.Vector3dVector(np.asarray(points, dtype=np.float64))
    return cloud


def from_open3d(cloud):
    return robicp.Cloud(np.asarray(cloud.points))  # float64 (N, 3), copied to float32


def reference_transform(args, reference, reading):
    if Path(args.reference).resolve() == DEFAULT_REFERENCE and Path(args.reading).resolve() == DEFAULT_READING:
        return np.loadtxt(DEFAULT_TRUTH), (f"libpointmatcher's regression transform ({DEFAULT_TRUTH.name}), itself "
                                           "a registration: errors of a few cm are within its uncertainty")
    result = robicp.Pipeline.default().register(reference, reading)
    return result.transform, "robicp's default pipeline from the identity (no ground truth for this pair)"


def robicp_method(reference, reading):
    """Cauchy MAD: the reference filtered and its kd-tree built once, then one registration per start."""
    pipeline = robicp.Pipeline.paper("Cauchy MAD")
    t = time.perf_counter()
    prepared = pipeline.prepare_reference(reference)
    prepare_seconds = time.perf_counter() - t
    return prepare_seconds, lambda start: pipeline.register(prepared, reading, start).transform


def open3d_method(target, source, max_correspondence, kernel=None):
    """Point-to-plane: normals of the target (the reference) estimated once, from 20 neighbours as robicp's."""
    t = time.perf_counter()
    target.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20))
    prepare_seconds = time.perf_counter() - t
    estimation = REG.TransformationEstimationPointToPlane(kernel) if kernel else REG.TransformationEstimationPointToPlane()
    criteria = REG.ICPConvergenceCriteria(max_iteration=40)  # robicp's iteration limit

    def run(start):
        return REG.registration_icp(source, target, max_correspondence, start, estimation, criteria).transformation

    return prepare_seconds, run


def evaluate(run, starts, truth):
    """Errors (m, deg) and wall time (s) of each start."""
    rows = []
    for start in starts:
        t = time.perf_counter()
        T = run(start)
        rows.append((*errors(truth, T), time.perf_counter() - t))
    return np.array(rows)


def report(name, prepare_seconds, rows):
    dt, dr, seconds = rows[:, 0] * 1000, rows[:, 1], rows[:, 2] * 1000
    print(f"{name:<34} {np.median(dt):9.1f} {dt.max():9.1f} {np.median(dr):8.2f} {dr.max():8.2f} "
          f"{prepare_seconds * 1000:8.1f} {np.median(seconds):9.1f}")


def main():
    args = parse_args()
    # robicp reads the files; Open3D gets them through numpy and robicp gets them back from Open3D.
    target = to_open3d(robicp.read_cloud(args.reference).points)
    source = to_open3d(robicp.read_cloud(args.reading).points)
    reference, reading = from_open3d(target), from_open3d(source)
    truth, truth_source = reference_transform(args, reference, reading)
    starts = [truth @ robicp.random_perturbation(args.seed * 100003 + i, args.max_translation, args.max_angle)
              for i in range(args.starts)]

    kernel = KERNELS[args.kernel](k=KERNEL_K[args.kernel])
    methods = {
        "robicp Cauchy MAD (k = 0.8)": robicp_method(reference, reading),
        f"Open3D point-to-plane, {args.max_correspondence} m": open3d_method(target, source, args.max_correspondence),
        f"Open3D + {type(kernel).__name__} k = {kernel.k:g}": open3d_method(target, source,
                                                                             args.max_correspondence, kernel),
    }
    print(f"{len(reference)} reference and {len(reading)} reading points; {args.starts} starts up to "
          f"{args.max_translation} m and {args.max_angle} deg off (seed {args.seed})")
    print(f"reference transform: {truth_source}\n")
    print(f"{'method':<34} {'dt med':>9} {'dt max':>9} {'dR med':>8} {'dR max':>8} {'prep':>8} {'reg med':>9}")
    print(f"{'':<34} {'mm':>9} {'mm':>9} {'deg':>8} {'deg':>8} {'ms':>8} {'ms':>9}")
    for name, (prepare_seconds, run) in methods.items():
        report(name, prepare_seconds, evaluate(run, starts, truth))
    print("\nprep: robicp's reference filters and kd-tree, Open3D's normal estimation (once per pair);"
          "\nreg: one registration (robicp filters the reading in it; Open3D builds its kd-tree in it)")


if __name__ == "__main__":
    main()
