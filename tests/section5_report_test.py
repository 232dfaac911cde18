#!/usr/bin/env python3
"""Tests of tools/section5_report.py on a synthetic run folder built here with numpy.

The synthetic run follows the paper: every claim holds on it except where a test rewrites
the CSVs to break one. The tool runs as a subprocess (/usr/bin/python3), as a user runs it,
with --design-table pointing at a synthetic design table (the delay margins) beside the
runs; the gains are small CSVs in the run folder that its manifest.json names.

Usage: section5_report_test.py [REPO_ROOT] [unittest options]
(REPO_ROOT defaults to the parent of this file's folder.)
"""
import csv
import json
import re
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
                  "swing_peak_bus3_hz", "settling_bus3_s", "seen_freq_hz", "seen_damping",
                  "wall_s"]
# Per design: mean objective, relative spread over the scenarios, state-cost share. The
# risk designs: a slightly higher mean, a far smaller spread, more input effort.
DELAY_DESIGNS = {"no-WADC": (500.0, 0.3, 0.9), "SG": (1.0, 0.05, 0.7),
                 "SG-Risk": (1.01, 0.01, 0.6), "VSC": (0.9, 0.05, 0.7),
                 "VSC-Risk": (0.909, 0.01, 0.6), "DC-15": (1.1, 0.05, 0.7),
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


def result_row(study, level, scenario, design, objective, state, lost=False, set_name=None):
    msfd = 1e-4 * objective
    return [study, set_name or f"{study}-{level}", level, scenario, design, int(not lost),
            int(lost),
            "" if lost else 8.0 * objective, state, objective - state, objective, msfd,
            1.2 * msfd, 10 * msfd ** 0.5, 12 * msfd ** 0.5,
            "" if lost else 11 * msfd ** 0.5, "" if lost else 5.0 * objective, 0.6, 0.1, 0.5]


def standard(rng):
    """SCENARIOS draws of mean 0 and std 1 exactly, so the designed statistics hold."""
    z = rng.standard_normal(SCENARIOS)
    return (z - z.mean()) / z.std()


def study_rows(study, levels, designs, growth, rng):
    """designs: {design: (mean, spread, state-cost share)} at level 0; the mean grows by
    `growth` per unit level. Scenario k is one draw z[k] for every design and level, as
    the paired sets are."""
    rows = []
    z = standard(rng)
    for level in levels:
        for design, (mean, spread, share) in designs.items():
            for k in range(SCENARIOS):
                objective = mean * (1 + growth * level) * (1 + spread * z[k])
                rows.append(result_row(study, level, k, design, objective, share * objective))
    return rows


def tolerance_rows(rng):
    """As the paper's Fig. 10: with growing c the objective's mean rises and its spread
    falls, the state cost's mean and spread both rise."""
    rows = []
    z, w = standard(rng), standard(rng)  # paired: scenario k is one draw for every c
    for c, design in ((0.4, "VSC-Risk-c0.4"), (0.6, "VSC-Risk"), (0.8, "VSC-Risk-c0.8")):
        for k in range(SCENARIOS):
            objective = c * (1 + 0.05 / c ** 2 * z[k])  # std 0.05 / c
            state = 0.1 * c * (1 + c / 5 * w[k])
            # Every c on the scenarios of the delay set at 0.1 s, as `wadc reproduce` runs it.
            rows.append(result_row("tolerance", c, k, design, objective, state,
                                   set_name="delay-0.1"))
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
    op = study_rows("operating_point", (1, 5, 10), {"VSC-OP": (1.0, 0.1, 0.7),
                                                    "VSC-Risk-OP": (0.8, 0.02, 0.6)}, 0.1, rng)
    # VSC-OP loses synchronism where three lines are out; VSC-Risk-OP keeps it (claim 10s).
    for row in op:
        if (row[2], row[3], row[4]) == (10, OP_LOST_SCENARIO, "VSC-OP"):
            row[5:8] = [0, 1, ""]
    write_csv(run / "results/operating_point.csv", RESULT_COLUMNS, op)
    for name in ("packet_loss", "packet_loss_slot"):
        write_csv(run / f"results/{name}.csv", RESULT_COLUMNS, study_rows(
            name, (0.025, 0.05, 0.075, 0.1), {"VSC-PL": (1.0, 0.1, 0.7),
                                              "VSC-Risk-PL": (0.8, 0.02, 0.6)}, 4.0, rng))


IMPULSE_HZ = 0.05  # the exciter impulse's first sample: the same for every curve, the largest


def swing(t, amplitude, decay_per_s):
    """A decaying 0.6 Hz swing after the impulse's first sample (t = 0.05 s)."""
    y = amplitude * np.exp(-decay_per_s * t) * np.sin(2 * np.pi * 0.6 * t)
    y[1] = IMPULSE_HZ
    return y


# Fig. 4 as the paper has it: VSC-Risk the smallest swing, DC-30 above DC-15 and slower.
FIG4_SWINGS = {"VSC-Risk": (0.015, 0.5), "DC-15": (0.018, 0.4), "DC-30": (0.02, 0.3)}


def write_traces(run):
    t = np.arange(0, 10, 0.05)
    figures = {"fig4": ("VSC-Risk", "DC-15", "DC-30"), "fig5": ("h0.02", "h0.06", "h0.10"),
               "fig6": ("VSC", "VSC-Risk"), "fig7": ("SG-Risk", "VSC-Risk"),
               "fig11": ("VSC-OP", "VSC-Risk-OP"), "fig13": ("VSC-PL", "VSC-Risk-PL")}
    for fig, curves in figures.items():
        columns = [c.lower() for c in curves]
        data = [t] + [swing(t, *FIG4_SWINGS[c]) if fig == "fig4" else swing(t, 0.02, 0.3 + 0.1 * i)
                      for i, c in enumerate(curves)]
        write_csv(run / f"traces/{fig}.csv", ["time_s"] + columns, np.column_stack(data))
        (run / f"traces/{fig}.json").write_text(json.dumps({
            "title": f"synthetic {fig}", "set": "delay-0.1", "scenario": "3",
            "signal": "bus-3 frequency deviation (Hz)", "curves": dict(zip(columns, curves))}))


def write_modes_curves_rc(run):
    modes = []
    for design, zeta in (("open-loop", -0.02), ("SG", 0.06), ("SG-Risk", 0.08),
                         ("VSC", 0.09), ("VSC-Risk", 0.11)):
        # Six modes in Table III's band 0.1-2 Hz and one below and one above it.
        for f_hz, inter in ((0.05, 0), (0.4, 1), (0.65, 1), (1.1, 0), (1.2, 0), (1.4, 0),
                            (1.6, 0), (2.5, 0)):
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
        ["VSC", 0.2320, 1.23e-6, 6e-8, "", 0], ["VSC-Risk", 0.2321, 7.3e-7, 4e-8, 7.37e-7, 733],
        ["VSC-Risk-c0.4", 0.2326, 4.9e-7, 3e-8, 4.9e-7, 900],
        ["VSC-Risk-c0.8", 0.2320, 9.5e-7, 5e-8, 9.8e-7, 500],
        ["VSC-Risk-PL", 0.2322, 7.2e-7, 4e-8, 7.47e-7, 700]])


