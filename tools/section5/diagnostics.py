"""Why this model differs from the paper: diagnostics, each a computed number and a rule."""
import math
from dataclasses import dataclass

import numpy as np

from .inputs import NotRun, highest_delay, paper_levels, study
from .paired import below, paired_delta
from .paper import TRAINED
from .tables import frobenius_distance, gain, table_gains_text, table_margins
from .words import NOISE, fmt, pct, relative

# Thresholds of the diagnostics' rules.
SPREAD_RATIO = 5     # scenario std / largest difference of the designs' means
CORRELATION = 0.9    # of two designs' values across the same scenarios
MARGIN_RATIO = 1.5   # smallest delay margin / largest h_max tested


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
                                             lambda st: paper_levels(st)[-1:]),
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


def shift_in_std(before, after):
    """The paired change of the mean from Stats before to after (a Delta), the pooled
    across-scenario std, and the change's size in that std (inf when the std is 0)."""
    spread = pooled_std(before, after)
    d = paired_delta(after, before, "mean")
    return d, spread, abs(d.value) / spread if spread > 0 else math.inf


def level_set(st, level):
    return next((r["set"] for r in st.rows if r["level"] == level), "?")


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
    levels = paper_levels(delay)
    ok = ratio >= MARGIN_RATIO
    if len(levels) > 1:
        lo, hi = (delay.at(lv, ("VSC-Risk",), "objective")["VSC-Risk"]
                  for lv in (levels[0], levels[-1]))
        d, spread, moved = shift_in_std(lo, hi)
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
    return risk_trade(inputs, ("delay",), "VSC-Risk", "VSC", lambda st: paper_levels(st)[-1:])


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
                d, spread, moved = shift_in_std(a, b)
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
