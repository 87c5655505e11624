"""robicp from Python: the binding's overhead over the C++ registration, and robicp against Open3D.

a) Overhead: one registration through Pipeline.register, timed in Python around the call, against the C++
   registration's own total (Result.times['total']), with the reference as a Cloud and as a prepared
   Reference, interleaved; medians over --repeat calls.
b) robicp (Pipeline.default(), Pipeline.paper("Var. Trim.")) against Open3D's point-to-plane registration_icp
   (plain and with a robust kernel) on the same pairs from the same seeded perturbed starts, interleaved:
   median time per registration and median / 90th percentile errors. Every time covers all of a method's
   work from the loaded clouds to the transform: robicp filters both clouds (normals included), builds
   its kd-tree and registers; Open3D estimates the reference's normals, builds its kd-tree and registers.

Open3D runs on --threads OpenMP threads (default 1, as robicp's one core): OMP_NUM_THREADS is set before
Open3D is imported. Run from the project root:
    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_python.py
"""
import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import robicp

DATA = (Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "libpointmatcher").resolve()
# Each pair: reference, reading, and its reference transform (a file, or None: robicp's default from the identity).
PAIRS = {
    "outdoor": (DATA / "outdoor-cloud.00000.vtk", DATA / "outdoor-cloud.00001.vtk",
                DATA / "icp_data" / "defaultIdentityDataPointsFilter.ref_trans"),
    "indoor": (DATA / "indoor-cloud_0.vtk", DATA / "indoor-cloud_1.vtk", None),
}
# Open3D's gate on match distances: the starts are up to 1 m and 25 deg off, so far points move by more
# than 1 m, while a wider gate lets in more outliers; 1.5 m is the middle of that 1-2 m range.
MAX_CORRESPONDENCE = 1.5
CAUCHY_K = 0.20  # the paper's fixed-scale Cauchy (Table III): Open3D's kernels have no MAD scale
FAILURE = 0.1  # m of translation error


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeat", type=int, default=30, help="calls per variant in a) (default 30)")
    p.add_argument("--starts", type=int, default=16, help="perturbed starts per pair in b) (default 16)")
    p.add_argument("--seed", type=int, default=1, help="seed of the starts (default 1)")
    p.add_argument("--threads", type=int, default=1, help="Open3D's OpenMP threads (default 1)")
    p.add_argument("--pairs", nargs="+", choices=sorted(PAIRS), default=list(PAIRS), help="pairs of b)")
    p.add_argument("--skip-overhead", action="store_true", help="b) only")
    p.add_argument("--skip-open3d", action="store_true", help="a) only")
    return p.parse_args()


def import_open3d(threads):
    os.environ["OMP_NUM_THREADS"] = str(threads)  # libgomp reads it when Open3D's library loads
    import open3d
    return open3d


# --- a) overhead ---------------------------------------------------------------------------------------------

def timed_register(pipeline, reference, reading):
    """(wall seconds around the Python call, the C++ registration's own total seconds)."""
    t = time.perf_counter()
    result = pipeline.register(reference, reading)
    wall = time.perf_counter() - t
    return wall, result.times["total"]


def measure_overhead(repeat):
    """{variant: (wall, total) per call}, the Cloud and prepared-Reference calls alternating."""
    reference, reading = load_pair("outdoor")
    pipeline = robicp.Pipeline.default()
    variants = {"Cloud reference": reference, "prepared Reference": pipeline.prepare_reference(reference)}
    for ref in variants.values():
        pipeline.register(ref, reading)  # warm caches and allocator
    samples = {name: [] for name in variants}
    for _ in range(repeat):
        for name, ref in variants.items():
            samples[name].append(timed_register(pipeline, ref, reading))
    return {name: np.array(s) for name, s in samples.items()}


def print_overhead(samples, repeat):
    print(f"## a) Python call over the C++ registration (outdoor pair, Pipeline.default(), {repeat} calls each)\n")
    print("| reference | C++ total ms (median) | Python wall ms (median) | overhead ms (median) | overhead % |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name, s in samples.items():
        wall, total = s[:, 0] * 1000, s[:, 1] * 1000
        overhead = np.median(wall - total)  # per call: wall - C++ total, then the median
        print(f"| {name} | {np.median(total):.2f} | {np.median(wall):.2f} | {overhead:.3f} | "
              f"{100 * overhead / np.median(total):.2f} |")
    print()


# --- b) robicp and Open3D --------------------------------------------------------------------------------------

def errors(truth, T):
    """The paper's metrics on truth^-1 T: translation (m) and rotation (deg)."""
    dt, dtheta = robicp.transform_errors(truth, T)
    return dt, np.degrees(dtheta)


def load_pair(name):
    reference, reading, _ = PAIRS[name]
    return robicp.read_cloud(reference), robicp.read_cloud(reading)


def reference_transform(name, reference, reading):
    path = PAIRS[name][2]
    if path is not None:
        return np.loadtxt(path), (f"libpointmatcher's regression transform ({path.name}), itself a registration: "
                                  "errors of a few cm are within its uncertainty")
    return robicp.Pipeline.default().register(reference, reading).transform, "robicp default from the identity"


def robicp_method(pipeline, reference, reading):
    def run(start, seed):
        return pipeline.register(reference, reading, start, seed=seed).transform
    return run


def open3d_method(o3d, reference, reading, kernel=None):
    """Point-to-plane on a fresh copy of the reference each run, its normals from 20 neighbours as robicp's."""
    reg = o3d.pipelines.registration
    target_points = o3d.geometry.PointCloud()
    target_points.points = o3d.utility.Vector3dVector(reference.points.astype(np.float64))
    source = o3d.geometry.PointCloud()
    source.points = o3d.utility.Vector3dVector(reading.points.astype(np.float64))
    estimation = reg.TransformationEstimationPointToPlane(kernel) if kernel else reg.TransformationEstimationPointToPlane()
    criteria = reg.ICPConvergenceCriteria(max_iteration=40)  # robicp's iteration limit

    def run(start, seed, timer):
        target = o3d.geometry.PointCloud(target_points)  # a copy without normals, outside the timed part
        t = time.perf_counter()
        target.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20))
        T = reg.registration_icp(source, target, MAX_CORRESPONDENCE, start, estimation, criteria).transformation
        timer.append(time.perf_counter() - t)
        return T
    return run