def write_dds(run):
    rows = [[d, "1", kind, 1e-4 * (1 + 0.001 * i), 0.02, 0.6, 0.1, 1]
            for d in ("VSC", "VSC-Risk") for i, kind in enumerate(("in-process", "lockstep",
                                                                   "realtime"))]
    write_csv(run / "dds.csv", ["design", "scenario", "run", "msfd_coi_hz2", "peak_bus3_hz",
                                "seen_freq_hz", "seen_damping", "completed"], rows)


# The gain file of each design (docs/reproduce.md), in the run folder's gains/.
GAIN_FILES = {"SG": "sg", "SG-Risk": "sg-risk", "VSC": "vsc", "VSC-Risk": "vsc-risk",
              "DC-15": "vsc", "DC-30": "vsc", "VSC-Risk-c0.4": "vsc-risk-c0.4",
              "VSC-Risk-c0.8": "vsc-risk-c0.8", "VSC-OP": "vsc", "VSC-Risk-OP": "vsc-risk",
              "VSC-PL": "vsc", "VSC-Risk-PL": "vsc-risk-pl"}
# Delay margins of the synthetic design table (s): linear, 6th-order envelope.
MARGINS = {"SG": (0.20, 0.22), "SG-Risk": (0.19, 0.21), "VSC": (0.20, 0.22),
           "VSC-Risk": (0.19, 0.21)}
OP_LOST_SCENARIO = 3  # the scenario of op level 10 with three lines out


def write_gains(run, rng):
    """16 x 64 SG gains, 19 x 64 VSC gains (3 VSC rows); the risk designs 10 % apart."""
    vsc = rng.standard_normal((19, 64)) * 0.05
    vsc[16:] *= 0.1
    gains = {"vsc": vsc, "sg": vsc[:16] * 1.001}
    for name, scale in (("vsc-risk", 0.9), ("vsc-risk-c0.4", 0.85), ("vsc-risk-c0.8", 0.95),
                        ("vsc-risk-pl", 0.9)):
        gains[name] = vsc * scale
    gains["sg-risk"] = gains["vsc-risk"][:16]
    for name, k in gains.items():
        (run / "gains").mkdir(parents=True, exist_ok=True)
        np.savetxt(run / f"gains/{name}.csv", k, delimiter=",")


def write_design_table(path):
    designs = [{"design": d, "gain": f"gains/{GAIN_FILES[d]}.csv", "delay_margin": {
        "linear": {"h_max_s": lin, "status": "ok"},
        "plant_envelope": {"h_max_s": env, "status": "ok"}}} for d, (lin, env) in MARGINS.items()]
    path.write_text(json.dumps({"designs": [{"design": "no WADC", "delay_margin": {
        "linear": {"h_max_s": None, "status": "unstable"}}}] + designs}))


