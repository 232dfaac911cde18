"""Reading and validating a run folder's inputs; the runs of a study by level and design.

A malformed input raises InputError naming the file, column and line; an absent one reads
as None, and what needs it raises NotRun saying which file is missing."""
import csv
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .paper import DESIGN_ORDER, OFFLINE, STUDIES, TRACE_FIGURES, TRAINED
from .words import fmt

ROOT = Path(__file__).resolve().parents[2]  # the repository: tools/section5/ is in it
DESIGN_TABLE = ROOT / "scenarios/gains/design-table.json"
# Cell kinds: text, 0/1, an integer, a finite number, a number that may be nan/inf or
# empty (-> nan).
STR, BOOL, INT, NUM, VALUE = "text", "0/1", "integer", "number", "number or empty"
RESULT_SCHEMA = {"study": STR, "set": STR, "level": NUM, "scenario": STR, "design": STR,
                 "completed": BOOL, "lost_synchronism": BOOL, "reached_s": VALUE,
                 "state_cost": VALUE, "input_cost": VALUE, "objective": VALUE,
                 "msfd_coi_hz2": VALUE, "msfd_bus3_hz2": VALUE, "peak_coi_hz": VALUE,
                 "peak_bus3_hz": VALUE, "swing_peak_bus3_hz": VALUE, "settling_bus3_s": VALUE,
                 "seen_freq_hz": VALUE, "seen_damping": VALUE, "wall_s": VALUE}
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
        if name in TRAINED + tuple(OFFLINE.values()) and isinstance(entry.get("gain"), str):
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
              for d in TRAINED + tuple(OFFLINE.values()) if curve_file(run, d)}
    manifest = read_json(run, "manifest.json")
    table, table_gains = read_design_table(design_table, run)
    return Inputs(manifest=manifest, studies=studies,
                  traces={f: t for f, t in traces.items() if t is not None},
                  modes=read_csv(run, "modes.csv", MODES_SCHEMA), curves=curves,
                  baseline=read_baseline(run), rc=read_csv(run, "rc.csv", RC_SCHEMA),
                  dds=read_csv(run, "dds.csv", DDS_SCHEMA, others=VALUE),
                  gains=read_gains(run, manifest),
                  table=table, table_path=design_table, table_gains=table_gains,
                  sets=read_sets(run))


def as_formulation(inputs, alias):
    """The inputs with each design alias[d] standing in for d (d's own rows, curves, trace
    columns and table entries dropped, alias[d]'s renamed d), so that every claim judges the
    other formulation of a risk design by the same code; the offline designs alias does not
    name are dropped (an empty alias: the gain-following designs alone)."""
    inverse = {v: k for k, v in alias.items()}
    alias = dict(alias) | {d: None for d in OFFLINE.values() if d not in inverse}

    def rows(table_rows):
        return [dict(r, design=inverse.get(r["design"], r["design"])) for r in table_rows
                if r["design"] not in alias]

    def table(t):
        return None if t is None else Table(t.columns, rows(t.rows))

    def by_design(d):
        return None if d is None else {inverse.get(k, k): v for k, v in d.items()
                                       if k not in alias}

    def trace(t):
        tab, meta = t
        rename = {c: inverse[c] for c in tab.columns if c in inverse}
        keep = [c for c in tab.columns if c not in alias]
        new_rows = [{rename.get(c, c): r[c] for c in keep} | {"_line": r["_line"]}
                    for r in tab.rows]
        curves = {rename.get(c, c): text for c, text in meta.get("curves", {}).items()
                  if c not in alias}
        return Table([rename.get(c, c) for c in keep], new_rows), dict(meta, curves=curves)

    design_table = inputs.table
    if design_table is not None:
        entries = [dict(e, design=inverse.get(e["design"], e["design"]))
                   for e in design_table["designs"] if e["design"] not in alias]
        design_table = dict(design_table, designs=entries)
    return replace(inputs, studies={n: Study(n, rows(st.rows)) for n, st in inputs.studies.items()},
                   traces={f: trace(t) for f, t in inputs.traces.items()},
                   modes=table(inputs.modes), curves=by_design(inputs.curves),
                   rc=table(inputs.rc), dds=table(inputs.dds), gains=by_design(inputs.gains),
                   table=design_table,
                   table_gains=by_design(inputs.table_gains))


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
    known = [d for d in DESIGN_ORDER + tuple(OFFLINE.values()) if d in unique]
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


PAPER_MAX_DELAY_S = 0.10  # the paper's highest h_max; the study goes on past the margins


def paper_levels(delay):
    """The delay study's levels within the paper's range (all when none is): where the
    paper's claims at 'the highest h_max' are judged; the levels past it are the regime
    map's."""
    within = [h for h in delay.levels() if h <= PAPER_MAX_DELAY_S + 1e-9]
    return within or delay.levels()


def highest_delay(inputs):
    delay = study(inputs, "delay")
    return delay, paper_levels(delay)[-1]
