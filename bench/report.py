#!/usr/bin/env python3
"""Reproduces the experiments of the thesis's chapter 6 with irkgen and writes
docs/BENCHMARKS.md, with the figures behind it as CSV in docs/benchmarks/ and the
work-precision diagrams as SVG there.

Every irkgen configuration is generated with --emit-driver, compiled with the host C
compiler (-O2) and timed by its driver's --bench mode (median of 15 batches, fastest of 3 runs); --profile
builds give the composition per phase. The SUNDIALS side is bench/sundials_sweep.cpp,
built per model by CMake (CVODES or IDAS on the same model code). Error measures as in
the thesis: the maximum relative error over the states at T (states whose reference is
exactly zero skipped), against a tight SUNDIALS reference (rtol = atol = 1e-13).

  bench/report.py [--build build] [--docs docs] [--work /tmp/irkgen-report] [--only NAME...]

NAME is one of: schemes profile precision init dae sundials output solvers.
"""
import argparse
import concurrent.futures
import csv
import hashlib
import os
import platform
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import find_step_counts  # noqa: E402  (the search for the fewest steps)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CFLAGS = ["-O2"]
ACCURACIES = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
HORIZON = {"vanderpol": 0.1, "crane": 0.1, "powerkite": 0.1, "pendulum": 1.0, "kite_dae": 1.0}
DAES = {"pendulum", "kite_dae"}
# Speed-up over CVODES / IDAS per accuracy 1e-1 .. 1e-6 (thesis Tables 6.3-6.7).
THESIS_SPEEDUP = {
    "vanderpol": [877, 624, 566, 516, 426, 311],
    "crane": [327, 160, 135, 78, 50, 36],
    "powerkite": [548, 218, 231, 117, 82, 57],
    "pendulum": [609, 232, 236, 122, 62, 48],
    "kite_dae": [444, 231, 110, 77, 47, 27],
}
# Thesis Tables 6.3-6.7: SUNDIALS's steps and time at 1e-1, and the 4th-order Gauss method's time per step (us).
THESIS_SUNDIALS_AT_1E1 = {"vanderpol": (17, 614), "crane": (11, 3928), "powerkite": (15, 8215), "pendulum": (14, 7308),
                          "kite_dae": (47, 34616)}
THESIS_GL4_PER_STEP = {"vanderpol": 0.39, "crane": 9.0, "powerkite": 38.0, "pendulum": 17.0, "kite_dae": 179.0}
THESIS_TABLE = {"vanderpol": "6.3", "crane": "6.4", "powerkite": "6.5", "pendulum": "6.6", "kite_dae": "6.7"}
# Thesis Table 6.1 (us per step on the crane) and Table 6.2 (gl4: % LU, solves, Jacobian, rest).
THESIS_PER_STEP = {"fd": [4.8, 15.7, 38.0], "ind-ad": [4.8, 23.3, 61.8], "ift": [3.0, 12.7, 33.8],
                   "ift-r": [2.2, 8.0, 21.2]}
THESIS_COMPOSITION = {"fd": [20.6, 39.6, 1.9, 37.9], "ind-ad": [16.1, 27.8, 3.7, 52.4],
                      "ift": [53.6, 27.3, 5.3, 13.9], "ift-r": [44.2, 41.9, 5.1, 8.8]}
SCHEMES = ["fd", "ind-ad", "ift", "ift-r"]


def scenarios():
    """The models' inputs from tests/support/model_scenarios.h: {model: (x0, u, p, z0)}."""
    text = open(os.path.join(ROOT, "tests", "support", "model_scenarios.h")).read()
    found = {}
    for model, body in re.findall(r'if \(model == "(\w+)"\)\s*return\s*(\{.*?\});', text, re.S):
        lists = eval(body.replace("{", "[").replace("}", "]"))  # noqa: S307 - our own header
        while len(lists) < 4:
            lists.append([])
        found[model] = lists
    return found


def driver_input(model):
    x0, u, p, z0 = SCENARIOS[model]
    return " ".join(str(v) for v in [0.0] + x0 + z0 + u + p)


def max_relative_error(x, ref):
    return max(abs(a - b) / abs(b) for a, b in zip(x, ref) if b != 0)


def mean_relative_error(a, b, rows, cols):
    """Mean over the entries of a row-major matrix, each relative to max(|b|, 1e-3 * its row's largest)."""
    total = 0.0
    for i in range(rows):
        row = b[i * cols:(i + 1) * cols]
        floor = 1e-3 * max(abs(v) for v in row) if row else 0
        for j in range(cols):
            scale = max(abs(row[j]), floor)
            total += abs(a[i * cols + j] - row[j]) / scale if scale > 0 else 0
    return total / (rows * cols)