def write_sets(run):
    """sets/<set>/index.csv of every set of the results, paired as `wadc reproduce` writes
    them: scenario k has the same seed and links' u in every set; for the operating-point
    sets the lines out (three in OP_LOST_SCENARIO of level 10, one elsewhere)."""
    names = sorted({r["set"] for f in (run / "results").glob("*.csv") for r in read_rows(f)})
    u = np.random.default_rng(3).random((SCENARIOS, 16))
    for name in names:
        rows = []
        for k in range(SCENARIOS):
            out = ""
            if name.startswith("operating_point"):
                out = "1-2-1;3-4-1;5-6-1" if (name, k) == ("operating_point-10",
                                                           OP_LOST_SCENARIO) else "1-2-1"
            rows.append([k, f"s{k:03d}.yaml", 1000 + k, out, ";".join(map(repr, u[k])), ""])
        write_csv(run / f"sets/{name}/index.csv",
                  ["scenario", "file", "seed", "branches_out", "delay_u", "excluded"], rows)


def unpair(run, name, scenarios):
    """Give `scenarios` of set `name` draws of their own (another seed and u)."""
    def own(r):
        if int(r["scenario"]) in scenarios:
            r["seed"], r["delay_u"] = str(int(r["seed"]) + 7), "0.5;" + r["delay_u"]
        return r
    rewrite_rows(run / f"sets/{name}/index.csv", own)


def make_run(run):
    rng = np.random.default_rng(5)
    (run / "manifest.json").parent.mkdir(parents=True, exist_ok=True)
    designs = {d: {"gain": f"gains/{g}.csv"} for d, g in GAIN_FILES.items()}
    designs["no-WADC"] = {"gain": "none (no WADC)"}
    (run / "manifest.json").write_text(json.dumps({"profile": "quick", "designs": designs,
                                                   "scenarios_per_set": SCENARIOS}))
    write_results(run, rng)
    write_traces(run)
    write_modes_curves_rc(run)
    write_dds(run)
    write_gains(run, rng)
    write_sets(run)


def command(run, table=None):
    return [PYTHON, str(ROOT / "tools/section5_report.py"), str(run), "--design-table",
            str(table or run.parent / "design-table.json")]


def run_tool(run, table=None):
    return subprocess.run(command(run, table), capture_output=True, text=True, timeout=120)


def run_tools(*jobs):
    """Several (run, table) at once, each to its end; their CompletedProcess-like results."""
    procs = [subprocess.Popen(command(run, table), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for run, table in jobs]
    out = []
    for proc in procs:
        stdout, stderr = proc.communicate(timeout=120)
        out.append(subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr))
    return out


def r0_spread(run, designs=("SG", "SG-Risk", "VSC", "VSC-Risk")):
    """max/min - 1 of the designs' R0 in rc.csv, as the tool writes it ('0.0862 %')."""
    r0 = [float(r["R0"]) for r in read_rows(run / "rc.csv") if r["design"] in designs]
    return f"{100 * (max(r0) / min(r0) - 1):.3g} %"


def break_for_reasons(run):
    """SG's objectives those of VSC (claim 4 fails); VSC-Risk's mean objective at 0.1 s that
    at 0.06 s (claim 5 fails); VSC-Risk-OP's MSFD 1.5 times VSC-OP's at half its input cost
    (claim 10 fails); VSC-OP loses synchronism in the scenario with three lines out
    (claim 12 fails)."""
    rows = read_rows(run / "results/delay.csv")
    vsc = {(r["level"], r["scenario"]): r for r in rows if r["design"] == "VSC"}
    for r in rows:
        if r["design"] == "SG":
            for column in ("state_cost", "input_cost", "objective"):
                r[column] = vsc[(r["level"], r["scenario"])][column]
        if r["design"] == "VSC-Risk" and r["level"] == "0.1":
            for column in ("state_cost", "input_cost", "objective"):
                r[column] = str(float(r[column]) * 1.3 / 1.5)
    write_csv(run / "results/delay.csv", list(rows[0]), [list(r.values()) for r in rows])

    def op(r):
        if r["design"] == "VSC-Risk-OP":
            r["msfd_coi_hz2"] = str(1.5 * float(r["msfd_coi_hz2"]))
            r["input_cost"] = str(0.5 * float(r["input_cost"]))
        if (r["design"], r["level"], r["scenario"]) == ("VSC-OP", "10", str(OP_LOST_SCENARIO)):
            r["completed"], r["lost_synchronism"] = "0", "1"
        return r
    rewrite_rows(run / "results/operating_point.csv", op)


def claims(run, formulation="gain-following"):
    """{id: row} of claims.csv for one formulation of the risk designs (the project's
    findings, judged once, in both)."""
    return {r["id"]: r for r in read_rows(run / "claims.csv")
            if r["formulation"] in (formulation, "all")}


