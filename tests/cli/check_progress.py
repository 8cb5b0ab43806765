#!/usr/bin/python3
"""The progress line and --quiet of `exosim run` (docs/config.md, "The progress line").

    check_progress.py EXOSIM WORKDIR

Run from tests/cli. Each case runs run/long.yaml with t_end shortened by --set (runs of
a fraction of a second) and checks what stderr receives:

- on a pseudo-terminal: progress lines "\\rexosim run: t = T / T_END s  P%  R s/s  ETA
  H:MM:SS", with T and P increasing, T_END the config's, no more than about 10 a second,
  and at the end the line erased ("\\r", spaces, "\\r") with nothing after it;
- on a pseudo-terminal with --quiet (and -q): nothing at all;
- on a pipe: nothing at all;
- on the pseudo-terminal that also receives the trajectory (stdout): no progress line;
- a failing run (run/singular.yaml) on a pseudo-terminal: its two-line report starts on a
  line of its own; with --quiet only the error line is left (the note on the rows written
  is left out) and the exit code is still 3; the same on a pipe.

Uses only the standard library (Debian's minimal python3).
"""
import os
import pty
import re
import select
import subprocess
import sys
import time

EXOSIM, WORK = sys.argv[1], sys.argv[2]
# The run with progress lines lasts about a second of wall time, so it shows several; its
# t_end is calibrated from a short run (a sanitizer build is ten times slower or more).
T_END = None
SHORT = ["run/long.yaml", "--set", "simulation.t_end=2"]
PROGRESS = re.compile(r"exosim run: t = ([0-9.e+-]+) / ([0-9.e+-]+) s +([0-9.]+)% +([0-9.e+-]+) s/s +"
                      r"ETA (\d+):(\d\d):(\d\d) *")


def fail(case, msg):
    sys.exit("check_progress %s: %s" % (case, msg))


def on_pty(args, stdout_too=False):
    """Runs exosim with stderr (and stdout if asked) on a new pseudo-terminal."""
    master, slave = pty.openpty()
    out = slave if stdout_too else subprocess.DEVNULL
    start = time.monotonic()
    p = subprocess.Popen([EXOSIM] + args, stdin=subprocess.DEVNULL, stdout=out, stderr=slave)
    os.close(slave)
    data = b""
    while True:
        r, _, _ = select.select([master], [], [], 0.1)
        if r:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # EIO: the child has closed the terminal
                chunk = b""
            if not chunk:
                break
            data += chunk
        elif p.poll() is not None:
            break
        if time.monotonic() - start > 50:
            p.kill()
            break
    rc = p.wait()
    os.close(master)
    return rc, data.decode(errors="replace"), time.monotonic() - start


def on_pipe(args):
    p = subprocess.run([EXOSIM] + args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return p.returncode, p.stderr.decode(errors="replace")


def main():
    try:  # a chroot without /dev/pts has no pseudo-terminals: nothing to test (ctest: skipped)
        for fd in pty.openpty():
            os.close(fd)
    except OSError as e:
        print("check_progress: skipped: no pseudo-terminal (%s)" % e)
        sys.exit(77)
    os.makedirs(WORK, exist_ok=True)
    out = os.path.join(WORK, "out.csv")

    global T_END
    start = time.monotonic()
    rc, err = on_pipe(["run", "run/long.yaml", "--set", "simulation.t_end=10", "-o", out])
    if rc != 0:
        fail("calibration", "exit %d, stderr %r" % (rc, err[:200]))
    T_END = int(min(150, max(5, 10.0 / max(time.monotonic() - start, 1e-3))))
    LONG = ["run/long.yaml", "--set", "simulation.t_end=%d" % T_END]

    # The progress line on a terminal.
    rc, text, wall = on_pty(["run"] + LONG + ["-o", out])
    long_wall = wall
    if rc != 0:
        fail("tty", "exit %d: %r" % (rc, text))
    if not text.startswith("\r") or not text.endswith("\r"):
        fail("tty", "stderr is not only progress lines: %r" % text[:200])
    parts = text[1:-1].split("\r")
    lines, erase = parts[:-1], parts[-1]
    if not lines:
        fail("tty", "no progress line in a run of %.2f s: %r" % (wall, text))
    if erase.strip(" ") != "" or len(erase) < max(len(s) for s in lines):
        fail("tty", "the last line is not erased: %r" % text[-200:])
    last_t = last_p = -1.0
    for s in lines:
        m = PROGRESS.fullmatch(s)
        if not m:
            fail("tty", "not a progress line: %r" % s)
        t, t_end, pct, rate = (float(m.group(k)) for k in range(1, 5))
        if t_end != T_END or not (0 < t <= T_END) or not t > last_t or pct < last_p or rate <= 0:
            fail("tty", "progress %r after t = %r" % (s, last_t))
        if abs(pct - 100.0 * t / T_END) > 0.051:
            fail("tty", "%r: %.1f%% is not t / t_end" % (s, pct))
        last_t, last_p = t, pct
    if len(lines) > 10 * wall + 2:
        fail("tty", "%d progress lines in %.2f s: more than about 10 a second" % (len(lines), wall))

    # --quiet, -q, a pipe, stdout on the same terminal: no progress line.
    for case, args in (("quiet", ["run", "--quiet"] + SHORT + ["-o", out]),
                       ("q", ["run", "-q"] + SHORT + ["-o", out])):
        rc, text, wall = on_pty(args)
        if rc != 0 or text:
            fail(case, "exit %d, stderr %r" % (rc, text[:200]))
    rc, err = on_pipe(["run"] + SHORT + ["-o", out])
    if rc != 0 or err:
        fail("pipe", "exit %d, stderr %r" % (rc, err[:200]))
    rc, text, wall = on_pty(["run"] + SHORT, stdout_too=True)
    if rc != 0 or "exosim run: t = " in text or not text.startswith("t,phi_1,psi_1,l_1,"):
        fail("stdout_tty", "exit %d, output %r" % (rc, text[:200]))

    # A failure: the report on lines of its own; --quiet keeps the error only.
    rc, text, wall = on_pty(["run", "run/singular.yaml", "-o", out])
    at = text.find("exosim: simulation failed at t = ")
    if rc != 3 or at < 0 or text[:at].split("\r")[-1] != "":
        fail("failure_tty", "exit %d, stderr %r" % (rc, text))
    report = text[at:].split("\r\n")
    if len(report) != 3 or report[2] or not report[1].startswith("exosim: 31 rows (up to t = "):
        fail("failure_tty", "the report is not two lines: %r" % report)
    for runner in ("pty", "pipe"):
        args = ["run", "run/singular.yaml", "-o", out, "--quiet"]
        if runner == "pty":
            rc, text, wall = on_pty(args)
            text = text.replace("\r\n", "\n")
        else:
            rc, text = on_pipe(args)
        if rc != 3 or text != report[0] + "\n":
            fail("failure_quiet_" + runner, "exit %d, stderr %r, expected only %r" % (rc, text, report[0]))
    print("check_progress: ok (%d progress lines in a run to t_end = %d s of %.2f s)" % (len(lines), T_END, long_wall))


if __name__ == "__main__":
    main()
