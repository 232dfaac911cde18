"""report.md: the summary table, the settings, the diagnostics, the figures and tables,
and an appendix with every claim in full."""
import json
import math
import os
from pathlib import Path

from .claims import (DECISIVE, EVIDENCE, FORMULATION, HOLDS, PAPER, PROJECT, REASON,
                     REASON_LINE)
from .inputs import DDS_SCHEMA, ROOT, NotRun
from .output import MAX_CELL, md_table
from .paired import PAIRING_RULE
from .paper import DDS_RUNS, DEPARTURES, GAIN_FOLLOWING, LEVEL_AXIS, STUDIES
from .reasons import CITES
from .tables import modes_section, rc_section, table_margins
from .words import fmt, relative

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


def deviations_section(run):
    """The places this project departs from the paper, each linked to where the repository
    justifies it (the link relative to the report, wherever the run folder is)."""
    lines = ["## Where this project departs from the paper", ""]
    for what, how, doc, anchor in DEPARTURES:
        link = Path(os.path.relpath(ROOT / doc, run.resolve())).as_posix()
        lines.append(f"- **{what}**: {how} ([{doc}]({link}#{anchor}))")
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
    extra = [c for c in inputs.dds.rows[0] if c not in DDS_SCHEMA and c != "_line"] \
        if pairs else []
    rows = []
    for design, scenario in pairs:
        for q in ("msfd_coi_hz2", "peak_bus3_hz", "seen_freq_hz", "seen_damping", "completed",
                  *extra):
            values = [by_key.get((design, scenario, k), {}).get(q) for k in runs]
            base = by_key.get((design, scenario, "in-process"), {}).get(q)
            diffs = [abs(relative(float(v), float(base))) for v in values
                     if v is not None and base is not None]
            worst = max((d for d in diffs if not math.isnan(d)), default=math.nan)
            rows.append([design, scenario, q] + ["–" if v is None else fmt(v) for v in values]
                        + [f"{100 * worst:.2f} %" if math.isfinite(worst) else fmt(worst)])
    return head + md_table(["design", "scenario", "quantity"] + runs +
                           ["largest difference from in-process"], rows) + "\n\n" + \
        command_ages_text(inputs)


def command_ages_text(inputs):
    """Whether the realtime runs' commands came older than the design's delay margin: past
    it, the run measures the network path, not the design."""
    aged = [r for r in inputs.dds.rows if r["run"] == "realtime"
            and isinstance(r.get("command_age_s_p99"), float)
            and math.isfinite(r["command_age_s_p99"])]
    if not aged:
        return "Command ages: not in dds.csv (no realtime run, or an older run folder)."
    try:
        margins = table_margins(inputs, sorted({r["design"] for r in aged}))
    except NotRun as why:
        return f"Command ages against the delay margins: not compared ({why})."
    past = [f"{r['design']} {r['scenario']} ({fmt(r['command_age_s_p99'])} s against "
            f"{fmt(margins[r['design']][0])} s)" for r in aged
            if r["command_age_s_p99"] > margins[r["design"]][0]]
    oldest = max(aged, key=lambda r: r["command_age_s_p99"])
    if past:
        return ("Realtime runs whose p99 command age exceeds their design's smallest delay "
                "margin (design-table.json): " + "; ".join(past) + ". These runs measure the "
                "network path past the margin and say nothing about the designs.")
    return (f"Every realtime run's p99 command age is within its design's smallest delay "
            f"margin (the oldest: {oldest['design']} {oldest['scenario']}, "
            f"{fmt(oldest['command_age_s_p99'])} s against "
            f"{fmt(margins[oldest['design']][0])} s): the runs compare the designs.")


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
    failing = [row for row in claims if row[HOLDS] == "no" and row[FORMULATION] != "offline"]
    explained = [row[0] for row in failing if any(
        f"({key}) {d.title}" in row[REASON] and d.met for key, d in diagnostics.items())]
    if failing:
        lines += ["", f"Of the {len(failing)} claims that do not hold, {len(explained)} have a "
                  "diagnostic whose rule is met" + (f" ({', '.join(explained)})" if explained
                                                     else "") + "."]
    for key, d in diagnostics.items():
        cited = list(dict.fromkeys(row[0] for row in claims
                                   if f"({key}) {d.title}" in row[REASON]))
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


SUMMARY_HEADER = ["id", "claim", "paper's figure", "holds? gain-following / offline",
                  "paired Δ with 95 % CI (gain-following)", "reason (gain-following)"]


def summary_rows(claims, source):
    """A row per claim: its verdict for each formulation of the risk designs (a project
    finding has one), the gain-following one's evidence."""
    offline = {c[0]: c[HOLDS] for c in claims if c[FORMULATION] == "offline"}
    return [[c[0], SUMMARY.get(c[0], (c[2], "-"))[0], SUMMARY.get(c[0], ("", "-"))[1],
             c[HOLDS] + (f" / {offline[c[0]]}" if c[0] in offline else ""),
             c[DECISIVE] or "-", c[REASON_LINE]]
            for c in claims if c[1] == source and c[FORMULATION] != "offline"]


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
        formulation = (f", {c[FORMULATION]} risk designs" if c[1] == PAPER else "")
        parts.append(f"### Claim {c[0]} ({whose}{formulation}): holds: {c[HOLDS]}\n\n{c[2]}\n\n"
                     f"Paper: {c[3]}\n\nThis run: {c[4] or '-'}\n\nEvidence: {c[EVIDENCE]}"
                     + (f"\n\nReason: {c[REASON]}" if c[REASON] else ""))
    return "\n\n".join(parts)


def report(run, inputs, figures, claims, diagnostics):
    def counts(formulation):
        held = [c[HOLDS] for c in claims if c[1] == PAPER and c[FORMULATION] == formulation]
        return ", ".join(f"{held.count(v)} {v}" for v in ("yes", "no", "not run"))
    by_name = {f.name: f for f in figures}
    parts = [f"# Section V reproduced: {run.resolve().name}",
             "Written by tools/section5_report.py from this folder's CSVs; every number "
             "below is computed from them. The paper's claims, with the risk designs whose "
             f"statistics follow the gain: {counts(GAIN_FOLLOWING)}; with the paper's offline "
             f"statistics: {counts('offline')}.\n"
             "Rules, evidence and diagnostics: the appendix and the sections after the "
             "summary; every comparison of sets is paired by scenario.",
             summary_section(claims), deviations_section(run),
             settings_section(inputs),
             diagnostics_section(diagnostics, claims),
             figure_section(by_name["fig3"]), rc_section(inputs), modes_section(inputs)]
    parts += [figure_section(by_name[f"fig{n}"]) for n in range(4, 15)]
    parts.append(figure_section(by_name["regime-map"]))
    parts += [studies_section(inputs), dds_section(inputs), claims_appendix(claims)]
    return "\n\n".join(parts) + "\n"
