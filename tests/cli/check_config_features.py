#!/usr/bin/python3
"""--set, angles: deg, --print-config, `exosim validate` and `exosim template`
(docs/config.md, "Overrides (--set)" ... "exosim template").

    check_config_features.py EXOSIM CASE WORKDIR [CONFIG...]

Run from tests/cli. CASE is one of:

  sweep       the shell loop `for m in 1 2 3; do exosim eval CFG --set links[0].mass=$m; done`
              gives three JSON objects whose M[l_1][l_1] is m n^2 + (the mass carried), for
              each m: the override reaches the model
  roundtrip   for each CONFIG: `eval --print-config`, `validate --print-config` and
              `run --print-config` print the same text; that text fed back through `eval -`
              gives eval's output byte for byte, and through `run -` the same CSV byte for
              byte; printing it again gives it again (a fixed point)
  angles      features/angles_deg.yaml and its radian twin features/angles_rad.yaml give eval
              JSON equal to 1e-15, the same CSV from run to 1e-5 (the inputs may
              differ by an ulp, and the solver's steps with them), and the same
              --print-config but for the table's name and scale
  frequencies validate --format json on a one-link config and on two-link chains: the axial
              natural frequencies against the hand formulas sqrt(k / (m n^2)) (isolated) and
              sqrt(k / (m n^2 + the masses carried)) (M's l_i diagonal)
  summary     validate's text for each example: the links, the tree of two_legs.yaml as
              drawn here, the DOF list, the state list; exit codes 0, 2 and 4; nothing on
              stdout on a bad config
  template    `template --links N` (N = 1, 3, the default 2) loads with validate, eval and
              run (exit 0) from stdout and from -o; -o refuses an existing file (exit 4,
              the file untouched) unless --force; an unwritable path gives 4 and leaves
              nothing; `--links 0` is bad usage (2)

Uses only the standard library (Debian's minimal python3).
"""
import json
import math
import os
import subprocess
import sys

EXOSIM, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
CONFIGS = sys.argv[4:]
os.makedirs(WORK, exist_ok=True)


def fail(msg):
    sys.exit("check_config_features %s: %s" % (CASE, msg))


