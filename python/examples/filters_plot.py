"""The 14 outlier filters of the paper (Table III, "All" parameters) on one pair, from seeded perturbed starts.

Each filter's pipeline is Table II's with that filter; all of them register every start. The reference is
filtered once and shared by the 14 pipelines (their reference filters are the same), registrations run in
threads (robicp releases the GIL). Prints each filter's median and 90th percentile errors and its failures,
and saves a box plot of the translation errors (log scale) to --out.

Run from the project root:
    PYTHONPATH=build/python /usr/bin/python3 python/examples/filters_plot.py --out filters.png
"""
import argparse
import os
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np
import robicp

DATA = (Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "libpointmatcher").resolve()
DEFAULT_REFERENCE = DATA / "outdoor-cloud.00000.vtk"
DEFAULT_READING = DATA / "outdoor-cloud.00001.vtk"
# libpointmatcher's transform for this pair with its default point-to-plane config (not a surveyed truth).
DEFAULT_TRUTH = DATA / "icp_data" / "defaultIdentityDataPointsFilter.ref_trans"


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("reference", nargs="?", default=str(DEFAULT_REFERENCE), help="default: outdoor-cloud.00000.vtk")
    p.add_argument("reading", nargs="?", default=str(DEFAULT_READING), help="default: outdoor-cloud.00001.vtk")
    p.add_argument("--truth", help="4x4 text file, reading -> reference (default: libpointmatcher's for the "
                                   "default pair, else robicp's default pipeline from the identity)")
    p.add_argument("--starts", type=int, default=16, help="perturbed starts per filter (default 16)")
    p.add_argument("--seed", type=int, default=1, help="seed of the starts (default 1)")
    p.add_argument("--max-translation", type=float, default=1.0, help="m (default 1, the paper's)")
    p.add_argument("--max-angle", type=float, default=25.0, help="deg (default 25, the paper's)")
    p.add_argument("--failure", type=float, default=0.1, help="translation error counted as a failure, m "
                                                              "(default 0.1)")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count(), help="threads (default: one per core)")
    p.add_argument("--out", default="filters.png", help="plot file (default filters.png)")
    return p.parse_args()


def errors(truth, T):
    """The paper's metrics on truth^-1 T: translation (m) and rotation (deg)."""
    dt, dtheta = robicp.transform_errors(truth, T)
    return dt, np.degrees(dtheta)


def reference_transform(args, reference, reading):
    if args.truth:
        return np.loadtxt(args.truth), args.truth
    if Path(args.reference).resolve() == DEFAULT_REFERENCE and Path(args.reading).resolve() == DEFAULT_READING:
        return np.loadtxt(DEFAULT_TRUTH), (f"libpointmatcher's regression transform ({DEFAULT_TRUTH.name}), itself "
                                           "a registration: errors of a few cm are within its uncertainty")
    result = robicp.Pipeline.default().register(reference, reading)
    return result.transform, "robicp's default pipeline from the identity (no ground truth for this pair)"


def register_starts(pipeline, prepared, readings, starts, truth):
    """(translation m, rotation deg, ok) per start, start i from its own filtered reading."""
    out = []
    for reading, start in zip(readings, starts):
        result = pipeline.align(reading, prepared, start)
        out.append((*errors(truth, result.transform), result.ok))
    return np.array(out)


def run_filters(reference, reading, starts, truth, jobs):
    """Every paper filter on every start, one thread task per filter; {name: rows of register_starts}."""
    pipelines = {name: robicp.Pipeline.paper(name) for name in robicp.paper_filters()}
    # Pipeline.paper only changes the outlier filter: one prepared reference and one filtered reading per start
    # (its random subsample seeded i + 1) serve all 14.
    prepared = pipelines["L2"].prepare_reference(reference)
    readings = [pipelines["L2"].filter_reading(reading, seed=i + 1) for i in range(len(starts))]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {name: pool.submit(register_starts, p, prepared, readings, starts, truth)
                   for name, p in pipelines.items()}
        return {name: f.result() for name, f in futures.items()}


def label(name):
    parameter = robicp.paper_parameter(name)
    return name if parameter is None else f"{name} ({parameter:g})"


def print_table(results, failure):
    print(f"{'filter':<20} {'dt median':>10} {'dt p90':>10} {'dR median':>10} {'failures':>9}")
    print(f"{'':<20} {'mm':>10} {'mm':>10} {'deg':>10}")
    for name, rows in results.items():
        dt, dr, ok = rows[:, 0] * 1000, rows[:, 1], rows[:, 2].astype(bool)
        failures = np.count_nonzero(~ok | (rows[:, 0] > failure))
        print(f"{label(name):<20} {np.median(dt):10.1f} {np.percentile(dt, 90):10.1f} {np.median(dr):10.3f} "
              f"{failures:>5}/{len(rows)}")
    print(f"failure: status 'failed' or a translation error above {failure * 1000:g} mm")


def plot(results, title, path):
    fig, ax = plt.subplots(figsize=(11, 5))
    ax.boxplot([rows[:, 0] * 1000 for rows in results.values()], labels=[label(n) for n in results], whis=(10, 90))
    ax.set_yscale("log")
    ax.set_ylabel("translation error (mm)")
    ax.set_title(title, fontsize=10)
    ax.grid(axis="y", which="both", alpha=0.3)
    plt.setp(ax.get_xticklabels(), rotation=40, ha="right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    args = parse_args()
    reference, reading = robicp.read_cloud(args.reference), robicp.read_cloud(args.reading)
    truth, truth_source = reference_transform(args, reference, reading)
    starts = [truth @ robicp.random_perturbation(args.seed * 100003 + i, args.max_translation, args.max_angle)
              for i in range(args.starts)]
    print(f"{args.starts} starts up to {args.max_translation} m and {args.max_angle} deg off (seed {args.seed}); "
          f"reference transform: {truth_source}")
    t = time.perf_counter()
    results = run_filters(reference, reading, starts, truth, args.jobs)
    print(f"{len(results) * len(starts)} registrations in {time.perf_counter() - t:.1f} s on {args.jobs} threads\n")
    print_table(results, args.failure)
    title = (f"{Path(args.reading).name} onto {Path(args.reference).name}: {args.starts} starts up to "
             f"{args.max_translation:g} m, {args.max_angle:g}°; boxes: quartiles, whiskers: 10th-90th percentiles")
    plot(results, title, args.out)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
