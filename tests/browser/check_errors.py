#!/usr/bin/python3
"""`exosim animate` on bad input (docs/viewer.md, "Errors"): located messages, the documented
exit codes, nothing written (an existing output keeps its content). No browser needed.

  check_errors.py EXOSIM EXAMPLES_DIR WORKDIR"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402
from browser import check  # noqa: E402



def main():
    exosim, examples, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    os.chdir(work)
    two, one, three = (os.path.join(examples, n + ".yaml") for n in ("two_legs", "one_link", "three_link"))
    subprocess.run([exosim, "run", three, "-o", "three.csv", "--quiet"], check=True)
    subprocess.run([exosim, "run", two, "-o", "two.csv", "--quiet"], check=True)
    lines = open("three.csv").read().splitlines()
    head = lines[0].split(",")

    def write(name, rows):
        with open(name, "w") as f:
            f.write("\n".join(rows) + "\n")

    # a garbled cell: line 4, the column of psi_2
    bad = list(lines)
    cells = bad[3].split(",")
    cells[head.index("psi_2")] = "abc"
    bad[3] = ",".join(cells)
    write("garbled.csv", bad)
    col = len(",".join(cells[:head.index("psi_2")])) + 2
    # a row cut short, and a time that goes back
    short = list(lines)
    short[5] = ",".join(short[5].split(",")[:10])
    back = list(lines)
    back[6], back[7] = back[7], back[6]
    write("short.csv", short)
    write("back.csv", back)
    write("empty.csv", [])
    write("header_only.csv", [lines[0]])
    missing = [",".join(c for i, c in enumerate(l.split(",")) if head[i] != "l_3") for l in lines]
    write("missing.csv", missing)
    write("csv_as.sto", lines)  # a CSV under a .sto name

    cases = [
        # (name, args, exit code, texts expected in stderr)
        ("garbled cell", ["garbled.csv", "--config", three], 2,
         ["garbled.csv:4:%d: column 'psi_2': expected a finite number, found 'abc'" % col]),
        ("short row", ["short.csv", "--config", three], 2, ["short.csv:6:1: found 10 cells, but the header (line 1) names"]),
        ("time going back", ["back.csv", "--config", three], 2, ["back.csv:8:1: times must increase strictly: ", "(line 7)"]),
        ("empty file", ["empty.csv", "--config", three], 2, ["empty.csv:1:1: the file is empty"]),
        ("no rows", ["header_only.csv", "--config", three], 2, ["header_only.csv:1:1: no rows after the column names"]),
        ("a CSV named .sto", ["csv_as.sto", "--config", three], 2,
         ["csv_as.sto:1:1: the file reads as csv, not as the sto"]),
        ("missing column", ["missing.csv", "--config", three], 2,
         ["missing.csv:1: no column 'l_3', which the config"]),
        ("a link the config lacks", ["two.csv", "--config", three], 2,
         ["two.csv:1:", "column 'phi_4' is of link 4, but the config", "has no such link"]),
        ("another model's run", ["three.csv", "--config", three, "--set", "links[1].com_ratio=0.3",
                                 "--set", "links[2].parent=base"], 2,
         ["three.csv:2: column 'x_3' = ", "puts the distal end of link 3"]),
        ("a run of fewer links", ["three.csv", "--config", one], 2,
         ["column 'phi_2' is of link 2, but the config"]),
        ("no such file", ["nope.csv", "--config", three], 4, ["cannot read 'nope.csv'"]),
        ("bad config", ["three.csv", "--config", three, "--set", "links[0].mass=-1"], 2, ["links[0].mass"]),
        ("unknown extension", ["three.csv", "--config", three, "-o", "out.txt"], 2, [".html (the viewer), .gif"]),
        ("bad --size", ["three.csv", "--config", three, "-o", "x.gif", "--size", "big"], 2, ["--size 'big'"]),
        ("unknown --column", ["three.csv", "--config", three, "--column", "nope"], 2, ["--column 'nope'"]),
        ("no Chromium for a GIF", ["three.csv", "--config", three, "-o", "out.gif"], 4,
         ["needs Chromium to draw the frames"]),
        ("unwritable output", ["three.csv", "--config", three, "-o", "no/such/dir/out.html"], 4, ["cannot write"]),
    ]
    # exosim run --html: a viewer file of another kind, or the trajectory's own file
    for args, text in ((["--html", "x.gif"], "the viewer is an .html file"),
                       (["-o", "same.html", "--format", "csv", "--html", "same.html"], "--output and --html name the same file")):
        p = subprocess.run([exosim, "run", three] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check(p.returncode == 2 and text in p.stderr and not os.path.exists(args[-1]),
              "run %s: exit %d, %s" % (" ".join(args), p.returncode, p.stderr))
        print("ok: run %s (exit %d)" % (" ".join(args), p.returncode))
    with open("out.html", "w") as f:
        f.write("keep me")
    for name, args, code, texts in cases:
        out = "out.html"
        if "-o" not in args:
            args = args + ["-o", out]
        env = dict(os.environ, EXOSIM_CHROMIUM="/nonexistent/chromium")
        p = subprocess.run([exosim, "animate"] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           env=env)
        check(p.returncode == code, "%s: exit %d, expected %d; stderr: %s" % (name, p.returncode, code, p.stderr))
        for t in texts:
            check(t in p.stderr, "%s: stderr lacks %r: %s" % (name, t, p.stderr))
        check(open("out.html").read() == "keep me", "%s: the existing output was touched" % name)
        check(not any(f.startswith(".out.") for f in os.listdir(".")), "%s: a temporary file is left" % name)
        check(not os.path.exists("out.gif"), "%s: out.gif written" % name)
        print("ok: %s (exit %d): %s" % (name, p.returncode, p.stderr.strip().splitlines()[0] if p.stderr else ""))
    browser.finish()


if __name__ == "__main__":
    main()
