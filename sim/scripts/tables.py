#!/usr/bin/env python3
"""The markdown tables of docs/RESULTS.md from mhm_sim sweep results.csv files.

  tables.py housekeeper ON_DIR OFF_DIR   housekeeper on against off (one policy)
  tables.py policies DIR HOURS           every policy of one sweep (HOURS simulated per run), with the time lost by those who gave up
  tables.py hints ON_DIR OFF_DIR         hints sent against --no-hints on the same traces (one policy)
"""
import csv
import math
import sys
from collections import defaultdict

# Two-sided 95 % Student-t quantiles by degrees of freedom.
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}


def rows(directory):
    with open(f"{directory}/results.csv", newline="") as f:
        return list(csv.DictReader(f))


def by_point(directory):
    points = defaultdict(list)
    for r in rows(directory):
        points[(r["policy"], float(r["rate_per_min"]))].append(r)
    return points


def mean_ci(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, 0.0
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, T95.get(n - 1, 1.96) * sd / math.sqrt(n)


def col(runs, key):
    return [float(r[key]) for r in runs]


def fmt_rate(rate):
    return f"{rate:g}"


def paired(on_dir, off_dir):
    """Per point of both sweeps: the key, both runs, and the columns every
    on/off table starts with (means with intervals, p99s, both changes)."""
    on, off = by_point(on_dir), by_point(off_dir)
    for key in sorted(on):
        if key not in off:
            continue
        a, b = on[key], off[key]
        ma, ca = mean_ci(col(a, "wait_mean_s"))
        mb, cb = mean_ci(col(b, "wait_mean_s"))
        pa, pb = mean_ci(col(a, "wait_p99_s"))[0], mean_ci(col(b, "wait_p99_s"))[0]
        yield key, a, b, (f"| {fmt_rate(key[1])} | {ma:.2f} +- {ca:.2f} | {mb:.2f} +- {cb:.2f} | "
                          f"{100 * (ma / mb - 1):+.1f} % | {pa:.1f} | {pb:.1f} | {100 * (pa / pb - 1):+.1f} % ")


def housekeeper(on_dir, off_dir):
    print("| rate/min | on: mean s | off: mean s | change | on: p99 | off: p99 | change | "
          "on: gripper use | off: gripper use |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key, a, b, common in paired(on_dir, off_dir):
        ua, ub = mean_ci(col(a, "gripper_utilization_mean"))[0], mean_ci(col(b, "gripper_utilization_mean"))[0]
        print(f"{common}| {ua:.2f} | {ub:.2f} |")


def policies(directory):
    points = by_point(directory)
    print("| rate/min | policy | mean s | p95 | p99 | max | abandoned | lost by those who gave up, min/h | bound s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key in sorted(points, key=lambda k: (k[1], k[0])):
        runs = points[key]
        m, c = mean_ci(col(runs, "wait_mean_s"))
        p95 = mean_ci(col(runs, "wait_p95_s"))[0]
        p99 = mean_ci(col(runs, "wait_p99_s"))[0]
        mx = max(col(runs, "wait_max_s"))
        ab = mean_ci(col(runs, "abandonment_rate"))[0]
        lost = [float(r["abandoned_wait_s"]) / 60.0 for r in runs]
        bound = mean_ci(col(runs, "wait_lower_bound_s"))[0]
        print(f"| {fmt_rate(key[1])} | {key[0]} | {m:.1f} +- {c:.1f} | {p95:.1f} | {p99:.1f} | {mx:.1f} | "
              f"{100 * ab:.1f} % | {sum(lost) / len(lost) / HOURS:.1f} | {bound:.2f} |")


def hints(on_dir, off_dir):
    print("| rate/min | hints: mean s | --no-hints: mean s | change | hints: p99 | --no-hints: p99 | change | "
          "abandoned (hints / none) | prefetches | taken over | wasted |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for key, a, b, common in paired(on_dir, off_dir):
        aa, ab = mean_ci(col(a, "abandonment_rate"))[0], mean_ci(col(b, "abandonment_rate"))[0]
        pf, hit, waste = (sum(col(a, k)) / len(a) for k in ("prefetches", "prefetch_hits", "prefetches_wasted"))
        print(f"{common}| {100 * aa:.2f} % / {100 * ab:.2f} % | {pf:.0f} | {hit:.0f} | {waste:.0f} |")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "housekeeper":
        housekeeper(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "hints":
        hints(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "policies":
        HOURS = float(sys.argv[3])
        policies(sys.argv[2])
    else:
        sys.exit(__doc__)