class Build:
    """One generated integrator with its driver."""

    def __init__(self, report, model, options, cflags=None):
        self.report, self.model, self.options = report, model, list(options)
        self.cflags = cflags or CFLAGS
        key = " ".join([model] + self.options + self.cflags)
        self.dir = os.path.join(report.work, model + "_" + hashlib.sha1(key.encode()).hexdigest()[:12])
        self.exe = os.path.join(self.dir, "driver")

    def compile(self):
        if os.path.exists(self.exe):
            return self
        os.makedirs(self.dir, exist_ok=True)
        subprocess.run([self.report.irkgen, os.path.join(ROOT, "models", self.model + ".irk"), "-o", self.dir,
                        "--prefix", "b_", "--emit-driver", "--horizon", str(HORIZON[self.model]), *self.options],
                       check=True)
        sources = [os.path.join(self.dir, f) for f in ("b_integrator.c", "b_driver.c")]
        subprocess.run([self.report.cc, *self.cflags, *sources, "-lm", "-o", self.exe + ".tmp"], check=True)
        os.replace(self.exe + ".tmp", self.exe)
        return self

    def run(self, *args):
        out = subprocess.run([self.exe, *args], input=driver_input(self.model), capture_output=True, text=True).stdout
        values = {}
        for line in out.splitlines():
            key, *rest = line.split()
            values[key] = rest
        return values

    def result(self):
        v = self.run()
        if v.get("status") != ["0"]:
            return None
        return {k: [float(x) for x in v[k]] for k in ("x", "dx", "z", "dz") if k in v}

    def timing(self):
        """The driver's --bench figures with batches of about 20 ms, from the fastest of three runs (the
        machine's noise only ever adds time); measured once per build."""
        if self.dir not in self.report.timings:
            probe = float(self.run("--bench", "150")["us_per_call"][0])
            calls = min(2000000, max(150, int(15 * 20000 / max(probe, 1e-3))))
            runs = []
            for _ in range(3):
                v = self.run("--bench", str(calls))
                runs.append({k: float(x[0]) for k, x in v.items() if k != "status" and len(x) == 1})
            self.report.timings[self.dir] = min(runs, key=lambda t: t["us_per_call"])
        return self.report.timings[self.dir]


