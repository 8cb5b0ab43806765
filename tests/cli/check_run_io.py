#!/usr/bin/python3
"""Failures and output files of `exosim run` (docs/config.md, "exosim run").

    check_run_io.py EXOSIM CASE[.FORMAT] WORKDIR

Run from tests/cli. FORMAT (csv, jsonl or sto; default csv) is the trajectory's format,
chosen by the output's extension; the rows are read by its rules (.sto strictly, by
check_sto.parse_sto: nRows must be the rows kept). CASE is one of:

  singular      run/singular.yaml falls into the pole of the angle chart: exit 3, the error
                on stderr names the link and the time, the output is renamed into place with
                complete rows only, ending at the failure time (= the summary's t_final)
  budget        run/budget.yaml runs out of steps: exit 3, CV_TOO_MUCH_WORK, rows kept
  unwritable    -o /nonexistent-dir/x.FORMAT: exit 4, nothing created
  summary_unwritable
                --summary in a missing directory: exit 4, no output and no temporary left
  directory     -o a directory: exit 4
  dev_full      -o /dev/full: exit 4 (where /dev/full exists)
  stdout_full   -o - with standard output on /dev/full: exit 4
  file_too_large
                the disk fills up during the run (simulated with a file size limit,
                RLIMIT_FSIZE, and SIGXFSZ ignored, so a write fails with EFBIG): exit 4,
                "File too large", the existing output file and summary are untouched, no
                temporary file is left
  blocked_pipe  SIGINT while a write to standard output (a pipe nobody reads yet) is blocked:
                the write resumes once the pipe is read, the run stops at the next sample
                with exit 130 (not 4 for an interrupted write), the rows are complete
  dev_null      -o /dev/null (a device is written to directly, not replaced): exit 0
  bad_config    an existing output file is untouched when the config is bad (exit 2) or
                lacks t_end (exit 2) or the summary cannot be written (exit 4)
  replace       an existing output file is replaced whole on success, with the usual
                permissions; a symbolic link is followed (its target replaced, the link kept)
  same_file     -o and --summary naming one file: exit 2

Uses only the standard library (Debian's minimal python3).
"""
import json
import os
import resource
import signal
import stat
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_sto import StoError, parse_sto  # noqa: E402

EXOSIM, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
CASE, _, FMT = CASE.partition(".")
FMT = FMT or "csv"
EXT = "." + FMT


def fail(msg):
    sys.exit("check_run_io %s: %s" % (CASE, msg))


def run(*args, stdout=subprocess.PIPE, preexec_fn=None):
    p = subprocess.run([EXOSIM, "run"] + list(args), stdout=stdout, stderr=subprocess.PIPE,
                       preexec_fn=preexec_fn)
    return p.returncode, (p.stdout or b"").decode(errors="replace"), p.stderr.decode(errors="replace")


def expect(rc, want, err):
    if rc != want:
        fail("exit %d, expected %d; stderr:\n%s" % (rc, want, err))


def no_temporaries(d):
    left = [f for f in os.listdir(d) if f.startswith(".")]
    if left:
        fail("temporary files left in %s: %s" % (d, left))


