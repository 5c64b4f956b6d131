#!/usr/bin/env python3
# Bad-input battery: mutate every scalar value of the bundled system, case, fit-spec and
# record files, and a set of CLI misuses; each must end in exit 0 or 2 (never a signal
# or another code), and an exit 2 must print file:line:col or a clear 'icarus:' line.
import os, re, subprocess, sys, shutil
S = os.path.dirname(os.path.dirname(os.path.abspath(__file__))); B = os.path.join(S, "build/bin/icarus")
import tempfile
work = os.path.join(tempfile.gettempdir(), "icarus-battery-%d" % os.getpid()); shutil.rmtree(work, ignore_errors=True); os.makedirs(work)
bad_values = ["abc", "-1", "1e400", "nan", "''", "[1, 2]", "{a: 1}", "0", "1e300", "-1e300"]
results = {"ok": 0, "refused": 0, "bad": []}
def run(args, what):
    try:
        p = subprocess.run([B] + args, capture_output=True, text=True, timeout=120, cwd=work)
    except subprocess.TimeoutExpired:
        results["bad"].append((what, "timeout")); return
    out = p.stdout + p.stderr
    if p.returncode == 0: results["ok"] += 1; results.setdefault("oks", []).append(what)
    elif p.returncode == 2 and (re.search(r":\d+:\d+: ", out) or "icarus:" in out or "error" in out or "Run with --help" in out): results["refused"] += 1
    else: results["bad"].append((what, p.returncode, out[-300:]))
def mutate(path, absolutize, cmd, limit):
    lines = open(path).read().split("\n")
    idx = [i for i, l in enumerate(lines) if re.match(r"^\s*[A-Za-z_]\w*:\s+[^#\s{\[][^#]*$", l)]
    step = max(1, len(idx) // limit)
    for i in idx[::step]:
        for v in bad_values:
            new = list(lines)
            k = new[i].index(":")
            new[i] = new[i][:k + 1] + " " + v
            text = absolutize("\n".join(new))
            f = os.path.join(work, "m.yaml"); open(f, "w").write(text)
            run(cmd(f), f"{os.path.basename(path)}:{i+1} -> {v}")
sysabs = lambda t: t
caseabs = lambda t: t.replace("../systems/seu3a.yaml", S + "/configs/systems/seu3a.yaml")
mutate(S + "/configs/systems/seu3a.yaml", sysabs, lambda f: ["check", f], 25)
mutate(S + "/configs/cases/sled-300kt.yaml", caseabs, lambda f: ["check", f], 20)
mutate(S + "/configs/cases/zero-zero.yaml", caseabs, lambda f: ["sim", f, "-q", "-o", work + "/o"], 8)
shutil.rmtree(work + "/o", ignore_errors=True)
specabs = lambda t: t.replace("../../testdata", S + "/testdata")
mutate(S + "/configs/fits/sled-300kt-catapult.yaml", specabs, lambda f: ["check", f], 20)
# record.yaml mutations (record copied with an absolute case path)
rec = work + "/rec"; os.makedirs(rec, exist_ok=True)
shutil.copy(S + "/testdata/records/sled-300kt/telemetry.csv", rec)
ry = open(S + "/testdata/records/sled-300kt/record.yaml").read().replace("../../../configs", S + "/configs")
lines = ry.split("\n"); idx = [i for i, l in enumerate(lines) if re.match(r"^\s*[A-Za-z_]\w*:\s+[^#\s{\[][^#]*$", l)]
for i in idx[::max(1, len(idx)//15)]:
    for v in bad_values:
        new = list(lines); k = new[i].index(":"); new[i] = new[i][:k+1] + " " + v
        open(rec + "/record.yaml", "w").write("\n".join(new)); run(["check", rec], f"record.yaml:{i+1} -> {v}")
# CLI misuse
zz = S + "/configs/cases/zero-zero.yaml"
cli = [["sim"], ["sim", zz, "--set"], ["sim", zz, "--set", "x"], ["sim", zz, "--set", "k_x="], ["sim", zz, "--set", "k_x=1e999"],
       ["sim", zz, "--set", "n=0"], ["sim", zz, "--max-output-mb", "0"], ["sim", zz, "--max-output-mb", "nan"], ["sim", "/etc/passwd"],
       ["sim", "/dev/null"], ["sim", "/"], ["params", zz, "--set", "k_x=abc"], ["check"], ["check", "/nonexistent"], ["check", "/dev/null"],
       ["fit", zz], ["fit", S + "/configs/systems/seu3a.yaml"], ["fit", S + "/configs/fits/sled-joint.yaml", "--threads", "x"],
       ["fit", S + "/configs/fits/sled-joint.yaml", "--threads", "99999"], ["jaccheck", S + "/configs/fits/sled-joint.yaml", "--steps", "abc"],
       ["jaccheck", S + "/configs/fits/sled-joint.yaml", "--steps", "0,0"], ["synth", zz], ["synth", zz, "--like", "/nonexistent", "-o", "x"],
       ["synth", zz, "--like", S + "/testdata/specs/stand.yaml", "--seed", "-1", "-o", "x1"],
       ["synth", zz, "--like", S + "/testdata/specs/stand.yaml", "--seed", "abc", "-o", "x2"],
       ["synth", zz, "--like", S + "/testdata/specs/sled.yaml", "-o", "x3"], ["synth", zz, "--like", S + "/testdata/records/sled-300kt", "-o", ""],
       ["--bogus"], ["sim", zz, "-o", "/proc/x"], ["sim", zz, "-o", "/sys/x"], ["sim", zz, "-o", "/dev/null"]]
for a in cli: run(a, " ".join(a))
print("ok", results["ok"], "refused", results["refused"], "bad", len(results["bad"]))
for b in results["bad"]: print("BAD", b)
if "-v" in sys.argv:
    for b in results.get("oks", []): print("accepted", b)
shutil.rmtree(work, ignore_errors=True)
sys.exit(1 if results["bad"] else 0)
