#!/usr/bin/env python3
"""make fuzz-cli: argument lists of every verb mutated at random.

A seeded mutator (random.Random(seed): the same sequence of cases on every
machine) starts from a valid, quick command of each verb and mutates it:
tokens replaced by hostile values (NaN, infinities, 1e308, 1e-320, empty
parts, control bytes, a file of the corpus), deleted, swapped or
duplicated, and options inserted from the verb's own --help (every verb
that `cylstab --help` lists, every option its help names, every key that
`params --json` prints, for --set). Each case runs on each tool given
(the release build and the ASan/UBSan build), in a scratch folder holding
a copy of a small corpus of valid and broken inputs. A case is a finding
when the tool

  - dies of a signal,
  - exits with a code outside {0, 1, 2},
  - leaves an output file after a nonzero exit (a new file, or a corpus
    file changed), but for what is documented: a map grid's journal, and
    the curve or branch written up to a failure (curve, continue: exit 1),
  - leaves a temporary (NAME.tmp.XXXXXX),
  - prints a sanitizer report (AddressSanitizer, LeakSanitizer, UBSan's
    "runtime error:"),
  - runs over its time bound.

usage: cli_fuzz.py --seconds S --seed N --time-bound T --work DIR TOOL...
(the first TOOL the release build; every other one a sanitized build,
whose bound is --sanitized-factor times T).
Findings are printed with the command that reproduces them (run in the
scratch copy of the corpus, DIR/corpus) and written to DIR/findings.txt;
the figures (cases, runs, findings by kind) end the output. Exit 1 when
there is a finding.
"""

import argparse
import hashlib
import json
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

# The corpus: valid inputs made by the tool itself, and broken ones.
BROKEN = {
    "cr.ini": b"[damping]\rdelta = 120\r",
    "nul.ini": b"[damping]\ndelta = 1\x002\n",
    "long.ini": b"[damping]\ndelta = " + b"1" * 300 + b"\n",
    "badkey.ini": b"[damping]\nnosuchkey = 1\n",
    "neg.ini": b"[body]\nmass = -1\n",
    "junk.txt": b"hello \x1b[31mred\n1 2 3\n\xff\xfe\n",
    "empty.txt": b"",
    "short.csv": b"tau,theta,dtheta\n0,1\n",
    "crlf.csv": b"tau,theta,dtheta,gamma,dgamma,beta,dbeta\r\n0,0,0,0,0,0,0\r\n",
    "target_bad.ini": b"[free]\nmu = 3:1\n[observed]\nbeating = 2.3\n",
    "target_nan.ini": b"[free]\ndelta = 10:400\n[observed]\n"
    b"edge.constant-roll.beating = nan\n[fit]\nedge_search = 1e308\n",
    "rec_bad.txt": b"t ax ay az wx wy wz\n0 1 2 3 4 5 6\n1 1 2 3\n",
    "out.csv.journal": b"cylstab-journal 1\nGARBAGE\n",
}

# Values a hostile user types.
HOSTILE = [
    "0", "-0", "1", "-1", "2", "0.5", "2.28", "2.8", "3", "10", "1000",
    "1e9", "1e308", "-1e308", "1e-320", "5e-324", "1e-300", "1e999",
    "nan", "-nan", "inf", "-inf", "NaN", "0x10", "1x", " 1", "1 ", "",
    " ", "x", "-", "--", "---", "1,2", "1,,2", "1,2,3", ",", "1:2",
    "2.2:2.3:0.05", "1::2", "1:2:", ":", "3:1", "1:2:0", "1:2:-1",
    "2:3:1e-300", "0:0", "99999999999999999999", "-99999999999999999999",
    "\x1b[31m", "a\nb", "%s%n", "x" * 300, "mu", "delta", "sim", "hopf",
    "both", "up", "down", "small", "large", "ms", "s", "counts", "deg/s",
    "x,-z,y", "x,y,z,", "t,,ay,az,wx,wy,wz", "0,0,0,0,0,0",
    "0.1,0,0,0,0,0", "delta=120", "mu=1:2:0.5", "mu=1:2:1e-9", "=",
    "mass=1e-300", "map_step=1e-9",
]