def break_verdicts(run):
    """DC-15 best at 0.10 s; Rc(VSC-Risk) above its c; one VSC run lost synchronism;
    VSC-Risk's inter-area damping 0.5 % above VSC's; no packet-loss study."""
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


def break_by_noise_and_flat_training(run):
    """SG-Risk's objective VSC-Risk's times 1.02 +- 0.2 alternating by scenario: VSC-Risk's
    mean 2 % below, but the paired differences' spread puts 0 inside their CI (claim 4).
    SG's training curve flat: its final R0 its start's, however far below no-WADC's
    (claim 13)."""
    rows = read_rows(run / "results/delay.csv")
    risk = {(r["level"], r["scenario"]): float(r["objective"]) for r in rows
            if r["design"] == "VSC-Risk"}
    for r in rows:
        if r["design"] == "SG-Risk":
            r["objective"] = str(risk[(r["level"], r["scenario"])]
                                 * (1.02 + 0.2 * (-1) ** int(r["scenario"])))
    write_csv(run / "results/delay.csv", list(rows[0]), [list(r.values()) for r in rows])
    rewrite_rows(run / "curves/sg.curve.csv", lambda r: dict(r, R0="0.25"))


def break_reasons_changed(run):
    """As break_for_reasons, SG's R0 in rc.csv 8 % higher, and scenarios 0 and 5 of
    packet_loss-0.05 not paired with the other loss sets."""
    break_for_reasons(run)
    rewrite_rows(run / "rc.csv", lambda r: dict(r, R0="0.25") if r["design"] == "SG" else r)
    unpair(run, "packet_loss-0.05", (0, 5))


