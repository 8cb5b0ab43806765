#!/usr/bin/python3
"""SIGINT and SIGTERM stop `exosim run` cleanly in every format (docs/config.md, "Failures,
interruption, output files").

    check_signal.py EXOSIM CONFIG SIGNAL FORMAT WORKDIR      (SIGNAL: INT or TERM)

Run from tests/cli. Starts `exosim run CONFIG -o WORKDIR/out.FORMAT --summary ...` on a
run that cannot finish (run/long.yaml), with stderr on a pseudo-terminal so that the
progress line says when the run has written rows; then sends the signal and checks:

- the exit code is 128 + the signal's number (130, 143);
- the output is renamed into place, complete, with at least one row: CSV and JSON Lines
  every line whole; .sto parsed strictly (check_sto.parse_sto) with nRows equal to the
  rows kept; the rows are those of an uninterrupted run's start (t = k dt_out);
- the summary says "stopped", its rows are the file's, its message names the signal;
- stderr ends with "exosim: interrupted by SIG... at t = T s; N rows written to '...'"
  on a line of its own after the progress line was erased; no temporary file is left.

Where no pseudo-terminal can be opened (a chroot without /dev/pts), stderr goes to a pipe
instead: the signal is sent a second after the start (the first rows are written at once),
and the message is checked as a line of its own without a progress line before it.

Uses only the standard library (Debian's minimal python3).
"""
import json
import os
import pty
import select
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_sto import StoError, parse_sto  # noqa: E402

EXOSIM, CONFIG, SIG, FMT, WORK = sys.argv[1:6]
SIGNUM = {"INT": signal.SIGINT, "TERM": signal.SIGTERM}[SIG]
DT_OUT = 0.01  # run/long.yaml


def fail(msg):
    sys.exit("check_signal %s %s: %s" % (SIG, FMT, msg))


def read_pty(fd, until=None, timeout=30.0):
    """Reads the pseudo-terminal until `until` occurs, EOF, or the timeout."""
    data = b""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        r, _, _ = select.select([fd], [], [], 0.1)
        if not r:
            continue
        try:
            chunk = os.read(fd, 4096)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        data += chunk
        if until is not None and until in data:
            break
    return data


def rows_of(path):
    if FMT == "sto":
        try:
            header, labels, rows = parse_sto(path)
        except StoError as e:
            fail("%s: %s" % (path, e))
        return [r[0] for r in rows]
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        fail("%s does not end with a newline (a torn row)" % path)
    lines = data.decode().split("\n")[:-1]
    if FMT == "csv":
        n = len(lines[0].split(","))
        for k, line in enumerate(lines[1:], start=2):
            if len(line.split(",")) != n:
                fail("%s:%d: an incomplete row" % (path, k))
        return [float(line.split(",", 1)[0]) for line in lines[1:]]
    times = []
    for k, line in enumerate(lines, start=1):
        try:
            times.append(json.loads(line)["t"])
        except ValueError:
            fail("%s:%d: not a JSON object: %r" % (path, k, line[:80]))
    return times


def main():
    os.makedirs(WORK, exist_ok=True)
    for f in os.listdir(WORK):
        os.remove(os.path.join(WORK, f))
    out, summ = os.path.join(WORK, "out." + FMT), os.path.join(WORK, "summary.json")
    try:
        master, slave = pty.openpty()
    except OSError as e:
        master = slave = None
        print("check_signal %s %s: no pseudo-terminal (%s): stderr on a pipe" % (SIG, FMT, e))
    # --max-output none: the run is endless by design (docs/config.md, "Output size").
    cmd = [EXOSIM, "run", CONFIG, "-o", out, "--summary", summ, "--max-output", "none"]
    if master is None:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            time.sleep(1.0)
            if p.poll() is not None:
                fail("exosim ended before it was interrupted: %r" % p.stderr.read()[-300:])
            if os.path.exists(out):
                fail("%s exists before the run ended (it must appear only when complete)" % out)
            p.send_signal(SIGNUM)
            seen = p.stderr.read()
            rc = p.wait(timeout=30)
        finally:
            if p.poll() is None:
                p.kill()
    else:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=slave)
        os.close(slave)
        try:
            seen = read_pty(master, until=b"exosim run: t = ")
            if b"exosim run: t = " not in seen:
                fail("no progress line within 30 s: %r" % seen[-200:])
            if os.path.exists(out):
                fail("%s exists before the run ended (it must appear only when complete)" % out)
            p.send_signal(SIGNUM)
            seen += read_pty(master)
            rc = p.wait(timeout=30)
        finally:
            if p.poll() is None:
                p.kill()
            os.close(master)
    if rc != 128 + SIGNUM:
        fail("exit %d, expected %d; stderr: %r" % (rc, 128 + SIGNUM, seen[-300:]))
    text = seen.decode(errors="replace")
    # The run's warnings at its start (millions of steps, a huge output) are expected.
    text = "".join(l for l in text.splitlines(True) if ": warning: " not in l)
    msg = "exosim: interrupted by SIG%s at t = " % SIG
    at = text.find(msg)
    if at < 0:
        fail("no %r on stderr: %r" % (msg, text[-300:]))
    if master is None:  # a pipe: no progress line, plain newlines
        if text[:at] != "":
            fail("stderr before the message: %r" % text[:at])
        line = text[at:]
        if not line.endswith("\n") or "\n" in line[:-1] or "\r" in line:
            fail("the message is not one line of its own: %r" % line)
    else:
        before = text[:at].split("\r")
        if before[-1] != "" or before[-2].strip(" ") != "":
            fail("the message does not start a line after the progress line was erased: %r" % text[at - 100:at])
        line = text[at:]
        if not line.endswith("\r\n") or "\r" in line[:-2] or "\n" in line[:-2]:
            fail("the message is not one line of its own: %r" % line)
    if any(f.startswith(".") for f in os.listdir(WORK)):
        fail("temporary files left: %s" % os.listdir(WORK))
    times = rows_of(out)
    if not times:
        fail("no rows kept")
    for k, t in enumerate(times):
        if abs(t - k * DT_OUT) > 1e-9:
            fail("row %d: t = %r, expected %r" % (k, t, k * DT_OUT))
    want = "; %d rows written to '%s'" % (len(times), out)
    if want not in line:
        fail("the message %r does not say %r" % (line, want))
    with open(summ) as f:
        s = json.load(f)
    if s["status"] != "stopped" or s["rows"] != len(times) or not s["message"].startswith("interrupted by SIG" + SIG):
        fail("summary %s; the file has %d rows" % (s, len(times)))
    print("check_signal %s %s: stopped after %d rows, exit %d" % (SIG, FMT, len(times), rc))


if __name__ == "__main__":
    main()