FILES = [
    "default.ini", "sim.csv", "rec.txt", "swing.txt", "target.ini",
    "out.csv", "out2.csv", "new/out.csv", "dir", "missing.txt",
    "/dev/null", "/dev/full", "/dev/zero", "-",
] + sorted(BROKEN)

# A valid, quick command of each verb (about 0.1 s each; OUT is a new file).
BASES = [
    ["params", "--nu", "2.28"],
    ["simulate", "--nu", "2.28", "--t-end", "20", "--dt-out", "0.5",
     "--out", "out.csv"],
    ["simulate", "--format", "gy521", "--nu", "2.28", "--samples", "100",
     "--out", "out.csv"],
    ["simulate", "--format", "gy521", "--swing", "0.1", "--samples", "200",
     "--out", "out.csv"],
    ["classify", "--in", "sim.csv"],
    ["map", "--nu", "2.2:2.3:0.05", "--quiet", "--out", "out.csv"],
    ["map", "--nu", "2.2:2.3:0.05", "--par", "mu=1:2:1", "--quiet", "--out",
     "out.csv"],
    ["equilibria", "--nu", "2.28"],
    ["regime", "--nu", "2.28"],
    ["record", "rec.txt", "--nu", "2.28"],
    ["record", "--calibrate", "swing.txt"],
    ["compare", "--record", "rec.txt", "--nu", "2.28", "--rates-out",
     "out.csv"],
    ["stability", "--nu", "2.28"],
    ["hopf", "--nu", "2:3"],
    ["hopf", "--nu", "2.28", "--par", "mu", "--range", "1:3"],
    ["spectrum", "--nu", "2:3:0.1", "--out", "out.csv"],
    ["orbit", "--nu", "2.8"],
    ["continue", "--from", "hopf", "--nu0", "2.8", "--range", "2.7:2.9",
     "--out", "out.csv"],
    ["fit", "--target", "target.ini", "--max-evals", "2", "--no-profiles",
     "--quiet", "--out", "out.csv"],
    ["curve", "hopf", "--nu0", "2.7", "--par", "delta", "--range", "80:100",
     "--out", "out.csv"],
]

# Options that set the amount of work of a base command: kept with their
# value (fit without --max-evals is 250 evaluations, half a minute; the
# bounds on work are tested by make test and by hostile values of the
# other options).
PINNED = {"--max-evals"}

# Documented: written up to a failure (exit 1).
PARTIAL_ON_FAILURE = {"curve", "continue"}

SANITIZER = re.compile(
    r"AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|"
    r"runtime error:|ThreadSanitizer|MemorySanitizer")


def tool_cmd(tool):
    return shlex.split(tool)


def discover(tool, env):
    """The verbs of `cylstab --help`, the options of each (its --help, and
    for simulate those of --format gy521, for compare those of record),
    and the parameter keys of `params --json`."""
    out = subprocess.run(tool_cmd(tool) + ["--help"], capture_output=True,
                         text=True, env=env, timeout=60).stdout
    verbs = re.findall(r"^  ([a-z]+)  ", out, re.M)
    flags = {}
    for v in verbs:
        texts = [[v, "--help"]]
        if v == "simulate":
            texts.append([v, "--format", "gy521", "--help"])
        if v == "compare":
            texts.append(["record", "--help"])
        found = set()
        for t in texts:
            h = subprocess.run(tool_cmd(tool) + t, capture_output=True,
                               text=True, env=env, timeout=60).stdout
            found |= set(re.findall(r"(--[a-z][a-z0-9-]*)", h))
        flags[v] = sorted(found - {"--help"})
    pj = json.loads(subprocess.run(
        tool_cmd(tool) + ["params", "--json"], capture_output=True,
        text=True, env=env, timeout=60).stdout)
    keys = sorted(k for sec in pj["parameters"].values()
                  if isinstance(sec, dict) for k in sec)
    return verbs, flags, keys