def exosim(*args, stdin=None, expect=0):
    p = subprocess.run([EXOSIM] + list(args), input=stdin, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    if p.returncode != expect:
        fail("exosim %s: exit %d, expected %d\n%s" % (" ".join(args), p.returncode, expect,
                                                        p.stderr.decode()))
    return p


def close(a, b, tol, what):
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            fail("%s: shapes differ" % what)
        for k, (x, y) in enumerate(zip(a, b)):
            close(x, y, tol, "%s[%d]" % (what, k))
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        if abs(a - b) > tol * max(1.0, abs(a), abs(b)):
            fail("%s: %r != %r (tolerance %g)" % (what, a, b, tol))
    elif a != b:
        fail("%s: %r != %r" % (what, a, b))


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def link_yaml(m, n, k, extra=""):
    return ("  - {mass: %r, inertia: 0.01, com_ratio: %r, rest_length: 0.5, stiffness: %r%s}\n"
            % (m, n, k, extra))


if CASE == "sweep":
    cfg = write("sweep.yaml", "links:\n" + link_yaml(1.0, 0.5, 100.0) + link_yaml(0.5, 0.5, 0.0))
    loop = 'for m in 1 2 3; do "$0" eval "$1" --set "links[0].mass=$m"; done'
    p = subprocess.run(["sh", "-c", loop, EXOSIM, cfg], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    if p.returncode != 0:
        fail("the loop failed: %s" % p.stderr.decode())
    # Three JSON objects, one after the other.
    dec, text, objs, pos = json.JSONDecoder(), p.stdout.decode(), [], 0
    while text[pos:].strip():
        while text[pos].isspace():
            pos += 1
        o, pos = dec.raw_decode(text, pos)
        objs.append(o)
    if len(objs) != 3:
        fail("expected 3 JSON objects, found %d" % len(objs))
    for m, o in zip([1, 2, 3], objs):
        # The l_1 row: link 1's COM moves at n l1' (m n^2), link 2 is carried whole (0.5 kg).
        close(o["M"][4][4], m * 0.25 + 0.5, 1e-14, "m = %d: M[l_1][l_1]" % m)
    print("sweep: M[l_1][l_1] = %s" % [o["M"][4][4] for o in objs])

elif CASE == "roundtrip":
    for cfg in CONFIGS:
        name = os.path.splitext(os.path.basename(cfg))[0]
        printed = exosim("run", cfg, "--print-config").stdout
        for cmd in ("eval", "validate"):
            other = exosim(cmd, cfg, "--print-config").stdout
            if other != printed:
                fail("%s: %s --print-config differs from run's" % (cfg, cmd))
        text = printed.decode()
        for key in ("schema_version: 1", "angles: rad", "gravity: [", "simulation:",
                    "  dt_out: ", "  max_steps: ", "    stiffness: ", "    initial: {phi: "):
            if key not in text:
                fail("%s: --print-config lacks %r" % (cfg, key))
        again = exosim("eval", "-", "--print-config", stdin=printed).stdout
        if again.split(b"\n", 1)[1] != printed.split(b"\n", 1)[1]:  # the first line names the source
            fail("%s: printing the printed config again changes it" % cfg)
        if exosim("eval", cfg).stdout != exosim("eval", "-", stdin=printed).stdout:
            fail("%s: eval of --print-config's output differs from eval of the config" % cfg)
        if "  t_end: " in text:
            a = os.path.join(WORK, name + ".csv")
            b = os.path.join(WORK, name + ".printed.csv")
            exosim("run", cfg, "-o", a)
            exosim("run", "-", "-o", b, stdin=printed)
            if open(a, "rb").read() != open(b, "rb").read():
                fail("%s: run of --print-config's output gives another CSV" % cfg)
        print("roundtrip %s: eval%s identical" % (cfg, " and run" if "  t_end: " in text else ""))

elif CASE == "angles":
    rad = json.loads(exosim("eval", "features/angles_rad.yaml").stdout)
    deg = json.loads(exosim("eval", "features/angles_deg.yaml").stdout)
    for key in rad:
        close(rad[key], deg[key], 1e-15, key)
    a = os.path.join(WORK, "rad.csv")
    b = os.path.join(WORK, "deg.csv")
    exosim("run", "features/angles_rad.yaml", "-o", a)
    exosim("run", "features/angles_deg.yaml", "-o", b)
    ra = [line.split(",") for line in open(a).read().split("\n") if line]
    rb = [line.split(",") for line in open(b).read().split("\n") if line]
    if ra[0] != rb[0] or len(ra) != len(rb):
        fail("the CSVs differ in shape")
    for r, (x, y) in enumerate(zip(ra[1:], rb[1:])):
        # Two integrations at rtol 1e-8 whose inputs differ by rounding (degrees to radians)
        # take different steps: their samples differ at the tolerance's level, and the
        # forces (accelerations) more: 1.2e-6 already before issue #14's changes, 2.5e-6 after.
        close([float(v) for v in x], [float(v) for v in y], 1e-5, "CSV row %d" % (r + 1))
    # --print-config of the degree config is in radians: the radian twin's, but for the
    # source line and the table's name and scale.
    pr = exosim("eval", "features/angles_rad.yaml", "--print-config").stdout.decode().split("\n")[1:]
    pd = exosim("eval", "features/angles_deg.yaml", "--print-config").stdout.decode().split("\n")[1:]
    diff = [(x, y) for x, y in zip(pr, pd) if x != y]
    if len(pr) != len(pd) or len(diff) != 1 or "reference_deg.csv" not in diff[0][1] \
            or "scale: 0.017453292519943295" not in diff[0][1]:
        fail("--print-config of the two differs unexpectedly: %r" % diff)
    print("angles: eval equal to 1e-15 (%d members), %d CSV rows" % (len(rad), len(ra) - 1))

elif CASE == "frequencies":
    def modes(text):
        cfg = write("freq.yaml", text)
        return json.loads(exosim("validate", cfg, "--format", "json").stdout)["axial_modes"]

    # One link: sqrt(k / (m n^2)) both ways.
    m, n, k = 1.5, 0.4, 2500.0
    got = modes("links:\n" + link_yaml(m, n, k))
    want = math.sqrt(k / (m * n * n))
    if len(got) != 1:
        fail("one link: %d modes" % len(got))
    close(got[0]["isolated_omega"], want, 1e-13, "one link: isolated omega")
    close(got[0]["omega"], want, 1e-13, "one link: omega")
    close(got[0]["hz"], want / (2 * math.pi), 1e-13, "one link: Hz")
    close(got[0]["period"], 2 * math.pi / want, 1e-13, "one link: period")
    # Two-link chain, in two poses (M's l diagonal does not depend on them): link 1 carries
    # link 2 whole; link 2 is a link alone.
    m1, n1, k1, m2, n2, k2 = 2.0, 0.45, 8.0e4, 0.7, 0.3, 1.2e4
    for pose in ("", ", initial: {phi: 0.7, psi: -1.1, length: 0.55}"):
        got = modes("links:\n" + link_yaml(m1, n1, k1, pose) + link_yaml(m2, n2, k2, pose))
        w1 = math.sqrt(k1 / (m1 * n1 ** 2 + m2))
        w2 = math.sqrt(k2 / (m2 * n2 ** 2))
        close([g["link"] for g in got], [1, 2], 0, "chain: links")
        close(got[0]["omega"], w1, 1e-13, "chain: omega_1")
        close(got[0]["isolated_omega"], math.sqrt(k1 / (m1 * n1 ** 2)), 1e-13, "chain: isolated omega_1")
        close(got[1]["omega"], w2, 1e-13, "chain: omega_2")
        close(got[1]["isolated_omega"], w2, 1e-13, "chain: isolated omega_2")
    # No spring, or prescribed: no mode.
    got = modes("links:\n" + link_yaml(m1, n1, 0.0) + link_yaml(
        m2, n2, k2, ", length: {mode: prescribed, delta: 0.01}"))
    if got:
        fail("no spring / prescribed: expected no modes, found %r" % got)
    # A dt_out that cannot resolve the fastest period warns (stderr) and still exits 0.
    cfg = write("freq.yaml", "links:\n" + link_yaml(m, n, k) + "simulation: {t_end: 1, dt_out: 0.1}\n")
    p = exosim("validate", cfg, "--format", "json")
    if b"warning: simulation.dt_out = 0.1 s" not in p.stderr:
        fail("no dt_out warning: %s" % p.stderr.decode())
    if len(json.loads(p.stdout)["warnings"]) != 1:
        fail("the JSON lacks the warning")
    print("frequencies: one link %.6g rad/s, chain %.6g, %.6g rad/s" % (want, w1, w2))

elif CASE == "summary":
    ex = CONFIGS[0]  # the examples directory
    out = exosim("validate", os.path.join(ex, "two_legs.yaml")).stdout.decode()
    tree = ("  base\n"
            "  ├── left_thigh (1)\n"
            "  │   └── left_shank (2)\n"
            "  │       └── left_foot (3)\n"
            "  └── right_thigh (4)\n"
            "      └── right_shank (5)\n"
            "          └── right_foot (6)\n")
    if tree not in out:
        fail("two_legs.yaml: the tree is not drawn as\n%s\nin\n%s" % (tree, out))
    for want in ("valid (schema_version 1), 6 links, 18 coordinates",
                 "total mass: 24.16 kg", "gravity: [0, 0, -9.81] m/s^2", "angle chart: pole [0, 1, 0], azimuth_zero [0, 0, 1]",
                 "l_2    left_shank   prescribed", "l_1    left_thigh   free",
                 "(32 components", "dl_1, dl_3, dl_4, dl_6\n"):
        if want not in out:
            fail("two_legs.yaml: the summary lacks %r:\n%s" % (want, out))
    out = exosim("validate", os.path.join(ex, "three_link.yaml")).stdout.decode()
    chain = "  base\n  └── thigh (1)\n      └── shank (2)\n          └── foot (3)\n"
    if chain not in out:
        fail("three_link.yaml: the chain is not drawn as\n%s\nin\n%s" % (chain, out))
    out = exosim("validate", os.path.join(ex, "one_link.yaml")).stdout.decode()
    if "  base\n  └── " not in out:
        fail("one_link.yaml: no tree")
    js = json.loads(exosim("validate", os.path.join(ex, "two_legs.yaml"), "--format", "json").stdout)
    close(js["parents"], [0, 1, 2, 0, 4, 5], 0, "two_legs.yaml: parents")
    close(js["prescribed"], ["l_2", "l_5"], 0, "two_legs.yaml: prescribed")
    # Exit codes: a bad config (2, nothing on stdout), an unreadable one (4), bad usage (2).
    p = exosim("validate", "bad/many_errors.yaml", expect=2)
    if p.stdout or len(p.stderr.decode().splitlines()) != 9:
        fail("bad/many_errors.yaml: stdout %r, stderr %r" % (p.stdout, p.stderr))
    exosim("validate", "bad/vertical.yaml", expect=2)  # what eval rejects
    p = exosim("validate", "bad/no_such_file.yaml", expect=4)
    if p.stdout or b"cannot read 'bad/no_such_file.yaml'" not in p.stderr:
        fail("missing file: %r" % p.stderr)
    exosim("validate", os.path.join(ex, "one_link.yaml"), "--format", "xml", expect=2)
    p = exosim("validate", os.path.join(ex, "one_link.yaml"), "--set", "links[0].mass=-1", expect=2)
    if p.stdout or not p.stderr.startswith(b"<--set 1>:1:15: links[0].mass: must be > 0 [kg], found -1"):
        fail("--set out of range: %r" % p.stderr)
    print("summary: trees, lists and exit codes as expected")

elif CASE == "template":
    for n in (1, 3, None):
        args = ["template"] + ([] if n is None else ["--links", str(n)])
        text = exosim(*args).stdout
        links = 2 if n is None else n
        path = os.path.join(WORK, "t%d.yaml" % links)
        if os.path.exists(path):
            os.remove(path)
        exosim(*(args + ["-o", path]))
        if open(path, "rb").read() != text:
            fail("-o wrote another text than stdout")
        js = json.loads(exosim("validate", path, "--format", "json").stdout)
        if js["n"] != links or js["parents"] != list(range(links)):
            fail("--links %s: not a chain of %d links: %r" % (n, links, js["parents"]))
        if js["warnings"]:
            fail("the template warns: %r" % js["warnings"])
        exosim("eval", path)
        exosim("eval", "-", stdin=text)
        exosim("run", path, "-o", os.path.join(WORK, "t%d.csv" % links))
        # Every top-level section and every link key is there, commented.
        for key in ("schema_version:", "angles:", "gravity:", "links:", "simulation:", "  t_end:",
                    "    mass:", "    inertia:", "    com_ratio:", "    rest_length:",
                    "    stiffness:", "    damping:", "    length:", "    initial:", "    force:"):
            lines = [l for l in text.decode().split("\n") if l.startswith(key)]
            if not lines or any("#" not in l for l in lines):
                fail("--links %s: %r missing or without a comment" % (n, key))
    path = os.path.join(WORK, "t1.yaml")
    before = open(path, "rb").read()
    p = exosim("template", "--links", "3", "-o", path, expect=4)
    if b"exists" not in p.stderr or open(path, "rb").read() != before:
        fail("an existing file was not kept: %r" % p.stderr)
    exosim("template", "--links", "3", "-o", path, "--force")
    if open(path, "rb").read() == before:
        fail("--force did not overwrite")
    missing = os.path.join(WORK, "no_such_dir", "t.yaml")
    p = exosim("template", "-o", missing, expect=4)
    if os.path.exists(os.path.dirname(missing)) or p.stdout:
        fail("an unwritable path left something")
    listing = sorted(os.listdir(WORK))
    if any(f.startswith(".") for f in listing):
        fail("temporary files left: %r" % listing)
    exosim("template", "--links", "0", expect=2)
    exosim("template", "--links", "x", expect=2)
    print("template: N = 1, 2, 3 load; overwrite refused; unwritable path: 4")

else:
    fail("unknown case")