def read_rows(path):
    """The output's column names and rows (lists of floats), every row complete."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        fail("%s does not end with a newline (a torn row)" % path)
    if FMT == "sto":
        try:
            header, labels, rows = parse_sto(path)
        except StoError as e:
            fail("%s: %s" % (path, e))
        return ["t"] + labels[1:], rows
    lines = data.decode().split("\n")[:-1]
    if FMT == "jsonl":
        rows = []
        for k, line in enumerate(lines, start=1):
            try:
                obj = json.loads(line, object_pairs_hook=lambda pairs: pairs)
            except ValueError:
                fail("%s:%d: not a JSON object (an incomplete row)" % (path, k))
            if rows and [key for key, _ in obj] != header:
                fail("%s:%d: other members than line 1" % (path, k))
            header = [key for key, _ in obj]
            rows.append([float(v) for _, v in obj])
        return (header if rows else []), rows
    header = lines[0].split(",")
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            fail("%s:%d: %d cells, expected %d (an incomplete row)" % (path, k, len(cells), len(header)))
        rows.append([float(c) for c in cells])
    return header, rows


def failed_run(config, t_end, dt, words):
    out, summ = os.path.join(WORK, "out" + EXT), os.path.join(WORK, "summary.json")
    rc, so, err = run(config, "-o", out, "--summary", summ)
    expect(rc, 3, err)
    if so:
        fail("stdout is not empty")
    first = err.split("\n")[0]
    prefix = "exosim: simulation failed at t = "
    if not first.startswith(prefix):
        fail("stderr does not start with %r:\n%s" % (prefix, err))
    for w in words:
        if w not in first:
            fail("the error does not mention %r:\n%s" % (w, err))
    t_fail = float(first[len(prefix):].split(" s: ", 1)[0])
    header, rows = read_rows(out)
    if not rows:
        fail("no rows kept")
    with open(summ) as f:
        s = json.load(f)
    if s["t_final"] != t_fail or s["rows"] != len(rows) or s["status"] == "completed":
        fail("summary %s disagrees with the stderr time %r / %d rows" % (s, t_fail, len(rows)))
    for k, r in enumerate(rows[:-1]):
        if r[0] != k * dt:
            fail("row %d: t = %r, expected %r" % (k, r[0], k * dt))
    if not (0 < t_fail < t_end):
        fail("failure time %r not inside (0, t_end)" % t_fail)
    no_temporaries(WORK)
    return s, rows, t_fail


def main():
    os.makedirs(WORK, exist_ok=True)
    for f in os.listdir(WORK):
        p = os.path.join(WORK, f)
        if os.path.isfile(p) or os.path.islink(p):
            os.remove(p)

    if CASE == "singular":
        s, rows, t_fail = failed_run("run/singular.yaml", 2.0, 0.01, ["link 1 'rod'", "cos psi"])
        if s["status"] != "singular" or s["flag_name"] != "SINGULAR" or "link 1 'rod'" not in s["message"]:
            fail("summary %s" % s)
        if rows[-1][0] != t_fail:
            fail("the output ends at t = %r, the run failed at %r" % (rows[-1][0], t_fail))
    elif CASE == "budget":
        s, rows, t_fail = failed_run("run/budget.yaml", 2.0, 0.01, ["max_steps = 200"])
        if s["status"] != "failed" or s["flag_name"] != "CV_TOO_MUCH_WORK":
            fail("summary %s" % s)
        if not rows[-1][0] <= t_fail:
            fail("a row after the failure time")
    elif CASE == "unwritable":
        rc, so, err = run("../../examples/one_link.yaml", "-o", "/nonexistent-dir/x" + EXT)
        expect(rc, 4, err)
        if "exosim: cannot write '/nonexistent-dir/x%s': No such file or directory" % EXT not in err or so:
            fail("stderr: %s" % err)
        if os.path.exists("/nonexistent-dir"):
            fail("/nonexistent-dir was created")
    elif CASE == "summary_unwritable":
        out = os.path.join(WORK, "out" + EXT)
        rc, so, err = run("../../examples/one_link.yaml", "-o", out, "--summary", "/nonexistent-dir/s.json")
        expect(rc, 4, err)
        if "cannot write '/nonexistent-dir/s.json'" not in err:
            fail("stderr: %s" % err)
        if os.path.exists(out):
            fail("the output was written although the summary could not be")
        no_temporaries(WORK)
    elif CASE == "directory":
        rc, so, err = run("../../examples/one_link.yaml", "-o", WORK)
        expect(rc, 4, err)
        if "Is a directory" not in err:
            fail("stderr: %s" % err)
        no_temporaries(WORK)
    elif CASE == "dev_full":
        rc, so, err = run("../../examples/one_link.yaml", "-o", "/dev/full", "--format", FMT)
        expect(rc, 4, err)
        if "exosim: cannot write '/dev/full': No space left on device" not in err:
            fail("stderr: %s" % err)
        if not stat.S_ISCHR(os.stat("/dev/full").st_mode):
            fail("/dev/full is no longer a device")
    elif CASE == "stdout_full":
        with open("/dev/full", "wb") as full:
            rc, so, err = run("../../examples/one_link.yaml", "--format", FMT, stdout=full)
        expect(rc, 4, err)
        if err != "exosim: cannot write standard output: No space left on device\n":
            fail("stderr: %r" % err)
    elif CASE == "file_too_large":
        out, summ = os.path.join(WORK, "out" + EXT), os.path.join(WORK, "summary.json")
        precious = b"precious\n"
        for path in (out, summ):
            with open(path, "wb") as f:
                f.write(precious)

        def limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # kept across exec: writes fail with EFBIG
            resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))

        # two_legs writes about 200 kB in every format: the limit is reached mid-run.
        rc, so, err = run("../../examples/two_legs.yaml", "-o", out, "--summary", summ, preexec_fn=limit)
        expect(rc, 4, err)
        if err != "exosim: cannot write '%s': File too large\n" % out:
            fail("stderr: %r" % err)
        for path in (out, summ):
            with open(path, "rb") as f:
                if f.read() != precious:
                    fail("%s was changed" % path)
        no_temporaries(WORK)
    elif CASE == "blocked_pipe":
        p = subprocess.Popen([EXOSIM, "run", "run/long.yaml", "--format", FMT, "--max-output", "none"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
        time.sleep(1.0)  # the run fills the pipe (64 KiB) in a fraction of that
        if p.poll() is not None:
            fail("exosim ended before it was interrupted: %r" % p.stderr.read())
        p.send_signal(signal.SIGINT)
        time.sleep(0.3)
        so, err = p.communicate(timeout=30)
        err = err.decode(errors="replace")
        expect(p.returncode, 130, err)
        if "exosim: interrupted by SIGINT at t = " not in err:
            fail("stderr: %r" % err)
        path = os.path.join(WORK, "stdout" + EXT)
        with open(path, "wb") as f:
            f.write(so)
        header, rows = read_rows(path)
        if len(rows) < 10 or "; %d rows written to standard output" % len(rows) not in err:
            fail("%d rows on stdout; stderr %r" % (len(rows), err))
    elif CASE == "dev_null":
        rc, so, err = run("../../examples/one_link.yaml", "-o", "/dev/null", "--format", FMT)
        expect(rc, 0, err)
        if not stat.S_ISCHR(os.stat("/dev/null").st_mode):
            fail("/dev/null is no longer a device")
    elif CASE == "bad_config":
        keep = os.path.join(WORK, "keep" + EXT)
        precious = b"precious,data\n1,2\n"
        for args, want in ((["bad/signal_kinds.yaml", "-o", keep], 2),
                           (["bad/no_t_end.yaml", "-o", keep, "--summary", keep + ".json"], 2),
                           (["../../examples/one_link.yaml", "-o", keep, "--summary", "/nonexistent-dir/s.json"], 4)):
            with open(keep, "wb") as f:
                f.write(precious)
            rc, so, err = run(*args)
            expect(rc, want, err)
            with open(keep, "rb") as f:
                if f.read() != precious:
                    fail("exosim run %s changed the existing output file" % " ".join(args))
            if os.path.exists(keep + ".json"):
                fail("a summary was written for a bad config")
            no_temporaries(WORK)
    elif CASE == "replace":
        target = os.path.join(WORK, "target" + EXT)
        link = os.path.join(WORK, "link" + EXT)
        with open(target, "w") as f:
            f.write("old\n" * 100000)
        os.symlink("target" + EXT, link)
        rc, so, err = run("../../examples/three_link.yaml", "-o", link)
        expect(rc, 0, err)
        if not os.path.islink(link):
            fail("the symbolic link was replaced by a file")
        header, rows = read_rows(target)
        if not header or header[0] != "t" or len(rows) != 601:
            fail("the target was not replaced whole")
        umask = os.umask(0)
        os.umask(umask)
        mode = stat.S_IMODE(os.stat(target).st_mode)
        if mode != 0o666 & ~umask:
            fail("the output's mode is %o, expected %o" % (mode, 0o666 & ~umask))
        no_temporaries(WORK)
    elif CASE == "same_file":
        same = os.path.join(WORK, "same")
        rc, so, err = run("../../examples/one_link.yaml", "-o", same, "--summary", same)
        expect(rc, 2, err)
        if os.path.exists(same):
            fail("a file was written")
    else:
        fail("unknown case")
    print("check_run_io %s (%s): ok" % (CASE, FMT))


if __name__ == "__main__":
    main()