def make_corpus(tool, root, env):
    os.makedirs(root)
    os.makedirs(os.path.join(root, "dir"))
    here = os.path.dirname(os.path.abspath(__file__))
    top = os.path.dirname(os.path.dirname(here))
    shutil.copy(os.path.join(top, "analyses", "default.ini"),
                os.path.join(root, "default.ini"))
    shutil.copy(os.path.join(top, "analyses", "calibration", "paper.ini"),
                os.path.join(root, "target.ini"))
    for name, data in BROKEN.items():
        with open(os.path.join(root, name), "wb") as f:
            f.write(data)
    made = [
        ["simulate", "--nu", "2.28", "--t-end", "200", "--dt-out", "0.5",
         "--out", "sim.csv"],
        ["simulate", "--format", "gy521", "--nu", "2.28", "--out",
         "rec.txt"],
        ["simulate", "--format", "gy521", "--swing", "0.1", "--out",
         "swing.txt"],
    ]
    for m in made:
        subprocess.run(tool_cmd(tool) + m, cwd=root, env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       timeout=120)


def snapshot(d):
    """{relative path: sha1} of the regular files under d."""
    snap = {}
    for base, dirs, files in os.walk(d):
        for n in files:
            p = os.path.join(base, n)
            rel = os.path.relpath(p, d)
            try:
                with open(p, "rb") as f:
                    snap[rel] = hashlib.sha1(f.read()).hexdigest()
            except OSError:
                snap[rel] = "?"
    return snap


def value(rng, keys):
    r = rng.random()
    if r < 0.55:
        return rng.choice(HOSTILE)
    if r < 0.85:
        return rng.choice(FILES)
    return rng.choice(keys) + "=" + rng.choice(HOSTILE)


def perturb(rng, tok):
    """A number of tok (each of A:B:C, a,b,c) scaled by a factor in
    [0.5, 2]: a value still near a valid one, so that the run goes past
    the checks of its options."""
    def one(x):
        try:
            v = float(x)
        except ValueError:
            return x
        return "%.6g" % (v * rng.uniform(0.5, 2.0))
    for sep in (":", ","):
        if sep in tok:
            return sep.join(one(x) for x in tok.split(sep))
    return one(tok)


def mutate(rng, base, flags, keys):
    args = list(base)
    # one mutation in two cases, so that many go past the checks
    for _ in range(rng.choice((1, 1, 1, 1, 2, 2, 3, 4))):
        op = rng.randrange(10)
        free = [i for i in range(1, len(args)) if args[i] not in PINNED
                and args[i - 1] not in PINNED]
        pos = rng.choice(free) if free else None
        if op == 0 and pos is not None and not args[pos].startswith("--"):
            args[pos] = value(rng, keys)            # a value replaced
        elif op == 1 and pos is not None:
            del args[pos]                           # a token dropped
        elif op == 2 and flags:                     # an option inserted
            at = rng.randrange(1, len(args) + 1)
            f = [rng.choice(flags)]
            if rng.random() < 0.8:
                f.append(value(rng, keys))
            args[at:at] = f
        elif op == 3 and pos is not None:           # a token repeated
            args[pos:pos] = args[pos:pos + 2]
        elif op == 4 and len(free) > 1:             # two tokens swapped
            i, j = rng.sample(free, 2)
            args[i], args[j] = args[j], args[i]
        elif op == 5:                               # a parameter set
            args += ["--set", rng.choice(keys) + "=" + rng.choice(HOSTILE)]
        elif op == 6 and pos is not None and args[pos].startswith("--") \
                and flags:
            args[pos] = rng.choice(flags)           # an option replaced
        elif op == 7:
            args.append("--json")
        elif op == 8:
            args += ["--params", rng.choice(FILES)]
        elif op == 9 and pos is not None and not args[pos].startswith("--"):
            args[pos] = perturb(rng, args[pos])     # a value moved a little
    return args


