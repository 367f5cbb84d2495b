#!/usr/bin/env python3
"""The Newton robustness and error-estimate table of docs/ROBUSTNESS.md (issue 16).

For each problem of the stiff suite (bench/stiff/, public problems with published reference
solutions where the literature gives them) and the shipped models, and for gl4 and radau5:
finds the sufficient step count N* (the fewest of a doubling sequence at which the integrator
with --newton 8 is accurate to 1e-3 relative), then runs N*/16 .. 2 N* steps with the default
Newton options and --error-estimate --rtol 1e-3 --atol 1e-6, and with --newton 8 beside them.
Every run is generated, compiled natively at -O1 with its driver, and run once.

Columns: steps, status (5 = STATUS_NEWTON, 6 = STATUS_INACCURATE), relative error at T
(max_r |x_r - ref_r| / (|ref_r| + atol/rtol), over x and z), steps recovered, largest theta,
mem->error_estimate, the true error in the estimate's units (max_r |x_r - ref_r| / (atol +
rtol |ref_r|)), and status and error of --newton 8. Then the issue's targets (a)-(c) counted.

  bench/robustness.py --irkgen build/generator/irkgen [--problems orego hires] [--jobs 2]
"""
import argparse
import concurrent.futures
import math
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ATOL, RTOL = 1e-6, 1e-3
ROUNDING = 1e-13  # relative: the reference runs agree with the published values to about this

# name: model, horizon, driver input (t0, x0, [z0,] u, p), reference x(T) [and z(T)] or None
# (computed by radau5 with `reference_steps` steps, 8 Newton iterations), its source, first N.
PROBLEMS = {
    "orego": dict(model="bench/stiff/orego.irk", horizon=360, input="0 1 2 3", start=1000,
                  ref=[1.000814870318523, 1228.178521549917, 132.0554942846706],
                  source="Hairer and Wanner II, IV.10 (OREGO)"),
    "rober": dict(model="bench/stiff/rober.irk", horizon=40, input="0 1 0 0", start=8,
                  ref=[0.7158270687193267, 9.185534764557270e-06, 0.2841637457458814],
                  source="Hairer and Wanner II, IV.10 (ROBER); IVP test set"),
    "rober_dae": dict(model="bench/stiff/rober_dae.irk", horizon=40, input="0 1 0 0", start=8,
                      ref=[0.7158270687193267, 9.185534764557270e-06, 0.2841637457458814],
                      source="as rober: y3 algebraic"),
    "hires": dict(model="bench/stiff/hires.irk", horizon=321.8122, input="0 1 0 0 0 0 0 0 0.0057", start=8,
                  ref=[0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
                       0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
                       0.2849998395185769e-2, 0.2850001604814231e-2],
                  source="IVP test set (HIRES)"),
    "vdpol": dict(model="bench/stiff/vdpol.irk", horizon=2, input="0 2 -0.66", start=16, ref=None,
                  reference_steps=100000, source="Hairer and Wanner II, IV.10 (VDPOL), eps = 1e-3"),
    "vdpol_dae": dict(model="bench/stiff/vdpol_dae.irk", horizon=2, input="0 2 -0.66 0", start=16, ref=None,
                      reference_steps=100000, source="vdpol as a circuit DAE"),
    "vanderpol": dict(model="models/vanderpol.irk", horizon=2, input="0 2 0", start=8, ref=None,
                      reference_steps=20000, source="thesis 6.1.1, eps = 0.01"),
    "crane": dict(model="models/crane.irk", horizon=1, input="0 0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3 0 0",
                  start=1, ref=None, reference_steps=2000, source="thesis 6.1.2"),
    "pendulum": dict(model="models/pendulum.irk", horizon=1,
                     input="0 1 -5 1 0.1 -0.5 0.1 -1.5 -0.3 -0.3 -3 19 0", start=1, ref=None,
                     reference_steps=2000, source="thesis 6.2.1 (DAE)"),
    "kite_dae": dict(model="models/kite_dae.irk", horizon=1,
                     input="0 43.30127018922193 0 25 0 10 0 50 0 0 0.8 0 0.4 0 0 0.8", start=1, ref=None,
                     reference_steps=2000, source="thesis 6.2.2 (DAE)"),
}


def run(args, problem, method, steps, options):
    """Status, the newton line, the error estimate and x(T) (with z) of one generated integrator."""
    p = PROBLEMS[problem]
    d = tempfile.mkdtemp(prefix="robust_", dir=args.work)
    gen = subprocess.run([args.irkgen, os.path.join(ROOT, p["model"]), "-o", d, "--prefix", "r_", "--emit-driver",
                          "--method", method, "--steps", str(steps), "--horizon", repr(p["horizon"]),
                          "--sens", "none", *options], capture_output=True, text=True)
    if gen.returncode != 0:
        return dict(status="gen", error=gen.stderr.strip())
    subprocess.run("cc -O1 {0}/*.c -lm -o {0}/driver".format(d), shell=True, check=True)
    out = subprocess.run(os.path.join(d, "driver"), input=p["input"], capture_output=True, text=True).stdout
    r = dict(status=None, x=None, recovered=0, theta=0.0, estimate=None)
    values = []
    for line in out.splitlines():
        f = line.split()
        if f[0] == "status":
            r["status"] = int(f[1])
        elif f[0] == "newton":
            r["recovered"], r["theta"] = int(f[2]), math.sqrt(float(f[3]))
        elif f[0] == "error_estimate":
            r["estimate"] = float(f[1])
        elif f[0] in ("x", "z"):
            values += [float(v) for v in f[1:]]
    r["x"] = values or None
    subprocess.run(["rm", "-rf", d])
    return r


