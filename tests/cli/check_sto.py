#!/usr/bin/python3
"""`exosim run -o X.sto` against OpenSim's Storage (.sto) format (docs/config.md, "OpenSim .sto").

    check_sto.py EXOSIM CONFIG --links N WORKDIR

Runs CONFIG once to .sto and once to CSV and checks the .sto file strictly by the rules of
the format's documentation:

- OpenSim documentation, "Storage (.sto) Files",
  https://opensimconfluence.atlassian.net/wiki/spaces/OpenSim/pages/53089996 : the first
  line is the name; `nRows=` the number of data rows; `nColumns=` the number of columns
  *including the time column*; `version=1` and `inDegrees=yes/no` (radians unless yes);
  the header ends with the line `endheader`; then the data section of a .mot file, whose
  first column is time, which need not be uniformly spaced;
- "Motion (.mot) Files", https://opensimconfluence.atlassian.net/wiki/spaces/OpenSim/pages/53089415 :
  the data section is a row of column labels, then the rows of numbers, tab-delimited;
- how OpenSim 4 reads it (opensim-core, OpenSim/Common/Storage.cpp, Storage::Storage and
  Storage::parseHeaders): a `version` <= 1 file is read by the legacy reader, which takes
  `key=value` lines up to `endheader`, reads the labels from the next line (split at
  spaces and tabs) and then exactly nRows rows of nColumns numbers with `>>` (so nRows
  must be exact, and no value may be `nan`/`inf`, which `>>` does not read); the newer
  reader (OpenSim/Common/DelimFileAdapter.h) rejects a header line that looks like data
  (the regex `[0-9][0-9.\\t -]+`) and requires the first label to be `time`.

Then: the labels are `time` and the CSV's other columns, the coordinates phi_1..phi_n,
psi_1..psi_n, l_1..l_n first; time increases strictly; every value equals the CSV's.
`parse_sto(path)` is also used by check_run_io.py and check_signal.py.

Uses only the standard library (Debian's minimal python3).
"""
import math
import os
import re
import subprocess
import sys


class StoError(Exception):
    pass


def parse_sto(path):
    """Returns (header dict, labels, rows) or raises StoError naming the rule broken."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        raise StoError("%s does not end with a newline (a torn row)" % path)
    if b"\r" in data:
        raise StoError("%s has carriage returns" % path)
    lines = data.decode("ascii").split("\n")[:-1]
    if not lines or not lines[0] or "=" in lines[0]:
        raise StoError("line 1 must be the file's name, found %r" % (lines[0] if lines else ""))
    header = {"name": lines[0]}
    k = 1
    while True:
        if k >= len(lines):
            raise StoError("no 'endheader' line")
        line = lines[k]
        k += 1
        if line == "endheader":
            break
        if re.fullmatch(r"[0-9][0-9.\t -]+", line):
            raise StoError("header line %d looks like data (OpenSim 4: 'Missing end of header block')" % k)
        key, eq, value = line.partition("=")
        if not eq or not key or not value or key in header:
            raise StoError("header line %d is not a new key=value: %r" % (k, line))
        header[key] = value
    for key, pattern in (("version", r"1"), ("nRows", r"0|[1-9][0-9]*"), ("nColumns", r"[1-9][0-9]*"),
                         ("inDegrees", r"yes|no")):
        if key not in header or not re.fullmatch(pattern, header[key]):
            raise StoError("header %s=%r, expected %s" % (key, header.get(key), pattern))
    n_rows, n_cols = int(header["nRows"]), int(header["nColumns"])
    if k >= len(lines):
        raise StoError("no column labels after endheader")
    labels = lines[k].split("\t")
    k += 1
    if any(not lab or re.search(r"\s", lab) for lab in labels):
        raise StoError("empty labels or labels with white space: %r" % labels)
    if labels[0] != "time":
        raise StoError("the first label is %r, expected 'time'" % labels[0])
    if len(labels) != n_cols:
        raise StoError("nColumns=%d, but %d labels" % (n_cols, len(labels)))
    if len(set(labels)) != len(labels):
        raise StoError("duplicate labels")
    body = lines[k:]
    if len(body) != n_rows:
        raise StoError("nRows=%d, but %d data rows" % (n_rows, len(body)))
    rows = []
    for j, line in enumerate(body, start=k + 1):
        cells = line.split("\t")
        if len(cells) != n_cols:
            raise StoError("line %d: %d values, expected nColumns=%d" % (j, len(cells), n_cols))
        row = []
        for c in cells:
            # What C++'s >> reads: a decimal number, no nan/inf, no surrounding blanks.
            if not re.fullmatch(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", c):
                raise StoError("line %d: %r is not a number OpenSim reads" % (j, c))
            row.append(float(c))
        rows.append(row)
    for a, b in zip(rows, rows[1:]):
        if not b[0] > a[0]:
            raise StoError("time does not increase: %r then %r" % (a[0], b[0]))
    return header, labels, rows


def read_csv(path):
    with open(path) as f:
        lines = f.read().split("\n")[:-1]
    return lines[0].split(","), [[float(c) for c in line.split(",")] for line in lines[1:]]


def main():
    if len(sys.argv) != 6 or sys.argv[3] != "--links":
        sys.exit(__doc__)
    exosim, config, n, work = sys.argv[1], sys.argv[2], int(sys.argv[4]), sys.argv[5]

    def fail(msg):
        sys.exit("check_sto: %s: %s" % (config, msg))

    os.makedirs(work, exist_ok=True)
    sto, csv = os.path.join(work, "out.sto"), os.path.join(work, "out.csv")
    for path in (sto, csv):
        if os.path.exists(path):
            os.remove(path)
        p = subprocess.run([exosim, "run", config, "-o", path], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if p.returncode != 0 or p.stderr or p.stdout:
            fail("exosim run -o %s: exit %d\n%s" % (path, p.returncode, p.stderr.decode(errors="replace")))
    try:
        header, labels, rows = parse_sto(sto)
    except StoError as e:
        fail("%s: %s" % (sto, e))
    if header["inDegrees"] != "no" or header["name"] != "exosim":
        fail("header %s: expected the name exosim and inDegrees=no (radians)" % header)
    if list(header) != ["name", "version", "nRows", "nColumns", "inDegrees"]:
        fail("header keys %s" % list(header))
    coords = ["%s_%d" % (q, i) for q in ("phi", "psi", "l") for i in range(1, n + 1)]
    if labels[1:1 + 3 * n] != coords:
        fail("labels %s: expected time, then the coordinates %s" % (labels, coords))
    csv_header, csv_rows = read_csv(csv)
    if ["t"] + labels[1:] != csv_header:
        fail("labels %s, the CSV's columns %s (t is 'time')" % (labels, csv_header))
    if rows != csv_rows:
        bad = next(j for j, (a, b) in enumerate(zip(rows, csv_rows)) if a != b) if len(rows) == len(csv_rows) else -1
        fail("the values differ from the CSV's (%d rows against %d; first differing row %d)"
             % (len(rows), len(csv_rows), bad))
    if any(not math.isfinite(v) for r in rows for v in r):
        fail("a value is not finite")
    print("check_sto: %s: %d rows, %d columns, as the CSV" % (config, len(rows), len(labels)))


if __name__ == "__main__":
    main()
