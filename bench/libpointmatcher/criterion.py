#!/usr/bin/env python3
"""libpointmatcher's pass criterion (utest/ui/icp/GeneralTests.cpp) for one registration.

usage: criterion.py READING.vtk T.txt T_REF.txt
Prints median |T p - T_ref p| / median |T p| over the reading's points p: coordinate-wise absolute values of the
homogeneous points (x, y, z and the 1, as libpointmatcher holds them) pooled; the median is the element at n/2
of the sorted values. It passes below 0.05.
"""
import sys


def matrix(path):
    values = [float(v) for v in open(path).read().replace(",", " ").split()[:16]]
    if len(values) != 16:
        sys.exit(f"{path}: expected a 4x4 matrix")
    return [values[4 * r:4 * r + 4] for r in range(4)]


def vtk_points(path):
    words = open(path).read().split()
    at = words.index("POINTS")
    n = int(words[at + 1])
    xyz = [float(v) for v in words[at + 3:at + 3 + 3 * n]]
    return [xyz[3 * i:3 * i + 3] + [1.0] for i in range(n)]


def moved(T, p):
    return [sum(T[r][c] * p[c] for c in range(4)) for r in range(4)]


def upper_median(values):
    values.sort()
    return values[len(values) // 2]


def relative_error(points, T, T_ref):
    diff, data = [], []
    for p in points:
        a, b = moved(T, p), moved(T_ref, p)
        diff += [abs(x - y) for x, y in zip(a, b)]
        data += [abs(x) for x in a]
    return upper_median(diff) / upper_median(data)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    print(f"{relative_error(vtk_points(sys.argv[1]), matrix(sys.argv[2]), matrix(sys.argv[3])):.6f}")