def errors(x, ref):
    """Relative error (max |e| / (|ref| + atol/rtol)) and the error in units of atol + rtol |ref|."""
    if x is None:
        return math.inf, math.inf
    rel = max(abs(a - b) / (abs(b) + ATOL / RTOL) for a, b in zip(x, ref))
    return rel, rel / RTOL


def reference(args, name):
    p = PROBLEMS[name]
    if p["ref"] is not None:
        return p["ref"]
    r = run(args, name, "radau5", p["reference_steps"], ["--newton", "8", "--newton-recover", "20"])
    assert r["status"] == 0, (name, r)
    return r["x"]


WELL_ITERATED = ["--newton", "8", "--newton-recover", "8"]
DEFAULT = ["--error-estimate", "--rtol", str(RTOL), "--atol", str(ATOL)]


def study(args, pool, name, method):
    ref = reference(args, name)
    n = PROBLEMS[name]["start"]
    while n <= args.max_steps:
        r = run(args, name, method, n, WELL_ITERATED)
        if r["status"] == 0 and errors(r["x"], ref)[0] <= 1e-3:
            break
        n *= 2
    if n > args.max_steps:
        return n, []
    counts = sorted({max(1, (n * k) // 16) for k in (1, 2, 4, 8, 16, 32)})
    jobs = [(c, pool.submit(run, args, name, method, c, DEFAULT), pool.submit(run, args, name, method, c,
                                                                                   WELL_ITERATED))
            for c in counts]
    rows = []
    for c, default, well in jobs:
        d, w = default.result(), well.result()
        rel, scaled = errors(d["x"], ref)
        rows.append(dict(steps=c, status=d["status"], rel=rel, scaled=scaled, recovered=d["recovered"],
                         theta=d["theta"], estimate=d["estimate"], n8_status=w["status"],
                         n8_rel=errors(w["x"], ref)[0]))
    return n, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--irkgen", required=True)
    ap.add_argument("--problems", nargs="+", default=list(PROBLEMS))
    ap.add_argument("--methods", nargs="+", default=["gl4", "radau5"])
    ap.add_argument("--max-steps", type=int, default=200000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", default=tempfile.gettempdir())
    ap.add_argument("--options", default="", help="irkgen options added to the default runs, e.g. "
                    "'--newton-recover 0' for the behaviour before the recovery")
    args = ap.parse_args()
    DEFAULT.extend(args.options.split())
    fmt = lambda v: "-" if v is None else ("inf" if v == math.inf else "%.1e" % v)
    a_bad = b_total = b_good = c_total = c_bad = 0
    print("| problem | method | N* | steps | status | rel. error | recovered | max theta | estimate | true "
          "(units) | --newton 8 status, error |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for name in args.problems:
            for method in args.methods:
                n, rows = study(args, pool, name, method)
                if not rows:
                    print("| %s | %s | > %d | | | | | | | | |" % (name, method, args.max_steps), flush=True)
                for r in rows:
                    print("| %s | %s | %d | %d | %s | %s | %d | %.2g | %s | %s | %s, %s |" % (
                        name, method, n, r["steps"], r["status"], fmt(r["rel"]), r["recovered"], r["theta"],
                        fmt(r["estimate"]), fmt(r["scaled"]), r["n8_status"], fmt(r["n8_rel"])), flush=True)
                    newton_failed = r["status"] not in (0, 6)
                    if r["n8_status"] == 0 and r["n8_rel"] <= 1e-3 and newton_failed:
                        a_bad += 1
                    if r["status"] in (0, 6) and r["rel"] > 100 * ROUNDING and r["estimate"] is not None:
                        b_total += 1
                        b_good += r["scaled"] / 10 <= r["estimate"] <= r["scaled"] * 10
                    if r["rel"] > 0.1:
                        c_total += 1
                        c_bad += r["status"] == 0 and (r["estimate"] or 0) <= 1
    print()
    print("(a) runs with a nonzero Newton status where --newton 8 is accurate to 1e-3: %d" % a_bad)
    print("(b) estimate within a factor of 10 of the true error: %d of %d runs (%.0f %%)" % (
        b_good, b_total, 100.0 * b_good / max(b_total, 1)))
    print("(c) runs with a relative error above 0.1 and status 0 with an estimate of at most 1: %d of %d" % (
        c_bad, c_total))


if __name__ == "__main__":
    main()
