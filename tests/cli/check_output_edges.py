#!/usr/bin/python3
"""Output files at the edges (issue #11; docs/config.md, "Failures, interruption, output files").

    check_output_edges.py EXOSIM CASE WORKDIR

Run from tests/cli. CASE is one of:

  keep_mode  an existing output file (mode 0600) replaced by `exosim run -o` and by
             `exosim template -o --force` keeps its mode; a new file gets 0666 less the umask
  xfsz       `exosim run` under bash's `ulimit -f` with SIGXFSZ at its default action (as a
             shell leaves it): not killed by SIGXFSZ (exit 153) but exit 4, "File too large",
             the existing output untouched, no temporary file left

Uses only the standard library (Debian's minimal python3).
"""
import os
import shutil
import stat
import subprocess
import sys

EXOSIM, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    sys.exit("check_output_edges %s: %s" % (CASE, msg))


def run(argv):
    # restore_signals (the default) gives the child SIGXFSZ and SIGPIPE at SIG_DFL, which
    # Python itself ignores.
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, restore_signals=True)
    return p.returncode, p.stderr.decode(errors="replace")


def expect(rc, want, err):
    if rc != want:
        fail("exit %d, expected %d; stderr:\n%s" % (rc, want, err))


def no_temporaries(d):
    left = [f for f in os.listdir(d) if f.startswith(".")]
    if left:
        fail("temporary files left in %s: %s" % (d, left))


def mode_of(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    if CASE == "keep_mode":
        umask = os.umask(0)
        os.umask(umask)
        commands = [("run", ".csv", lambda out: [EXOSIM, "run", "../../examples/one_link.yaml", "-o", out, "-q"]),
                    ("template", ".yaml", lambda out: [EXOSIM, "template", "-o", out, "--force"])]
        for name, ext, argv in commands:
            old = os.path.join(WORK, name + "_old" + ext)
            with open(old, "w") as f:
                f.write("old\n")
            os.chmod(old, 0o600)
            rc, err = run(argv(old))
            expect(rc, 0, err)
            with open(old) as f:
                if f.read() == "old\n":
                    fail("exosim %s did not replace the file" % name)
            if mode_of(old) != 0o600:
                fail("exosim %s: the replaced file's mode is %o, expected 600" % (name, mode_of(old)))
            new = os.path.join(WORK, name + "_new" + ext)
            rc, err = run(argv(new))
            expect(rc, 0, err)
            if mode_of(new) != 0o666 & ~umask:
                fail("exosim %s: a new file's mode is %o, expected %o" % (name, mode_of(new), 0o666 & ~umask))
        no_temporaries(WORK)
    elif CASE == "xfsz":
        bash = shutil.which("bash")
        if not bash:
            fail("bash not found")
        out = os.path.join(WORK, "out.csv")
        precious = b"precious\n"
        with open(out, "wb") as f:
            f.write(precious)
        # two_legs writes about 200 kB: a limit of 20 KiB is reached mid-run.
        rc, err = run([bash, "-c", 'ulimit -f 20 && exec "$0" "$@"', EXOSIM, "run",
                       "../../examples/two_legs.yaml", "-o", out, "-q"])
        if rc == 128 + 25 or rc == -25:
            fail("exosim was killed by SIGXFSZ (exit %d)" % rc)
        expect(rc, 4, err)
        if err != "exosim: cannot write '%s': File too large\n" % out:
            fail("stderr: %r" % err)
        with open(out, "rb") as f:
            if f.read() != precious:
                fail("the existing output was changed")
        no_temporaries(WORK)
    else:
        fail("unknown case")


main()
