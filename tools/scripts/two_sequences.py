#!/usr/bin/env python3
"""Whether two sequences of one bench differ: success counts and times of the qsplan runs in
DIR/runs.jsonl, a two-sided Mann-Whitney test on the times (an unsolved run counts at its time
limit, so it ranks behind every solved run) and Fisher's exact test on the success counts.

Heavy-tailed, bimodal run times (solved in seconds or stalled) make medians over a few seeds
move a lot; this says how likely a difference at least this large is between equal planners.

usage: two_sequences.py DIR SEQUENCE_A SEQUENCE_B
       two_sequences.py --self-test"""
import json
import math
import statistics
import sys


def mann_whitney_p(a, b):
    """Two-sided p of the Mann-Whitney U test, normal approximation with the tie correction."""
    pooled = sorted([(v, 0) for v in a] + [(v, 1) for v in b])
    n = len(pooled)
    ranks = [0.0] * n
    ties = 0
    i = 0
    while i < n:
        j = i
        while j + 1 < n and pooled[j + 1][0] == pooled[i][0]:
            j += 1
        for k in range(i, j + 1):
            ranks[k] = (i + j) / 2 + 1
        t = j - i + 1
        ties += t ** 3 - t
        i = j + 1
    n1, n2 = len(a), len(b)
    u = sum(r for r, (_, side) in zip(ranks, pooled) if side == 0) - n1 * (n1 + 1) / 2
    var = n1 * n2 / 12 * ((n1 + n2 + 1) - ties / ((n1 + n2) * (n1 + n2 - 1)))
    if var <= 0:
        return 1.0
    z = (u - n1 * n2 / 2) / math.sqrt(var)
    return math.erfc(abs(z) / math.sqrt(2))


def fisher_p(solved_a, failed_a, solved_b, failed_b):
    """Two-sided p of Fisher's exact test on the 2x2 table (tables no more likely than the one seen)."""
    n = solved_a + failed_a + solved_b + failed_b
    row, col = solved_a + failed_a, solved_a + solved_b

    def prob(x):
        return math.comb(row, x) * math.comb(n - row, col - x) / math.comb(n, col)

    seen = prob(solved_a)
    lo, hi = max(0, row + col - n), min(row, col)
    return min(1.0, sum(prob(x) for x in range(lo, hi + 1) if prob(x) <= seen * (1 + 1e-9)))


def self_test():
    # Disjoint samples of 5: U = 0, z = -12.5 / sqrt(25 * 11 / 12).
    assert abs(mann_whitney_p([1, 2, 3, 4, 5], [6, 7, 8, 9, 10]) - 0.009023) < 1e-5
    assert mann_whitney_p([1, 2, 3], [1, 2, 3]) == 1.0
    # The lady tasting tea: 3 of 4 right, two-sided p = 34/70.
    assert abs(fisher_p(3, 1, 1, 3) - 34 / 70) < 1e-12
    assert fisher_p(5, 5, 5, 5) == 1.0
    print("ok")


def main(argv):
    if argv[1:] == ["--self-test"]:
        self_test()
        return 0
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    directory, name_a, name_b = argv[1:]
    with open(directory + "/runs.jsonl") as f:
        runs = [json.loads(line) for line in f if line.strip()]
    sides = []
    for name in (name_a, name_b):
        mine = [r for r in runs if r["sequence"] == name and r.get("tool", "qsplan") == "qsplan" and "error" not in r]
        if not mine:
            print(f"two_sequences.py: no qsplan run of {name} in {directory}", file=sys.stderr)
            return 2
        times = [r["time_s"] if r["solved"] else r["time_limit_s"] for r in mine]
        sides.append((name, mine, times, sum(r["solved"] for r in mine)))
    for name, mine, times, solved in sides:
        print(f"{name}: {solved}/{len(mine)} solved, median {statistics.median(times):.3g} s, "
              f"mean {statistics.mean(times):.3g} s (unsolved at the limit)")
    (_, ra, ta, sa), (_, rb, tb, sb) = sides
    print(f"Mann-Whitney on times: p = {mann_whitney_p(ta, tb):.2g}; "
          f"Fisher on success: p = {fisher_p(sa, len(ra) - sa, sb, len(rb) - sb):.2g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
