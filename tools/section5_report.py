#!/usr/bin/python3
"""Section V of the paper (numerical tests) from the CSVs of a `wadc reproduce` run.

Usage: tools/section5_report.py RUN_DIR [--design-table FILE]

Reads in RUN_DIR (every input may be absent; what depends on it then says "not run"):
  manifest.json                   the run's settings, printed at the top of the report
  results/<study>.csv             one row per (scenario, design) of the studies delay,
                                  tolerance, operating_point, packet_loss, packet_loss_slot
  traces/<fig>.csv + .json        bus-3 frequency deviation of Figs. 4-7, 11 and 13
  modes.csv                       closed-loop modes in [0.1, 2] Hz per design (Table III)
  curves/<design>.curve.csv       training curves of SG, SG-Risk, VSC, VSC-Risk (Fig. 3),
  curves/no-wadc.json             and the no-WADC cost drawn as their baseline
  rc.csv                          each design's R0, Rc +- its standard error, c and lambda
  dds.csv                         scenarios rerun in-process, lockstep and realtime
  sets/<set>/index.csv            each scenario's draws: its disturbance seed, the links' u
                                  (delay_u) and the lines out (branches_out), ';'-separated;
                                  the sets share them scenario by scenario, so every
                                  comparison is a paired difference with a 95 % CI
and outside RUN_DIR, for the diagnostics of the claims that do not hold:
  the gain files manifest.json names ("designs" -> <design> -> "gain"): comma-separated
      numbers, no header, one row per control input (a relative path is taken from RUN_DIR,
      then from the repository root)
  scenarios/gains/design-table.json of the repository this file is in (the repository root
      is Path(__file__).resolve().parents[1]): the designs' delay margins; --design-table
      FILE reads another (the tests' synthetic one)
Writes, each file atomically (a temporary name in the same folder, then os.replace):
  figures/figN.png, figures/figN.csv   Figs. 3-14 and the data of each as plotted
  claims.csv                      id,source,claim,paper,project,holds,evidence,reason,
                                  decisive,reason_line: the paper's claims (source "paper")
                                  and the project's own findings ("project") judged on this
                                  run's numbers by the rule each one states; reason, for a
                                  claim that does not hold, the diagnostics that explain it
                                  (empty when it holds or was not run); decisive, the
                                  comparison that fails (else the first) with its paired CI;
                                  reason_line, the reason in a line
  report.md                       a title, a two-line header, the summary table (the
                                  paper's claims, then the project's findings apart), the
                                  settings, why this model differs from the paper (the
                                  diagnostics, each a computed number and its rule),
                                  figures, Table III, Rc, the DDS runs, and an appendix
                                  with every claim in full; no table cell over 300
                                  characters
Every number in the outputs is computed from the inputs. Runs that lost synchronism are
counted and shown (in the box plots' labels, the bands' legends, the claims), never dropped.
A malformed input (missing column, a non-number, in a gain file or the design table too)
stops the tool with the file, column and line named, exit status 2. An absent input is no
error: a diagnostic that needs it says which file is missing.
"""
import argparse
import csv
import functools
import io
import json
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]  # the repository this tool is in
DESIGN_TABLE = ROOT / "scenarios/gains/design-table.json"
STUDIES = ("delay", "tolerance", "operating_point", "packet_loss", "packet_loss_slot")
TRAINED = ("SG", "SG-Risk", "VSC", "VSC-Risk")
DESIGN_ORDER = ("no-WADC", "SG", "SG-Risk", "VSC", "VSC-Risk", "DC-15", "DC-30",
                "VSC-Risk-c0.4", "VSC-Risk-c0.8", "VSC-OP", "VSC-Risk-OP", "VSC-PL",
                "VSC-Risk-PL")
DDS_RUNS = ("in-process", "lockstep", "realtime")
LEVEL_AXIS = {"delay": "maximum delay h_max (s)", "tolerance": "c / Rc(VSC)",
              "operating_point": "VSC injection perturbation (%)",
              "packet_loss": "packet-loss probability p",
              "packet_loss_slot": "packet-loss probability p"}
# Which loss model each packet-loss study is (core/experiments/test_sets.hpp), for the
# legend of Fig. 14.
LOSS_MODEL = {"packet_loss": "link model: each link's packet lost per step",
              "packet_loss_slot": "slot model (Sec. V-D): one draw per step"}
METRIC_LABEL = {"objective": "LQR objective", "state_cost": "state cost",
                "msfd_coi_hz2": "MSFD, COI frequency (Hz²)",
                "peak_bus3_hz": "peak bus-3 deviation (Hz)"}

# Relative differences below NOISE are 'equal within 1 %': no claim of "smaller" or
# "larger" rests on them. SLIGHT bounds the paper's "slightly increased" mean.
NOISE = 0.01
EQUAL = "equal within 1 %"  # change()'s words for a difference below NOISE
SLIGHT = 0.05

# Cell kinds: text, 0/1, an integer, a finite number, a number that may be nan/inf or
# empty (-> nan).
STR, BOOL, INT, NUM, VALUE = "text", "0/1", "integer", "number", "number or empty"
RESULT_SCHEMA = {"study": STR, "set": STR, "level": NUM, "scenario": STR, "design": STR,
                 "completed": BOOL, "lost_synchronism": BOOL, "reached_s": VALUE,
                 "state_cost": VALUE, "input_cost": VALUE, "objective": VALUE,
                 "msfd_coi_hz2": VALUE, "msfd_bus3_hz2": VALUE, "peak_coi_hz": VALUE,
                 "peak_bus3_hz": VALUE, "seen_freq_hz": VALUE, "seen_damping": VALUE,
                 "wall_s": VALUE}
# A completed run has all of these; a run that lost synchronism may not.
COMPLETED_NEEDS = ("state_cost", "input_cost", "objective", "msfd_coi_hz2",
                   "msfd_bus3_hz2", "peak_coi_hz", "peak_bus3_hz")
MODES_SCHEMA = {"design": STR, "real": NUM, "imag": NUM, "freq_hz": NUM, "damping": NUM,
                "inter_area": BOOL}
CURVE_SCHEMA = {"evaluation": INT, "refresh": INT, "lambda": VALUE, "L": VALUE, "R0": VALUE,
                "state_cost": VALUE, "Rc": VALUE, "gradient_norm": VALUE, "seconds": VALUE}
RC_SCHEMA = {"design": STR, "R0": VALUE, "Rc": VALUE, "Rc_standard_error": VALUE,
             "c": VALUE, "lambda": VALUE}
DDS_SCHEMA = {"design": STR, "scenario": STR, "run": STR, "msfd_coi_hz2": VALUE,
              "peak_bus3_hz": VALUE, "seen_freq_hz": VALUE, "seen_damping": VALUE,
              "completed": BOOL}


class InputError(Exception):
    """A malformed input file; the message names the file, column and line (a file of
    the run folder by its path in the folder, any other by its full path: external)."""

    def __init__(self, message, external=False):
        super().__init__(message)
        self.external = external


class NotRun(Exception):
    """The inputs a figure or claim needs are absent; the message says which."""


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------

def parse_cell(text, kind, where):
    if text is None:
        raise InputError(f"{where}: missing value (the row is short)")
    if kind == STR:
        return text
    if kind == BOOL:
        if text not in ("0", "1"):
            raise InputError(f"{where}: '{text}' is not 0 or 1")
        return text == "1"
    if text == "" and kind == VALUE:
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{where}: '{text}' is not a number") from None
    if kind in (NUM, INT) and not math.isfinite(value):
        raise InputError(f"{where}: '{text}' is not a finite number")
    if kind == INT:
        if not value.is_integer():
            raise InputError(f"{where}: '{text}' is not an integer")
        return int(value)
    return value


@dataclass
class Table:
    columns: list  # header order
    rows: list     # dicts column -> parsed value, each with its file line in "_line"


def read_csv(run, rel, schema, others=None):
    """RUN/rel parsed by schema (column -> kind), or None when the file is absent.

    `others`: the kind of the columns not in schema (None: they are ignored)."""
    path = run / rel
    if not path.exists():
        return None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader, [])]
        if not header:
            raise InputError(f"{rel}: empty file, no header row")
        missing = [c for c in schema if c not in header]
        if missing:
            raise InputError(f"{rel}: missing column {', '.join(repr(c) for c in missing)} "
                             f"(header: {','.join(header)})")
        kinds = dict(schema)
        if others is not None:
            kinds.update({c: others for c in header if c not in schema})
        index = {c: header.index(c) for c in kinds}
        rows = []
        for cells in reader:
            if not any(c.strip() for c in cells):
                continue
            line = reader.line_num
            row = {"_line": line}
            for column, kind in kinds.items():
                i = index[column]
                text = cells[i].strip() if i < len(cells) else None
                row[column] = parse_cell(text, kind, f"{rel}: line {line}, column '{column}'")
            rows.append(row)
    if not rows:
        raise InputError(f"{rel}: a header and no data rows")
    return Table([c for c in header if c in kinds], rows)


def read_json(run, rel):
    """RUN/rel's JSON object, or None when the file is absent."""
    path = run / rel
    if not path.exists():
        return None
    try:
        value = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise InputError(f"{rel}: not valid JSON ({e})") from None
    if not isinstance(value, dict):
        raise InputError(f"{rel}: not a JSON object")
    return value


def check_results(rel, table):
    """A completed run has its costs and kept synchronism; a (set, level, scenario,
    design) appears once."""
    seen = {}
    for row in table.rows:
        if row["completed"] and row["lost_synchronism"]:
            raise InputError(f"{rel}: line {row['_line']}: completed = 1 and "
                             "lost_synchronism = 1")
        if row["completed"]:
            for column in COMPLETED_NEEDS:
                if math.isnan(row[column]):
                    raise InputError(f"{rel}: line {row['_line']}, column '{column}': "
                                     "empty or nan in a completed run")
        key = (row["set"], row["level"], row["scenario"], row["design"])
        if key in seen:
            raise InputError(f"{rel}: line {row['_line']}: scenario {row['scenario']} of "
                             f"design {row['design']} already on line {seen[key]}")
        seen[key] = row["_line"]


def read_trace(run, fig):
    """traces/<fig>.csv and its .json, or None when either is absent."""
    meta = read_json(run, f"traces/{fig}.json")
    if meta is None or not (run / f"traces/{fig}.csv").exists():
        return None
    curves = meta.get("curves", {})
    if not isinstance(curves, dict):
        raise InputError(f"traces/{fig}.json: 'curves' is not an object column -> description")
    table = read_csv(run, f"traces/{fig}.csv", {"time_s": NUM}, others=VALUE)
    for column in curves:
        if column not in table.columns:
            raise InputError(f"traces/{fig}.json: curve column '{column}' is not in "
                             f"traces/{fig}.csv")
    return table, meta


def curve_file(run, design):
    """curves/<design>.curve.csv, in the design's spelling or lower case."""
    for name in (design, design.lower()):
        rel = f"curves/{name}.curve.csv"
        if (run / rel).exists():
            return rel
    return None


def read_baseline(run):
    """The no-WADC cost of curves/no-wadc.json, or None when absent."""
    meta = read_json(run, "curves/no-wadc.json")
    if meta is None:
        return None
    value = meta.get("R0")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError("curves/no-wadc.json: key 'R0' missing or not a number")
    return float(value)


def read_gain(path):
    """A gain file: comma-separated finite numbers, no header, rows of equal length."""
    rows = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        for cells in reader:
            if not any(c.strip() for c in cells):
                continue
            values = []
            for column, text in enumerate(cells, start=1):
                where = f"{path}: line {reader.line_num}, column {column}"
                try:
                    value = float(text)
                except ValueError:
                    raise InputError(f"{where}: '{text.strip()}' is not a number",
                                     external=True) from None
                if not math.isfinite(value):
                    raise InputError(f"{where}: '{text.strip()}' is not a finite number",
                                     external=True)
                values.append(value)
            if rows and len(values) != len(rows[0]):
                raise InputError(f"{path}: line {reader.line_num}: {len(values)} columns, "
                                 f"the first row has {len(rows[0])}", external=True)
            rows.append(values)
    if not rows:
        raise InputError(f"{path}: empty gain file", external=True)
    return np.array(rows)


def gain_path(text, run):
    """A gain file named in manifest.json or the design table: absolute, or relative to
    the run folder, then to the repository root. None when no such file."""
    path = Path(text)
    for candidate in ([path] if path.is_absolute() else [run / path, ROOT / path]):
        if candidate.is_file():
            return candidate
    return None


def read_gains(run, manifest):
    """{design: gain array, or why it is absent} of manifest.json's "designs"."""
    designs = (manifest or {}).get("designs", {})
    if not isinstance(designs, dict):
        raise InputError("manifest.json: 'designs' is not an object design -> settings")
    gains, by_path = {}, {}
    for design, settings in designs.items():
        text = settings.get("gain") if isinstance(settings, dict) else None
        if not isinstance(text, str):
            raise InputError(f"manifest.json: designs.{design}: key 'gain' missing or not "
                             "a text")
        if text.startswith("none"):  # no-WADC
            continue
        path = gain_path(text, run)
        if path is None:
            gains[design] = f"{text} (the gain of {design} in manifest.json) absent"
            continue
        if path not in by_path:
            by_path[path] = read_gain(path)
        gains[design] = by_path[path]
    return gains


def read_design_table(path, run):
    """(the design table's JSON, {design: its gain array or why absent}), or (None, {})
    when the file is absent. The table lists per design its delay margins."""
    if not path.is_file():
        return None, {}
    try:
        table = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})", external=True) from None
    designs = table.get("designs") if isinstance(table, dict) else None
    if not isinstance(designs, list) or not all(isinstance(d, dict) for d in designs):
        raise InputError(f"{path}: key 'designs' missing or not a list of objects",
                         external=True)
    gains = {}
    for i, entry in enumerate(designs):
        name = entry.get("design")
        if not isinstance(name, str):
            raise InputError(f"{path}: designs[{i}]: key 'design' missing or not a text",
                             external=True)
        margins = entry.get("delay_margin")
        if not isinstance(margins, dict):
            raise InputError(f"{path}: designs[{i}] ({name}): key 'delay_margin' missing or "
                             "not an object", external=True)
        for kind, m in margins.items():
            if isinstance(m, dict) and "h_max_s" in m:
                h = m["h_max_s"]
                if h is not None and (isinstance(h, bool) or not isinstance(h, (int, float))):
                    raise InputError(f"{path}: designs[{i}] ({name}): delay_margin.{kind}."
                                     f"h_max_s: {h!r} is not a number or null", external=True)
        if name in TRAINED and isinstance(entry.get("gain"), str):
            gpath = gain_path(entry["gain"], run)
            gains[name] = read_gain(gpath) if gpath else f"{entry['gain']} absent"
    return table, gains


