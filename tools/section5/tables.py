"""Table III (the modes and their damping), Rc against c, and the design table's delay
margins and gains."""
import math

import numpy as np

from .inputs import NotRun, ordered
from .output import csv_text, md_table
from .paper import TABLE3_BAND_HZ, TABLE3_MODES
from .words import fmt, pct, verdict


def least_inter_area_damping(inputs):
    """{design: least damping ratio over its modes marked inter-area}."""
    if inputs.modes is None:
        raise NotRun("modes.csv absent")
    least = {}
    for row in inputs.modes.rows:
        if row["inter_area"]:
            least[row["design"]] = min(least.get(row["design"], math.inf), row["damping"])
    return least


def open_loop_stable(inputs):
    """The no-WADC loop's stability as the design table's linear delay margin says (True,
    False), or None when the design table is absent or does not list it."""
    for entry in (inputs.table or {}).get("designs", []):
        if entry.get("design") in ("no WADC", "no-WADC"):
            status = entry["delay_margin"].get("linear", {}).get("status")
            return None if status is None else status != "unstable"
    return None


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


FULL_SPECTRUM = "table3-full.csv"
FULL_SPECTRUM_HEADER = ["design", "real", "imag", "freq_hz", "damping", "inter_area",
                        "in_table3"]


def spectrum(inputs):
    """{design: its modes by frequency, a conjugate pair once}, the open loop first."""
    designs = ordered(r["design"] for r in inputs.modes.rows)
    out = {}
    for design in ["open-loop"] + [d for d in designs if d != "open-loop"]:
        seen, modes = set(), []
        for r in sorted((r for r in inputs.modes.rows if r["design"] == design),
                        key=lambda r: r["freq_hz"]):
            key = (r["real"], abs(r["imag"]))
            if key not in seen:
                seen.add(key)
                modes.append(r)
        if modes:
            out[design] = modes
    return out


def table3_modes(modes):
    """The modes Table III shows of a design: its TABLE3_MODES lowest in TABLE3_BAND_HZ
    (the inter-area modes and the slowest local ones)."""
    low, high = TABLE3_BAND_HZ
    return [r for r in modes if low <= r["freq_hz"] <= high][:TABLE3_MODES]


def full_spectrum_text(inputs):
    """Every mode of modes.csv, marked whether Table III shows it."""
    rows = []
    for design, modes in spectrum(inputs).items():
        shown = {id(r) for r in table3_modes(modes)}
        rows += [[design, r["real"], r["imag"], r["freq_hz"], r["damping"],
                  int(r["inter_area"]), int(id(r) in shown)] for r in modes]
    return csv_text(FULL_SPECTRUM_HEADER, rows)


def modes_section(inputs):
    head = "## Table III: modes and damping ratios\n\n"
    if inputs.modes is None:
        return head + "not run (modes.csv absent)"
    rows = []
    for design, modes in spectrum(inputs).items():
        cells = [f"{r['freq_hz']:.3f} Hz, {r['damping']:.3f}{' *' if r['inter_area'] else ''}"
                 for r in table3_modes(modes)]
        rows.append([design] + cells + [""] * (TABLE3_MODES - len(cells)))
    least = least_inter_area_damping(inputs)
    summary = ", ".join(f"{d} {fmt(z)}" for d, z in least.items())
    low, high = TABLE3_BAND_HZ
    return (head + f"Per design its {TABLE3_MODES} lowest modes in {low:g}-{high:g} Hz as the "
            "paper's table has them: frequency, damping ratio. Every mode of modes.csv: "
            f"[{FULL_SPECTRUM}]({FULL_SPECTRUM}).\n\n"
            + md_table(["design"] + [f"mode {n + 1}" for n in range(TABLE3_MODES)], rows)
            + f"\n\n\\* inter-area mode. Least inter-area damping ratio: "
            f"{summary or 'none marked'}.")


def rc_section(inputs):
    head = "## Risk: Rc against c (rc.csv)\n\n"
    if inputs.rc is None:
        return head + "not run (rc.csv absent)"
    rows = [[r["design"], fmt(r["R0"]), fmt(r["Rc"]), fmt(r["Rc_standard_error"]), fmt(r["c"]),
             "-" if math.isnan(r["c"]) else verdict(r["Rc"] <= r["c"]), fmt(r["lambda"])]
            for r in inputs.rc.rows]
    return head + md_table(["design", "R0", "Rc", "Rc SE", "c", "Rc <= c", "λ"], rows)
