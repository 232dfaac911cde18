#!/usr/bin/env python3
"""Tests of tools/section5_report.py on a synthetic run folder built here with numpy.

The synthetic run follows the paper: every claim holds on it except where a test rewrites
the CSVs to break one. The tool runs as a subprocess (/usr/bin/python3), as a user runs it.

Usage: section5_report_test.py [REPO_ROOT] [unittest options]
(REPO_ROOT defaults to the parent of this file's folder.)
"""
import csv
import json
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PYTHON = "/usr/bin/python3"
SCENARIOS = 8
RESULT_COLUMNS = ["study", "set", "level", "scenario", "design", "completed",
                  "lost_synchronism", "reached_s", "state_cost", "input_cost", "objective",
                  "msfd_coi_hz2", "msfd_bus3_hz2", "peak_coi_hz", "peak_bus3_hz",
                  "seen_freq_hz", "seen_damping", "wall_s"]
# Per design: mean objective, relative spread over the scenarios, state-cost share. The
# risk designs: a slightly higher mean, a far smaller spread, more input effort.
DELAY_DESIGNS = {"no-WADC": (500.0, 0.3, 0.9), "SG": (1.0, 0.10, 0.7),
                 "SG-Risk": (1.02, 0.02, 0.6), "VSC": (0.9, 0.10, 0.7),
                 "VSC-Risk": (0.918, 0.02, 0.6), "DC-15": (1.1, 0.05, 0.7),
                 "DC-30": (1.3, 0.05, 0.7)}