class Report:
    def __init__(self, args):
        self.args = args
        self.irkgen = os.path.join(args.build, "generator", "irkgen")
        self.cc = os.environ.get("CC", "cc")
        self.work = args.work
        self.docs = args.docs
        self.data = os.path.join(args.docs, "benchmarks")
        os.makedirs(self.work, exist_ok=True)
        os.makedirs(self.data, exist_ok=True)
        self.references = {}
        self.timings = {}  # per build directory
        self.md = []

    # --- helpers -------------------------------------------------------
    def build_all(self, builds):
        # One compile per directory: two configurations that map to the same build (the same step
        # count for two accuracies) would race on its driver.tmp.
        distinct = list({b.dir: b for b in builds}.values())
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
            list(pool.map(Build.compile, distinct))
        return builds

    def sweep(self, model, accuracies=()):
        """The tight reference ('reference' line) and the SUNDIALS rows for the accuracies."""
        exe = os.path.join(self.args.build, "bench", "sundials_sweep_" + model)
        out = subprocess.run([exe, *[str(a) for a in accuracies]], input=driver_input(model), capture_output=True,
                             text=True, check=True).stdout
        rows = []
        for line in out.splitlines():
            parts = line.split()
            if parts[0] == "reference":
                self.references[model] = [float(v) for v in parts[1:]]
            elif parts[0] == "row":
                rows.append({"accuracy": float(parts[1]), "tolerance": float(parts[2]), "steps": int(parts[3]),
                             "error": float(parts[4]), "us": float(parts[5]), "corrector": parts[6],
                             "fresh_us": float(parts[7])})
        return rows

    def reference(self, model):
        if model not in self.references:
            self.sweep(model)
        return self.references[model]

    def sweep_steps(self, model, variants, steps):
        """Per variant (label, irkgen options, CSV fields) and step count: the time per call and the state error.
        Returns the plot's series [(label, [(us, error)])] and the CSV rows (fields + [steps, us, error])."""
        builds = {(i, n): Build(self, model, options + ["--steps", str(n)])
                  for i, (_, options, _) in enumerate(variants) for n in steps}
        self.build_all(list(builds.values()))
        series, rows = [], []
        for i, (label, _, fields) in enumerate(variants):
            points = []
            for n in steps:
                b = builds[(i, n)]
                us, err = b.timing()["us_per_call"], self.state_error(b)
                points.append((us, err))
                rows.append(fields + [n, "%.4g" % us, "%.3e" % err])
            series.append((label, points))
        return series, rows

    def figure(self, model, variants, steps, name, title, header):
        """One work-precision diagram over step counts: CSV docs/benchmarks/NAME.csv and NAME.svg."""
        series, rows = self.sweep_steps(model, variants, steps)
        self.write_csv(name + ".csv", header + ["steps", "us_per_call", "state_error"], rows)
        self.plot(name + ".svg", title, "time per call [us]", "max relative state error", series)

    def state_error(self, build):
        r = build.result()
        return float("inf") if r is None else max_relative_error(r["x"], self.reference(build.model))

    def write_csv(self, name, header, rows):
        with open(os.path.join(self.data, name), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(rows)

    def table(self, header, rows):
        self.md.append("| " + " | ".join(header) + " |")
        self.md.append("|" + " --- |" * len(header))
        for r in rows:
            self.md.append("| " + " | ".join(str(c) for c in r) + " |")
        self.md.append("")

    def heading(self, title, level=2):
        self.md.append("#" * level + " " + title)
        self.md.append("")

    def text(self, *paragraphs):
        for p in paragraphs:
            self.md.append(p)
            self.md.append("")

    def plot(self, name, title, xlabel, ylabel, series):
        """series: [(label, [(x, y)...])], log-log."""
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for label, points in series:
            points = sorted(p for p in points if p[0] > 0 and p[1] > 0 and p[1] != float("inf"))
            if points:
                ax.loglog([p[0] for p in points], [p[1] for p in points], marker="o", markersize=3, label=label)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(self.data, name), format="svg", metadata={"Date": None})
        plt.close(fig)
        self.md.append("![%s](benchmarks/%s)" % (title, name))
        self.md.append("")

    # --- sections -------------------------------------------------------
    def schemes(self):
        """Table 6.1: us per step of the four sensitivity schemes on the crane."""
        methods = ["gl2", "gl4", "gl6"]
        builds = {(m, s): Build(self, "crane", ["--method", m, "--steps", "10", "--sens", s])
                  for m in methods for s in SCHEMES}
        self.build_all(list(builds.values()))
        per_step = {k: b.timing()["us_per_step"] for k, b in builds.items()}
        self.write_csv("table_6_1_schemes.csv", ["method", "scheme", "us_per_step"],
                       [[m, s, "%.4g" % per_step[(m, s)]] for m in methods for s in SCHEMES])
        self.heading("Sensitivity schemes: time per step (thesis Table 6.1)")
        self.text("The crane over 0.1 s in 10 steps, two Newton iterations per step, sensitivities "
                  "dx(T)/d(x0, u) by each scheme (`--sens`): microseconds per step, irkgen here and the "
                  "thesis's Table 6.1 in brackets.")
        rows = []
        for i, m in enumerate(methods):
            rows.append([m] + ["%.3f (%.1f)" % (per_step[(m, s)], THESIS_PER_STEP[s][i]) for s in SCHEMES])
        self.table(["method"] + SCHEMES, rows)
        order = [all(per_step[(m, "ift-r")] <= per_step[(m, s)] for s in SCHEMES) for m in methods]
        self.text("IFT-R is the fastest scheme for " + ", ".join(m for m, ok in zip(methods, order) if ok) +
                  (" (every method), as in the thesis." if all(order) else "; not for " +
                   ", ".join(m for m, ok in zip(methods, order) if not ok) + ".") +
                  " The thesis's FD is cheaper than its IND-AD; irkgen's FD repeats the step's Newton iterations "
                  "(model evaluations and solves) for each of the 10 directions, while its IND-AD iterates on "
                  "dK/dw with Jacobian products only, so here FD is the slowest scheme.")
        return per_step

    def profile(self):
        """Table 6.2: composition per phase for gl4 on the crane."""
        rows, csv_rows = [], []
        for s in SCHEMES:
            plain = Build(self, "crane", ["--method", "gl4", "--steps", "10", "--sens", s])
            prof = Build(self, "crane", ["--method", "gl4", "--steps", "10", "--sens", s, "--profile"])
            self.build_all([plain, prof])
            total = plain.timing()["us_per_step"]
            t = prof.timing()
            phases = [max(t["profile_%s_us_per_call" % p], 0.0) for p in ("lu", "solve", "jacobian", "rest")]
            share = [100 * v / sum(phases) for v in phases]
            rows.append([s] + ["%.1f %% (%.1f)" % (v, th) for v, th in zip(share, THESIS_COMPOSITION[s])] +
                        ["%.3f" % total] + ["%.3f" % (total * v / 100) for v in share])
            csv_rows.append([s] + ["%.2f" % v for v in share] + ["%.4g" % total])
        self.write_csv("table_6_2_composition.csv", ["scheme", "lu_pct", "solve_pct", "jacobian_pct", "rest_pct",
                                                     "us_per_step"], csv_rows)
        self.heading("Composition of a step per phase (thesis Table 6.2)")
        self.text("gl4 on the crane, 10 steps. A `--profile` build calls hooks around every LU factorisation, "
                  "linear solve and Jacobian evaluation; its driver accumulates the time inside each phase with "
                  "`clock_gettime` and takes the hooks' own cost out (measured on empty enter/leave pairs). The "
                  "hooks still distort a step of a few microseconds, so the table gives the shares of the profiled "
                  "call and scales them to the unprofiled time per step (the thesis's shares in brackets).")
        self.table(["scheme", "LU", "solves", "Jacobian", "rest", "us/step", "LU us", "solves us", "Jacobian us",
                    "rest us"], rows)

    def precision(self):
        """Figures 6.4/6.5: work-precision diagrams."""
        steps = [1, 2, 4, 8, 16, 32, 64]
        variants = [("%s, %d Newton" % (m, newton), ["--method", m, "--newton", str(newton)], [m, newton])
                    for m in ("gl2", "gl4", "gl6") for newton in (1, 2, 3)]
        variants.append(("erk4", ["--method", "erk4"], ["erk4", 0]))
        self.heading("Work-precision diagrams (thesis Figures 6.4 and 6.5)")
        self.text("Over 0.1 s with %s steps: time per call (with IFT-R sensitivities) against the maximum relative "
                  "state error, per order and number of Newton iterations, erk4 as reference: the crane (Fig. "
                  "6.4), Van der Pol and the kite ODE (Appendix D.1, D.2)." % ", ".join(map(str, steps)))
        for model, figure, label in (("crane", "figure_6_4_crane", "thesis Fig. 6.4"),
                                     ("vanderpol", "figure_d_1_vanderpol", "thesis Fig. D.1"),
                                     ("powerkite", "figure_d_2_kite", "thesis Fig. D.2")):
            self.figure(model, variants, steps, figure, "%s: order x Newton iterations (cf. %s)" % (model, label),
                        ["method", "newton"])

        # Figure 6.5: the kite ODE, the schemes' states and sensitivities, sensitivities against IFT.
        kite_steps = [2, 4, 8, 16, 32]
        builds = {(s, n): Build(self, "powerkite", ["--method", "gl4", "--steps", str(n), "--sens", s])
                  for s in SCHEMES for n in kite_steps}
        for n in kite_steps:
            builds[("erk4", n)] = Build(self, "powerkite", ["--method", "erk4", "--steps", str(4 * n)])
        self.build_all(list(builds.values()))
        states, sens, csv_rows = {}, {}, []
        nx, nw = 10, 13
        for n in kite_steps:
            ift = builds[("ift", n)].result()
            for s in SCHEMES + ["erk4"]:
                b = builds[(s, n)]
                r, us = b.result(), b.timing()["us_per_call"]
                err = float("inf") if r is None else max_relative_error(r["x"], self.reference("powerkite"))
                serr = float("nan") if r is None or ift is None or s == "erk4" else \
                    mean_relative_error(r["dx"], ift["dx"], nx, nw)
                states.setdefault(s, []).append((us, err))
                if s not in ("erk4", "ift"):
                    sens.setdefault(s, []).append((us, serr))
                csv_rows.append([s, n if s != "erk4" else 4 * n, "%.4g" % us, "%.3e" % err, "%.3e" % serr])
        self.write_csv("figure_6_5_kite.csv", ["scheme", "steps", "us_per_call", "state_error",
                                                 "sensitivity_error_vs_ift"], csv_rows)
        self.text("Kite ODE (`models/powerkite.irk`) over 0.1 s with gl4 and each sensitivity scheme (%s steps; "
                  "erk4 with four times as many): states against the reference, and the mean relative error of "
                  "dx/dw against IFT's at the same steps (the thesis's definition: IFT refactorises at the "
                  "converged stages, the others reuse a factorisation)." % ", ".join(map(str, kite_steps)))
        self.plot("figure_6_5_kite_states.svg", "Kite ODE: states (cf. thesis Fig. 6.5, top)", "time per call [us]",
                  "max relative state error", sorted(states.items()))
        self.plot("figure_6_5_kite_sensitivities.svg", "Kite ODE: sensitivities against IFT (cf. Fig. 6.5, bottom)",
                  "time per call [us]", "mean relative error of dx/dw", sorted(sens.items()))

    def init(self):
        """Figures 6.6 and 6.7: extra first-step iterations, warm start vs extrapolation."""
        steps = [2, 4, 8, 16, 32, 64]
        self.heading("Initialisation (thesis Figures 6.6 and 6.7)")
        variants = [("%s, %d extra" % (m, extra), ["--method", m, "--newton-init", str(extra)], [m, extra])
                    for m in ("gl2", "gl4") for extra in (0, 1, 2)]
        self.text("Crane, IFT-R, two Newton iterations per step and 0, 1 or 2 extra ones in a call's first step "
                  "(`--newton-init`); the error is the state error at T (the thesis averages over the interval).")
        self.figure("crane", variants, steps, "figure_6_6_newton_init",
                    "Crane: extra first-step iterations (cf. Fig. 6.6)", ["method", "newton_init"])
        variants = [("%s, %d Newton" % (init, newton), ["--method", "gl4", "--init", init, "--newton", str(newton)],
                     [init, newton]) for init in ("warm", "extrapolate") for newton in (1, 2)]
        self.text("gl4 IFT-R: the next step's stages from the previous ones (warm start) or extrapolated from the "
                  "collocation polynomial, with 1 and 2 Newton iterations: the crane (Fig. 6.7), Van der Pol and "
                  "the kite ODE (Appendix D.5, D.6).")
        for model, figure, label in (("crane", "figure_6_7_init", "thesis Fig. 6.7"),
                                     ("vanderpol", "figure_d_5_vanderpol_init", "thesis Fig. D.5"),
                                     ("powerkite", "figure_d_6_kite_init", "thesis Fig. D.6")):
            self.figure(model, variants, steps, figure, "%s gl4: warm start vs extrapolation (cf. %s)" % (model, label),
                        ["init", "newton"])

    def dae(self):
        """Figure 6.8: algebraic Newton iterations."""
        steps = [2, 4, 8, 16, 32]
        variants = [("gl4, %d algebraic iterations" % alg, ["--method", "gl4", "--alg-newton", str(alg)], ["gl4", alg])
                    for alg in (0, 1, 2, 3)]
        self.heading("Algebraic Newton iterations (thesis Figure 6.8)")
        self.text("Over 1 s, gl4 IFT-R, 0 to 3 Newton iterations per step on g(t_n+1, x_n+1, z) = 0 "
                  "(`--alg-newton`); the error is over the differential states at T: the pendulum (Fig. 6.8) and "
                  "the kite DAE (Appendix D.7).")
        for model, figure, label in (("pendulum", "figure_6_8_alg_newton", "thesis Fig. 6.8"),
                                     ("kite_dae", "figure_d_7_kite_dae_alg_newton", "thesis Fig. D.7")):
            self.figure(model, variants, steps, figure, "%s: algebraic iterations (cf. %s)" % (model, label),
                        ["method", "alg_newton"])

    def fewest_steps(self, model, method, accuracy, cache):
        """The fewest steps (at most 2048) whose state error reaches the accuracy (find_step_counts.py)."""
        def error(n):
            if (method, n) not in cache:
                cache[(method, n)] = self.state_error(Build(self, model, ["--method", method, "--steps", str(n)],
                                                            ["-O0"]).compile())
            return cache[(method, n)]
        return find_step_counts.fewest_steps(error, accuracy, 2048)

    def sundials(self):
        """Tables 6.3-6.7: steps and time against CVODES / IDAS with the speed-up."""
        self.heading("Against SUNDIALS (thesis Tables 6.3-6.7)")
        self.text("Per accuracy, the fewest steps of each method whose maximum relative state error at T "
                  "reaches it (found on -O0 builds, then timed at -O2), with IFT-R sensitivities of the states "
                  "(and z) by (x0, u, p) and the default iterations; and CVODES (ODEs) or IDAS (DAEs) with "
                  "forward sensitivities: the same model code (irkgen's right-hand side or residual and its dense "
                  "Jacobian; the sensitivity right-hand sides from that Jacobian), BDF, dense direct linear "
                  "solver, the solver set up once and reinitialised per solve, the loosest rtol = atol = "
                  "10^(-k/4) that reaches the accuracy, sensitivities without error control (the accuracy is "
                  "defined on the states), and the faster of the simultaneous and the staggered corrector. "
                  "Speed-up: SUNDIALS's time over the fastest irkgen integrator's, next to the thesis's. The last "
                  "column times SUNDIALS once more with a solver created, set up and freed in every solve, which "
                  "is not how a real-time user runs it; it is there because it shows where most of the gap to the "
                  "thesis's speed-ups comes from (see the discussion at the end).")
        verdicts, per_step = [], []
        for model in ("vanderpol", "crane", "powerkite", "pendulum", "kite_dae"):
            rows = self.sweep(model, ACCURACIES)
            methods = ["gl2", "gl4", "gl6", "radau5"] if model in DAES else ["erk4", "gl2", "gl4", "gl6", "radau5"]
            cache, found = {}, {}
            for m in methods:
                for a in ACCURACIES:
                    found[(m, a)] = self.fewest_steps(model, m, a, cache)
            timed = {k: Build(self, model, ["--method", k[0], "--steps", str(n)]) for k, n in found.items() if n}
            self.build_all(list(timed.values()))
            times = {k: b.timing()["us_per_call"] for k, b in timed.items()}
            table, csv_rows = [], []
            for i, (a, s) in enumerate(zip(ACCURACIES, rows)):
                cells, best = [], float("inf")
                for m in methods:
                    if (m, a) in times:
                        best = min(best, times[(m, a)])
                        cells.append("%d / %.2f" % (found[(m, a)], times[(m, a)]))
                        csv_rows.append([a, m, found[(m, a)], "%.4g" % times[(m, a)]])
                    else:
                        cells.append("-")
                speedup = s["us"] / best
                verdicts.append((model, a, speedup, THESIS_SPEEDUP[model][i]))
                csv_rows.append([a, "sundials", s["steps"], "%.4g" % s["us"], s["tolerance"], s["corrector"],
                                 "%.4g" % s["fresh_us"]])
                table.append(["%.0e" % a] + cells + ["%d / %.1f (%.0e, %s)" % (s["steps"], s["us"], s["tolerance"],
                                                                              s["corrector"]),
                                                     "**%.0f**" % speedup, "%d" % THESIS_SPEEDUP[model][i],
                                                     "%.0f / %.0f" % (s["fresh_us"], s["fresh_us"] / best)])
            self.write_csv("table_%s_sundials.csv" % THESIS_TABLE[model].replace(".", "_"),
                           ["accuracy", "method", "steps", "us_per_call", "tolerance", "corrector", "fresh_us"],
                           csv_rows)
            solver = "IDAS" if model in DAES else "CVODES"
            thesis_steps, thesis_us = THESIS_SUNDIALS_AT_1E1[model]
            gl4 = [(times[("gl4", a)] / found[("gl4", a)]) for a in ACCURACIES[2:3] if ("gl4", a) in times]
            per_step.append([model, solver, "%.1f" % (rows[0]["us"] / rows[0]["steps"]), "%.0f" % (thesis_us / thesis_steps),
                             "%.0f" % (thesis_us / thesis_steps / (rows[0]["us"] / rows[0]["steps"])),
                             "%.0f %%" % (100 * (rows[0]["fresh_us"] / rows[0]["us"] - 1)),
                             "%.2f" % gl4[0] if gl4 else "-", "%.2f" % THESIS_GL4_PER_STEP[model],
                             "%.0f" % (THESIS_GL4_PER_STEP[model] / gl4[0]) if gl4 else "-"])
            self.heading("%s over %g s (thesis Table %s)" % (model, HORIZON[model], THESIS_TABLE[model]), level=3)
            self.table(["accuracy"] + ["%s steps / us" % m for m in methods] +
                       ["%s steps / us (tolerance, corrector)" % solver, "speed-up", "thesis",
                        "%s set up per call: us / speed-up" % solver], table)
        self.heading("Per step, against the thesis", level=3)
        self.text("Where the speed-ups differ from the thesis's: SUNDIALS's time per step at 1e-1 (set up once; and "
                  "how much a solver set up per call adds), and gl4's time per step at 1e-3, each next to the "
                  "thesis's figure and the factor by which it is faster here.")
        self.table(["model", "solver", "us/step", "thesis", "faster by", "set-up per call adds", "gl4 us/step",
                    "thesis", "faster by"], per_step)
        below = [v for v in verdicts if v[2] <= v[3]]
        self.text("The bar (a speed-up above the thesis's at every row) is cleared at %d of %d rows." %
                  (len(verdicts) - len(below), len(verdicts)) +
                  ("" if not below else " Not at: " + "; ".join("%s %.0e (%.0f against %d)" % v for v in below) +
                   ". See the discussion at the end."))
        self.verdicts = verdicts

    def output(self):
        """Table 6.9: continuous output at 1 kHz (bench/bench_continuous_output)."""
        exe = os.path.join(self.args.build, "bench", "bench_continuous_output")
        out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout
        with open(os.path.join(self.data, "table_6_9_continuous_output.txt"), "w") as f:
            f.write(out)
        self.heading("Continuous output at 1 kHz (thesis Table 6.9)")
        self.text("`build/bench/bench_continuous_output` (kite DAE over 1 s, the position at 1000 points with its "
                  "sensitivities; each at the fewest steps that reach its accuracy, found while it builds), "
                  "verbatim:")
        self.md.append("```")
        self.md.extend(out.rstrip().splitlines())
        self.md.append("```")
        self.md.append("")

    def solvers(self):
        """QR vs LU."""
        rows, csv_rows = [], []
        for model, method, n in (("vanderpol", "gl4", 5), ("crane", "gl4", 10), ("crane", "gl6", 10),
                                 ("powerkite", "gl4", 10), ("pendulum", "gl4", 10), ("kite_dae", "gl4", 10),
                                 ("kite_dae", "radau5", 10)):
            lu = Build(self, model, ["--method", method, "--steps", str(n)])
            qr = Build(self, model, ["--method", method, "--steps", str(n), "--linear-solver", "qr"])
            self.build_all([lu, qr])
            tl, tq = lu.timing()["us_per_step"], qr.timing()["us_per_step"]
            rl, rq = lu.result(), qr.result()
            diff = max_relative_error(rq["x"], rl["x"]) if rl and rq else float("nan")
            rows.append([model, method, n, "%.3f" % tl, "%.3f" % tq, "%.2f" % (tq / tl), "%.1e" % diff])
            csv_rows.append([model, method, n, "%.4g" % tl, "%.4g" % tq, "%.3e" % diff])
        self.write_csv("qr_vs_lu.csv", ["model", "method", "steps", "lu_us_per_step", "qr_us_per_step",
                                        "state_difference"], csv_rows)
        self.heading("Householder QR against pivoted LU")
        self.text("`--linear-solver qr` factorises the run-time blocks of the Newton matrix by Householder "
                  "reflections (thesis 2.4.2 and C.2) instead of LU with partial pivoting; both are unrolled over "
                  "the block's structure. Microseconds per step with IFT-R sensitivities, and the largest "
                  "relative difference of the states between the two.")
        self.table(["model", "method", "steps", "LU us/step", "QR us/step", "QR / LU", "state difference"], rows)

    def structure(self):
        """--structure none against eliminate (bench/structure_report.py)."""
        out = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "structure_report.py"), "--build",
                              self.args.build, "--runs", "3"], check=True, capture_output=True, text=True).stdout
        self.heading("Structure exploitation: eliminated rows and minimum-degree order")
        self.text("Every shipped model and implicit method with `--structure none` (every block of the Newton "
                  "matrix factorised whole, the code before issue 14) and with the default `--structure "
                  "eliminate` (rows constant in their block's unknowns eliminated at generation time, the run-time "
                  "block ordered by minimum degree; docs/GENERATED_CODE.md). Printed by "
                  "`bench/structure_report.py`; the arrows read none → eliminate.")
        self.md.extend(line.replace("## ", "### ", 1) if line.startswith("## ") else line
                       for line in out.rstrip().splitlines())
        self.md.append("")

    def dirk(self):
        """esdirk4 against gl4 and radau5 at 1e-6, against ARKODE, and on the Cortex-M4F."""
        plugin = os.path.join(self.args.build, "tests", "qemu", "insn_count.so")
        wp = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "work_precision.py"), "--irkgen",
                             os.path.join(self.args.build, "generator", "irkgen"), "--rounds", "5", "--plugin", plugin,
                             "--work", self.args.work], check=True, capture_output=True, text=True).stdout
        arkode = self.bench_program("bench_arkode")
        self.heading("Diagonally implicit methods (issue 37)")
        self.text("esdirk4 (the implicit ARK4(3)6L[2]SA) with its blocks of one stage, next to gl4 and radau5: the "
                  "fewest steps that reach a state error of 1e-6 at T and the time of a call there "
                  "(`bench/work_precision.py`, which finds the step counts itself), its instructions and text on "
                  "the Cortex-M4F next to gl4, and against ARKODE's ARKStep with the same table "
                  "(`build/bench/bench_arkode`).")
        self.md.extend(wp.rstrip().splitlines())
        self.md.append("")
        self.code_block(arkode)

    def bench_program(self, target):
        """Builds build/bench/<target> and returns what it prints."""
        subprocess.run(["cmake", "--build", self.args.build, "--target", target], check=True, capture_output=True)
        return subprocess.run([os.path.join(self.args.build, "bench", target)], check=True, capture_output=True,
                              text=True).stdout

    def code_block(self, text):
        self.md.append("```")
        self.md.extend(text.rstrip().splitlines())
        self.md.append("```")
        self.md.append("")

    def adjoint(self):
        """The adjoint gradient call against the IFT-R call."""
        out = self.bench_program("bench_adjoint")
        self.heading("Adjoint sensitivities (issue 34)")
        self.text("The discrete adjoint (`--sens adjoint`: mem->adj = lambda^T dx(T)/dw in a backward sweep over the "
                  "kept factors) against the IFT-R call, which computes all of dx(T)/dw "
                  "(`build/bench/bench_adjoint`). The memory columns are `sizeof` the memory struct: the adjoint "
                  "keeps every step's factors of M and stage Jacobians, and each output point's Jacobian entries.")
        self.code_block(out)

    def hessian(self):
        """--hessian against the IFT-R and adjoint calls, natively and on the Cortex-M4F."""
        out = self.bench_program("bench_hessian")
        subprocess.run(["cmake", "--build", self.args.build], check=True, capture_output=True)  # the firmware
        target = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "hessian_target.py"), "--build",
                                 self.args.build], check=True, capture_output=True, text=True).stdout
        self.heading("Exact Hessians (issue 34)")
        self.text("`--hessian` (mem->hess = lambda^T d2x(T)/dw2, by the symmetric forward-backward scheme: the IFT-R "
                  "forward pass keeps each stage's second derivatives and argument derivatives, the adjoint sweep "
                  "adds V^T S V) against the IFT-R call and the `--sens adjoint` gradient call "
                  "(`build/bench/bench_hessian`); the last column is the Hessian's largest difference from central "
                  "differences of the IFT-R call's lambda^T dx/dw, relative to its largest entry.")
        self.code_block(out)
        self.text("On the Cortex-M4F (`bench/hessian_target.py`: the QEMU tests' firmware, single precision, 4 gl4 "
                  "steps of the crane over 0.1 s, mps2-an386): the call's instructions, the integrator's text, the "
                  "firmware's .bss (the memory struct plus the same harness arrays) and the call's stack.")
        self.md.extend(target.rstrip().splitlines())
        self.md.append("")

    def machine(self):
        cpu = "unknown CPU"
        try:
            for line in open("/proc/cpuinfo"):
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
        except OSError:
            pass
        cc = subprocess.run([self.cc, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
        return ("%s, %d cores, %s; generated code and drivers compiled with `%s %s`; SUNDIALS %s from Debian "
                "(libsundials-dev), its programs built by CMake in Release mode with the model code at -O2." %
                (cpu, os.cpu_count(), platform.platform(), cc, " ".join(CFLAGS), sundials_version()))

    def write(self):
        head = ["# Benchmarks", "",
                "What `bench/report.py` measured on this machine, reproducing the experiments of the thesis's "
                "chapter 6 (R. Quirynen 2012). Regenerate with `scripts/report.sh` (it builds what it needs and "
                "rewrites this file and `docs/benchmarks/`). Timings vary by a few percent between runs.", "",
                "**Machine:** " + self.machine(), ""]
        notes = os.path.join(ROOT, "bench", "report_notes.md")  # the hand-written discussion of the figures
        tail = [open(notes).read()] if os.path.exists(notes) else []
        with open(os.path.join(self.docs, "BENCHMARKS.md"), "w") as f:
            f.write("\n".join(head + self.md + tail).rstrip() + "\n")


def sundials_version():
    try:
        text = open("/usr/include/sundials/sundials_config.h").read()
        return re.search(r'SUNDIALS_VERSION "([^"]+)"', text).group(1)
    except (OSError, AttributeError):
        return "(version unknown)"


SCENARIOS = scenarios()
SECTIONS = ["schemes", "profile", "precision", "init", "dae", "sundials", "output", "solvers", "structure", "dirk",
            "adjoint", "hessian"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    p.add_argument("--work", default="/tmp/irkgen-report")
    p.add_argument("--only", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = p.parse_args()
    r = Report(args)
    for name in SECTIONS:
        if name in args.only:
            print("report:", name, flush=True)
            getattr(r, name)()
    r.write()


if __name__ == "__main__":
    sys.exit(main())