def read_sets(run):
    """{set: Table of sets/<set>/index.csv} of the sets present."""
    folder = run / "sets"
    if not folder.is_dir():
        return {}
    return {d.name: read_csv(run, f"sets/{d.name}/index.csv",
                             {"scenario": STR, "branches_out": STR}, others=STR)
            for d in sorted(folder.iterdir()) if (d / "index.csv").is_file()}


@dataclass
class Inputs:
    manifest: dict
    studies: dict   # study -> Study, present ones only
    traces: dict    # fig -> (Table, meta), present ones only
    modes: Table
    curves: dict    # design -> Table, present ones only
    baseline: float
    rc: Table
    dds: Table
    gains: dict = None         # design -> gain array, or why absent (manifest.json)
    table: dict = None         # the design table, None when absent
    table_path: Path = None
    table_gains: dict = None   # design -> the gain the design table describes, or why absent
    sets: dict = None          # set -> Table of sets/<set>/index.csv


def load_inputs(run, design_table=DESIGN_TABLE):
    studies = {}
    for name in STUDIES:
        table = read_csv(run, f"results/{name}.csv", RESULT_SCHEMA)
        if table is not None:
            check_results(f"results/{name}.csv", table)
            studies[name] = Study(name, table.rows)
    traces = {fig: read_trace(run, fig) for fig in TRACE_FIGURES}
    curves = {d: read_csv(run, curve_file(run, d), CURVE_SCHEMA)
              for d in TRAINED if curve_file(run, d)}
    manifest = read_json(run, "manifest.json")
    table, table_gains = read_design_table(design_table, run)
    return Inputs(manifest=manifest, studies=studies,
                  traces={f: t for f, t in traces.items() if t is not None},
                  modes=read_csv(run, "modes.csv", MODES_SCHEMA), curves=curves,
                  baseline=read_baseline(run), rc=read_csv(run, "rc.csv", RC_SCHEMA),
                  dds=read_csv(run, "dds.csv", DDS_SCHEMA, others=VALUE), gains=read_gains(run, manifest),
                  table=table, table_path=design_table, table_gains=table_gains,
                  sets=read_sets(run))


# ---------------------------------------------------------------------------------------
# Statistics over the scenarios of a set
# ---------------------------------------------------------------------------------------

@dataclass
class Stats:
    """A metric over the runs of one (level, design). The statistics are over the
    completed runs; lost-synchronism runs are counted, and make the worst case infinite
    (losing synchronism is worse than any completed run)."""
    values: np.ndarray
    runs: int
    lost: int
    incomplete: int  # neither completed nor lost synchronism
    scenarios: tuple = ()  # of the completed runs, in the order of values: the pairing

    def _of(self, f):
        return float(f(self.values)) if self.values.size else math.nan

    mean = property(lambda self: self._of(np.mean))
    std = property(lambda self: self._of(np.std))  # population std over the set
    min = property(lambda self: self._of(np.min))
    max = property(lambda self: self._of(np.max))
    q1 = property(lambda self: self._of(lambda v: np.percentile(v, 25)))
    median = property(lambda self: self._of(np.median))
    q3 = property(lambda self: self._of(lambda v: np.percentile(v, 75)))
    completed = property(lambda self: int(self.values.size))

    @property
    def worst(self):
        return math.inf if self.lost else self.max

    @property
    def range(self):
        return math.inf if self.lost else self.max - self.min


def ordered(designs):
    """Designs in the paper's order, unknown ones after in their order of appearance."""
    unique = list(dict.fromkeys(designs))
    known = [d for d in DESIGN_ORDER if d in unique]
    return known + [d for d in unique if d not in known]


class Study:
    def __init__(self, name, rows):
        self.name = name
        self.rows = rows
        self.groups = {}
        for row in rows:
            self.groups.setdefault((row["level"], row["design"]), []).append(row)

    def levels(self):
        return sorted({level for level, _ in self.groups})

    def designs(self, level=None):
        return ordered(d for lv, d in self.groups if level is None or lv == level)

    def stats(self, level, design, metric):
        rows = self.groups.get((level, design))
        if rows is None:
            return None
        done = [r for r in rows if r["completed"]]
        lost = sum(r["lost_synchronism"] for r in rows)
        incomplete = sum(not r["completed"] and not r["lost_synchronism"] for r in rows)
        return Stats(np.array([r[metric] for r in done], dtype=float), len(rows), lost,
                     incomplete, tuple(r["scenario"] for r in done))

    def at(self, level, designs, metric):
        """{design: Stats} at one level; NotRun naming the first design absent."""
        out = {}
        for design in designs:
            out[design] = self.stats(level, design, metric)
            if out[design] is None:
                raise NotRun(f"{design} absent from results/{self.name}.csv at level "
                             f"{fmt(level)}")
        return out


def study(inputs, name):
    if name not in inputs.studies:
        raise NotRun(f"results/{name}.csv absent")
    return inputs.studies[name]


# ---------------------------------------------------------------------------------------
# Numbers in words
# ---------------------------------------------------------------------------------------

def fmt(x):
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.4g}"


def relative(a, b):
    """(a - b) / |b|, with +-inf when only one of them is infinite or b is 0."""
    if a == b:
        return 0.0
    if math.isnan(a) or math.isnan(b):
        return math.nan
    if math.isinf(a) or math.isinf(b) or b == 0:
        return math.inf if a > b else -math.inf
    return (a - b) / abs(b)


def change(a, b):
    """a against b: '+2.0 %', '-35.1 %', 'equal within 1 %' or 'not comparable'."""
    r = relative(a, b)
    if math.isnan(r):
        return "not comparable"
    if abs(r) < NOISE:
        return EQUAL
    if math.isinf(r):
        return "+inf" if r > 0 else "-inf"
    return f"{100 * r:+.1f} %"


def lower(a, b):
    """a is below b by at least NOISE (relative)."""
    return relative(a, b) <= -NOISE


def higher(a, b):
    return relative(a, b) >= NOISE


def versus(name, a, b):
    return f"{name} {fmt(a)} vs {fmt(b)} ({change(a, b)})"


# ---------------------------------------------------------------------------------------
# Paired differences: the sets of a run share their draws (core/experiments/test_sets.hpp),
# so two designs, or two levels, compare scenario by scenario
# ---------------------------------------------------------------------------------------

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 20  # fixed: the same run gives the same intervals
STATISTIC = {"mean": np.mean, "std": np.std, "worst": np.max, "max": np.max, "min": np.min,
             "range": np.ptp}  # "max": of the completed runs only, "worst": inf if one lost
INFINITE_WHEN_LOST = ("worst", "range")  # as Stats has them
PAIRING_RULE = (
    "Every comparison of two designs or two levels is paired by scenario (scenario n of "
    "every set is the same draw: sets/<set>/index.csv): Δ = a - b over the scenarios both "
    "completed, with a 95 % CI; for a mean, the mean signed paired difference and a paired "
    "t interval; for a std, max or range, the difference of the statistic and a percentile "
    f"bootstrap over scenarios ({BOOTSTRAP_RESAMPLES} resamples, seed {BOOTSTRAP_SEED}).")


@functools.lru_cache(maxsize=None)
def t_quantile(p, dof):
    """The p-quantile (p >= 0.5) of Student's t with dof degrees of freedom. With
    t = sqrt(dof) tan(theta) the density in theta is proportional to cos(theta)^(dof - 1)
    on (-pi/2, pi/2), smooth and bounded: its integral, by the trapezoid rule, is inverted."""
    theta = np.linspace(0.0, math.pi / 2, 100001)
    density = np.cos(theta) ** (dof - 1)
    cumulative = np.concatenate(
        [[0.0], np.cumsum((density[1:] + density[:-1]) / 2 * np.diff(theta))])
    at = np.interp((2 * p - 1) * cumulative[-1], cumulative, theta)
    return math.sqrt(dof) * math.tan(at)


def paired_values(a, b):
    """The completed values of Stats a and b on the scenarios both completed, in a's order."""
    of_b = dict(zip(b.scenarios, b.values))
    common = [k for k, s in enumerate(a.scenarios) if s in of_b]
    return a.values[common], np.array([of_b[a.scenarios[k]] for k in common], dtype=float)


@dataclass
class Delta:
    """`stat` of a against b on their common completed scenarios."""
    stat: str
    a: float      # the statistic of a (inf for worst and range when a lost synchronism)
    b: float
    value: float  # stat(a) - stat(b) over the pairs
    low: float    # the 95 % interval of value
    high: float
    pairs: int

    def words(self):
        """The relative change with its CI relative to b: 'equal within 1 %' says whether
        the whole CI is inside +-1 % too."""
        r = relative(self.a, self.b)
        if not (math.isfinite(r) and math.isfinite(self.low) and self.b != 0):
            return change(self.a, self.b)
        low, high = (100 * x / abs(self.b) for x in (self.low, self.high))
        interval = f"CI {low:+.2g} % to {high:+.2g} %"
        if abs(r) >= NOISE:
            return f"{100 * r:+.1f} %, {interval}"
        inside = max(-low, high) < 100 * NOISE
        return f"{EQUAL}, {interval}" + ("" if inside else ": not all inside")

    def text(self):
        method = "paired t" if self.stat == "mean" else "bootstrap"
        return f"Δ {self.value:+.3g}, 95 % CI [{self.low:+.3g}, {self.high:+.3g}] " \
               f"({method}, {self.pairs} pairs)"


def confidence_interval(x, y, stat):
    """95 % interval of stat(x) - stat(y) over paired samples (nan below two pairs)."""
    n = x.size
    if n < 2:
        return math.nan, math.nan
    if stat == "mean":
        d = x - y
        half = t_quantile(0.975, n - 1) * float(np.std(d, ddof=1)) / math.sqrt(n)
        return float(d.mean()) - half, float(d.mean()) + half
    f = STATISTIC[stat]
    pick = np.random.default_rng(BOOTSTRAP_SEED).integers(0, n, size=(BOOTSTRAP_RESAMPLES, n))
    boot = f(x[pick], axis=1) - f(y[pick], axis=1)
    low, high = np.percentile(boot, [2.5, 97.5])
    return float(low), float(high)


def paired_delta(a, b, stat):
    x, y = paired_values(a, b)
    f = STATISTIC[stat]
    sa, sb = (float(f(v)) if v.size else math.nan for v in (x, y))
    low, high = confidence_interval(x, y, stat)
    delta = Delta(stat, sa, sb, sa - sb, low, high, int(x.size))
    if stat in INFINITE_WHEN_LOST:
        delta.a = math.inf if a.lost else sa
        delta.b = math.inf if b.lost else sb
    return delta


# Appended to the rule of each claim that compares designs' statistics over a set.
LOST_RULE = " A run that lost synchronism is worse than any completed one: of two " \
    "designs, the one with fewer such runs is the better whatever the statistic."


def clearly_below(d):
    """Delta d says a < b: by at least NOISE (relative), and its 95 % CI below 0."""
    return lower(d.a, d.b) and d.high < 0


def below(a, b, stat):
    """Stats a's `stat` clearly below b's: the lost-synchronism counts decide when they
    differ, else the statistic over the scenarios both completed, by at least NOISE and
    with the paired 95 % CI of a - b below 0."""
    if a.lost != b.lost:
        return a.lost < b.lost
    return clearly_below(paired_delta(a, b, stat))


def below_completed(a, b, stat):
    """As below, on the scenarios both completed whatever the lost-synchronism counts."""
    return clearly_below(paired_delta(a, b, stat))


def within(d, tolerance):
    """Delta d's whole 95 % CI inside +-tolerance of b's statistic: equal within it."""
    bound = tolerance * abs(d.b)
    return math.isfinite(d.low) and -bound <= d.low and d.high <= bound


def contrast(a, b, stat):
    """a's `stat` against b's in words, paired, naming the lost counts when they decide."""
    d = paired_delta(a, b, stat)
    if a.lost != b.lost:
        return f"{fmt(d.a)} vs {fmt(d.b)} (lost synchronism {a.lost}/{a.runs} vs " \
               f"{b.lost}/{b.runs}, which decides), {d.text()}"
    return f"{fmt(d.a)} vs {fmt(d.b)} ({d.words()}; {d.text()})"


def steps(series, stat):
    """The paired change of `stat` between consecutive Stats of series, in words."""
    def step(a, b):
        d = paired_delta(b, a, stat)
        lost = f"lost {a.lost} -> {b.lost}" if a.lost != b.lost else d.words()
        return f"{lost} ({d.text()})"
    return ", ".join(step(a, b) for a, b in zip(series, series[1:]))


def rises(series, stat):
    return all(below(a, b, stat) for a, b in zip(series, series[1:]))


def falls(series, stat):
    return all(below(b, a, stat) for a, b in zip(series, series[1:]))


def lost_text(stats):
    """Lost-synchronism counts of {label: Stats}, for the evidence."""
    lost = [f"{k} {s.lost}/{s.runs}" for k, s in stats.items() if s.lost]
    return "lost synchronism: " + (", ".join(lost) if lost else "none")


def verdict(ok):
    return "yes" if ok else "no"


def headline(label, d):
    """A paired Delta for the summary table: the difference, its CI, the relative change."""
    if math.isinf(d.a) or math.isinf(d.b):
        return f"{label}: {fmt(d.a)} vs {fmt(d.b)} (lost synchronism)"
    return f"{label}: Δ {d.value:+.3g}, CI [{d.low:+.3g}, {d.high:+.3g}] ({d.words()})"


def decisive(cases):
    """The summary of a claim's [(text, ok)] cases: the first that fails, else the first."""
    failing = [text for text, ok in cases if not ok]
    return (failing or [text for text, _ in cases] or ["-"])[0]


