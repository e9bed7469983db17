#!/usr/bin/env python3
"""Slab by slab: the band measures of each fault run's analysis, per elevation (docs/fidelity.md).

    slabs.py pair  KEY LO_G HI_G SWEEP_DIR [SWEEP_DIR ...]
    slabs.py table KEY SWEEP_DIR [SWEEP_DIR ...]

KEY names a per-slab value of the analysis summary (fault-<N>g/analysis/summary.json):
band_from_slip.levels[].thickness_10_90_mm, .thickness_25_75_mm, or
band_from_strain.levels[].thickness_mm, written as `slip.thickness_10_90_mm`,
`slip.thickness_25_75_mm` or `strain.thickness_mm`.

pair:  per member (a bed faulted at both g-levels), the mean over the slabs measured at both of
       value(LO_G) - value(HI_G); then the mean, sample sd and 95 % interval (Student t) over the
       members of every sweep named, pooled.  This compares like with like where the runs'
       own means (over the slabs each measured) do not.
table: per g-level and elevation, the mean over the members of the slabs measured, and how many.

The sweeps' members must have been analysed by a scarp with the measure (scarp analyze
MEMBER/fault-<N>g re-measures one).
"""
import glob
import json
import math
import os
import sys

# t(0.975, dof), dof = 1..30 (standard tables)
T975 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
        2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
        2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423]
SECTIONS = {"slip": "band_from_slip", "strain": "band_from_strain"}


def levels(run_dir, key):
    """{elevation_mm: value} of the slabs measured, None when the run has no analysis."""
    section, field = key.split(".", 1)
    if section not in SECTIONS:
        sys.exit(f"KEY {key!r}: the section must be one of {sorted(SECTIONS)}")
    path = os.path.join(run_dir, "analysis", "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        j = json.load(f)
    if SECTIONS[section] not in j:
        sys.exit(f"{path}: no {SECTIONS[section]} (analysed by an older scarp: run scarp analyze on it)")
    out = {}
    for lv in j[SECTIONS[section]]["levels"]:
        if field not in lv:
            sys.exit(f"{path}: no {field!r} in {SECTIONS[section]}.levels")
        if lv[field] is not None:
            out[round(lv["elevation_mm"], 6)] = lv[field]
    return out


def members(sweep_dir):
    return sorted(glob.glob(os.path.join(sweep_dir, "members", "*", "")))


def interval(d):
    n = len(d)
    mean = sum(d) / n
    if n < 2:
        return f"{mean:.4g} (n = 1, not judged)"
    if n - 1 > len(T975):
        sys.exit("more than 31 values: extend the t table")
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1))
    half = T975[n - 2] * sd / math.sqrt(n)
    return f"mean {mean:.4g}, sd {sd:.4g}, 95 % interval [{mean - half:.4g}, {mean + half:.4g}], n = {n}"


def pair(key, lo, hi, sweeps):
    d = []
    for s in sweeps:
        for m in members(s):
            a, b = levels(os.path.join(m, f"fault-{lo}g"), key), levels(os.path.join(m, f"fault-{hi}g"), key)
            if a is None or b is None:
                continue
            common = sorted(set(a) & set(b))
            if not common:
                continue
            v = sum(a[e] - b[e] for e in common) / len(common)
            d.append(v)
            print(f"{os.path.basename(os.path.normpath(s))}/{os.path.basename(os.path.normpath(m))}: "
                  f"{v:.4g} over {len(common)} slabs")
    if not d:
        sys.exit("no member with both g-levels measured")
    print(f"{key} {lo} g - {hi} g over the slabs measured at both: " + interval(d))


def table(key, sweeps):
    by_g = {}
    for s in sweeps:
        for m in members(s):
            for run in sorted(glob.glob(os.path.join(m, "fault-*g"))):
                g = os.path.basename(run)[len("fault-"):-1]
                lv = levels(run, key)
                for e, v in (lv or {}).items():
                    by_g.setdefault(g, {}).setdefault(e, []).append(v)
    for g in sorted(by_g, key=float):
        cells = [f"{e:g}: {sum(v) / len(v):.1f} ({len(v)})" for e, v in sorted(by_g[g].items())]
        print(f"{g} g  " + "  ".join(cells))


def main(argv):
    if len(argv) >= 6 and argv[1] == "pair":
        pair(argv[2], argv[3], argv[4], argv[5:])
    elif len(argv) >= 4 and argv[1] == "table":
        table(argv[2], argv[3:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
