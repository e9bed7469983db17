#!/usr/bin/env python3
"""Paired differences between two sweeps' members, matched by seed (docs/fidelity.md).

    paired.py A/sweep/members.csv METRIC_A B/sweep/members.csv METRIC_B [A2 ... B2 ...] [--sign +1|-1]
    paired.py --within METRIC_A METRIC_B A/sweep/members.csv [B/sweep/members.csv ...] [--sign +1|-1]
    ... [--plan D1,D2,...]

prints, for the seeds finished in both, the mean of METRIC_A(seed) - METRIC_B(seed), its
sample standard deviation and its 95 % interval (Student t, n - 1 degrees of freedom), and
what the interval says about the expected sign: 'expected', 'opposite', 'unresolved' (it
contains zero) or 'not judged' (fewer than two pairs) -- the rule of scarp's own sweep report
(src/analysis/statistics.h), for comparisons across two sweeps, which that report does not make.
Several quadruples (A, METRIC_A, B, METRIC_B) pool their pairs into one sample (the pairs of
each quadruple matched by seed; a quadruple is one bed series, e.g. one disk size). With
--within, each member's METRIC_A - METRIC_B (two g-levels of one bed) over the members of
every sweep named, pooled: the beds of several sweeps as one sample (docs/fidelity.md pools the
disk-size series this way, on the measured ground that its sizes give the same values).
With --plan, the planning figure for each true trend D (the metric's unit): how many paired
beds a sweep needs so that a trend of D is resolved (its 95 % interval excludes zero) with
80 % probability, were the pairs' standard deviation this sample's -- the smallest n with
(t(0.975, n - 1) + t(0.80, n - 1)) sd / sqrt(n) <= D. It is an estimate: the sample's sd is
itself uncertain (a sample of 15 puts the true sd within about -27 % / +58 % of it).
"""
import csv
import math
import os
import sys

# t(0.975, dof), dof = 1..30 (standard tables; scarp computes them, this script only looks up)
T975 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
        2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
        2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423]
# t(0.80, dof), dof = 1..30; beyond the tables t_quantile() from the normal quantiles
T80 = [1.3764, 1.0607, 0.9785, 0.9410, 0.9195, 0.9057, 0.8960, 0.8889, 0.8834, 0.8791,
       0.8755, 0.8726, 0.8702, 0.8681, 0.8662, 0.8647, 0.8633, 0.8620, 0.8610, 0.8600,
       0.8591, 0.8583, 0.8575, 0.8569, 0.8562, 0.8557, 0.8551, 0.8546, 0.8542, 0.8538]
Z975, Z80 = 1.959963985, 0.841621234