def run_case(tool, args, corpus, scratch, env, bound):
    """Run args in a fresh copy of the corpus; the findings (kind,
    detail) and the wall time."""
    if os.path.exists(scratch):
        shutil.rmtree(scratch)
    shutil.copytree(corpus, scratch, symlinks=True)
    before = snapshot(scratch)
    t0 = time.monotonic()
    for attempt in range(3):
        try:
            p = subprocess.Popen(tool_cmd(tool) + args, cwd=scratch, env=env,
                                 stdin=subprocess.DEVNULL,
                                 stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE,
                                 start_new_session=True)
            break
        except OSError as e:  # the tool being rebuilt: ETXTBSY, EACCES
            if attempt == 2:
                raise SystemExit("fuzz-cli: cannot run %s: %s" % (tool, e))
            time.sleep(1.0)
    timed_out = False
    try:
        out, err = p.communicate(timeout=bound)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
    wall = time.monotonic() - t0
    rc = p.returncode
    err = err.decode("utf-8", "replace")
    found = []
    if timed_out:
        found.append(("time", "over the bound of %g s" % bound))
    elif rc < 0:
        found.append(("signal", "died of signal %d" % -rc))
    elif rc not in (0, 1, 2):
        found.append(("exit", "exit code %d" % rc))
    m = SANITIZER.search(err)
    if m:
        line = err[max(0, err.rfind("\n", 0, m.start()) + 1):]
        found.append(("sanitizer", line.split("\n")[0][:200]))
    after = snapshot(scratch)
    tmps = [f for f in after if re.search(r"\.tmp\.[A-Za-z0-9]{6}$", f)]
    if tmps:
        found.append(("temporary", ", ".join(tmps)))
    if not timed_out and rc != 0 and not (
            rc == 1 and args and args[0] in PARTIAL_ON_FAILURE):
        left = [f for f in after if f not in before
                and not f.endswith(".journal") and f not in tmps]
        changed = [f for f in after if f in before and after[f] != before[f]
                   and not f.endswith(".journal")]
        if left or changed:
            found.append(("output", "exit %d left %s" % (
                rc, ", ".join(left + ["%s (changed)" % c for c in changed]))))
    return found, wall, rc