class Section5Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        """The synthetic run and its rewritten copies, the tool run on all at once (the
        figures take most of its time)."""
        cls.tmp = tempfile.TemporaryDirectory(prefix="section5_report_test.")
        cls.base = Path(cls.tmp.name) / "base"
        make_run(cls.base)
        write_design_table(Path(cls.tmp.name) / "design-table.json")
        cls.absent_table = Path(cls.tmp.name) / "no-such-design-table.json"
        cls.runs = {"base": cls.base}
        for name, edit in (("broken", break_verdicts), ("reasons", break_for_reasons),
                           ("noisy", break_by_noise_and_flat_training),
                           ("reasons_changed", break_reasons_changed)):
            cls.runs[name] = cls.copy(name)
            edit(cls.runs[name])
        tables = {"reasons_changed": cls.absent_table}
        cls.results = dict(zip(cls.runs, run_tools(
            *[(run, tables.get(name)) for name, run in cls.runs.items()])))
        cls.result = cls.results["base"]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    @classmethod
    def copy(cls, name):
        """A fresh copy of the synthetic inputs (without the tool's outputs)."""
        run = Path(cls.tmp.name) / name
        shutil.copytree(cls.base, run, ignore=shutil.ignore_patterns(
            "figures", "claims.csv", "report.md"))
        return run

    def test_writes_figures_and_report(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for n in range(3, 15):
            self.assertTrue((self.base / f"figures/fig{n}.png").stat().st_size > 0, n)
            self.assertTrue((self.base / f"figures/fig{n}.csv").exists(), n)
        self.assertTrue((self.base / "figures/regime-map.png").stat().st_size > 0)
        report = (self.base / "report.md").read_text()
        self.assertIn("![fig8](figures/fig8.png)", report)
        self.assertIn("![regime-map](figures/regime-map.png)", report)
        self.assertIn("Where the risk constraint pays", report)
        self.assertIn("| profile | quick |", report)
        self.assertNotIn("not run (", report)
        self.assertEqual(list(self.base.glob("**/*.tmp")), [])

    def test_claims_follow_the_paper_like_data(self):
        verdicts = {k: r["holds"] for k, r in claims(self.base).items() if r["source"] == "paper"}
        self.assertEqual(set(verdicts.values()), {"yes"}, verdicts)
        # The project's finding that no WADC run loses synchronism, apart: VSC-OP lost one.
        self.assertEqual((claims(self.base)["12"]["source"], claims(self.base)["12"]["holds"]),
                         ("project", "no"))
        # Claims 1 and 2 hold on the swings although the impulse's sample is the largest.
        self.assertIn("VSC-Risk: mean MSFD", claims(self.base)["1"]["project"])
        self.assertNotIn(f"swing peak {IMPULSE_HZ:g} Hz", claims(self.base)["1"]["project"])
        self.assertIn("## The project's own findings (not the paper's claims)",
                      (self.base / "report.md").read_text())

    def test_report_opens_with_the_summary_and_bounds_its_cells(self):
        lines = (self.base / "report.md").read_text().splitlines()
        # A title, a two-line header, then the summary: every paper claim a row in a screen.
        self.assertEqual(lines[0][:2], "# ")
        start = lines.index("## Summary")
        self.assertLessEqual(start, 5)
        end = next(i for i in range(start + 1, len(lines)) if lines[i].startswith("## "))
        self.assertLessEqual(end - start, 40)
        summary = "\n".join(lines[start:end])
        for cid, row in claims(self.base).items():
            self.assertIn(f"| {cid} | ", summary, cid)
        self.assertIn("### The project's own findings (not the paper's claims)", summary)
        # No table cell of any report over 300 characters: the long evidence is in prose.
        for name in self.runs:
            text = (self.runs[name] / "report.md").read_text()
            for line in text.splitlines():
                if line.startswith("| "):
                    for cell in re.split(r"(?<!\\)\|", line)[1:-1]:
                        self.assertLessEqual(len(cell.strip()), 300, (name, cell[:80]))
            self.assertIn("## Appendix: the claims in full", text)
        self.assertIn("### Claim 12 (the project's own finding, not the paper's): holds: no",
                      "\n".join(lines))

    def test_a_holding_difference_needs_its_ci_on_the_papers_side(self):
        run, result = self.runs["noisy"], self.results["noisy"]
        self.assertEqual(result.returncode, 0, result.stderr)
        row = claims(run)["4"]
        self.assertEqual(row["holds"], "no")
        # The failing case: at least 1 % lower, yet its paired 95 % CI straddles 0.
        number = r"([-+][0-9.e+-]+)"
        found = re.search(rf"VSC-Risk - SG-Risk: Δ {number}, CI \[{number}, {number}\] "
                          rf"\({number} %, CI", row["decisive"])
        self.assertIsNotNone(found, row["decisive"])
        low, high, percent = (float(found.group(k)) for k in (2, 3, 4))
        self.assertLess(low, 0)
        self.assertGreater(high, 0)
        self.assertLessEqual(percent, -1)

    def test_training_is_judged_against_its_start_gain(self):
        base, noisy = claims(self.base)["13"], claims(self.runs["noisy"])["13"]
        self.assertEqual((base["holds"], noisy["holds"]), ("yes", "no"))
        # The open loop of the design table is unstable: its cost is no baseline.
        self.assertIn("not a baseline: the open loop is unstable", base["evidence"])
        self.assertIn("SG 0.25 vs 0.25", noisy["evidence"])

    def test_op_msfd_on_completed_runs_and_synchronism_apart(self):
        # break_for_reasons: VSC-OP lost the scenario with three lines out at level 10,
        # VSC-Risk-OP's completed MSFD 1.5 times higher: the lost run no longer decides.
        one = claims(self.runs["reasons"])
        self.assertEqual((one["10"]["holds"], one["10s"]["holds"]), ("no", "yes"))
        self.assertIn("operating_point 10: mean +", one["10"]["evidence"])
        self.assertIn(f"(paired t, {SCENARIOS - 1} pairs)", one["10"]["evidence"])

    def test_lost_runs_are_counted_not_dropped(self):
        rows = [r for r in read_rows(self.base / "figures/fig8.csv")
                if r["design"] == "no-WADC" and float(r["level"]) == 0.1]
        self.assertEqual((rows[0]["lost_synchronism"], rows[0]["completed"]), ("2", "6"))
        self.assertIn("no-WADC: delay 2/", claims(self.base)["12"]["project"])
        self.assertIn("scenarios only VSC-OP lost: 1; only VSC-Risk-OP lost: 0",
                      claims(self.base)["10s"]["evidence"])

    def test_verdicts_follow_rewritten_data(self):
        run, result = self.runs["broken"], self.results["broken"]  # see break_verdicts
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
        self.assertEqual(claims(run)["11"]["reason"], "")  # not run: no reason
        # The lost run is in a delay set: diagnostic 6 (operating-point changes) is consulted
        # by claims 12 and 4 (the lost count decides there) and does not explain them.
        for cid in ("12", "4"):
            why = claims(run)[cid]["reason"]
            self.assertTrue(why.startswith("none of the diagnostics explains it: "), why)
            self.assertIn("(6) lost synchronism comes with the operating-point changes: WADC "
                          "lost runs: delay delay-0.02: VSC 1/8", why)
            self.assertIn("-> not met", why)
        self.assertEqual(verdicts["6"], "no")
        self.assertIn("VSC-Risk/VSC 0.0905 vs 0.09 (equal within 1 %)",
                      claims(run)["6"]["evidence"])
        self.assertEqual(verdicts["10"], "yes")
        self.assertFalse((run / "figures/fig14.png").exists())
        self.assertIn("## Fig. 14\n\nnot run (no run of VSC-PL, VSC-Risk-PL in "
                      "results/packet_loss.csv or results/packet_loss_slot.csv)",
                      (run / "report.md").read_text())

    def test_holding_claims_have_no_reason(self):
        for cid, row in claims(self.base).items():
            if row["source"] == "paper":
                self.assertEqual((row["holds"], row["reason"]), ("yes", ""), cid)
        report = (self.base / "report.md").read_text()
        self.assertIn("| id | claim | paper's figure | holds? gain-following / offline | paired Δ "
                      "with 95 % CI (gain-following) | reason (gain-following) |", report)
        section = report.split("## Why this model differs from the paper")[1].split("\n## ")[0]
        self.assertIn(f"R0 spread over SG, SG-Risk, VSC, VSC-Risk (rc.csv, max/min - 1) "
                      f"{r0_spread(self.base)}", section)
        self.assertIn("smallest delay margin 0.19 s (SG-Risk, linear; design-table.json)",
                      section)
        self.assertNotIn("not computed", section)
        # Of the paper's claims nothing fails, so only the project's claim 12 cites.
        self.assertEqual(set(re.findall(r"in the reason of ([^.]+)\.", section)),
                         {"none", "12"})

    def test_reasons_quote_their_numbers_and_follow_the_data(self):
        # Two copies broken alike (break_for_reasons); the second with SG's R0 in rc.csv
        # 8 % higher and no design table.
        first, second = self.runs["reasons"], self.runs["reasons_changed"]
        absent = self.absent_table
        for name in ("reasons", "reasons_changed"):
            self.assertEqual(self.results[name].returncode, 0, self.results[name].stderr)
        one, two = claims(first), claims(second)
        for cid in ("4", "5", "10", "12"):
            self.assertEqual((one[cid]["holds"], two[cid]["holds"]), ("no", "no"), cid)
        # Claim 4: VSC and SG equal within 1 %, the R0 spread of rc.csv explains it.
        self.assertIn("equal within 1 %", one["4"]["evidence"])
        self.assertTrue(one["4"]["reason"].startswith(
            "(1a) the designs hardly differ on their own design model: R0 spread over SG, "
            f"SG-Risk, VSC, VSC-Risk (rc.csv, max/min - 1) {r0_spread(first)}"),
            one["4"]["reason"])
        self.assertIn("Rule: R0 spread < 1 %", one["4"]["reason"])
        self.assertIn("-> met", one["4"]["reason"])
        self.assertIn("SG 0.1 %", one["4"]["reason"])  # gains' distance from VSC's
        # ... and with SG's R0 8 % higher it no longer does.
        self.assertEqual(r0_spread(second), "7.76 %")
        self.assertNotEqual(one["4"]["reason"], two["4"]["reason"])
        self.assertTrue(two["4"]["reason"].startswith("none of the diagnostics explains it: "
                                                      "(1a)"), two["4"]["reason"])
        self.assertIn("(rc.csv, max/min - 1) 7.76 %", two["4"]["reason"])
        self.assertIn("-> not met", two["4"]["reason"])
        # Claim 5: the delay margins of the design table, then its absence named.
        self.assertIn("smallest delay margin 0.19 s (SG-Risk, linear; design-table.json) = "
                      "1.9 x the largest h_max 0.1 s", one["5"]["reason"])
        self.assertIn("delay-0.02 and delay-0.1 paired (same seed and delay_u): 8 of 8 "
                      "scenarios", one["5"]["reason"])
        self.assertIn(f"(3) the test delays are well inside the designs' delay margins: not "
                      f"computed, {absent} absent", two["5"]["reason"])
        # The pairing of the sets as their index.csv files say, two scenarios unpaired.
        report = (second / "report.md").read_text()
        self.assertIn("packet_loss-0.025 and packet_loss-0.05 paired (same seed and delay_u): "
                      "6 of 8 scenarios", report)
        self.assertIn("packet_loss-0.075 and packet_loss-0.1 paired (same seed and delay_u): "
                      "8 of 8 scenarios", report)
        # Claim evidence: paired differences with their interval and its method.
        self.assertRegex(one["4"]["evidence"], r"Δ [-+][0-9.e+-]+, 95 % CI \[[-+][0-9.e+-]+, "
                         r"[-+][0-9.e+-]+\] \(paired t, 8 pairs\)")
        self.assertIn("(bootstrap, 8 pairs)", one["3"]["evidence"])
        # Claim 10: the risk design's costs and Rc's reduction against VSC-OP's.
        rc = {r["design"]: float(r["Rc"]) for r in read_rows(first / "rc.csv")}
        reduction = f"{100 * (rc['VSC-Risk'] / rc['VSC'] - 1):+.3g} %"
        self.assertIn("(5b) the risk design trades frequency deviation", one["10"]["reason"])
        self.assertIn(f"Rc(VSC-Risk)/Rc(VSC) - 1 = {reduction} (rc.csv)", one["10"]["reason"])
        self.assertIn("operating_point 1: MSFD mean +20 %", one["10"]["reason"])
        # Claim 12: the lost run is the one with three lines out.
        self.assertIn("(6) lost synchronism comes with the operating-point changes: WADC lost "
                      "runs: operating_point operating_point-10: VSC-OP 1/8", one["12"]["reason"])
        self.assertIn("lost mean 3 over 1 runs, completed mean 1.043 over 47 runs; lost/runs "
                      "by lines out: 1 out 0/46, 3 out 1/2", one["12"]["reason"])
        self.assertIn("-> met", one["12"]["reason"])
        # The report gathers the diagnostics and names the claims citing them.
        section = (first / "report.md").read_text().split(
            "## Why this model differs from the paper\n")[1].split("\n## ")[0]
        self.assertIn("- **(1a) the designs hardly differ on their own design model** — may "
                      "explain claims 3, 4, 6, 8; in the reason of 3, 4. Rule: R0 spread < 1 %",
                      section)
        self.assertIn("may explain claims 10s, 12; in the reason of 12. Rule: every WADC run "
                      "that lost synchronism", section)
        self.assertIn("Of the 5 claims that do not hold, ", section)

    def test_malformed_gain_exits_2_naming_file_column_and_line(self):
        run = self.copy("bad_gain")
        lines = (run / "gains/vsc.csv").read_text().splitlines()
        lines[1] = "0.1,abc," + lines[1].split(",", 2)[2]
        (run / "gains/vsc.csv").write_text("\n".join(lines) + "\n")
        result = run_tool(run)
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"{run / 'gains/vsc.csv'}: line 2, column 2: 'abc' is not a number",
                      result.stderr)
        self.assertFalse((run / "report.md").exists())

    def test_deviations_box_links_each_entry_to_an_existing_heading(self):
        lines = (self.base / "report.md").read_text().splitlines()
        start = lines.index("## Where this project departs from the paper")
        self.assertLess(start, 60)  # a reader sees it without scrolling past line 60
        entries = []
        for line in lines[start + 2:]:
            if not line.startswith("- "):
                break
            entries.append(line)
        self.assertGreaterEqual(len(entries), 6)
        for entry in entries:
            links = re.findall(r"\]\(([^)#]+)#([^)]+)\)", entry)
            self.assertEqual(len(links), 1, entry)
            target = (self.base / links[0][0]).resolve()
            self.assertTrue(target.is_file(), entry)
            self.assertIn(links[0][1], heading_anchors(target), entry)

    def test_table3_shows_five_modes_of_the_band_and_the_csv_all(self):
        lines = (self.base / "report.md").read_text().splitlines()
        start = lines.index("## Table III: modes and damping ratios")
        end = next(i for i in range(start + 1, len(lines)) if lines[i].startswith("## "))
        rows = [line for line in lines[start:end] if line.startswith("| ")][1:]
        modes = read_rows(self.base / "modes.csv")
        self.assertEqual(len(rows), len({m["design"] for m in modes}))
        for row in rows:
            design, *cells = [c.strip() for c in row.strip("|").split("|")]
            shown = [float(c.split(" Hz")[0]) for c in cells if c]
            # The five lowest of the six modes in 0.1-2 Hz that modes.csv gives each design.
            self.assertEqual(shown, [0.4, 0.65, 1.1, 1.2, 1.4], design)
        self.assertIn("[table3-full.csv](table3-full.csv)", "\n".join(lines[start:end]))
        full = read_rows(self.base / "table3-full.csv")
        key = ("design", "real", "imag", "freq_hz", "damping")
        self.assertEqual(sorted(tuple(float(r[k]) if k != "design" else r[k] for k in key)
                                for r in full),
                         sorted(tuple(float(r[k]) if k != "design" else r[k] for k in key)
                                for r in modes))
        self.assertEqual(sum(int(r["in_table3"]) for r in full), 5 * len(rows))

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


