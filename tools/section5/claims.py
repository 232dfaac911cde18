"""The paper's claims and the project's own findings, each judged on the run's numbers by
the rule it states; claims.csv's rows."""
import math

from .inputs import NotRun, as_formulation, highest_delay, ordered, study
from .paired import (LOST_RULE, below, below_completed, contrast, decisive, falls, headline,
                     lost_text, paired_delta, rises, step_cases, steps, within)
from .paper import FORMULATIONS, GAIN_FOLLOWING, TRAINED
from .reasons import reason, reason_line
from .tables import least_inter_area_damping, open_loop_stable
from .words import SLIGHT, fmt, higher, lower, relative, verdict, versus

# (id, the claim and its rule, the paper's words, inputs -> (project, ok, evidence))
CLAIMS = []
PAPER, PROJECT = "paper", "project"  # whose claim: the paper's, or this project's finding


def claim(cid, text, paper, source=PAPER):
    def register(fn):
        CLAIMS.append((cid, source, text, paper, fn))
        return fn
    return register


# The per-run swing measures of results/<study>.csv (core/experiments/swing_measures.hpp).
SWING_RULE = ("swing peak: per scenario the largest |Δf| of bus 3 from 0.1 s on, after the "
              "exciter impulse's own first samples (results' swing_peak_bus3_hz); settling "
              "time: per scenario the time after which |Δf| of bus 3 stays within 2 % of that "
              "run's swing peak (settling_bus3_s); each compared by its mean over the set, "
              "paired by scenario with a 95 % CI")


@claim("1", "VSC-Risk has the smallest frequency fluctuation against DC-15 and DC-30 at "
       "the highest h_max. Rule: VSC-Risk's mean MSFD (COI) and mean swing peak over the set "
       "each at least 1 % below both DCs', the paired 95 % CI below 0 (" + SWING_RULE + ")."
       + LOST_RULE,
       "'VSC-Risk has the smallest frequency fluctuation' (Fig. 4, h_max = 0.10 s)")
def smallest_fluctuation(inputs):
    delay, h = highest_delay(inputs)
    designs = ("VSC-Risk", "DC-15", "DC-30")
    msfd = delay.at(h, designs, "msfd_coi_hz2")
    swing = delay.at(h, designs, "swing_peak_bus3_hz")
    cases, evidence = [], [f"h_max = {fmt(h)} s"]
    for dc in designs[1:]:
        for label, metric in (("MSFD", msfd), ("swing peak", swing)):
            cases.append((headline(f"{label} VSC-Risk - {dc}",
                                   paired_delta(metric["VSC-Risk"], metric[dc], "mean")),
                          below(metric["VSC-Risk"], metric[dc], "mean")))
        evidence.append(f"vs {dc}: mean MSFD {contrast(msfd['VSC-Risk'], msfd[dc], 'mean')}; "
                        f"mean swing peak {contrast(swing['VSC-Risk'], swing[dc], 'mean')}")
    project = "; ".join(f"{d}: mean MSFD {fmt(msfd[d].mean)} Hz², mean swing peak "
                        f"{fmt(swing[d].mean)} Hz" for d in designs)
    return project, all(ok for _, ok in cases), \
        "; ".join(evidence + [lost_text(msfd)]), decisive(cases)


@claim("2", "DC-30 is worse than DC-15 at the highest h_max. Rule: DC-30's mean MSFD (COI), "
       "mean swing peak and mean settling time over the set each at least 1 % above DC-15's, "
       "the paired 95 % CI above 0 (" + SWING_RULE + ")." + LOST_RULE,
       "'DC-30 ... increased the maximum frequency deviation and the time to reach "
       "steady-state as compared to DC-15'")
def dc_estimation_error(inputs):
    delay, h = highest_delay(inputs)
    designs = ("DC-15", "DC-30")
    metrics = {"MSFD": delay.at(h, designs, "msfd_coi_hz2"),
               "swing peak": delay.at(h, designs, "swing_peak_bus3_hz"),
               "settling time": delay.at(h, designs, "settling_bus3_s")}
    cases = [(headline(f"{label} DC-30 - DC-15", paired_delta(m["DC-30"], m["DC-15"], "mean")),
              below(m["DC-15"], m["DC-30"], "mean")) for label, m in metrics.items()]
    evidence = [f"h_max = {fmt(h)} s"] + [
        f"DC-30 vs DC-15 mean {label} " + contrast(m["DC-30"], m["DC-15"], "mean")
        for label, m in metrics.items()] + [lost_text(metrics["MSFD"])]
    project = "; ".join(f"{d}: mean MSFD {fmt(metrics['MSFD'][d].mean)} Hz², mean swing peak "
                        f"{fmt(metrics['swing peak'][d].mean)} Hz, mean settling "
                        f"{fmt(metrics['settling time'][d].mean)} s" for d in designs)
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


CLAIM_HEADER = ["id", "source", "claim", "paper", "project", "holds", "evidence", "reason",
                "decisive", "reason_line", "formulation"]
# Columns of a claim row.
SOURCE, HOLDS, EVIDENCE, REASON, DECISIVE, REASON_LINE, FORMULATION = 1, 5, 6, 7, 8, 9, 10
ALL_FORMULATIONS = "all"  # a project finding, judged once over every design


def judged(cid, source, text, paper, judge, inputs, diagnostics, formulation):
    try:
        project, ok, evidence, summary = judge(inputs)
        why = "" if ok else reason(cid, evidence, diagnostics)
        line = "meets its rule" if ok else reason_line(cid, evidence, diagnostics)
        return [cid, source, text, paper, project, verdict(ok), evidence, why, summary, line,
                formulation]
    except NotRun as why:
        return [cid, source, text, paper, "", "not run", str(why), "", "", f"not run: {why}",
                formulation]


def make_claims(inputs, diagnostics):
    """Rows of CLAIM_HEADER: each paper's claim once per formulation of the risk designs
    (gain-following, then offline: the same rule with the offline twins standing in), each
    project finding once. decisive: the comparison that fails (else the first), paired with
    its CI where the claim compares sets; reason_line: the reason in a line."""
    rows = []
    for formulation, alias in FORMULATIONS:
        view = as_formulation(inputs, alias)
        for cid, source, text, paper, judge in CLAIMS:
            if source == PROJECT and formulation != GAIN_FOLLOWING:
                continue
            rows.append(judged(cid, source, text, paper, judge, view, diagnostics,
                               formulation if source == PAPER else ALL_FORMULATIONS))
    return rows