def self_test(work, env):
    """The detector on stand-ins that misbehave one way each (a shell
    script in place of the tool): every kind is flagged, and what is
    documented is not. Returns the number of wrong verdicts."""
    corpus = os.path.join(work, "corpus")
    os.makedirs(os.path.join(corpus, "dir"))
    with open(os.path.join(corpus, "default.ini"), "w") as f:
        f.write("[damping]\ndelta = 88\n")
    scratch = os.path.join(work, "run")
    cases = [
        # (script, args, bound, the kinds it must give)
        ("kill -SEGV $$", ["map"], 10, {"signal"}),
        ("exit 3", ["map"], 10, {"exit"}),
        ("echo x > out.csv; exit 2", ["map"], 10, {"output"}),
        ("echo y > default.ini; exit 1", ["map"], 10, {"output"}),
        ("echo x > out.csv.tmp.Ab12Cd", ["map"], 10, {"temporary"}),
        ("echo 'f.c:1:2: runtime error: x' >&2; exit 2", ["map"], 10,
         {"sanitizer"}),
        ("echo '==1==ERROR: AddressSanitizer: heap' >&2; exit 86", ["map"],
         10, {"sanitizer", "exit"}),
        ("sleep 10", ["map"], 0.5, {"time"}),
        ("echo x > out.csv.journal; exit 1", ["map"], 10, set()),
        ("echo x > out.csv; exit 1", ["curve"], 10, set()),
        ("echo x > out.csv; exit 0", ["map"], 10, set()),
        ("echo note >&2; exit 2", ["map"], 10, set()),
    ]
    wrong = 0
    for script, args, bound, want in cases:
        tool = "sh -c %s sh" % shlex.quote(script)
        found, _, _ = run_case(tool, args, corpus, scratch, env, bound)
        got = {k for k, _ in found}
        ok = got == want
        wrong += not ok
        print("fuzz-cli self-test: %-4s %-55s flagged %s" % (
            "ok" if ok else "FAIL", script[:55],
            ", ".join(sorted(got)) or "nothing"))
    return wrong


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-bound", type=float, default=30.0)
    ap.add_argument("--sanitized-factor", type=float, default=4.0,
                    help="the bound of every tool after the first (the "
                    "sanitized builds) is this many times --time-bound")
    ap.add_argument("--work", required=True)
    ap.add_argument("--self-test", action="store_true",
                    help="check the detector on stand-ins, then stop")
    ap.add_argument("tools", nargs="*")
    a = ap.parse_args()
    env = dict(os.environ)
    env.update({
        "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
        "OMP_WAIT_POLICY": "PASSIVE", "LC_ALL": "C",
        # a sanitizer's report exits with a code of its own (outside
        # {0, 1, 2}) besides its text
        "ASAN_OPTIONS": "exitcode=86:detect_leaks=1:abort_on_error=0",
        "UBSAN_OPTIONS": "halt_on_error=1:exitcode=87:print_stacktrace=1",
    })
    if os.path.exists(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    if a.self_test:
        return 1 if self_test(a.work, env) else 0
    if not a.tools:
        ap.error("a tool to fuzz is required")
    corpus = os.path.join(a.work, "corpus")
    make_corpus(a.tools[0], corpus, env)
    verbs, flags, keys = discover(a.tools[0], env)
    missing = sorted({b[0] for b in BASES} ^ set(verbs))
    if missing:
        print("fuzz-cli: verbs without a base command or not listed by "
              "--help: %s" % ", ".join(missing))
        return 1
    rng = random.Random(a.seed)
    scratch = os.path.join(a.work, "run")
    deadline = time.monotonic() + a.seconds
    cases = runs = 0
    kinds = {}
    exits = {}
    per_verb = {}
    findings = []
    slowest = (0.0, None)
    while time.monotonic() < deadline:
        base = rng.choice(BASES)
        args = mutate(rng, base, flags[base[0]], keys)
        cases += 1
        per_verb[base[0]] = per_verb.get(base[0], 0) + 1
        for k, tool in enumerate(a.tools):
            bound = a.time_bound * (a.sanitized_factor if k > 0 else 1.0)
            found, wall, rc = run_case(tool, args, corpus, scratch, env,
                                       bound)
            runs += 1
            exits[rc] = exits.get(rc, 0) + 1
            if wall > slowest[0]:
                slowest = (wall, args)
            for kind, detail in found:
                kinds[kind] = kinds.get(kind, 0) + 1
                line = "case %d [%s] %s: %s\n  in a copy of %s: %s" % (
                    cases, tool, kind, detail, corpus,
                    " ".join(shlex.quote(x) for x in tool_cmd(tool) + args))
                findings.append(line)
                print("fuzz-cli: finding: " + line, flush=True)
            if time.monotonic() >= deadline:
                break
    with open(os.path.join(a.work, "findings.txt"), "w") as f:
        f.write("\n".join(findings) + ("\n" if findings else ""))
    print("fuzz-cli: seed %d, %.0f s: %d cases (%s), %d runs on %d tools, "
          "slowest %.1f s (%s)" % (
              a.seed, a.seconds, cases,
              ", ".join("%s %d" % kv for kv in sorted(per_verb.items())),
              runs, len(a.tools), slowest[0],
              " ".join(slowest[1] or [])[:120]))
    print("fuzz-cli: exit codes: %s" % ", ".join(
        "%d: %d" % kv for kv in sorted(exits.items())))
    print("fuzz-cli: %d findings%s" % (
        len(findings), "" if not kinds else " (" + ", ".join(
            "%s %d" % kv for kv in sorted(kinds.items())) + ")"))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