def heading_anchors(path):
    """The anchors GitHub gives a markdown file's headings: lower case, punctuation but
    '-' dropped, spaces as '-'."""
    anchors = set()
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            title = line.lstrip("#").strip().lower()
            anchors.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return anchors


def section5_module(name):
    """A module of tools/section5, imported, for its functions of one job."""
    sys.path.insert(0, str(ROOT / "tools"))
    return __import__(f"section5.{name}", fromlist=[name])


class RegimeMap(unittest.TestCase):
    """Paired Δ(risk - neutral) of the regime map against what the pairing fixes."""
    LEVELS = (0.1, 0.3)
    BETTER = 0.04  # the risk design: 4 % of the neutral's mean objective below it everywhere

    def delay_study(self, neutral_lost=()):
        """VSC and VSC-Risk at LEVELS on SCENARIOS paired scenarios; the neutral loses
        synchronism on the scenarios neutral_lost at the highest level."""
        inputs = section5_module("inputs")
        neutral = 1.0 + 0.3 * standard(np.random.default_rng(3))  # mean 1, any spread
        rows = []
        for level in self.LEVELS:
            for design, values in (("VSC", neutral), ("VSC-Risk", neutral - self.BETTER)):
                for k, value in enumerate(values):
                    lost = design == "VSC" and level == self.LEVELS[-1] and k in neutral_lost
                    rows.append({"level": level, "design": design, "scenario": f"s{k:03d}",
                                 "completed": not lost, "lost_synchronism": lost,
                                 "objective": value, "msfd_coi_hz2": 1e-4 * value})
        return inputs.Study("delay", rows)

    def test_a_uniformly_better_design_has_a_zero_width_interval(self):
        regime = section5_module("regime")
        delay = self.delay_study()
        for metric, stat, expected_pct in (("objective", "mean", -100 * self.BETTER),
                                           ("objective", "std", 0.0),
                                           ("objective", "max", None),
                                           ("lost", "rate", 0.0)):
            row = regime.delta_row(delay, 0.1, "VSC-Risk", "VSC", metric, stat)
            neutral = row[6]
            if expected_pct is None:  # the same scenario is the max of both
                expected_pct = -100 * self.BETTER / neutral
            relative, low, high = row[12:15]
            self.assertAlmostEqual(relative, expected_pct, places=9, msg=(metric, stat))
            self.assertAlmostEqual(low, relative, places=9, msg=(metric, stat))
            self.assertAlmostEqual(high, relative, places=9, msg=(metric, stat))

    def test_lost_runs_count_in_the_rate_not_the_statistics(self):
        regime = section5_module("regime")
        delay = self.delay_study(neutral_lost=(0, 1))
        rate = regime.delta_row(delay, 0.3, "VSC-Risk", "VSC", "lost", "rate")
        self.assertAlmostEqual(rate[7], -2 / SCENARIOS)
        self.assertEqual(rate[10], SCENARIOS)
        mean = regime.delta_row(delay, 0.3, "VSC-Risk", "VSC", "objective", "mean")
        self.assertEqual(mean[10], SCENARIOS - 2)     # the pairs both completed
        self.assertAlmostEqual(mean[7], -self.BETTER)  # the same shift on each of them

    def test_the_paragraph_says_where_it_pays_and_what_is_absent(self):
        regime = section5_module("regime")
        delay = self.delay_study()
        rows = {name: regime.formulation_rows(delay, pairs)
                for name, pairs in regime.present(delay).items()}
        self.assertEqual(list(rows), ["gain-following statistics"])
        text = regime.paragraph(rows, delay.levels())
        self.assertIn("VSC-Risk against VSC pays on mean objective at h_max 0.1, 0.3 s "
                      f"(largest at 0.1 s: {-100 * self.BETTER:+.1f} %", text)
        self.assertIn("it costs nowhere", text)
        self.assertIn("Not in this run: offline statistics", text)