def step_cases(label, series, stat, rising=True):
    """[(text, ok)] of each step of series: its paired change and whether it goes the way
    `rising` says, clearly (below)."""
    out = []
    for a, b in zip(series, series[1:]):
        ok = below(a, b, stat) if rising else below(b, a, stat)
        out.append((headline(label, paired_delta(b, a, stat)), ok))
    return out


# ---------------------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------------------

def umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path, data):
    """Write to a temporary name in path's folder, then rename over path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~umask())  # mkstemp's 0600 would survive the rename
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def cell(value):
    """A CSV cell: floats at full precision, so the CSV is the data as plotted."""
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return value


def csv_text(header, rows):
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([cell(v) for v in row] for row in rows)
    return out.getvalue()


def save_figure(fig, figdir, name, header, rows):
    """figures/<name>.png and figures/<name>.csv (the plotted data)."""
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=100)
    plt.close(fig)
    write_atomic(figdir / f"{name}.png", png.getvalue())
    write_atomic(figdir / f"{name}.csv", csv_text(header, rows))


def log_scale_if_wide(ax, values, axis="y"):
    """Log scale when positive values span more than two decades (e.g. no-WADC's cost)."""
    finite = np.asarray([v for v in values if math.isfinite(v)])
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 100:
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")


# ---------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------

@dataclass
class Figure:
    name: str
    caption: str
    note: str = ""      # markdown under the image (computed numbers)
    not_run: str = ""   # why the figure was not drawn


TRACE_FIGURES = {
    "fig4": "Frequency deviation of VSC-Risk against the delay-compensator designs DC-15 "
            "and DC-30 (h_max = 0.10 s).",
    "fig5": "Frequency deviation of VSC-Risk for different maximum delays.",
    "fig6": "Frequency deviation of VSC and VSC-Risk.",
    "fig7": "Frequency deviation of SG-Risk and VSC-Risk.",
    "fig11": "Frequency deviation of VSC-OP and VSC-Risk-OP on a perturbed operating point.",
    "fig13": "Frequency deviation of VSC-PL and VSC-Risk-PL at a 5 % probability of "
             "packet losses.",
}


def chart_top(inputs):
    """The top of Fig. 3: thrice the no-WADC cost or the highest start of a curve. Higher
    evaluations are L-BFGS line-search trials of unstable gains (R0 up to inf); drawn to
    scale they would flatten the descent, so they run off the chart (and are counted)."""
    tops = [t.rows[0]["R0"] for t in inputs.curves.values()] + [inputs.baseline or 0.0]
    return 3 * max(v for v in tops if math.isfinite(v))


def fig3(inputs, figdir):
    caption = "LQR trajectories during training (log scale), the no-WADC cost as baseline."
    if not inputs.curves:
        raise NotRun("no curves/<design>.curve.csv")
    top = chart_top(inputs)
    fig, ax = plt.subplots(figsize=(7, 4))
    rows, note, bottom = [], ["| design | evaluations | above the chart | pool refreshes | "
                              "final λ | first R0 | final R0 | final R0 / no-WADC |",
                              "|---|---|---|---|---|---|---|---|"], math.inf
    for design, table in inputs.curves.items():
        evaluation = [r["evaluation"] for r in table.rows]
        series = {k: np.array([r[k] for r in table.rows]) for k in ("R0", "L")}
        # The Lagrangian is what a risk design descends; drawn only where it is not R0.
        drawn = ["R0"] + (["L"] if np.any(series["L"] != series["R0"]) else [])
        color = None
        for k in drawn:
            # Off-chart values drawn just above the top (matplotlib's log scale overflows
            # on 1e304), nan as a gap.
            y = np.minimum(series[k], 10 * top)
            line, = ax.plot(evaluation, y, "-" if k == "R0" else "--", color=color,
                            linewidth=1 if k == "R0" else 0.8,
                            label=f"{design}: {'R0' if k == 'R0' else 'L(K, λ)'}")
            color = line.get_color()
            rows += [(design, k, e, v) for e, v in zip(evaluation, series[k])]
            positive = series[k][series[k] > 0]
            bottom = min(bottom, positive.min() if positive.size else math.inf)
        last = table.rows[-1]
        ratio = last["R0"] / inputs.baseline if inputs.baseline else math.nan
        note.append(f"| {design} | {len(table.rows)} | {int(np.sum(~(series['R0'] <= top)))} | "
                    f"{last['refresh']} | {fmt(last['lambda'])} | {fmt(table.rows[0]['R0'])} | "
                    f"{fmt(last['R0'])} | {fmt(ratio)} |")
    if inputs.baseline is not None:
        ax.axhline(inputs.baseline, color="k", linestyle=":", label="no-WADC")
        rows.append(("no-WADC", "R0", "", inputs.baseline))
        note.append(f"\nno-WADC cost (curves/no-wadc.json): {fmt(inputs.baseline)}. Above "
                    f"the chart: evaluations with R0 above {fmt(top)} (or nan), line-search "
                    "trials; they are in the figure's CSV.")
    ax.set_yscale("log")
    ax.set_ylim(bottom / 2 if math.isfinite(bottom) else top / 1e3, top)
    ax.set_xlabel("objective evaluation")
    ax.set_ylabel("cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, figdir, "fig3", ["design", "series", "evaluation", "value"], rows)
    return Figure("fig3", caption, "\n".join(note))


def trace_figure(name):
    def draw(inputs, figdir):
        if name not in inputs.traces:
            raise NotRun(f"traces/{name}.csv or traces/{name}.json absent")
        table, meta = inputs.traces[name]
        curves = meta.get("curves", {})
        time = np.array([r["time_s"] for r in table.rows])
        fig, ax = plt.subplots(figsize=(7, 3.8))
        note = [f"Set {meta.get('set', '?')}, scenario {meta.get('scenario', '?')}.", "",
                "| curve | peak abs deviation (Hz) | at (s) | mean square over the trace (Hz²) |",
                "|---|---|---|---|"]
        for column in table.columns[1:]:
            y = np.array([r[column] for r in table.rows])
            label = curves.get(column, column)
            ax.plot(time, y, label=label, linewidth=1)
            peak = int(np.nanargmax(np.abs(y))) if np.isfinite(y).any() else None
            note.append(f"| {label} | {fmt(abs(y[peak])) if peak is not None else 'nan'} | "
                        f"{fmt(time[peak]) if peak is not None else 'nan'} | "
                        f"{fmt(float(np.nanmean(y ** 2)))} |")
        ax.set_title(f"{meta.get('title', name)}\nset {meta.get('set', '?')}, scenario "
                     f"{meta.get('scenario', '?')}", fontsize=10)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(meta.get("signal", "frequency deviation (Hz)"))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        rows = [[r[c] for c in table.columns] for r in table.rows]
        save_figure(fig, figdir, name, table.columns, rows)
        return Figure(name, TRACE_FIGURES[name], "\n".join(note))
    return draw


BOX_HEADER = ["panel", "level", "design", "runs", "completed", "lost_synchronism", "min",
              "q1", "median", "q3", "max", "mean"]


def box_panel(ax, panel, groups):
    """Box plots of groups [(label, level, design, Stats)] on ax: box over the completed
    runs, whiskers at min and max (the paper's), the mean as a marker, lost counts in the
    labels. Returns the rows of the figure's CSV."""
    stats, positions, rows = [], [], []
    for i, (label, level, design, s) in enumerate(groups, start=1):
        rows.append([panel, level, design, s.runs, s.completed, s.lost, s.min, s.q1,
                     s.median, s.q3, s.max, s.mean])
        if s.completed:
            stats.append({"label": label, "whislo": s.min, "q1": s.q1, "med": s.median,
                          "q3": s.q3, "whishi": s.max, "mean": s.mean, "fliers": []})
            positions.append(i)
    if stats:
        ax.bxp(stats, positions=positions, showmeans=True, showfliers=False, widths=0.6)
    ax.set_xticks(range(1, len(groups) + 1))
    ax.set_xticklabels([f"{label}\nlost {s.lost}/{s.runs}" for label, _, _, s in groups],
                       fontsize=7)
    log_scale_if_wide(ax, [v for st in stats for v in (st["whislo"], st["whishi"])])
    ax.grid(True, axis="y", which="both", alpha=0.3)
    return rows


def fig8(inputs, figdir):
    caption = "LQR objective over the test scenarios at each maximum delay (box: quartiles " \
              "and median of the completed runs, whiskers: min and max, triangle: mean)."
    delay = study(inputs, "delay")
    levels = delay.levels()
    fig, axes = plt.subplots(len(levels), 1, figsize=(8, 3.2 * len(levels)), squeeze=False)
    rows = []
    for ax, level in zip(axes[:, 0], levels):
        groups = [(d, level, d, delay.stats(level, d, "objective"))
                  for d in delay.designs(level)]
        rows += box_panel(ax, "objective", groups)
        ax.set_title(f"h_max = {fmt(level)} s", fontsize=10)
        ax.set_ylabel("objective")
    fig.tight_layout()
    save_figure(fig, figdir, "fig8", BOX_HEADER, rows)
    return Figure("fig8", caption)


def fig10(inputs, figdir):
    caption = "(a) Objective and (b) state cost for different risk tolerances c."
    tolerance = study(inputs, "tolerance")
    fig, axes = plt.subplots(2, 1, figsize=(7, 7))
    rows = []
    for ax, metric in zip(axes, ("objective", "state_cost")):
        groups = [(f"c = {fmt(lv)} Rc(VSC)\n{d}", lv, d, tolerance.stats(lv, d, metric))
                  for lv in tolerance.levels() for d in tolerance.designs(lv)]
        rows += box_panel(ax, metric, groups)
        ax.set_ylabel(METRIC_LABEL[metric])
    fig.tight_layout()
    save_figure(fig, figdir, "fig10", BOX_HEADER, rows)
    return Figure("fig10", caption)


BAND_HEADER = ["study", "design", "level", "runs", "completed", "lost_synchronism", "mean",
               "min", "max"]


def band_lines(inputs, series, metric):
    """[(study, design, label, style, [(level, Stats)])] of the series (study, design,
    label, style) that have runs; NotRun when none has."""
    lines = []
    for study_name, design, label, style in series:
        st = inputs.studies.get(study_name)
        points = [(lv, st.stats(lv, design, metric)) for lv in st.levels()] if st else []
        points = [(lv, s) for lv, s in points if s is not None]
        if points:
            lines.append((study_name, design, label, style, points))
    if not lines:
        files = dict.fromkeys(f"results/{s[0]}.csv" for s in series)
        designs = dict.fromkeys(s[1] for s in series)
        raise NotRun(f"no run of {', '.join(designs)} in {' or '.join(files)}")
    return lines


def band_figure(name, caption, series, metric, xlabel):
    """Mean line and min-max band over the levels of each series."""
    def draw(inputs, figdir):
        lines = band_lines(inputs, series, metric)
        fig, ax = plt.subplots(figsize=(7, 4))
        rows, values = [], []
        for study_name, design, label, style, points in lines:
            x = [lv for lv, _ in points]
            mean, lo, hi = ([getattr(s, k) for _, s in points] for k in ("mean", "min", "max"))
            lost = sum(s.lost for _, s in points)
            runs = sum(s.runs for _, s in points)
            line, = ax.plot(x, mean, style, marker="o", label=f"{label} (lost {lost}/{runs})")
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
            rows += [[study_name, design, lv, s.runs, s.completed, s.lost, s.mean, s.min, s.max]
                     for lv, s in points]
            values += lo + hi
        log_scale_if_wide(ax, values)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(METRIC_LABEL[metric])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        save_figure(fig, figdir, name, BAND_HEADER, rows)
        return Figure(name, caption)
    return draw


FIGURES = [
    ("fig3", fig3),
    ("fig4", trace_figure("fig4")),
    ("fig5", trace_figure("fig5")),
    ("fig6", trace_figure("fig6")),
    ("fig7", trace_figure("fig7")),
    ("fig8", fig8),
    ("fig9", band_figure(
        "fig9", "State costs of VSC and VSC-Risk under varying maximum delays (line: mean, "
        "band: min to max over the completed runs).",
        [("delay", "VSC", "VSC", "-"), ("delay", "VSC-Risk", "VSC-Risk", "-")],
        "state_cost", LEVEL_AXIS["delay"])),
    ("fig10", fig10),
    ("fig11", trace_figure("fig11")),
    ("fig12", band_figure(
        "fig12", "MSFD of VSC-OP and VSC-Risk-OP over RES perturbation levels (line: mean, "
        "band: min to max).",
        [("operating_point", "VSC-OP", "VSC-OP", "-"),
         ("operating_point", "VSC-Risk-OP", "VSC-Risk-OP", "-")],
        "msfd_coi_hz2", LEVEL_AXIS["operating_point"])),
    ("fig13", trace_figure("fig13")),
    ("fig14", band_figure(
        "fig14", "MSFD of VSC-PL and VSC-Risk-PL under varying packet-loss probability "
        "(line: mean, band: min to max); each line names its loss model.",
        [(s, d, f"{d}, {LOSS_MODEL[s]}", "-" if s == "packet_loss" else "--")
         for s in ("packet_loss", "packet_loss_slot") for d in ("VSC-PL", "VSC-Risk-PL")],
        "msfd_coi_hz2", LEVEL_AXIS["packet_loss"])),
]


def make_figures(inputs, figdir):
    """Every figure, or its not-run reason; a not-run figure's old files are removed so
    that the folder holds only this run's figures."""
    out = []
    for name, draw in FIGURES:
        try:
            out.append(draw(inputs, figdir))
        except NotRun as why:
            for ext in ("png", "csv"):
                (figdir / f"{name}.{ext}").unlink(missing_ok=True)
            out.append(Figure(name, "", not_run=str(why)))
    return out


# ---------------------------------------------------------------------------------------
# Claims
# ---------------------------------------------------------------------------------------

# (id, the claim and its rule, the paper's words, inputs -> (project, ok, evidence))
CLAIMS = []
PAPER, PROJECT = "paper", "project"  # whose claim: the paper's, or this project's finding


def claim(cid, text, paper, source=PAPER):
    def register(fn):
        CLAIMS.append((cid, source, text, paper, fn))
        return fn
    return register


def highest_delay(inputs):
    delay = study(inputs, "delay")
    return delay, delay.levels()[-1]


# The exciter impulse moves bus 3's frequency at the first sample (t = 0.01 s) by the same
# amount whatever the design: the design shows from the swing that follows.
SWING_FROM_S = 0.1
SETTLING_BAND = 0.02  # of the largest swing peak of the compared curves
SWING_RULE = (f"swing peak: the largest |Δf| of bus 3 from {SWING_FROM_S} s on (after the "
              "exciter impulse's own first samples); settling time: the time after which "
              f"|Δf| stays within {100 * SETTLING_BAND:g} % of the largest swing peak of the "
              "compared curves; both on traces/fig4.csv, the one scenario of the set the run "
              "folder holds per-step traces of (results/ has whole-run peaks only), so they "
              "carry no CI; a trace that stops (lost synchronism) has both infinite")


def swing_peak(time_s, deviation, from_s=SWING_FROM_S):
    """The largest |deviation| from from_s on; inf when the trace stops (NaN samples: the
    run lost synchronism), nan when nothing is that late."""
    late = np.asarray(deviation, dtype=float)[np.asarray(time_s) >= from_s]
    if late.size == 0:
        return math.nan
    if np.isnan(late).any():
        return math.inf
    return float(np.max(np.abs(late)))


def settling_time(time_s, deviation, band):
    """The first sample time from which |deviation| stays within band to the trace's end;
    inf when the last sample is outside it or the trace stops (NaN)."""
    size = np.abs(np.asarray(deviation, dtype=float))
    if np.isnan(size).any() or size[-1] > band:
        return math.inf
    outside = np.nonzero(size > band)[0]
    return float(time_s[0] if outside.size == 0 else time_s[outside[-1] + 1])


def trace_column(meta, columns, design):
    """The column of a trace figure that holds `design`'s curve (its name, or a description
    naming it first)."""
    for column in columns:
        described = str(meta.get("curves", {}).get(column, ""))
        if column == design or described.split(" ")[0] == design:
            return column
    raise NotRun(f"no curve of {design} in its trace")


def swings(inputs, fig, designs):
    """({design: (swing peak, settling time)}, the band, the trace's set/scenario)."""
    if fig not in inputs.traces:
        raise NotRun(f"traces/{fig}.csv absent")
    table, meta = inputs.traces[fig]
    time = np.array([r["time_s"] for r in table.rows])
    curves = {d: np.array([r[trace_column(meta, table.columns, d)] for r in table.rows],
                          dtype=float) for d in designs}
    peaks = {d: swing_peak(time, y) for d, y in curves.items()}
    band = SETTLING_BAND * max((v for v in peaks.values() if math.isfinite(v)),
                               default=math.nan)
    out = {d: (peaks[d], settling_time(time, y, band)) for d, y in curves.items()}
    return out, band, f"{meta.get('set', '?')}/{meta.get('scenario', '?')}"


def swing_text(swing, band, where):
    return f"traces/fig4.csv ({where}, band {fmt(band)} Hz): " + ", ".join(
        f"{d} swing peak {fmt(p)} Hz, settles at {fmt(t)} s" for d, (p, t) in swing.items())


@claim("1", "VSC-Risk has the smallest frequency fluctuation against DC-15 and DC-30 at "
       "the highest h_max. Rule: VSC-Risk's mean MSFD (COI) over the set at least 1 % below "
       "both DCs', the paired 95 % CI below 0, and its swing peak at least 1 % below both "
       "DCs' (" + SWING_RULE + ")." + LOST_RULE,
       "'VSC-Risk has the smallest frequency fluctuation' (Fig. 4, h_max = 0.10 s)")
def smallest_fluctuation(inputs):
    delay, h = highest_delay(inputs)
    designs = ("VSC-Risk", "DC-15", "DC-30")
    msfd = delay.at(h, designs, "msfd_coi_hz2")
    swing, band, where = swings(inputs, "fig4", designs)
    cases, evidence = [], [f"h_max = {fmt(h)} s"]
    for dc in designs[1:]:
        cases += [(headline(f"MSFD VSC-Risk - {dc}", paired_delta(msfd["VSC-Risk"], msfd[dc],
                                                                  "mean")),
                   below(msfd["VSC-Risk"], msfd[dc], "mean")),
                  (f"swing peak VSC-Risk vs {dc} (1 scenario, no CI): "
                   f"{change(swing['VSC-Risk'][0], swing[dc][0])}",
                   lower(swing["VSC-Risk"][0], swing[dc][0]))]
        evidence.append(f"vs {dc}: mean MSFD {contrast(msfd['VSC-Risk'], msfd[dc], 'mean')}; "
                        + versus("swing peak", swing["VSC-Risk"][0], swing[dc][0]))
    project = "; ".join(f"{d}: mean MSFD {fmt(msfd[d].mean)} Hz², swing peak "
                        f"{fmt(swing[d][0])} Hz" for d in designs)
    return project, all(ok for _, ok in cases), \
        "; ".join(evidence + [swing_text(swing, band, where), lost_text(msfd)]), decisive(cases)


@claim("2", "DC-30 is worse than DC-15 at the highest h_max. Rule: DC-30's mean MSFD (COI) "
       "over the set at least 1 % above DC-15's, the paired 95 % CI above 0, and its swing "
       "peak and settling time each at least 1 % above DC-15's (" + SWING_RULE + ")."
       + LOST_RULE,
       "'DC-30 ... increased the maximum frequency deviation and the time to reach "
       "steady-state as compared to DC-15'")
def dc_estimation_error(inputs):
    delay, h = highest_delay(inputs)
    designs = ("DC-15", "DC-30")
    msfd = delay.at(h, designs, "msfd_coi_hz2")
    swing, band, where = swings(inputs, "fig4", designs)
    (peak15, settle15), (peak30, settle30) = swing["DC-15"], swing["DC-30"]
    cases = [(headline("MSFD DC-30 - DC-15", paired_delta(msfd["DC-30"], msfd["DC-15"], "mean")),
              below(msfd["DC-15"], msfd["DC-30"], "mean")),
             (f"swing peak (1 scenario, no CI): {change(peak30, peak15)}", higher(peak30, peak15)),
             (f"settling time (1 scenario, no CI): {fmt(settle30)} vs {fmt(settle15)} s "
              f"({change(settle30, settle15)})", higher(settle30, settle15))]
    evidence = [f"h_max = {fmt(h)} s",
                "DC-30 vs DC-15 mean MSFD " + contrast(msfd["DC-30"], msfd["DC-15"], "mean"),
                versus("swing peak", peak30, peak15), versus("settling time", settle30, settle15),
                swing_text(swing, band, where), lost_text(msfd)]
    project = "; ".join(f"{d}: mean MSFD {fmt(msfd[d].mean)} Hz², swing peak "
                        f"{fmt(swing[d][0])} Hz, settles at {fmt(swing[d][1])} s"
                        for d in designs)
    return project, all(ok for _, ok in cases), "; ".join(evidence), decisive(cases)


PAIRS = (("SG-Risk", "SG"), ("VSC-Risk", "VSC"))


@claim("3", "The risk constraint raises the mean objective slightly but cuts its variance "
       "and maximum (SG-Risk vs SG, VSC-Risk vs VSC at each h_max). Rule: the risk "
       "design's mean equal within ±5 % of its twin's (the paired 95 % CI of the difference "
       "inside ±5 % of the twin's mean; no more lost-synchronism runs), its std and max each "
       "at least 1 % below, their CI below 0." + LOST_RULE,
       "'slightly increased the objective values on average, yet significantly reduced "
       "the variance and also the maximum' (Fig. 8)")
def risk_cuts_variance(inputs):
    delay = study(inputs, "delay")
    cases, failed, summary = [], [], []
    for h in delay.levels():
        for risk, twin in PAIRS:
            s = delay.at(h, (risk, twin), "objective")
            a, b = s[risk], s[twin]
            mean, std, worst = (paired_delta(a, b, stat) for stat in ("mean", "std", "worst"))
            ok = a.lost <= b.lost and within(mean, SLIGHT) and \
                below(a, b, "std") and below(a, b, "worst")
            label = f"h {fmt(h)} {risk} - {twin}"
            summary += [(headline(label + " mean", mean), within(mean, SLIGHT)),
                        (headline(label + " std", std), below(a, b, "std")),
                        (headline(label + " max", worst), below(a, b, "worst"))]
            text = (f"h {fmt(h)} {risk}/{twin}: mean {mean.words()}, within ±5 %: "
                    f"{verdict(within(mean, SLIGHT))} ({mean.text()}), std {std.words()} "
                    f"({std.text()}), max {worst.words()} ({worst.text()}), lost "
                    f"{a.lost}/{a.runs} vs {b.lost}/{b.runs}")
            cases.append(text + ("" if ok else " (fails)"))
            if not ok:
                failed.append(text)
    project = f"{len(cases) - len(failed)}/{len(cases)} (pair, h_max) cases meet the rule"
    return project, not failed, "; ".join(cases), decisive(summary)


@claim("4", "VSCs improve the objective: VSC beats SG and VSC-Risk beats SG-Risk at each "
       "h_max. Rule: the VSC design's mean objective at least 1 % below the SG one's."
       + LOST_RULE,
       "'VSC and VSC-Risk respectively outperform SG and SG-Risk' (Fig. 8)")
def vscs_improve(inputs):
    delay = study(inputs, "delay")
    cases, summary = [], []
    for h in delay.levels():
        for vsc, sg in (("VSC", "SG"), ("VSC-Risk", "SG-Risk")):
            s = delay.at(h, (vsc, sg), "objective")
            summary.append((headline(f"h {fmt(h)} {vsc} - {sg}", paired_delta(s[vsc], s[sg],
                                                                             "mean")),
                            below(s[vsc], s[sg], "mean")))
            cases.append(f"h {fmt(h)}: {vsc}/{sg} mean {contrast(s[vsc], s[sg], 'mean')}")
    wins = sum(ok for _, ok in summary)
    return f"{wins}/{len(cases)} (pair, h_max) cases at least 1 % lower", \
        wins == len(cases), "; ".join(cases), decisive(summary)


@claim("5", "Performance degrades with delay. Rule: VSC-Risk's mean objective rises by at "
       "least 1 % from each h_max to the next." + LOST_RULE,
       "'the WADC performance degrades gradually with increasing delays' (Fig. 5)")
def degrades_with_delay(inputs):
    delay = study(inputs, "delay")
    levels = delay.levels()
    if len(levels) < 2:
        raise NotRun("results/delay.csv has one h_max only")
    series = [delay.at(h, ("VSC-Risk",), "objective")["VSC-Risk"] for h in levels]
    project = ", ".join(f"h {fmt(h)}: {fmt(s.mean)}" for h, s in zip(levels, series))
    return project, rises(series, "mean"), \
        f"mean objective of VSC-Risk, step to step: {steps(series, 'mean')}", \
        decisive(step_cases("VSC-Risk mean objective, a step of h_max", series, "mean"))


def least_inter_area_damping(inputs):
    """{design: least damping ratio over its modes marked inter-area}."""
    if inputs.modes is None:
        raise NotRun("modes.csv absent")
    least = {}
    for row in inputs.modes.rows:
        if row["inter_area"]:
            least[row["design"]] = min(least.get(row["design"], math.inf), row["damping"])
    return least


@claim("6", "Table III: the risk constraint and the VSCs improve damping. Rule: the least "
       "damping ratio over the inter-area modes is at least 1 % (relative) higher for "
       "SG-Risk than SG, VSC-Risk than VSC, VSC than SG and VSC-Risk than SG-Risk.",
       "'incorporating the risk constraint enhances the damping performance ... integrating "
       "VSCs improves damping performance' (Table III)")
def damping_improves(inputs):
    least = least_inter_area_damping(inputs)
    missing = [d for d in TRAINED if d not in least]
    if missing:
        raise NotRun("no inter-area mode of " + ", ".join(missing) + " in modes.csv")
    comparisons = (("SG-Risk", "SG"), ("VSC-Risk", "VSC"), ("VSC", "SG"), ("VSC-Risk", "SG-Risk"))
    ok = all(higher(least[a], least[b]) for a, b in comparisons)
    project = ", ".join(f"{d} {fmt(least[d])}" for d in TRAINED)
    evidence = "; ".join(versus(f"{a}/{b}", least[a], least[b]) for a, b in comparisons)
    summary = decisive([(versus(f"{a} - {b} (computed, no CI)", least[a], least[b]),
                         higher(least[a], least[b])) for a, b in comparisons])
    return "least inter-area damping: " + project, ok, evidence, summary


@claim("7", "The risk designs meet the risk constraint and their twins do not. Rule: "
       "Rc(X-Risk) <= c < Rc(X) for X = VSC and SG, c the risk design's (rc.csv, point "
       "estimates; the margin in standard errors is given).",
       "'VSC-Risk achieves Rc(K) = 0.48 when c = 0.5, while VSC results in a higher "
       "Rc(K) = 0.84'")
def risk_constraint_met(inputs):
    if inputs.rc is None:
        raise NotRun("rc.csv absent")
    rc = {r["design"]: r for r in inputs.rc.rows}
    ok, project, evidence = True, [], []
    for risk, twin in (("VSC-Risk", "VSC"), ("SG-Risk", "SG")):
        if risk not in rc or twin not in rc:
            raise NotRun(f"{risk} or {twin} absent from rc.csv")
        c = rc[risk]["c"]
        if math.isnan(c):
            raise NotRun(f"rc.csv: {risk} has no c")
        a, b = rc[risk], rc[twin]
        ok &= a["Rc"] <= c < b["Rc"]
        project.append(f"Rc({risk}) = {fmt(a['Rc'])} {'<=' if a['Rc'] <= c else '>'} "
                       f"c = {fmt(c)} {'<' if c < b['Rc'] else '>='} Rc({twin}) = {fmt(b['Rc'])}")
        evidence.append(f"{risk}: c - Rc = {margin(c - a['Rc'], a['Rc_standard_error'])}; "
                        f"{twin}: Rc - c = {margin(b['Rc'] - c, b['Rc_standard_error'])}")
    return "; ".join(project), ok, "; ".join(evidence), evidence[0]


def margin(difference, standard_error):
    """A difference with its size in standard errors, flagged when inside one."""
    if not standard_error > 0:
        return fmt(difference)
    z = difference / standard_error
    return f"{fmt(difference)} ({z:+.1f} SE{', within noise' if abs(z) < 1 else ''})"


@claim("8", "Fig. 9: the risk constraint mitigates the state cost at high delay. Rule: at "
       "the highest h_max VSC-Risk's mean state cost and its range (max - min) are each at "
       "least 1 % below VSC's." + LOST_RULE,
       "'incorporating the risk constraint mitigates state cost increases at high delays "
       "and reduces variability' (Fig. 9)")
def state_cost_at_high_delay(inputs):
    delay, h = highest_delay(inputs)
    s = delay.at(h, ("VSC-Risk", "VSC"), "state_cost")
    a, b = s["VSC-Risk"], s["VSC"]
    cases = [(headline(f"VSC-Risk - VSC {stat}", paired_delta(a, b, stat)), below(a, b, stat))
             for stat in ("mean", "range")]
    ok = all(good for _, good in cases)
    project = (f"h_max = {fmt(h)} s: VSC-Risk mean {fmt(a.mean)} range [{fmt(a.min)}, "
               f"{fmt(a.max)}]; VSC mean {fmt(b.mean)} range [{fmt(b.min)}, {fmt(b.max)}]")
    evidence = f"mean {contrast(a, b, 'mean')}; range {contrast(a, b, 'range')}"
    return project, ok, evidence + "; " + lost_text(s), decisive(cases)


def tolerance_series(inputs, metric):
    """[(c, design, Stats)] of the tolerance study in increasing c."""
    tolerance = study(inputs, "tolerance")
    series = [(lv, d, tolerance.stats(lv, d, metric))
              for lv in tolerance.levels() for d in tolerance.designs(lv)]
    if len(series) < 2:
        raise NotRun("results/tolerance.csv has fewer than two tolerances")
    return series


def tolerance_text(series):
    return "; ".join(f"c {fmt(lv)} ({d}): mean {fmt(s.mean)}, std {fmt(s.std)}, lost "
                     f"{s.lost}/{s.runs}" for lv, d, s in series)


def tolerance_trend(inputs, column, std_trend):
    """Whether the mean of `column` rises with c and its std follows `std_trend`."""
    series = tolerance_series(inputs, column)
    stats = [s for *_, s in series]
    evidence = f"with growing c, mean: {steps(stats, 'mean')}; std: {steps(stats, 'std')}"
    cases = step_cases("mean, a step of c", stats, "mean") + \
        step_cases("std, a step of c", stats, "std", rising=std_trend is rises)
    return tolerance_text(series), rises(stats, "mean") and std_trend(stats, "std"), evidence, \
        decisive(cases)


@claim("9a", "Fig. 10(b): a smaller c gives a smaller state cost, in mean and variance. "
       "Rule: the mean and the std of the state cost each rise by at least 1 % from each c "
       "to the next larger." + LOST_RULE,
       "'both the state cost and the variance decrease with the c value'")
def tolerance_state_cost(inputs):
    return tolerance_trend(inputs, "state_cost", rises)


@claim("9b", "Fig. 10(a): a smaller c gives a smaller objective but a higher variance "
       "(the paper's words; its next sentence says a smaller c may raise the LQR cost). "
       "Rule: the mean objective rises and its std falls, each by at least 1 %, from each "
       "c to the next larger." + LOST_RULE,
       "'a smaller value of c ... leads to a smaller objective value but higher variance'")
def tolerance_objective(inputs):
    return tolerance_trend(inputs, "objective", falls)


def risk_reduces_msfd(inputs, names, risk, twin, compare=below):
    """Whether `risk` has a lower mean and max MSFD than `twin` at every level of each
    study in names (the present ones; NotRun if none), by compare(a, b, stat)."""
    present = [n for n in names if n in inputs.studies]
    if not present:
        raise NotRun(" and ".join(f"results/{n}.csv" for n in names) + " absent")
    worst = "worst" if compare is below else "max"
    ok, project, evidence, cases = True, [], [], []
    for name in present:
        st = inputs.studies[name]
        for lv in st.levels():
            s = st.at(lv, (risk, twin), "msfd_coi_hz2")
            a, b = s[risk], s[twin]
            ok &= compare(a, b, "mean") and compare(a, b, worst)
            cases += [(headline(f"{name} {fmt(lv)} {stat} MSFD", paired_delta(a, b, stat)),
                       compare(a, b, stat)) for stat in ("mean", worst)]
            project.append(f"{name} {fmt(lv)}: mean {fmt(a.mean)} vs {fmt(b.mean)}")
            if compare is below:
                evidence.append(f"{name} {fmt(lv)}: mean {contrast(a, b, 'mean')}, max "
                                f"{contrast(a, b, worst)}")
            else:
                mean, top = paired_delta(a, b, "mean"), paired_delta(a, b, worst)
                evidence.append(f"{name} {fmt(lv)}: mean {mean.words()} ({mean.text()}), "
                                f"max {top.words()} ({top.text()})")
    return "; ".join(project), ok, "; ".join(evidence), decisive(cases)


@claim("10", "VSC-Risk-OP reduces the MSFD against VSC-OP at every operating-point level. "
       "Rule: on the scenarios both completed, its mean and max MSFD (COI) are each at least "
       "1 % below VSC-OP's at each level, the paired 95 % CI below 0 (lost synchronism is "
       "claim 10s).",
       "'VSC-Risk-OP consistently reduces the MSFD values across all scenarios' (Fig. 12)")
def op_robustness(inputs):
    return risk_reduces_msfd(inputs, ("operating_point",), "VSC-Risk-OP", "VSC-OP",
                             below_completed)


@claim("10s", "VSC-Risk-OP keeps synchronism where VSC-OP loses it. Rule: over the "
       "operating-point study, the scenarios only VSC-OP lost outnumber those only "
       "VSC-Risk-OP lost (paired by scenario), and VSC-Risk-OP loses no more runs than "
       "VSC-OP at any level.",
       "(part of Fig. 12's 'consistently reduces ... across all scenarios')")
def op_synchronism(inputs):
    st = study(inputs, "operating_point")
    only_twin = only_risk = 0
    ok, project = True, []
    for lv in st.levels():
        lost = {d: {r["scenario"] for r in st.groups.get((lv, d), []) if r["lost_synchronism"]}
                for d in ("VSC-Risk-OP", "VSC-OP")}
        st.at(lv, lost, "msfd_coi_hz2")  # NotRun if either design is absent
        ok &= len(lost["VSC-Risk-OP"]) <= len(lost["VSC-OP"])
        only_twin += len(lost["VSC-OP"] - lost["VSC-Risk-OP"])
        only_risk += len(lost["VSC-Risk-OP"] - lost["VSC-OP"])
        project.append(f"operating_point {fmt(lv)}: lost VSC-Risk-OP {len(lost['VSC-Risk-OP'])}"
                       f", VSC-OP {len(lost['VSC-OP'])}")
    evidence = f"scenarios only VSC-OP lost: {only_twin}; only VSC-Risk-OP lost: {only_risk}"
    return "; ".join(project), ok and only_twin > only_risk, evidence, evidence


@claim("11", "VSC-Risk-PL reduces the MSFD against VSC-PL at every p, in each loss model "
       "run. Rule: its mean and max MSFD (COI) are each at least 1 % below VSC-PL's."
       + LOST_RULE,
       "'VSC-Risk-PL maintains a consistent reduction in the MSFD values ... across all p "
       "values' (Fig. 14)")
def pl_robustness(inputs):
    return risk_reduces_msfd(inputs, ("packet_loss", "packet_loss_slot"), "VSC-Risk-PL",
                             "VSC-PL")


@claim("11b", "The MSFD grows with the loss probability. Rule: the mean MSFD (COI) of VSC-PL "
       "and VSC-Risk-PL rises by at least 1 % from each p to the next, in each loss model."
       + LOST_RULE,
       "'As p increases, both VSC-PL and VSC-Risk-PL exhibit growing MSFD values'")
def pl_growth(inputs):
    present = [n for n in ("packet_loss", "packet_loss_slot") if n in inputs.studies]
    if not present:
        raise NotRun("results/packet_loss.csv and results/packet_loss_slot.csv absent")
    ok, project, evidence, cases = True, [], [], []
    for name in present:
        st = inputs.studies[name]
        for design in ("VSC-PL", "VSC-Risk-PL"):
            series = [st.at(lv, (design,), "msfd_coi_hz2")[design] for lv in st.levels()]
            ok &= rises(series, "mean")
            cases += step_cases(f"{name} {design} mean MSFD, a step of p", series, "mean")
            project.append(f"{name} {design}: " + ", ".join(fmt(s.mean) for s in series))
            evidence.append(f"{name} {design}: {steps(series, 'mean')}")
    return "; ".join(project), ok, "; ".join(evidence), decisive(cases)


@claim("12", "No WADC design lost synchronism. Rule: no run of any design but no-WADC (the "
       "open-loop baseline, counted apart) has lost_synchronism = 1, in every study run.",
       "(not the paper's: its test scenarios are all reported as damped)", PROJECT)
def synchronism_kept(inputs):
    if not inputs.studies:
        raise NotRun("no results/<study>.csv")
    lost = runs = 0
    baseline, evidence = [], []
    for name, st in inputs.studies.items():
        counts = {}
        for row in st.rows:
            n = counts.setdefault(row["design"], [0, 0, 0])
            n[0] += row["lost_synchronism"]
            n[1] += 1
            n[2] += not row["completed"] and not row["lost_synchronism"]
        for design in ordered(counts):
            lost_d, runs_d, incomplete = counts[design]
            if design == "no-WADC":
                baseline.append(f"{name} {lost_d}/{runs_d}")
            else:
                lost += lost_d
                runs += runs_d
            if lost_d or incomplete:
                evidence.append(f"{name} {design}: lost {lost_d}/{runs_d}"
                                + (f", {incomplete} incomplete" if incomplete else ""))
    project = f"{lost}/{runs} WADC runs lost synchronism" + \
        (f"; no-WADC: {', '.join(baseline)}" if baseline else "")
    return project, lost == 0, "; ".join(evidence) or "every run completed", project


def open_loop_stable(inputs):
    """The no-WADC loop's stability as the design table's linear delay margin says (True,
    False), or None when the design table is absent or does not list it."""
    for entry in (inputs.table or {}).get("designs", []):
        if entry.get("design") in ("no WADC", "no-WADC"):
            status = entry["delay_margin"].get("linear", {}).get("status")
            return None if status is None else status != "unstable"
    return None


@claim("13", "Training converges to a better gain than it starts from. Rule: the final R0 of "
       "every training curve is at least 1 % below its first (the start gain, the projected "
       "LQR gain: a baseline a gain can lose to; R0 is computed, not sampled, so there is no "
       "CI), and below the no-WADC cost where the open loop is stable (the design table's "
       "no-WADC linear margin; an unstable open loop's cost is no baseline).",
       "'Convergence has been observed for all trajectories, outperforming the baseline' "
       "(Fig. 3)")
def training_beats_baseline(inputs):
    if not inputs.curves:
        raise NotRun("curves/<design>.curve.csv absent")
    start = {d: t.rows[0]["R0"] for d, t in inputs.curves.items()}
    final = {d: t.rows[-1]["R0"] for d, t in inputs.curves.items()}
    ok = all(lower(final[d], start[d]) for d in final)
    summary = decisive([(f"{d} final vs start R0 (computed, no CI): {fmt(final[d])} vs "
                         f"{fmt(start[d])} ({100 * relative(final[d], start[d]):+.2g} %)",
                         lower(final[d], start[d])) for d in final])
    evidence = ["against the start gain: " + "; ".join(
        f"{d} {fmt(final[d])} vs {fmt(start[d])} ({100 * relative(final[d], start[d]):+.3g} %)"
        for d in final)]
    stable = open_loop_stable(inputs)
    if stable and inputs.baseline is not None:
        ok &= all(r0 < inputs.baseline for r0 in final.values())
        evidence.append(f"against no-WADC {fmt(inputs.baseline)}: " + "; ".join(
            versus(d, r0, inputs.baseline) for d, r0 in final.items()))
    elif stable is None:
        evidence.append("no-WADC not a baseline: the open loop's stability is unknown (the "
                        "design table does not list it)")
    elif stable:
        evidence.append("no-WADC not compared: curves/no-wadc.json absent")
    else:
        evidence.append(f"no-WADC ({fmt(inputs.baseline) if inputs.baseline else 'absent'}) "
                        "not a baseline: the open loop is unstable")
    project = ", ".join(f"{d} {fmt(start[d])} -> {fmt(final[d])}" for d in final)
    return "R0 start -> final: " + project, ok, "; ".join(evidence), summary


# ---------------------------------------------------------------------------------------
# Why this model differs from the paper: diagnostics, each a computed number and a rule
# ---------------------------------------------------------------------------------------

# Thresholds of the diagnostics' rules.
SPREAD_RATIO = 5     # scenario std / largest difference of the designs' means
CORRELATION = 0.9    # of two designs' values across the same scenarios
MARGIN_RATIO = 1.5   # smallest delay margin / largest h_max tested

DECIDES = "which decides"   # contrast()'s words when lost-synchronism counts decide


@dataclass
class Diagnostic:
    key: str
    title: str
    rule: str          # when its numbers explain a claim that does not hold
    text: str = ""     # the numbers
    met: bool = None   # the rule holds on this run; None: not computed
    missing: str = ""  # why not computed (the file absent)

    def sentence(self):
        if self.met is None:
            return f"({self.key}) {self.title}: not computed, {self.missing}"
        return f"({self.key}) {self.title}: {self.text}. Rule: {self.rule} -> " + \
            ("met" if self.met else "not met")


# (key, title, rule, inputs -> (text, met))
DIAGNOSTICS = []


def diagnostic(key, title, rule):
    def register(fn):
        DIAGNOSTICS.append((key, title, rule, fn))
        return fn
    return register


def pct(x, sign=False):
    if not math.isfinite(x):
        return fmt(x)
    return f"{100 * x:+.3g} %" if sign else f"{100 * x:.3g} %"


def gain(inputs, design):
    """The gain array of a design (manifest.json), NotRun saying why when absent."""
    value = (inputs.gains or {}).get(design)
    if value is None:
        raise NotRun(f"manifest.json names no gain file of {design}" if inputs.manifest
                     else "manifest.json absent (it names the gain files)")
    if isinstance(value, str):
        raise NotRun(value)
    return value


def frobenius_distance(k, reference):
    """||K - K_ref||_F / ||K_ref||_F over the rows both have; nan if the columns differ."""
    n = min(k.shape[0], reference.shape[0])
    if k.shape[1] != reference.shape[1] or not np.linalg.norm(reference[:n]) > 0:
        return math.nan
    return float(np.linalg.norm(k[:n] - reference[:n]) / np.linalg.norm(reference[:n]))


def rc_rows(inputs, designs):
    if inputs.rc is None:
        raise NotRun("rc.csv absent")
    rc = {r["design"]: r for r in inputs.rc.rows}
    absent = [d for d in designs if d not in rc]
    if absent:
        raise NotRun(f"{', '.join(absent)} absent from rc.csv")
    return rc


def designs_alike(inputs, designs, reference):
    """R0 spread (rc.csv) of designs, their gains' distance from reference's, and the share
    of the rows beyond the shortest gain's (the VSC inputs) in each longer gain's norm."""
    rc = rc_rows(inputs, designs)
    r0 = [rc[d]["R0"] for d in designs]
    spread = max(r0) / min(r0) - 1 if min(r0) > 0 else math.nan
    rcs = ", ".join(fmt(rc[d]["Rc"]) for d in designs)
    parts = [f"R0 spread over {', '.join(designs)} (rc.csv, max/min - 1) {pct(spread)} "
             f"(R0 {', '.join(fmt(v) for v in r0)}; Rc {rcs})"]
    try:
        gains = {d: gain(inputs, d) for d in designs}
        n = min(k.shape[0] for k in gains.values())
        distance = ", ".join(f"{d} {pct(frobenius_distance(gains[d], gains[reference]))}"
                             for d in designs if d != reference)
        parts.append(f"gains' relative Frobenius distance from {reference}'s (first {n} rows): "
                     + distance)
        longer = [d for d in designs if gains[d].shape[0] > n]
        if longer:
            share = ", ".join(f"{d} {pct(np.linalg.norm(gains[d][n:]) / np.linalg.norm(gains[d]))}"
                              for d in longer)
            parts.append(f"share of rows {n + 1}-{max(gains[d].shape[0] for d in longer)} "
                         f"(the VSC inputs) in the gain's Frobenius norm: {share}")
    except NotRun as why:
        parts.append(f"gains not compared: {why}")
    return "; ".join(parts), spread < NOISE


ALIKE_RULE = "R0 spread < 1 %: on their own design model the designs' costs are equal " \
    "within the 1 % the claims ask, so no test set separates them by 1 %"


@diagnostic("1a", "the designs hardly differ on their own design model", ALIKE_RULE)
def table_ii_alike(inputs):
    return designs_alike(inputs, TRAINED, "VSC")


@diagnostic("1b", "the risk tolerances' designs hardly differ on their own design model",
            ALIKE_RULE)
def tolerances_alike(inputs):
    return designs_alike(inputs, ("VSC-Risk-c0.4", "VSC-Risk", "VSC-Risk-c0.8"), "VSC-Risk")


def completed(rows, metric):
    """{(set, scenario): value} of the completed rows."""
    return {(r["set"], r["scenario"]): r[metric] for r in rows if r["completed"]}


def correlation(x, y):
    """Pearson correlation across the scenarios both completed, and their count."""
    keys = sorted(set(x) & set(y))
    if len(keys) < 3:
        return math.nan, len(keys)
    a, b = np.array([x[k] for k in keys]), np.array([y[k] for k in keys])
    if not (a.std() > 0 and b.std() > 0):
        return math.nan, len(keys)
    return float(np.corrcoef(a, b)[0, 1]), len(keys)


def spread_vs_difference(groups, pair, metric):
    """groups [(label, {design: rows})]: per group the least across-scenario std of the
    designs' `metric` against the largest difference of their means, and the correlation
    of pair's values across the scenarios."""
    ok, parts = True, []
    for label, by_design in groups:
        values = {d: completed(rows, metric) for d, rows in by_design.items()}
        arrays = {d: np.array(list(v.values())) for d, v in values.items()}
        if any(not a.size for a in arrays.values()):
            empty = [d for d, a in arrays.items() if not a.size]
            parts.append(f"{label}: no completed run of {', '.join(empty)}")
            ok = False
            continue
        mean = {d: float(a.mean()) for d, a in arrays.items()}
        std = {d: float(a.std()) for d, a in arrays.items()}
        least = min(std, key=std.get)
        hi, lo = max(mean, key=mean.get), min(mean, key=mean.get)
        difference = mean[hi] - mean[lo]
        ratio = std[least] / difference if difference > 0 else math.inf
        r, n = correlation(values[pair[0]], values[pair[1]])
        ok &= ratio > SPREAD_RATIO and r > CORRELATION
        parts.append(f"{label}: least std {fmt(std[least])} ({least}) / largest mean "
                     f"difference {fmt(difference)} ({hi} - {lo}) = {fmt(ratio)}; "
                     f"correlation {pair[0]}/{pair[1]} "
                     f"{'nan' if math.isnan(r) else f'{r:.5f}'} over {n} scenarios")
    return "; ".join(parts), ok


SPREAD_RULE = f"ratio > {SPREAD_RATIO} and correlation > {CORRELATION} at each level: the " \
    "designs' difference is within the scenarios' spread, and the scenario (its " \
    "disturbance), not the design, decides each run's value"


def delay_groups(inputs, designs, levels=None):
    delay = study(inputs, "delay")
    levels = delay.levels() if levels is None else levels(delay)
    groups = []
    for h in levels:
        delay.at(h, designs, "objective")  # NotRun naming an absent design
        groups.append((f"h_max {fmt(h)} s", {d: delay.groups[(h, d)] for d in designs}))
    return groups


@diagnostic("2a", "the disturbance, not the design, decides each scenario's objective",
            SPREAD_RULE)
def objective_spread(inputs):
    return spread_vs_difference(delay_groups(inputs, TRAINED), ("VSC", "VSC-Risk"),
                                "objective")


@diagnostic("2b", "the disturbance, not the design, decides each scenario's state cost at "
            "the highest h_max", SPREAD_RULE)
def state_cost_spread(inputs):
    return spread_vs_difference(delay_groups(inputs, ("VSC", "VSC-Risk"),
                                             lambda st: st.levels()[-1:]),
                                ("VSC", "VSC-Risk"), "state_cost")


def tolerance_groups(inputs):
    tolerance = study(inputs, "tolerance")
    designs = tolerance.designs()
    if len(designs) < 2:
        raise NotRun("results/tolerance.csv has fewer than two designs")
    by_design = {d: [r for r in tolerance.rows if r["design"] == d] for d in designs}
    order = sorted(designs, key=lambda d: by_design[d][0]["level"])
    return [("over c", by_design)], (order[0], order[-1])


@diagnostic("2c", "the disturbance, not the risk tolerance, decides each scenario's "
            "objective", SPREAD_RULE)
def tolerance_objective_spread(inputs):
    groups, pair = tolerance_groups(inputs)
    return spread_vs_difference(groups, pair, "objective")


@diagnostic("2d", "the disturbance, not the risk tolerance, decides each scenario's state "
            "cost", SPREAD_RULE)
def tolerance_state_spread(inputs):
    groups, pair = tolerance_groups(inputs)
    return spread_vs_difference(groups, pair, "state_cost")


def paired_sets(inputs, set_a, set_b):
    """'paired: k of n scenarios' of two sets with the same draws, scenario by scenario
    (sets/<set>/index.csv: the disturbance seed and, where written, the links' u), or why
    unknown."""
    tables = [(inputs.sets or {}).get(s) for s in (set_a, set_b)]
    for name, table in zip((set_a, set_b), tables):
        if table is None:
            return f"pairing not checked, sets/{name}/index.csv absent"
        if "seed" not in table.columns:
            return f"pairing not checked, sets/{name}/index.csv has no column 'seed'"
    keys = [c for c in ("seed", "delay_u") if all(c in t.columns for t in tables)]
    a, b = ({r["scenario"]: tuple(r[c] for c in keys) for r in t.rows if r["seed"]}
            for t in tables)
    common = [k for k in a if k in b]
    same = sum(a[k] == b[k] for k in common)
    return f"{set_a} and {set_b} paired (same {' and '.join(keys)}): {same} of " \
           f"{len(common)} scenarios"


def pooled_std(a, b):
    return math.sqrt((a.std ** 2 + b.std ** 2) / 2)


def level_set(st, level):
    return next((r["set"] for r in st.rows if r["level"] == level), "?")


def table_margins(inputs, designs):
    """{design: (smallest delay margin in s, its kind)} of the design table."""
    if inputs.table is None:
        raise NotRun(f"{inputs.table_path} absent")
    out = {}
    for entry in inputs.table["designs"]:
        if entry["design"] not in designs:
            continue
        found = []
        for kind, m in entry["delay_margin"].items():
            if not isinstance(m, dict) or "h_max_s" not in m:
                continue
            if m["h_max_s"] is not None:
                found.append((float(m["h_max_s"]), kind))
            elif m.get("status") == "unstable":
                found.append((0.0, kind))
        if found:
            out[entry["design"]] = min(found)
    absent = [d for d in designs if d not in out]
    if absent:
        raise NotRun(f"no delay margin of {', '.join(absent)} in {inputs.table_path}")
    return out


def table_gains_text(inputs, designs):
    """Whether the design table describes the run's gains (it is of the shipped ones)."""
    notes = []
    for d in designs:
        theirs = (inputs.table_gains or {}).get(d)
        try:
            ours = gain(inputs, d)
        except NotRun:
            continue
        if theirs is None or isinstance(theirs, str):
            notes.append(f"{d}: the table's gain {theirs or 'not named'}")
        else:
            distance = frobenius_distance(ours, theirs) if ours.shape == theirs.shape \
                else math.nan
            if not distance == 0:
                notes.append(f"{d}: the run's gain differs from the table's by {pct(distance)}")
    return "the design table's gains are the run's" if not notes else \
        "the margins may be of other gains (" + "; ".join(notes) + ")"


@diagnostic("3", "the test delays are well inside the designs' delay margins",
            f"smallest margin >= {MARGIN_RATIO} x the largest h_max, and the change of the "
            "mean from the smallest to the largest h_max (paired) < one across-scenario std: "
            "the delays hardly move the loop against what the scenarios' disturbances give")
def delay_margins(inputs):
    delay, h = highest_delay(inputs)
    designs = [d for d in TRAINED if d in delay.designs()]
    if not designs:
        raise NotRun(f"none of {', '.join(TRAINED)} in results/delay.csv")
    margins = table_margins(inputs, designs)
    least = min(margins, key=margins.get)
    value, kind = margins[least]
    ratio = value / h if h > 0 else math.inf
    parts = [f"smallest delay margin {fmt(value)} s ({least}, {kind}; "
             f"{inputs.table_path.name}) = {fmt(ratio)} x the largest h_max {fmt(h)} s; "
             + table_gains_text(inputs, designs)]
    levels = delay.levels()
    ok = ratio >= MARGIN_RATIO
    if len(levels) > 1:
        lo, hi = (delay.at(lv, ("VSC-Risk",), "objective")["VSC-Risk"]
                  for lv in (levels[0], levels[-1]))
        spread = pooled_std(lo, hi)
        d = paired_delta(hi, lo, "mean")
        moved = abs(d.value) / spread if spread > 0 else math.inf
        ok &= moved < 1
        parts.append(f"VSC-Risk's mean objective {fmt(d.b)} at h_max {fmt(levels[0])} s "
                     f"-> {fmt(d.a)} at {fmt(levels[-1])} s "
                     f"({pct(relative(d.a, d.b), sign=True)}; {d.text()}) = {fmt(moved)} x "
                     f"the across-scenario std {fmt(spread)} (pooled, {lo.completed} and "
                     f"{hi.completed} runs); "
                     + paired_sets(inputs, level_set(delay, levels[0]),
                                   level_set(delay, levels[-1])))
    return "; ".join(parts), ok


@diagnostic("4", "the delay compensator nearly restores the undelayed loop",
            "|DC - VSC| < |VSC-Risk - VSC| in mean MSFD for DC-15 and DC-30: the compensated "
            "loops stay nearer the gain they wrap than the risk design is, so VSC-Risk "
            "against the DCs is in effect VSC-Risk against VSC")
def compensator(inputs):
    delay, h = highest_delay(inputs)
    s = delay.at(h, ("VSC", "VSC-Risk", "DC-15", "DC-30"), "msfd_coi_hz2")
    m = {d: st.mean for d, st in s.items()}
    risk = relative(m["VSC-Risk"], m["VSC"])
    dc = {d: relative(m[d], m["VSC"]) for d in ("DC-15", "DC-30")}
    gap = abs(m["DC-15"] - m["VSC"])
    ratio = abs(m["DC-30"] - m["DC-15"]) / gap if gap > 0 else math.inf
    lost = [f"{d} {st.lost}/{st.runs}" for d, st in s.items() if st.lost]
    text = (f"mean MSFD at h_max {fmt(h)} s against VSC (the gain the DCs wrap): DC-15 "
            f"{pct(dc['DC-15'], True)}, DC-30 {pct(dc['DC-30'], True)}, VSC-Risk "
            f"{pct(risk, True)}; against VSC-Risk: DC-15 "
            f"{pct(relative(m['DC-15'], m['VSC-Risk']), True)}, DC-30 "
            f"{pct(relative(m['DC-30'], m['VSC-Risk']), True)}; |DC-30 - DC-15| / "
            f"|DC-15 - VSC| = {fmt(ratio)} (the estimation error 15 % -> 30 % against what "
            "separates DC-15 from VSC)")
    if lost:
        text += "; lost synchronism: " + ", ".join(lost)
    return text, all(abs(v) < abs(risk) for v in dc.values())


# The gain each test design uses is the trained design rc.csv lists (docs/reproduce.md).
RC_DESIGN = {"VSC-OP": "VSC", "VSC-Risk-OP": "VSC-Risk", "VSC-PL": "VSC"}


def risk_trade(inputs, names, risk, twin, levels=None):
    """At the levels where risk's MSFD is not below twin's (the lost counts equal), the
    change of its state and input costs, and its Rc against its twin's (rc.csv)."""
    present = [n for n in names if n in inputs.studies]
    if not present:
        raise NotRun(" and ".join(f"results/{n}.csv" for n in names) + " absent")
    a_rc, b_rc = RC_DESIGN.get(risk, risk), RC_DESIGN.get(twin, twin)
    rc = rc_rows(inputs, (a_rc, b_rc))
    rc_change = relative(rc[a_rc]["Rc"], rc[b_rc]["Rc"])
    worse, ok = [], rc_change <= -NOISE
    for name in present:
        st = inputs.studies[name]
        for lv in (st.levels() if levels is None else levels(st)):
            s = {m: st.at(lv, (risk, twin), m)
                 for m in ("msfd_coi_hz2", "state_cost", "input_cost")}
            a, b = s["msfd_coi_hz2"][risk], s["msfd_coi_hz2"][twin]
            if a.lost != b.lost or (below(a, b, "mean") and below(a, b, "worst")):
                continue
            cost = {m: relative(s[m][risk].mean, s[m][twin].mean)
                    for m in ("state_cost", "input_cost")}
            ok &= cost["input_cost"] <= -NOISE
            worse.append(f"{name} {fmt(lv)}: MSFD mean {pct(relative(a.mean, b.mean), True)}, "
                         f"max {pct(relative(a.worst, b.worst), True)}, state cost "
                         f"{pct(cost['state_cost'], True)}, input cost "
                         f"{pct(cost['input_cost'], True)}")
    rc_text = f"Rc({a_rc})/Rc({b_rc}) - 1 = {pct(rc_change, True)} (rc.csv)"
    if not worse:
        return f"{risk}'s MSFD is below {twin}'s wherever the lost counts are equal; " \
            + rc_text, False
    return f"{risk} against {twin} where its MSFD is not below: " + "; ".join(worse) + \
        "; " + rc_text, ok


RISK_RULE = "where the risk design's MSFD is not below its twin's, its input cost is >= 1 % " \
    "below and its Rc >= 1 % below its twin's: the constraint bought less risk (and input " \
    "effort), and the frequency deviation is what it gave up"


@diagnostic("5a", "the risk design trades frequency deviation for the risk it was "
            "constrained on (VSC-Risk, highest h_max)", RISK_RULE)
def risk_trade_delay(inputs):
    return risk_trade(inputs, ("delay",), "VSC-Risk", "VSC", lambda st: st.levels()[-1:])


@diagnostic("5b", "the risk design trades frequency deviation for the risk it was "
            "constrained on (VSC-Risk-OP)", RISK_RULE)
def risk_trade_op(inputs):
    return risk_trade(inputs, ("operating_point",), "VSC-Risk-OP", "VSC-OP")


@diagnostic("5c", "the risk design trades frequency deviation for the risk it was "
            "constrained on (VSC-Risk-PL)", RISK_RULE)
def risk_trade_pl(inputs):
    return risk_trade(inputs, ("packet_loss", "packet_loss_slot"), "VSC-Risk-PL", "VSC-PL")


def outages(text):
    return len([b for b in text.split(";") if b.strip()])


@diagnostic("6", "lost synchronism comes with the operating-point changes",
            "every WADC run that lost synchronism is in an operating-point set, and the lost "
            "runs have more line outages on average than the completed ones")
def lost_with_op(inputs):
    if not inputs.studies:
        raise NotRun("no results/<study>.csv")
    counts, baseline, lost_rows = {}, {}, []
    for name, st in inputs.studies.items():
        for row in st.rows:
            if row["design"] == "no-WADC":
                n = baseline.setdefault(name, [0, 0])
            else:
                n = counts.setdefault((name, row["set"], row["design"]), [0, 0])
                if row["lost_synchronism"]:
                    lost_rows.append((name, row))
            n[0] += row["lost_synchronism"]
            n[1] += 1
    by_set = {}
    for (name, set_, design), n in counts.items():
        if n[0]:
            by_set.setdefault((name, set_), []).append(f"{design} {n[0]}/{n[1]}")
    listed = [f"{name} {set_}: {', '.join(v)}" for (name, set_), v in by_set.items()]
    parts = ["WADC lost runs: " + ("; ".join(listed) or "none")]
    if baseline:
        parts.append("no-WADC (not in the rule): " + ", ".join(
            f"{name} {n[0]}/{n[1]}" for name, n in baseline.items()))
    outside = [name for name, _ in lost_rows if name != "operating_point"]
    op = inputs.studies.get("operating_point")
    more = False
    if op is not None:
        lost_out, done_out, index = [], [], {}
        for row in op.rows:
            if row["design"] == "no-WADC":
                continue
            if row["set"] not in index:
                table = (inputs.sets or {}).get(row["set"])
                if table is None:
                    raise NotRun(f"sets/{row['set']}/index.csv absent")
                index[row["set"]] = {r["scenario"]: outages(r["branches_out"])
                                     for r in table.rows}
            out = index[row["set"]].get(row["scenario"])
            if out is None:
                raise NotRun(f"scenario {row['scenario']} absent from "
                             f"sets/{row['set']}/index.csv")
            if row["lost_synchronism"]:
                lost_out.append(out)
            elif row["completed"]:
                done_out.append(out)
        lost_mean = float(np.mean(lost_out)) if lost_out else math.nan
        done_mean = float(np.mean(done_out)) if done_out else math.nan
        more = lost_mean > done_mean
        by_count = ", ".join(f"{k} out {lost_out.count(k)}/{lost_out.count(k) + done_out.count(k)}"
                             for k in sorted(set(lost_out) | set(done_out)))
        parts.append("line outages (sets/<set>/index.csv, branches_out) of the operating-point "
                     f"runs: lost mean {fmt(lost_mean)} over {len(lost_out)} runs, completed "
                     f"mean {fmt(done_mean)} over {len(done_out)} runs; lost/runs by lines "
                     f"out: {by_count}")
    return "; ".join(parts), bool(lost_rows) and not outside and more


@diagnostic("7", "the scenarios' disturbances move the MSFD more than p does",
            "every step of p where the mean MSFD does not rise by 1 % moves it (paired) by "
            "less than one across-scenario std (|change| / pooled std < 1), with the lost "
            "counts equal")
def loss_levels_vs_draws(inputs):
    present = [n for n in ("packet_loss", "packet_loss_slot") if n in inputs.studies]
    if not present:
        raise NotRun("results/packet_loss.csv and results/packet_loss_slot.csv absent")
    ok, failing, seeds = True, [], []
    for name in present:
        st = inputs.studies[name]
        levels = st.levels()
        for lo, hi in zip(levels, levels[1:]):
            seeds.append(paired_sets(inputs, level_set(st, lo), level_set(st, hi)))
        for design in ("VSC-PL", "VSC-Risk-PL"):
            series = [st.at(lv, (design,), "msfd_coi_hz2")[design] for lv in levels]
            for lv_a, lv_b, a, b in zip(levels, levels[1:], series, series[1:]):
                if below(a, b, "mean"):
                    continue
                if a.lost != b.lost:
                    ok = False
                    failing.append(f"{name} {design} p {fmt(lv_a)} -> {fmt(lv_b)}: lost "
                                   f"{a.lost} -> {b.lost}")
                    continue
                spread = pooled_std(a, b)
                d = paired_delta(b, a, "mean")
                moved = abs(d.value) / spread if spread > 0 else math.inf
                ok &= moved < 1
                failing.append(f"{name} {design} p {fmt(lv_a)} -> {fmt(lv_b)}: "
                               f"{pct(relative(d.a, d.b), True)} ({d.text()}), "
                               f"{fmt(moved)} std")
    pairing = "; " + ", ".join(seeds)
    if not failing:
        return "the mean MSFD rises by 1 % at every step of p" + pairing, False
    return "steps that do not rise: " + "; ".join(failing) + pairing, ok


@diagnostic("8", "the worst peak is one scenario's first swing, the same for every design",
            "the set's worst bus-3 peak differs by < 1 % across the WADC designs at the "
            "highest h_max and is the same scenario's for each: that scenario's impulse sets "
            "it, whatever the design")
def peak_first_swing(inputs):
    delay, h = highest_delay(inputs)
    designs = [d for d in delay.designs(h) if d != "no-WADC"]
    worst = {}
    for d in designs:
        stats = delay.stats(h, d, "peak_bus3_hz")
        peaks = completed(delay.groups[(h, d)], "peak_bus3_hz")
        if stats.lost or not peaks:
            worst[d] = (math.inf, "a lost run")
        else:
            key = max(peaks, key=peaks.get)
            worst[d] = (peaks[key], key[1])
    values = [v for v, _ in worst.values()]
    spread = max(values) / min(values) - 1 if min(values) > 0 else math.nan
    scenarios = sorted({k for _, k in worst.values()})
    per_scenario = {}
    for d in designs:
        for key, value in completed(delay.groups[(h, d)], "peak_bus3_hz").items():
            per_scenario.setdefault(key, []).append(value)
    others = [max(v) / min(v) - 1 for v in per_scenario.values() if len(v) > 1 and min(v) > 0]
    text = (f"at h_max {fmt(h)} s the worst bus-3 peak of {', '.join(designs)}: "
            + ", ".join(f"{d} {fmt(v)} Hz ({k})" for d, (v, k) in worst.items())
            + f", spread (max/min - 1) {pct(spread)} (results/delay.csv); the largest spread of "
            f"any one scenario's peak across the designs, for comparison: "
            f"{pct(max(others)) if others else 'nan'}")
    if "fig4" in inputs.traces:
        table, meta = inputs.traces["fig4"]
        time = np.array([r["time_s"] for r in table.rows])
        at = []
        for column in table.columns[1:]:
            y = np.array([r[column] for r in table.rows])
            if np.isfinite(y).any():
                i = int(np.nanargmax(np.abs(y)))
                at.append(f"{column} at t = {fmt(time[i])} s (sample {i} of {len(time)})")
        text += f"; traces/fig4.csv ({meta.get('scenario', '?')}) peaks: " + ", ".join(at)
    return text, spread < NOISE and len(scenarios) == 1


# Claim id -> the diagnostics that may explain it when it does not hold, each with the
# words its evidence must contain for it to apply (None: always). Any claim whose evidence
# says the lost-synchronism counts decided also consults diagnostic 6.
CITES = {
    "1": [("4", None), ("5a", None), ("3", None)],
    "2": [("4", None), ("3", None)],
    "3": [("1a", EQUAL), ("2a", None)],
    "4": [("1a", EQUAL), ("2a", None)],
    "5": [("3", None)],
    "6": [("1a", EQUAL)],
    "8": [("1a", EQUAL), ("2b", None), ("5a", None)],
    "9a": [("1b", EQUAL), ("2d", None)],
    "9b": [("1b", EQUAL), ("2c", None)],
    "10": [("5b", None)],
    "10s": [("6", None)],
    "11": [("5c", None)],
    "11b": [("7", None)],
    "12": [("6", None)],
}


def make_diagnostics(inputs):
    """{key: Diagnostic} of every diagnostic, computed or with why not."""
    out = {}
    for key, title, rule, fn in DIAGNOSTICS:
        try:
            text, met = fn(inputs)
            out[key] = Diagnostic(key, title, rule, text, bool(met))
        except NotRun as why:
            out[key] = Diagnostic(key, title, rule, missing=str(why))
    return out


def cites(cid, evidence):
    listed = list(CITES.get(cid, []))
    if DECIDES in evidence and all(key != "6" for key, _ in listed):
        listed.append(("6", None))
    return listed


def consulted(cid, evidence, diagnostics):
    """(the diagnostics a claim consults, the keys it skips: their words not in evidence)."""
    listed = cites(cid, evidence)
    used = [diagnostics[key] for key, words in listed if words is None or words in evidence]
    skipped = [key for key, words in listed if not (words is None or words in evidence)]
    return used, skipped


def reason_line(cid, evidence, diagnostics):
    """The reason in a line: the first diagnostic met, with how many more."""
    met = [d for d in consulted(cid, evidence, diagnostics)[0] if d.met]
    if not met:
        return "no diagnostic of this tool explains it"
    more = f" (+{len(met) - 1} more)" if len(met) > 1 else ""
    return f"({met[0].key}) {met[0].title}{more}"


def reason(cid, evidence, diagnostics):
    """Why a claim that does not hold fails here: the diagnostics whose rule is met (and
    those not computed, naming the file absent), or all consulted when none is met."""
    listed = cites(cid, evidence)
    if not listed:
        return f"no diagnostic of this tool addresses claim {cid}; the evidence gives its numbers"
    used, skipped = consulted(cid, evidence, diagnostics)
    met = [d for d in used if d.met]
    absent = [d for d in used if d.met is None]
    if met:
        return "; ".join(d.sentence() for d in met + absent)
    note = "; ".join(f"({key}) not consulted: the evidence has no '{words}'"
                     for key, words in listed if key in skipped)
    pieces = [d.sentence() for d in used] + ([note] if note else [])
    head = "no diagnostic could be computed: " if len(absent) == len(used) and used else \
        "none of the diagnostics explains it: "
    return head + "; ".join(pieces)


# Claim id -> (the claim in a few words, where the paper shows it), for the summary table.
SUMMARY = {
    "1": ("VSC-Risk fluctuates less than DC-15 and DC-30", "Fig. 4"),
    "2": ("DC-30 is worse than DC-15 (peak, settling, MSFD)", "Fig. 4"),
    "3": ("risk: mean slightly up, std and max down", "Fig. 8"),
    "4": ("VSC beats SG, VSC-Risk beats SG-Risk", "Fig. 8"),
    "5": ("performance degrades with delay", "Fig. 5"),
    "6": ("risk and VSCs raise inter-area damping", "Table III"),
    "7": ("risk designs meet Rc <= c, their twins do not", "Sec. V-B"),
    "8": ("risk cuts the state cost and its range at high delay", "Fig. 9"),
    "9a": ("a smaller c: smaller state cost, mean and std", "Fig. 10(b)"),
    "9b": ("a smaller c: smaller objective, higher std", "Fig. 10(a)"),
    "10": ("VSC-Risk-OP lowers the MSFD at every level", "Fig. 12"),
    "10s": ("VSC-Risk-OP keeps synchronism where VSC-OP loses it", "Fig. 12"),
    "11": ("VSC-Risk-PL lowers the MSFD at every p", "Fig. 14"),
    "11b": ("the MSFD grows with p", "Fig. 14"),
    "12": ("no WADC run loses synchronism", "-"),
    "13": ("training ends below its start gain", "Fig. 3"),
}


CLAIM_HEADER = ["id", "source", "claim", "paper", "project", "holds", "evidence", "reason",
                "decisive", "reason_line"]
HOLDS, EVIDENCE, REASON, DECISIVE, REASON_LINE = 5, 6, 7, 8, 9  # columns of a claim row


def make_claims(inputs, diagnostics):
    """Rows of CLAIM_HEADER; decisive: the comparison that fails (else the first), paired
    with its CI where the claim compares sets; reason_line: the reason in a line."""
    rows = []
    for cid, source, text, paper, judge in CLAIMS:
        try:
            project, ok, evidence, summary = judge(inputs)
            why = "" if ok else reason(cid, evidence, diagnostics)
            line = "meets its rule" if ok else reason_line(cid, evidence, diagnostics)
            rows.append([cid, source, text, paper, project, verdict(ok), evidence, why, summary,
                         line])
        except NotRun as why:
            rows.append([cid, source, text, paper, "", "not run", str(why), "", "",
                         f"not run: {why}"])
    return rows


# ---------------------------------------------------------------------------------------
# The report
# ---------------------------------------------------------------------------------------

MAX_CELL = 300  # characters of a table cell; longer text goes to the appendix


def md_cell(value):
    text = str(value).replace("\n", " ")
    if len(text) > MAX_CELL:
        text = text[:MAX_CELL - 1] + "…"
    return text.replace("|", "\\|")


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(md_cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def settings_section(inputs):
    if inputs.manifest is None:
        return "## Run settings\n\nmanifest.json absent."
    rows = setting_rows("", inputs.manifest)
    return "## Run settings (manifest.json)\n\nA value longer than a cell ends in '…'; " \
        "manifest.json has it in full.\n\n" + md_table(["setting", "value"], rows)


def setting_text(value):
    if isinstance(value, dict):
        return ", ".join(f"{k}: {setting_text(v)}" for k, v in value.items())
    if isinstance(value, list):
        return ", ".join(setting_text(v) for v in value)
    return value if isinstance(value, str) else fmt(value) if isinstance(
        value, (int, float)) else json.dumps(value)


def setting_rows(prefix, settings, split=True):
    """[key, value] rows of a settings object, a top-level object too long for a cell split
    into a row per key (deeper ones are cut at the cell's length: manifest.json has them)."""
    rows = []
    for key, value in settings.items():
        text = setting_text(value)
        if split and isinstance(value, dict) and len(text) > MAX_CELL:
            rows += setting_rows(f"{prefix}{key}.", value, split=False)
        else:
            rows.append([prefix + key, text])
    return rows


def studies_section(inputs):
    """Per study, level and design: counts and the statistics the claims use."""
    parts = ["## Studies run"]
    for name in STUDIES:
        if name not in inputs.studies:
            parts.append(f"### {name}\n\nnot run (results/{name}.csv absent)")
            continue
        st = inputs.studies[name]
        rows = []
        for lv in st.levels():
            for d in st.designs(lv):
                obj, sc = st.stats(lv, d, "objective"), st.stats(lv, d, "state_cost")
                msfd, peak = st.stats(lv, d, "msfd_coi_hz2"), st.stats(lv, d, "peak_bus3_hz")
                rows.append([fmt(lv), d, obj.runs, obj.completed, obj.lost, fmt(obj.mean),
                             fmt(obj.std), fmt(obj.min), fmt(obj.max), fmt(sc.mean),
                             fmt(msfd.mean), fmt(msfd.worst), fmt(peak.worst)])
        wall = sum(r["wall_s"] for r in st.rows if math.isfinite(r["wall_s"]))
        parts.append(f"### {name}\n\n{len(st.rows)} runs, {fmt(wall)} s of wall time. Level: "
                     f"{LEVEL_AXIS[name]}. Statistics over the completed runs; a lost-"
                     "synchronism run makes the worst case inf.\n\n" + md_table(
                         ["level", "design", "runs", "completed", "lost", "objective mean",
                          "std", "min", "max", "state cost mean", "MSFD mean",
                          "MSFD worst", "peak bus 3 worst, whole run (Hz)"], rows))
    return "\n\n".join(parts)


def modes_section(inputs):
    head = "## Table III: modes and damping ratios\n\n"
    if inputs.modes is None:
        return head + "not run (modes.csv absent)"
    rows, shown = [], set()
    designs = ordered(r["design"] for r in inputs.modes.rows)
    for design in ["open-loop"] + [d for d in designs if d != "open-loop"]:
        modes = sorted((r for r in inputs.modes.rows if r["design"] == design),
                       key=lambda r: r["freq_hz"])
        first = True
        for r in modes:
            key = (design, r["real"], abs(r["imag"]))
            if key in shown:  # a conjugate of a listed mode
                continue
            shown.add(key)
            star = " *" if r["inter_area"] else ""
            rows.append([design if first else "", f"{r['real']:.3f} ± j{abs(r['imag']):.3f}{star}",
                         f"{r['freq_hz']:.3f}", f"{r['damping']:.3f}"])
            first = False
    least = least_inter_area_damping(inputs)
    summary = ", ".join(f"{d} {fmt(z)}" for d, z in least.items())
    return head + md_table(["design", "eigenvalue", "mode (Hz)", "damping ratio"], rows) + \
        f"\n\n\\* inter-area mode. Least inter-area damping ratio: {summary or 'none marked'}."


def rc_section(inputs):
    head = "## Risk: Rc against c (rc.csv)\n\n"
    if inputs.rc is None:
        return head + "not run (rc.csv absent)"
    rows = [[r["design"], fmt(r["R0"]), fmt(r["Rc"]), fmt(r["Rc_standard_error"]), fmt(r["c"]),
             "-" if math.isnan(r["c"]) else verdict(r["Rc"] <= r["c"]), fmt(r["lambda"])]
            for r in inputs.rc.rows]
    return head + md_table(["design", "R0", "Rc", "Rc SE", "c", "Rc <= c", "λ"], rows)


def dds_section(inputs):
    """The same scenarios in-process and through DDS, one row per (design, scenario,
    quantity), with the largest relative difference from the in-process run."""
    head = "## DDS runs against in-process (dds.csv)\n\n"
    if inputs.dds is None:
        return head + "not run (dds.csv absent)"
    present = list(dict.fromkeys(r["run"] for r in inputs.dds.rows))
    runs = [k for k in DDS_RUNS if k in present] + [k for k in present if k not in DDS_RUNS]
    by_key = {(r["design"], r["scenario"], r["run"]): r for r in inputs.dds.rows}
    pairs = list(dict.fromkeys((r["design"], r["scenario"]) for r in inputs.dds.rows))
    # Beyond the schema: what the runs report of their pace (realtime's lateness, ...).
    extra = [c for c in inputs.dds.rows[0] if c not in DDS_SCHEMA and c != "_line"] if pairs else []
    rows = []
    for design, scenario in pairs:
        for q in ("msfd_coi_hz2", "peak_bus3_hz", "seen_freq_hz", "seen_damping", "completed", *extra):
            values = [by_key.get((design, scenario, k), {}).get(q) for k in runs]
            base = by_key.get((design, scenario, "in-process"), {}).get(q)
            diffs = [abs(relative(float(v), float(base))) for v in values
                     if v is not None and base is not None]
            worst = max((d for d in diffs if not math.isnan(d)), default=math.nan)
            rows.append([design, scenario, q] + ["–" if v is None else fmt(v) for v in values]
                        + [f"{100 * worst:.2f} %" if math.isfinite(worst) else fmt(worst)])
    return head + md_table(["design", "scenario", "quantity"] + runs +
                           ["largest difference from in-process"], rows)


def diagnostics_section(diagnostics, claims):
    """Every diagnostic with its rule, its numbers and the claims whose reason cites it."""
    can = {}
    for cid, listed in CITES.items():
        for key, _ in listed:
            can.setdefault(key, []).append(cid)
    lines = ["## Why this model differs from the paper", "",
             "Each diagnostic is computed from this folder's CSVs (and the gain files and "
             "design table named) and judged by its one-line rule. The `reason` of a claim "
             "that does not hold quotes the diagnostics it consults whose rule is met (all "
             "it consults when none is)."]
    failing = [row for row in claims if row[HOLDS] == "no"]
    explained = [row[0] for row in failing if any(
        f"({key}) {d.title}" in row[REASON] and d.met for key, d in diagnostics.items())]
    if failing:
        lines += ["", f"Of the {len(failing)} claims that do not hold, {len(explained)} have a "
                  "diagnostic whose rule is met" + (f" ({', '.join(explained)})" if explained
                                                     else "") + "."]
    for key, d in diagnostics.items():
        cited = [row[0] for row in claims if f"({key}) {d.title}" in row[REASON]]
        state = "not computed" if d.met is None else "met" if d.met else "not met"
        explains = can.get(key, [])
        lines += ["", f"- **({key}) {d.title}** — may explain claim"
                  f"{'s' if len(explains) > 1 else ''} {', '.join(explains) or '-'}; in the "
                  f"reason of {', '.join(cited) or 'none'}. Rule: {d.rule}: **{state}**. "
                  + (f"Not computed: {d.missing}." if d.met is None else f"{d.text}.")]
    return "\n".join(lines)


def figure_section(figure):
    title = f"## {figure.name.replace('fig', 'Fig. ')}"
    if figure.not_run:
        return f"{title}\n\nnot run ({figure.not_run})"
    body = [title, "", figure.caption, "", f"![{figure.name}](figures/{figure.name}.png)", "",
            f"Data as plotted: [figures/{figure.name}.csv](figures/{figure.name}.csv)"]
    if figure.note:
        body += ["", figure.note]
    return "\n".join(body)


SUMMARY_HEADER = ["id", "claim", "paper's figure", "holds?", "paired Δ with 95 % CI",
                  "reason"]


def summary_rows(claims, source):
    return [[c[0], SUMMARY.get(c[0], (c[2], "-"))[0], SUMMARY.get(c[0], ("", "-"))[1],
             c[HOLDS], c[DECISIVE] or "-", c[REASON_LINE]] for c in claims if c[1] == source]


def summary_section(claims):
    """The claims in a screen: the paper's, then the project's own findings apart."""
    return ("## Summary\n\n" + md_table(SUMMARY_HEADER, summary_rows(claims, PAPER))
            + "\n\n### The project's own findings (not the paper's claims)\n\n"
            + md_table(SUMMARY_HEADER, summary_rows(claims, PROJECT)))


def claims_appendix(claims):
    """Every claim in full: its rule, the paper's words, this run's numbers, the evidence
    and the reason, as paragraphs (no table cell holds them)."""
    parts = ["## Appendix: the claims in full", "holds: whether the run's numbers meet the "
             "claim's rule. A relative difference below 1 % is 'equal within 1 %' and "
             "supports no 'smaller' or 'larger'; a 'smaller' or 'larger' also needs the paired "
             "95 % CI on its side of 0. " + PAIRING_RULE + " reason: for a claim that does not "
             "hold, the diagnostics (section 'Why this model differs from the paper') that "
             "explain it."]
    for c in claims:
        whose = "the paper's" if c[1] == PAPER else "the project's own finding, not the paper's"
        parts.append(f"### Claim {c[0]} ({whose}): holds: {c[HOLDS]}\n\n{c[2]}\n\n"
                     f"Paper: {c[3]}\n\nThis run: {c[4] or '-'}\n\nEvidence: {c[EVIDENCE]}"
                     + (f"\n\nReason: {c[REASON]}" if c[REASON] else ""))
    return "\n\n".join(parts)


def report(run, inputs, figures, claims, diagnostics):
    paper = [c[HOLDS] for c in claims if c[1] == PAPER]
    counts = ", ".join(f"{paper.count(v)} {v}" for v in ("yes", "no", "not run"))
    by_name = {f.name: f for f in figures}
    parts = [f"# Section V reproduced: {run.resolve().name}",
             "Written by tools/section5_report.py from this folder's CSVs; every number "
             f"below is computed from them. The paper's claims: {counts}.\n"
             "Rules, evidence and diagnostics: the appendix and the sections after the "
             "summary; every comparison of sets is paired by scenario.",
             summary_section(claims),
             settings_section(inputs),
             diagnostics_section(diagnostics, claims),
             figure_section(by_name["fig3"]), rc_section(inputs), modes_section(inputs)]
    parts += [figure_section(by_name[f"fig{n}"]) for n in range(4, 15)]
    parts += [studies_section(inputs), dds_section(inputs), claims_appendix(claims)]
    return "\n\n".join(parts) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="the folder `wadc reproduce` wrote")
    parser.add_argument("--design-table", type=Path, default=DESIGN_TABLE,
                        help="the designs' delay margins (default: %(default)s)")
    args = parser.parse_args(argv)
    run = args.run_dir
    if not run.is_dir():
        print(f"section5_report.py: {run}: not a folder", file=sys.stderr)
        return 2
    try:
        inputs = load_inputs(run, args.design_table)
    except InputError as e:
        print(f"section5_report.py: {e if e.external else f'{run}/{e}'}", file=sys.stderr)
        return 2
    figures = make_figures(inputs, run / "figures")
    diagnostics = make_diagnostics(inputs)
    claims = make_claims(inputs, diagnostics)
    write_atomic(run / "claims.csv", csv_text(CLAIM_HEADER, claims))
    write_atomic(run / "report.md", report(run, inputs, figures, claims, diagnostics))
    drawn = sum(not f.not_run for f in figures)
    held = [c[HOLDS] for c in claims]
    print(f"{run}: {drawn}/{len(figures)} figures, claims: {held.count('yes')} hold, "
          f"{held.count('no')} do not, {held.count('not run')} not run; report.md written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