def methods_for(o3d, reference, reading):
    """{name: run(start, seed, timer) -> transform}; each run appends its seconds to timer."""
    def timed(run):
        def wrapped(start, seed, timer):
            t = time.perf_counter()
            T = run(start, seed)
            timer.append(time.perf_counter() - t)
            return T
        return wrapped

    reg = o3d.pipelines.registration
    return {
        "robicp Pipeline.default() (Cauchy MAD)": timed(robicp_method(robicp.Pipeline.default(), reference, reading)),
        "robicp Pipeline.paper(\"Var. Trim.\")": timed(robicp_method(robicp.Pipeline.paper("Var. Trim."), reference,
                                                                   reading)),
        "Open3D point-to-plane": open3d_method(o3d, reference, reading),
        f"Open3D point-to-plane + CauchyLoss k={CAUCHY_K:g}": open3d_method(o3d, reference, reading,
                                                                            reg.CauchyLoss(k=CAUCHY_K)),
    }


def compare_on_pair(o3d, name, n_starts, seed):
    """{method: (seconds, dt m, dR deg) per start}, the methods' order rotating from start to start."""
    reference, reading = load_pair(name)
    truth, truth_source = reference_transform(name, reference, reading)
    starts = [truth @ robicp.random_perturbation(seed * 100003 + i) for i in range(n_starts)]
    methods = methods_for(o3d, reference, reading)
    names = list(methods)
    rows = {m: [] for m in names}
    for i, start in enumerate(starts):
        for m in names[i % len(names):] + names[:i % len(names)]:
            timer = []
            T = methods[m](start, i + 1, timer)
            rows[m].append((timer[0], *errors(truth, T)))
    return {m: np.array(r) for m, r in rows.items()}, truth_source, check_truth(o3d, name, reference, reading, truth)


def check_truth(o3d, name, reference, reading, truth):
    """For a pair without a given transform: how far Open3D's point-to-plane from the identity lands from it."""
    if PAIRS[name][2] is not None:
        return ""
    dt, dr = errors(truth, open3d_method(o3d, reference, reading)(np.eye(4), 1, []))
    return f"; Open3D point-to-plane from the identity ends {dt * 1000:.1f} mm, {dr:.3f} deg from it"


def print_comparison(results, n_starts):
    print(f"## b) robicp and Open3D from Python ({n_starts} perturbed starts per pair, up to 1 m and 25 deg)\n")
    print("| pair | method | ms / registration (median) | dt median mm | dt p90 mm | dR median deg | dR p90 deg | "
          "failures |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for pair, (rows_by_method, _, _) in results.items():
        for method, rows in rows_by_method.items():
            ms, dt, dr = rows[:, 0] * 1000, rows[:, 1] * 1000, rows[:, 2]
            failures = np.count_nonzero(rows[:, 1] > FAILURE)
            print(f"| {pair} | {method} | {np.median(ms):.1f} | {np.median(dt):.1f} | {np.percentile(dt, 90):.1f} | "
                  f"{np.median(dr):.3f} | {np.percentile(dr, 90):.3f} | {failures}/{len(rows)} |")
    print()
    for pair, (_, truth_source, check) in results.items():
        print(f"- {pair}: errors against {truth_source}{check}")
    print(f"- failure: translation error above {FAILURE * 1000:g} mm. Open3D: max correspondence distance "
          f"{MAX_CORRESPONDENCE} m, 40 iterations, normals from 20 neighbours, full-resolution clouds; robicp: "
          f"Table II's filters (reading subsampled).")
    print()


def print_setup(o3d, threads):
    open3d = f", Open3D {o3d.__version__} on {threads} OpenMP thread(s)" if o3d else ""
    print(f"Python {platform.python_version()}, numpy {np.__version__}{open3d}, robicp on one thread; "
          f"{os.cpu_count()} cores")
    print("command: PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_python.py " + " ".join(sys.argv[1:]))
    print()


def main():
    args = parse_args()
    o3d = None if args.skip_open3d else import_open3d(args.threads)
    print_setup(o3d, args.threads)
    if not args.skip_overhead:
        print_overhead(measure_overhead(args.repeat), args.repeat)
    if o3d:
        results = {pair: compare_on_pair(o3d, pair, args.starts, args.seed) for pair in args.pairs}
        print_comparison(results, args.starts)


if __name__ == "__main__":
    main()