class TraceFigure(unittest.TestCase):
    """The trace figures' y-range and difference panel."""

    def test_first_sample_does_not_set_the_y_range(self):
        sys.path.insert(0, str(ROOT / "tools"))
        from section5 import figures
        t = np.arange(0, 10, 0.01)
        y = 0.02 * np.exp(-0.3 * t) * np.sin(2 * np.pi * 0.6 * t)
        late = y[t >= 0.1]
        y[1] = 100 * np.max(np.abs(late))  # the impulse's first sample
        fig, ax = figures.plt.subplots()
        bottom, top = figures.trace_panel(ax, t, {"a": y, "b": 0.5 * y})
        self.assertEqual(ax.get_ylim(), (bottom, top))
        self.assertLessEqual(bottom, late.min())
        self.assertGreaterEqual(top, late.max())
        # A margin, not the spike: the range is within 1.5 times the swings' span.
        self.assertLess(top - bottom, 1.5 * (late.max() - late.min()))
        figures.plt.close(fig)

    def test_difference_panel_is_the_named_minuend_less_the_subtrahend(self):
        sys.path.insert(0, str(ROOT / "tools"))
        from section5 import figures
        data = {"vsc": np.array([1.0, 2.0, 4.0]), "vsc-risk": np.array([0.5, 3.0, 4.0])}
        diff = figures.trace_differences("fig6", list(data), data)
        self.assertEqual(list(diff), ["VSC-Risk - VSC"])
        np.testing.assert_array_equal(diff["VSC-Risk - VSC"], [-0.5, 1.0, 0.0])


class ConvergenceFigure(unittest.TestCase):
    def test_convergence_is_the_distance_to_the_final_r0(self):
        sys.path.insert(0, str(ROOT / "tools"))
        from section5 import figures
        r0 = np.array([1.0, 50.0, 0.5, 0.19, 0.2])  # a trial above the top, one below final
        fig, ax = figures.plt.subplots()
        drawn = figures.convergence_panel(ax, np.arange(5), r0, 10.0, "C0", "SG")
        # The trial above the top and the final evaluation (distance 0) are left out.
        np.testing.assert_allclose(sorted(drawn), [0.01, 0.3, 0.8])
        self.assertEqual([line.get_label() for line in ax.lines],
                         ["SG: above final", "SG: below final"])
        figures.plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        ROOT = Path(sys.argv.pop(1)).resolve()
    unittest.main()
