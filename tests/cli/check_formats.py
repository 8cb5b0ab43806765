#!/usr/bin/python3
"""The trajectory formats of `exosim run` (docs/config.md, "The trajectory formats").

    check_formats.py EXOSIM CONFIG WORKDIR

Checks, for CONFIG:

- determinism: for each of csv, jsonl and sto, two runs to files give identical bytes, and
  a run to standard output (`-o - --format F`) gives those bytes too;
- the format follows the extension: .csv, .CSV; .jsonl, .ndjson; .sto, .mot give the bytes
  of their format; --format overrides the extension; a name without an extension is CSV;
  an unknown extension without --format is exit 2 with a message and creates nothing;
- JSON Lines: every line is one JSON object whose members are the CSV's columns, in order,
  with the CSV's values, exactly (both are shortest round-trip decimals of one double);
  there is no header line and every line ends with a newline.

Uses only the standard library (Debian's minimal python3).
"""
import json
import os
import subprocess
import sys

EXOSIM, CONFIG, WORK = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    sys.exit("check_formats: %s: %s" % (CONFIG, msg))


def run(*args):
    p = subprocess.run([EXOSIM, "run", CONFIG] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


def run_ok(*args):
    rc, out, err = run(*args)
    if rc != 0 or err:
        fail("exosim run %s: exit %d\n%s" % (" ".join(args), rc, err))
    return out


def to_file(name, *extra):
    path = os.path.join(WORK, name)
    if run_ok("-o", path, *extra):
        fail("-o %s: something on stdout" % name)
    with open(path, "rb") as f:
        return f.read()


def main():
    os.makedirs(WORK, exist_ok=True)
    for f in os.listdir(WORK):
        os.remove(os.path.join(WORK, f))

    ref = {}
    for fmt in ("csv", "jsonl", "sto"):
        a, b = to_file("a." + fmt), to_file("b." + fmt)
        if a != b:
            fail("two runs to .%s differ: the output is not deterministic" % fmt)
        if run_ok("-o", "-", "--format", fmt) != a:
            fail("--format %s on standard output differs from the file" % fmt)
        ref[fmt] = a
    if len(set(ref.values())) != 3:
        fail("two formats gave the same bytes")
    if run_ok() != ref["csv"]:
        fail("standard output without -o is not the CSV")
    for name, fmt in (("upper.CSV", "csv"), ("x.ndjson", "jsonl"), ("x.mot", "sto"), ("noext", "csv")):
        if to_file(name) != ref[fmt]:
            fail("-o %s did not give %s" % (name, fmt))
    for name, fmt in (("x.csv", "sto"), ("x.txt", "jsonl"), ("x.sto", "csv")):
        if to_file("over-" + name, "--format", fmt) != ref[fmt]:
            fail("--format %s -o %s did not give %s" % (fmt, name, fmt))

    unknown = os.path.join(WORK, "x.json")
    rc, out, err = run("-o", unknown)
    want = "exosim: cannot tell the output format from the extension '.json' of '%s'" % unknown
    if rc != 2 or out or want not in err or "--format" not in err:
        fail("-o x.json: exit %d, stderr %r" % (rc, err))
    rc, out, err = run("-o", os.path.join(WORK, "y.csv"), "--format", "json")
    if rc != 2 or out:
        fail("--format json: exit %d" % rc)
    if any(f.startswith(("x.json", ".x.json", "y.csv", ".y.csv")) for f in os.listdir(WORK)):
        fail("a bad format created a file: %s" % os.listdir(WORK))

    text = ref["csv"].decode()
    lines = text.split("\n")
    columns = lines[0].split(",")
    csv_rows = [[float(c) for c in line.split(",")] for line in lines[1:-1]]
    jl = ref["jsonl"].decode()
    if not jl.endswith("\n"):
        fail("the JSON Lines output does not end with a newline")
    objects = [json.loads(line, object_pairs_hook=lambda pairs: pairs) for line in jl.split("\n")[:-1]]
    if len(objects) != len(csv_rows):
        fail("%d JSON lines, %d CSV rows" % (len(objects), len(csv_rows)))
    for k, (obj, row) in enumerate(zip(objects, csv_rows)):
        if [key for key, _ in obj] != columns:
            fail("line %d: members %s, expected the CSV's columns" % (k + 1, [key for key, _ in obj]))
        values = [v for _, v in obj]
        if any(not isinstance(v, (int, float)) or isinstance(v, bool) for v in values):
            fail("line %d: a member is not a number: %s" % (k + 1, values))
        if [float(v) for v in values] != row:
            fail("line %d: values differ from the CSV's row" % (k + 1))
    print("check_formats: %s: csv, jsonl, sto deterministic and consistent (%d rows)" % (CONFIG, len(csv_rows)))


if __name__ == "__main__":
    main()