def write_csv(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rewrite_rows(path, edit):
    """Apply edit(row) -> row to every row of a CSV."""
    rows = [edit(r) for r in read_rows(path)]
    write_csv(path, list(rows[0]), [list(r.values()) for r in rows])


def result_row(study, level, scenario, design, objective, state, lost=False):
    msfd = 1e-4 * objective
    return [study, f"{study}-{level}", level, scenario, design, int(not lost), int(lost),
            "" if lost else 8.0 * objective, state, objective - state, objective, msfd,
            1.2 * msfd, 10 * msfd ** 0.5, 12 * msfd ** 0.5, 0.6, 0.1, 0.5]


def standard(rng):
    """SCENARIOS draws of mean 0 and std 1 exactly, so the designed statistics hold."""
    z = rng.standard_normal(SCENARIOS)
    return (z - z.mean()) / z.std()


def study_rows(study, levels, designs, growth, rng):
    """designs: {design: (mean, spread, state-cost share)} at level 0; the mean grows by
    `growth` per unit level."""
    rows = []
    for level in levels:
        for design, (mean, spread, share) in designs.items():
            z = standard(rng)
            for k in range(SCENARIOS):
                objective = mean * (1 + growth * level) * (1 + spread * z[k])
                rows.append(result_row(study, level, k, design, objective, share * objective))
    return rows


def tolerance_rows(rng):
    """As the paper's Fig. 10: with growing c the objective's mean rises and its spread
    falls, the state cost's mean and spread both rise."""
    rows = []
    for c, design in ((0.4, "VSC-Risk-c0.4"), (0.6, "VSC-Risk"), (0.8, "VSC-Risk-c0.8")):
        z, w = standard(rng), standard(rng)
        for k in range(SCENARIOS):
            objective = c * (1 + 0.05 / c ** 2 * z[k])  # std 0.05 / c
            state = 0.1 * c * (1 + c / 5 * w[k])
            rows.append(result_row("tolerance", c, k, design, objective, state))
    return rows


def write_results(run, rng):
    delay = study_rows("delay", (0.02, 0.06, 0.1), DELAY_DESIGNS, 5.0, rng)
    # no-WADC is unstable open loop: it loses synchronism in a few runs, which the tool
    # counts apart from the WADC designs.
    first = len(delay) - SCENARIOS * len(DELAY_DESIGNS)  # no-WADC's runs at 0.1 s
    delay[first:first + 2] = [
        result_row("delay", 0.1, k, "no-WADC", 1e9, 1e9, lost=True) for k in (0, 1)]
    write_csv(run / "results/delay.csv", RESULT_COLUMNS, delay)
    write_csv(run / "results/tolerance.csv", RESULT_COLUMNS, tolerance_rows(rng))
    write_csv(run / "results/operating_point.csv", RESULT_COLUMNS, study_rows(
        "operating_point", (1, 5, 10), {"VSC-OP": (1.0, 0.1, 0.7),
                                        "VSC-Risk-OP": (0.8, 0.02, 0.6)}, 0.1, rng))
    for name in ("packet_loss", "packet_loss_slot"):
        write_csv(run / f"results/{name}.csv", RESULT_COLUMNS, study_rows(
            name, (0.025, 0.05, 0.075, 0.1), {"VSC-PL": (1.0, 0.1, 0.7),
                                              "VSC-Risk-PL": (0.8, 0.02, 0.6)}, 4.0, rng))


def write_traces(run):
    t = np.arange(0, 10, 0.05)
    figures = {"fig4": ("VSC-Risk", "DC-15", "DC-30"), "fig5": ("h0.02", "h0.06", "h0.10"),
               "fig6": ("VSC", "VSC-Risk"), "fig7": ("SG-Risk", "VSC-Risk"),
               "fig11": ("VSC-OP", "VSC-Risk-OP"), "fig13": ("VSC-PL", "VSC-Risk-PL")}
    for fig, curves in figures.items():
        columns = [c.lower() for c in curves]
        data = [t] + [0.02 * np.exp(-(0.3 + 0.1 * i) * t) * np.sin(2 * np.pi * 0.6 * t)
                      for i in range(len(curves))]
        write_csv(run / f"traces/{fig}.csv", ["time_s"] + columns, np.column_stack(data))
        (run / f"traces/{fig}.json").write_text(json.dumps({
            "title": f"synthetic {fig}", "set": "delay-0.1", "scenario": "3",
            "signal": "bus-3 frequency deviation (Hz)", "curves": dict(zip(columns, curves))}))


def write_modes_curves_rc(run):
    modes = []
    for design, zeta in (("open-loop", -0.02), ("SG", 0.06), ("SG-Risk", 0.08),
                         ("VSC", 0.09), ("VSC-Risk", 0.11)):
        for f_hz, inter in ((0.4, 1), (0.65, 1), (1.4, 0)):
            w = 2 * np.pi * f_hz
            real = -zeta * w / np.sqrt(1 - zeta ** 2)
            modes.append([design, real, w, f_hz, zeta + (0.1 if not inter else 0), inter])
    write_csv(run / "modes.csv", ["design", "real", "imag", "freq_hz", "damping", "inter_area"],
              modes)
    header = ["evaluation", "refresh", "lambda", "L", "R0", "state_cost", "Rc",
              "gradient_norm", "seconds"]
    for design in ("SG", "SG-Risk", "VSC", "VSC-Risk"):
        e = np.arange(50)
        r0 = 0.23 * (1 + 5 * np.exp(-e / 10))
        lam = 800.0 if "Risk" in design else 0.0
        write_csv(run / f"curves/{design.lower()}.curve.csv", header, np.column_stack(
            [e, e // 20, np.full(50, lam), r0 * (1.001 if lam else 1), r0, 0.7 * r0,
             np.full(50, 1e-6), np.exp(-e / 10), 0.05 * e]))
    (run / "curves/no-wadc.json").write_text(json.dumps({"R0": 9.0e6}))
    write_csv(run / "rc.csv", ["design", "R0", "Rc", "Rc_standard_error", "c", "lambda"], [
        ["SG", 0.2320, 1.24e-6, 6e-8, "", 0], ["SG-Risk", 0.2322, 7.2e-7, 4e-8, 7.46e-7, 862],
        ["VSC", 0.2320, 1.23e-6, 6e-8, "", 0], ["VSC-Risk", 0.2321, 7.3e-7, 4e-8, 7.37e-7, 733]])


def write_dds(run):
    rows = [[d, "1", kind, 1e-4 * (1 + 0.001 * i), 0.02, 0.6, 0.1, 1]
            for d in ("VSC", "VSC-Risk") for i, kind in enumerate(("in-process", "lockstep",
                                                                   "realtime"))]
    write_csv(run / "dds.csv", ["design", "scenario", "run", "msfd_coi_hz2", "peak_bus3_hz",
                                "seen_freq_hz", "seen_damping", "completed"], rows)


def make_run(run):
    rng = np.random.default_rng(5)
    (run / "manifest.json").parent.mkdir(parents=True, exist_ok=True)
    (run / "manifest.json").write_text(json.dumps({"profile": "quick",
                                                   "scenarios_per_set": SCENARIOS}))
    write_results(run, rng)
    write_traces(run)
    write_modes_curves_rc(run)
    write_dds(run)


def run_tool(run):
    return subprocess.run([PYTHON, str(ROOT / "tools/section5_report.py"), str(run)],
                          capture_output=True, text=True, timeout=120)


def claims(run):
    return {r["id"]: r for r in read_rows(run / "claims.csv")}


class Section5Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="section5_report_test.")
        cls.base = Path(cls.tmp.name) / "base"
        make_run(cls.base)
        cls.result = run_tool(cls.base)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def copy(self, name):
        """A fresh copy of the synthetic inputs (without the tool's outputs)."""
        run = Path(self.tmp.name) / name
        shutil.copytree(self.base, run, ignore=shutil.ignore_patterns(
            "figures", "claims.csv", "report.md"))
        return run

    def test_writes_figures_and_report(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for n in range(3, 15):
            self.assertTrue((self.base / f"figures/fig{n}.png").stat().st_size > 0, n)
            self.assertTrue((self.base / f"figures/fig{n}.csv").exists(), n)
        report = (self.base / "report.md").read_text()
        self.assertIn("![fig8](figures/fig8.png)", report)
        self.assertIn("| profile | quick |", report)
        self.assertNotIn("not run (", report)
        self.assertEqual(list(self.base.glob("**/*.tmp")), [])

    def test_claims_follow_the_paper_like_data(self):
        verdicts = {k: r["holds"] for k, r in claims(self.base).items()}
        self.assertEqual(set(verdicts.values()), {"yes"}, verdicts)

    def test_lost_runs_are_counted_not_dropped(self):
        rows = [r for r in read_rows(self.base / "figures/fig8.csv")
                if r["design"] == "no-WADC" and float(r["level"]) == 0.1]
        self.assertEqual((rows[0]["lost_synchronism"], rows[0]["completed"]), ("2", "6"))
        self.assertIn("no-WADC: delay 2/", claims(self.base)["12"]["project"])

    def test_verdicts_follow_rewritten_data(self):
        run = self.copy("broken")
        # DC-15 best at 0.10 s; Rc(VSC-Risk) above its c; one VSC run lost synchronism;
        # VSC-Risk's inter-area damping 0.5 % above VSC's; no packet-loss study.
        def dc15_best(r):
            if r["design"] == "DC-15" and float(r["level"]) == 0.1:
                r["msfd_coi_hz2"] = str(float(r["msfd_coi_hz2"]) / 10)
                r["peak_bus3_hz"] = str(float(r["peak_bus3_hz"]) / 10)
            if (r["design"], r["level"], r["scenario"]) == ("VSC", "0.02", "0"):
                r["completed"], r["lost_synchronism"] = "0", "1"
            return r
        rewrite_rows(run / "results/delay.csv", dc15_best)
        rewrite_rows(run / "rc.csv", lambda r: dict(r, Rc=str(2 * float(r["c"])))
                     if r["design"] == "VSC-Risk" else r)
        rewrite_rows(run / "modes.csv", lambda r: dict(r, damping="0.0905")
                     if (r["design"], r["inter_area"]) == ("VSC-Risk", "1") else r)
        for name in ("packet_loss", "packet_loss_slot"):
            (run / f"results/{name}.csv").unlink()
        result = run_tool(run)
        self.assertEqual(result.returncode, 0, result.stderr)
        verdicts = {k: r["holds"] for k, r in claims(run).items()}
        self.assertEqual(verdicts["1"], "no")
        self.assertEqual(verdicts["7"], "no")
        self.assertEqual(verdicts["12"], "no")
        # The lost run makes VSC worse than SG at 0.02 s whatever VSC's mean objective.
        self.assertEqual(verdicts["4"], "no")
        self.assertIn("h 0.02: VSC/SG mean", claims(run)["4"]["evidence"])
        self.assertIn("(lost synchronism 1/8 vs 0/8, which decides)", claims(run)["4"]["evidence"])
        self.assertEqual(verdicts["11"], "not run")
        self.assertEqual(verdicts["6"], "no")
        self.assertIn("VSC-Risk/VSC 0.0905 vs 0.09 (equal within 1 %)",
                      claims(run)["6"]["evidence"])
        self.assertEqual(verdicts["10"], "yes")
        self.assertFalse((run / "figures/fig14.png").exists())
        self.assertIn("## Fig. 14\n\nnot run (no run of VSC-PL, VSC-Risk-PL in "
                      "results/packet_loss.csv or results/packet_loss_slot.csv)",
                      (run / "report.md").read_text())

    def test_missing_column_exits_2_naming_file_and_column(self):
        run = self.copy("missing_column")
        rewrite_rows(run / "results/delay.csv",
                     lambda r: {k: v for k, v in r.items() if k != "objective"})
        result = run_tool(run)
        self.assertEqual(result.returncode, 2)
        self.assertIn("results/delay.csv", result.stderr)
        self.assertIn("'objective'", result.stderr)
        self.assertFalse((run / "report.md").exists())

    def test_non_number_exits_2_naming_file_column_and_line(self):
        run = self.copy("non_number")
        lines = (run / "modes.csv").read_text().splitlines()
        cells = lines[3].split(",")
        cells[4] = "abc"  # the damping of the third mode
        lines[3] = ",".join(cells)
        (run / "modes.csv").write_text("\n".join(lines) + "\n")
        result = run_tool(run)
        self.assertEqual(result.returncode, 2)
        self.assertIn("modes.csv: line 4, column 'damping': 'abc' is not a number",
                      result.stderr)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        ROOT = Path(sys.argv.pop(1)).resolve()
    unittest.main()