def t_quantile(z, dof):
    """Student's t quantile from the normal one z beyond the tables (dof > 30): the
    Cornish-Fisher expansion to 1/dof^3, within 2e-6 of the exact value there."""
    g1 = (z ** 3 + z) / 4
    g2 = (5 * z ** 5 + 16 * z ** 3 + 3 * z) / 96
    g3 = (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / 384
    return z + g1 / dof + g2 / dof ** 2 + g3 / dof ** 3


def t975(dof):
    """t(0.975, dof): the table, or t_quantile beyond it."""
    return T975[dof - 1] if dof <= len(T975) else t_quantile(Z975, dof)


def t80(dof):
    """t(0.80, dof): the table, or t_quantile beyond it."""
    return T80[dof - 1] if dof <= len(T80) else t_quantile(Z80, dof)


def resolvable_trend(sd, n):
    """The true trend n paired beds resolve with 80 % probability at this sd:
    (t(0.975, n - 1) + t(0.80, n - 1)) sd / sqrt(n), t from the tables or t_quantile beyond."""
    return (t975(n - 1) + t80(n - 1)) * sd / math.sqrt(n)


def beds_needed(sd, trend):
    """The smallest n >= 2 whose paired sample resolves a true trend with 80 % probability."""
    if trend <= 0:
        raise ValueError("a planned trend must be > 0")
    for n in range(2, 1000001):
        if resolvable_trend(sd, n) <= trend:
            return n
    return None


def column(path, metric, by_member=False):
    """{seed: value} of the done members (one group: a seed names one member), or with
    by_member {(group, seed): value}; a sweep with several groups must be read by member."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if metric not in row:
                sys.exit(f"{path}: no column {metric!r}")
            if row["status"] == "done" and row[metric] != "":
                key = (row["group"], row["seed"]) if by_member else row["seed"]
                if key in out:
                    sys.exit(f"{path}: seed {row['seed']} names more than one member (several groups): not paired by seed")
                out[key] = float(row[metric])
    return out


def sweep_name(path):
    """The sweep folder's name from SWEEP/sweep/members.csv."""
    return os.path.basename(os.path.dirname(os.path.dirname(os.path.abspath(path))))


def main(argv):
    sign = +1
    plan = []
    if "--plan" in argv:
        k = argv.index("--plan")
        try:
            plan = [float(x) for x in argv[k + 1].split(",")]
        except (IndexError, ValueError):
            sys.exit("--plan: give trends as D1,D2,... (numbers > 0)")
        if not plan or any(not (x > 0) or math.isinf(x) for x in plan):
            sys.exit("--plan: every trend must be a finite number > 0")
        del argv[k:k + 2]
    if "--sign" in argv:
        k = argv.index("--sign")
        sign = int(argv[k + 1])
        del argv[k:k + 2]
    if len(argv) >= 5 and argv[1] == "--within":
        ma, mb, d, names, seen = argv[2], argv[3], [], [], set()
        for path in argv[4:]:
            if os.path.realpath(path) in seen:
                sys.exit(f"{path}: named twice (its beds would count twice)")
            seen.add(os.path.realpath(path))
            a, b = column(path, ma, True), column(path, mb, True)
            for k in sorted(set(a) & set(b)):
                d.append(a[k] - b[k])
                names.append(f"{sweep_name(path)}:{k[1]}" + (f" (group {k[0]})" if k[0] != "0" else ""))
        n = len(d)
        print(f"{ma} - {mb} over {n} beds: " + ", ".join(f"{s}: {x:.4g}" for s, x in zip(names, d)))
    elif len(argv) >= 5 and (len(argv) - 1) % 4 == 0:
        d, names, seen = [], [], set()
        for q in range(1, len(argv), 4):
            pa, ma, pb, mb = argv[q:q + 4]
            key = (os.path.realpath(pa), ma, os.path.realpath(pb), mb)
            if key in seen:
                sys.exit(f"{pa} {ma} {pb} {mb}: named twice (its pairs would count twice)")
            seen.add(key)
            a, b = column(pa, ma), column(pb, mb)
            for seed in sorted(set(a) & set(b)):
                d.append(a[seed] - b[seed])
                names.append(f"{sweep_name(pa)}/{sweep_name(pb)}:{seed}" if len(argv) > 5 else seed)
        n = len(d)
        what = f"{argv[2]} - {argv[4]}" + (f" (and {len(argv) // 4 - 1} more series)" if len(argv) > 5 else "")
        print(f"{what} over {n} seeds: " + ", ".join(f"{s}: {x:.4g}" for s, x in zip(names, d)))
    else:
        sys.exit(__doc__)
    if n < 2:
        print("not judged (fewer than two pairs)")
        return
    mean = sum(d) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1))
    half = t975(n - 1) * sd / math.sqrt(n)
    lo, hi = mean - half, mean + half
    if sign * lo > 0 and sign * hi > 0:
        order = "expected"
    elif sign * lo < 0 and sign * hi < 0:
        order = "opposite"
    else:
        order = "unresolved"
    print(f"mean {mean:.4g}, sd {sd:.4g}, 95 % interval [{lo:.4g}, {hi:.4g}]: {order} (expected sign {sign:+d})")
    for trend in plan:
        need = beds_needed(sd, trend)
        print(f"plan: a true trend of {trend:g} is resolved with 80 % probability by "
              + (f"{need} paired beds" if need else "more than a million paired beds") + f" (at sd {sd:.4g})")
    if plan:
        print(f"plan: five paired beds resolve, with 80 % probability, a true trend of "
              f"{resolvable_trend(sd, 5):.3g} or more")


if __name__ == "__main__":
    main(sys.argv)
