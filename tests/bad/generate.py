# Writes the bad inputs too large or too odd to commit into DIR (run_bad.sh calls it at run time):
# huge files, binary files, deep nesting, a million obstacles, ten thousand links, include chains.
# Their expectations are the `gen/` rows of expected.tsv. usage: generate.py DIR QSPLAN
import os
import random
import sys

out, qsplan = sys.argv[1], sys.argv[2]

WORLD_OPEN = "world plane {\n  bounds (-3, -3) (3, 3)\n"
ROBOT = """robot snake {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.4 radius 0.04
  }
}
"""
PROBLEM = "problem {\n  start (-2, 0, 0, 0)\n  goal (2, 0, 0, 0)\n}\n"
BASE = WORLD_OPEN + "  box wall { at (0, 0) size (0.2, 1) }\n}\n" + ROBOT + PROBLEM


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(out, name), mode) as f:
        f.write(data)


# Empty, binary and text-with-NUL files; UTF-16 text; the qsplan executable itself as input (its
# first MiB: a sanitizer build's executable is larger than the 16 MiB a .qs file may have).
write("empty.qs", "")
write("binary.qs", random.Random(1).randbytes(4096))
write("nul_byte.qs", BASE.replace("size (0.2, 1)", "size (0.2,\0 1)").encode())
with open(qsplan, "rb") as f:
    write("elf.qs", f.read(1 << 20))
write("utf16.qs", BASE.encode("utf-16"))

# 100 MB (sparse: the size is what matters, and what the front end must check before reading).
with open(os.path.join(out, "big_100mb.qs"), "wb") as f:
    f.truncate(100 * 1000 * 1000)
write("include_big.qs", 'include "big_100mb.qs"\n' + BASE)
# Just under the 16 MiB limit: 15 MB of comments, then an error on the last line.
line = "# " + "x" * 77 + "\n"
lines = 15 * 1000 * 1000 // len(line)
write("comments_15mb.qs", BASE + line * lines + "let a = @\n")
# Five includes of 14 MB each pass the per-file limit but not the 64 MiB total.
for k in range(5):
    write("part%d.qs" % k, line * (14 * 1000 * 1000 // len(line)))
write("include_total.qs", "".join('include "part%d.qs"\n' % k for k in range(5)) + BASE)

# One line of a megabyte with the error at its end (the caret shows a window of it).
write("long_line.qs", "let a = " + "1 + " * 250000 + "@\n" + BASE)
# A name of 100,000 letters (messages shorten it).
write("long_name.qs", "let a = " + "n" * 100000 + "\n" + BASE)

# Deep nesting of every kind the grammar has.
write("deep_parens.qs", "let a = " + "(" * 100000 + "1" + ")" * 100000 + "\n" + BASE)
write("deep_unary.qs", "let a = " + "-" * 100000 + "1\n" + BASE)
write("deep_calls.qs", "let a = " + "sqrt(" * 10000 + "1" + ")" * 10000 + "\n" + BASE)
write("deep_blocks.qs", WORLD_OPEN + "for i in 0 .. 1 {\n" * 1000 + "}\n" * 1000 + "}\n" + ROBOT + PROBLEM)
write("deep_vectors.qs", "let a = " + "(1, " * 50000 + "1" + ")" * 50000 + "\n" + BASE)
# A flat chain of a million terms, then a rebinding error: evaluating it must not recurse a
# million deep.
write("long_sum.qs", "let a = " + "1 + " * 1000000 + "1\nlet a = 2\n" + BASE)
# A million errors: the front end stops after 20.
write("million_errors.qs", BASE + "@\n" * 1000000)

# A million obstacles. At the limit (a loop of 1,000,000 disks) the file is good, and the plan
# stops because the start is inside one of them; one more obstacle is over the limit. Written
# out in full, a million disks take 45 MB, over the 16 MiB a file may have (and a world is one
# block of one file). Under the sanitizers (QS_TEST_SCALE < 1) the good file has fewer disks.
scale = float(os.environ.get("QS_TEST_SCALE", "1"))
many = int(1000000 * min(scale, 1.0))
dust = "  for i in 0 .. %d {\n    disk dust { at (i * %.9g - 3, -2.5) radius 0.000002 }\n  }\n" % (many, 6.0 / many)
write("million_obstacles_start_hit.qs", WORLD_OPEN + dust + "}\n" + ROBOT +
      "problem {\n  start (-2, -2.5, 0, 0)\n  goal (2, 0, 0, 0)\n}\n")
write("million_and_one_obstacles.qs", WORLD_OPEN + "  box extra { at (0, 0) size (0.1, 0.1) }\n" +
      "  for i in 0 .. 1000000 {\n    disk dust { at (i * 0.000006 - 3, -2.5) radius 0.000002 }\n  }\n}\n" + ROBOT + PROBLEM)
with open(os.path.join(out, "million_obstacles_written.qs"), "w") as f:
    f.write(WORLD_OPEN)
    for n in range(1000000):
        f.write("  disk d%d { at (%g, %g) radius 0.001 }\n" % (n, (n % 1000) * 0.006 - 2.9, (n // 1000) * 0.006 - 2.9))
    f.write("}\n" + ROBOT + PROBLEM)

# Ten thousand links: written out, and by `repeat` past the limit; 4096 (the limit) is a good
# robot whose start is in collision.
with open(os.path.join(out, "links_10000.qs"), "w") as f:
    f.write(WORLD_OPEN + "}\nrobot arm {\n  base fixed { at (0, 0) }\n")
    for n in range(1, 10001):
        f.write("  link l%d {\n    joint revolute (-1, 1)\n    body capsule 0.0003 radius 0.0001\n    next 0.0003\n  }\n" % n)
    f.write("}\nproblem {\n  start (%s)\n  goal (%s)\n}\n" % (", ".join(["0"] * 10000), ", ".join(["0.1"] * 10000)))
write("links_repeat_over.qs", WORLD_OPEN + "}\nrobot arm {\n  base fixed { at (0, 0) }\n" +
      "  repeat 4000 link a {\n    joint revolute (-1, 1)\n    body capsule 0.0003 radius 0.0001\n    next 0.0003\n  }\n" +
      "  repeat 2000 link b {\n    joint revolute (-1, 1)\n    body capsule 0.0003 radius 0.0001\n    next 0.0003\n  }\n}\n" +
      "problem {\n  start (0)\n  goal (0)\n}\n")
write("links_4096_start_hit.qs", WORLD_OPEN + "  disk post { at (0.5, 0) radius 0.01 }\n}\nrobot arm {\n  base fixed { at (0, 0) }\n" +
      "  repeat 4096 link l {\n    joint revolute (-1, 1)\n    body capsule 0.0003 radius 0.0001\n    next 0.0003\n  }\n}\n" +
      "problem {\n  start (%s)\n  goal (%s)\n}\n" % (", ".join(["0"] * 4096), ", ".join(["0.5"] + ["0"] * 4095)))

# Includes 17 deep (the limit is 16).
for k in range(17):
    write("chain%02d.qs" % k, 'include "chain%02d.qs"\n' % (k + 1) if k < 16 else "let deep = 1\n")
write("include_chain.qs", 'include "chain00.qs"\n' + BASE)
