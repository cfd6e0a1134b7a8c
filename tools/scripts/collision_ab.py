#!/usr/bin/env python3
"""Two bench_collision binaries side by side: RUNS runs of each, in alternating order (A B, B A,
A B, ...), and per robot the median, least and greatest FCL / native ratio of each binary, and
the median over the runs of the paired ratio B / A of the native every-verdict time (each run of
B against the run of A next to it, which cancels most of a shared machine's drift).

On the shared machines here the same binary's times move by 10-30% between runs and in steps
(a neighbour starts or stops); single runs or medians of a few runs of each binary taken apart
are not enough to see a 5% change, paired ratios over 7-9 runs are.

usage: collision_ab.py [--runs N] [--robots DIR] [--only SUBSTRING] [--native-only] BIN_A BIN_B
       collision_ab.py --self-test
BIN_A, BIN_B: bench_collision executables (for example a copy of an older build's)."""
import statistics
import subprocess
import sys

# The columns of bench_collision's table, counted from the scene's.
SWEEP_RATIO, EVERY_NS, EVERY_RATIO, FREE_RATIO = 8, 9, 11, 14


def parse(text):
    """Rows of a bench_collision table: scene -> (sweep ratio, native every-verdict ns,
    every-verdict ratio, free ratio, whether it said the verdicts differ)."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if len(cells) <= FREE_RATIO or not cells[0] or cells[0] == 'scene' or cells[0].startswith('---'):
            continue
        ratio = lambda s: float(s.split()[0].rstrip('x'))
        rows[cells[0]] = (ratio(cells[SWEEP_RATIO]), float(cells[EVERY_NS]), ratio(cells[EVERY_RATIO]),
                          ratio(cells[FREE_RATIO]), 'differ' in line)
    return rows


def summary(values):
    return f"{statistics.median(values):.1f}x ({min(values):.1f}-{max(values):.1f})"


def main(argv):
    runs, robots, only, native_only, bins = 7, None, '.qs', False, []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ('--runs', '--robots', '--only') and i + 1 < len(argv):
            if a == '--runs':
                runs = int(argv[i + 1])
            elif a == '--robots':
                robots = argv[i + 1]
            else:
                only = argv[i + 1]
            i += 2
            continue
        if a == '--native-only':
            native_only = True
        elif a.startswith('--'):
            sys.exit(__doc__)
        else:
            bins.append(a)
        i += 1
    if len(bins) != 2 or runs < 1:
        sys.exit(__doc__)
    command = ['--configs', '100000', '--only', only] + (['--robots', robots] if robots else []) + \
              (['--native-only'] if native_only else [])
    got = {0: [], 1: []}
    for r in range(runs):
        for b in ((0, 1) if r % 2 == 0 else (1, 0)):
            out = subprocess.run([bins[b]] + command, capture_output=True, text=True, check=True).stdout
            got[b].append(parse(out))
    print(f"{runs} runs of each, alternating; FCL / native: median (least-greatest)\n")
    print('| robot | every verdict, A | every verdict, B | sweep, A | sweep, B | native every verdict B / A |')
    print('|---|---|---|---|---|---|')
    for scene in got[0][0]:
        col = lambda b, k: [run[scene][k] for run in got[b]]
        paired = statistics.median(b / a for a, b in zip(col(0, 1), col(1, 1)))
        differ = any(run[scene][4] for b in (0, 1) for run in got[b])
        if native_only:
            print(f"| {scene} | - | - | - | - | {paired:.3f} |")
        else:
            print(f"| {scene} | {summary(col(0, 2))} | {summary(col(1, 2))} | {summary(col(0, 0))} | "
                  f"{summary(col(1, 0))} | {paired:.3f} |{' (verdicts differ!)' if differ else ''}")


SAMPLE = """\
| scene | dof | obstacles | bodies | self pairs | colliding | native ns/config, sweep | FCL ns/config, sweep | FCL / native, sweep | native ns/config, every verdict | FCL ns/config, every verdict | FCL / native, every verdict | native ns/free config | FCL ns/free config | FCL / native, free |
|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|
| kuka_iiwa.qs | 7 | 15 | 9 | 20 | 18.7% | 158 | 4628 | 29.4x | 103 | 4619 | 44.7x | 117 | 5084 | 43.6x |
| spatial_snake.qs | 10 | 100 | 5 | 6 | 35.8% | 148 | 2170 | 14.7x | 104 | 2132 | 20.6x | 83 | 1945 | 23.3x (verdicts differ!) |
"""


def self_test():
    rows = parse(SAMPLE)
    assert set(rows) == {'kuka_iiwa.qs', 'spatial_snake.qs'}, rows
    assert rows['kuka_iiwa.qs'] == (29.4, 103.0, 44.7, 43.6, False), rows['kuka_iiwa.qs']
    assert rows['spatial_snake.qs'] == (14.7, 104.0, 20.6, 23.3, True), rows['spatial_snake.qs']
    assert summary([20.6, 22.6, 21.0]) == '21.0x (20.6-22.6)'
    print('collision_ab self-test passed')


if __name__ == '__main__':
    if sys.argv[1:] == ['--self-test']:
        self_test()
    else:
        main(sys.argv[1:])
