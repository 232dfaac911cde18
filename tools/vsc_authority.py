#!/usr/bin/python3
"""How much the three VSC inputs can do in the linear WADC model (issue 9, item 5).

What: for the case scenarios/cases/ieee68.yaml (16 SG exciter inputs dV, 3 VSC inputs dP),
  1. the full-information DARE (LQR) optimum with and without the VSC inputs, for the paper's
     Q = R = I on the discrete model (dt = 0.01 s) and x0 = B_V w, w ~ N(0, I) on the 16
     exciter inputs: the expected infinite-horizon cost tr(P Sigma0), Sigma0 = B_V B_V', the
     part a gain can change, tr(P Sigma0) - tr(Q Sigma0) (the cost over t >= 0 minus the
     x0'Q x0 that no gain changes), and the least inter-area damping ratio of A - B K;
  2. the modal controllability |w_i' b_j| of every open-loop inter-area mode by every input
     (continuous A_c, B_c; right eigenvector ||v_i|| = 1, left eigenvector w_i' v_i = 1);
  3. the sensitivity of 1. to the VSC input weight r_vsc (R = diag(I_16, r_vsc I_3)), to the
     VSC rating scale s (a column b_j scaled by s is the same design problem as r_j / s^2) and
     to the VSC placement (each VSC moved alone to other load buses; case YAMLs under OUT_DIR),
     and, aside, to a larger weight on omega in Q;
  4. the same cost of the WAMS-structured projections of the DARE gains (`wadc lqr
     --structured [--sg-only] --r R`, R = 1 and 100) and of the gains in scenarios/gains.
How: `wadc linearize` gives A, B, A_c, B_c; `wadc lqr --q ... --r 1 [--r-vsc R | --sg-only]`
solves the DARE; `wadc cost` gives a gain's expected cost (its Lyapunov equation); `wadc modes
[--gain K.csv] --json` gives the modes with their participation by kind of state and the
modal controllability. Each open-loop inter-area mode is followed into a closed loop by a
one-to-one assignment of largest total cosine between the generator participations (scipy's
linear_sum_assignment; the cosine is reported: a low one means the modes mixed).

Inter-area mode: a mode of 0.1-1 Hz whose participation lies mostly (>= 50 %) in the delta
and omega states and whose swinging and opposing generator groups (`wadc modes`) lie in
disjoint sets of areas. For A - B K the modes are those of log(z) / dt (`discrete_modes`).

Usage: tools/vsc_authority.py WADC OUT_DIR
Writes OUT_DIR/vsc_authority.json, OUT_DIR/vsc_authority.md and OUT_DIR/vsc_authority.png.
"""
import json
import math
import pathlib
import re
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE = ROOT / "scenarios/cases/ieee68.yaml"
NUM_SG = 16
BAND_HZ = (0.1, 1.0)
FOLLOW_HZ = (0.05, 2.0)  # closed-loop candidates for an open-loop inter-area mode
EM_SHARE_MIN = 0.5  # share of participation in delta and omega for an electromechanical mode
STATE_KINDS = ("delta", "omega", "E", "Efd")
R_VSC = [0.01, 0.1, 1.0, 10.0]
RATING_SCALE = [1.0, 2.0, 5.0, 10.0]
Q_OMEGA = [1.0, 10.0, 100.0]  # a side study: the cost pricing the swings more than Q = I does
STRUCTURED_R = [1.0, 100.0]  # the paper's R = I, and r = 100 of the shipped training start
# Gains in scenarios/gains evaluated as found at run time (the training start and the designs).
SHIPPED = ["lqr-structured-sg.csv", "lqr-structured-vsc.csv", "sg.csv", "vsc.csv"]
# Alternative buses per VSC: load buses of its area (area 4 has no load bus but 42, so V2's
# alternatives are the load buses next to it in areas 3 and 5 and the NYPS buses tied to them).
PLACEMENTS = {"V1": [21, 24, 27, 60], "V2": [41, 18, 50, 40], "V3": [53, 55, 61, 68]}


# ---------------------------------------------------------------------------- wadc and the case

def run_wadc(wadc, args):
    """Run wadc with args; return (ok, stdout, error: the last line wadc printed on failure)."""
    p = subprocess.run([wadc] + [str(a) for a in args], capture_output=True, text=True)
    if p.returncode == 0:
        return True, p.stdout, ""
    lines = (p.stderr.strip() or p.stdout.strip() or f"wadc {args[0]} failed").splitlines()
    return False, p.stdout, lines[-1]


def linearize(wadc, case, out_dir):
    """`wadc linearize CASE --out DIR`: dict of A, B, Ac, Bc and the model's names, or an error."""
    ok, _, err = run_wadc(wadc, ["linearize", case, "--out", out_dir])
    if not ok:
        return {"error": err}
    folder = pathlib.Path(out_dir)
    meta = json.loads((folder / "model.json").read_text())
    mats = {k: np.loadtxt(folder / f"{k}.csv", delimiter=",", ndmin=2) for k in ("A", "B", "Ac", "Bc")}
    return {**mats, "states": meta["states"], "inputs": meta["inputs"], "dt": meta["dt_s"]}


def modes(wadc, case, gain=None):
    """`wadc modes CASE [--gain K.csv] --json`: the open-loop continuous modes, or for a gain
    the discrete modes of A - B K (log(z) / dt)."""
    ok, out, err = run_wadc(wadc, ["modes", case, "--json"] + (["--gain", gain] if gain else []))
    if not ok:
        raise RuntimeError(f"wadc modes {case} {gain or ''}: {err}")
    data = json.loads(out)
    return data["discrete_modes"] if gain else data["modes"]


def generator_areas(case_text):
    """Generator id -> area, from the case's `buses:` (area) and `generators:` (bus) entries."""
    bus_area = {int(b): int(a) for b, a in re.findall(r"\{id: (\d+), area: (\d+)", case_text)}
    gens = re.findall(r"- id: (G\d+)\s*\n\s*bus: (\d+)", case_text)
    return {g: bus_area[int(b)] for g, b in gens}


def vsc_buses(case_text):
    """VSC id -> bus, from the case's `vscs:` entries."""
    return {v: int(b) for v, b in re.findall(r"\{id: (V\d+), bus: (\d+)", case_text)}


def moved_case(case_text, vsc, bus):
    """The case text with one VSC moved to another bus."""
    return re.sub(rf"(\{{id: {vsc}, bus: )\d+", rf"\g<1>{bus}", case_text)


def write_gain(k, path):
    """A gain K (inputs x 64) as the CSV that `wadc modes --gain` reads."""
    np.savetxt(path, k, delimiter=",", fmt="%.17g")
    return str(path)


# ---------------------------------------------------------------------------- gains and their costs

def dare_gain(wadc, case, path, q_weights, r_vsc, sg_only):
    """Writes to path the LQR gain of the DARE (`wadc lqr`) for Q = diag(q_weights per
    generator), R = diag(1 per exciter, r_vsc per VSC), over the exciters only if sg_only."""
    inputs = ["--sg-only"] if sg_only else ["--r-vsc", r_vsc]
    ok, _, err = run_wadc(wadc, ["lqr", case, "--q", *q_weights, "--r", 1, "--out", path] + inputs)
    if not ok:
        raise RuntimeError(f"wadc lqr {case}: {err}")


def design_summary(wadc, case, path, q_weights=(1.0, 1.0, 1.0, 1.0), r_vsc=1.0):
    """`wadc cost` of the gain in path (Q = diag(q_weights per generator), R = diag(1 per
    exciter, r_vsc per VSC), x0 = B_V w): cost, changeable part (split into state kinds over
    t >= 1 and inputs over t >= 0), the VSC share of the input cost, and the gain's row
    norms; for an unstable A - B K its fastest growth rate max Re log(z) / dt instead."""
    k = np.loadtxt(path, delimiter=",", ndmin=2)
    args = ["cost", case, "--gain", path, "--q", *q_weights, "--r", 1, "--r-vsc", r_vsc, "--json"]
    ok, text, err = run_wadc(wadc, args)
    if not ok:
        raise RuntimeError(f"wadc cost {case} --gain {path}: {err}")
    c = json.loads(text)
    cost = c["cost"] if c["stable"] else math.inf
    out = {"cost": cost, "changeable": cost - c["fixed_x0Qx0"], "fixed_x0Qx0": c["fixed_x0Qx0"],
           "sg_row_norm": float(np.linalg.norm(k[:NUM_SG])),
           "vsc_row_norm": float(np.linalg.norm(k[NUM_SG:])) if k.shape[0] > NUM_SG else 0.0}
    if not c["stable"]:
        out["unstable_growth_rate_per_s"] = c["unstable_growth_rate_per_s"]
        out["unstable_mode_states"] = c["unstable_mode_states"]
        return out
    out.update({key: c[key] for key in ("input_cost", "vsc_input_cost_share", "changeable_by_kind")})
    return out


# ---------------------------------------------------------------------------- modes

def electromechanical_share(mode):
    """Participation share of the delta and omega states in a `wadc modes --json` mode."""
    kinds = mode["state_kind_participation"]
    return (kinds["delta"] + kinds["omega"]) / sum(kinds.values())


def inter_area_modes(mode_list, areas):
    """The inter-area modes (see the module docstring) of a `wadc modes` list, each with its
    swinging areas."""
    out = []
    for m in mode_list:
        if not BAND_HZ[0] <= m["freq_hz"] <= BAND_HZ[1] or not m["swings"] or not m["against"]:
            continue
        a, b = {areas[g] for g in m["swings"]}, {areas[g] for g in m["against"]}
        if a & b:
            continue
        share = electromechanical_share(m)
        if share < EM_SHARE_MIN:
            continue
        out.append({"freq_hz": m["freq_hz"], "damping": m["damping"], "real": m["real"],
                    "imag": m["imag"], "areas": f"{','.join(map(str, sorted(a)))} vs "
                                                f"{','.join(map(str, sorted(b)))}",
                    "swings": m["swings"], "against": m["against"], "em_share": share,
                    "participation": m["participation"],
                    "controllability": m.get("controllability")})
    return out


def cosine(a, b):
    """Cosine similarity of two participation dicts (generator -> share)."""
    keys = set(a) | set(b)
    dot = sum(a.get(g, 0.0) * b.get(g, 0.0) for g in keys)
    return dot / math.sqrt(sum(v * v for v in a.values()) * sum(v * v for v in b.values()))


def closed_loop_inter_area(wadc, case, areas, path, follow=()):
    """Least damping ratio over the inter-area modes of A - B K (K in path), and the
    open-loop modes in `follow` matched one to one to closed-loop modes of FOLLOW_HZ by the
    largest total cosine of their generator participations."""
    cl = modes(wadc, case, path)
    ia = inter_area_modes(cl, areas)
    worst = min(ia, key=lambda m: m["damping"]) if ia else None
    out = {"least_damping": worst["damping"] if worst else None,
           "at_hz": worst["freq_hz"] if worst else None, "inter_area_count": len(ia)}
    band = [m for m in cl if FOLLOW_HZ[0] <= m["freq_hz"] <= FOLLOW_HZ[1]]
    if follow and len(band) >= len(follow):
        sim = np.array([[cosine(ol["participation"], m["participation"]) for m in band] for ol in follow])
        rows, cols = linear_sum_assignment(-sim)
        out["followed"] = [{"open_loop_hz": follow[i]["freq_hz"], "freq_hz": band[j]["freq_hz"],
                            "damping": band[j]["damping"], "cosine": float(sim[i, j])}
                           for i, j in zip(rows, cols)]
    return out


def modal_controllability(model, ia_modes):
    """|w_i' b_j| (`wadc modes --json`: continuous A_c, B_c, ||v_i|| = 1, w_i' v_i = 1) for
    each open-loop inter-area mode i and input j, with the exciters' best and median and the
    VSCs' best."""
    rows = []
    for m in ia_modes:
        c = np.array([m["controllability"][name] for name in model["inputs"]])
        sg, vsc = c[:NUM_SG], c[NUM_SG:]
        rows.append({"freq_hz": m["freq_hz"], "damping": m["damping"], "areas": m["areas"],
                     "per_input": dict(zip(model["inputs"], map(float, c))),
                     "exciter_best": float(sg.max()),
                     "exciter_best_input": model["inputs"][int(sg.argmax())],
                     "exciter_median": float(np.median(sg)), "vsc_best": float(vsc.max()),
                     "vsc_best_input": model["inputs"][NUM_SG + int(vsc.argmax())],
                     "vsc_best_over_exciter_best": float(vsc.max() / sg.max()),
                     "vsc_best_over_exciter_median": float(vsc.max() / np.median(sg))})
    return rows


# ---------------------------------------------------------------------------- studies

def dare_designs(wadc, case, areas, work, r_vsc=1.0, tag="base", follow=(),
                 q_weights=(1.0, 1.0, 1.0, 1.0)):
    """The DARE optimum with all 19 inputs and with the 16 exciters only (same Q, x0)."""
    out = {}
    for name in ("with_vsc", "sg_only"):
        path = work / f"K_{tag}_{name}.csv"
        dare_gain(wadc, case, path, q_weights, r_vsc, name == "sg_only")
        row = design_summary(wadc, case, path, q_weights, r_vsc)
        row.update(closed_loop_inter_area(wadc, case, areas, path, follow))
        out[name] = row
    return out


def evaluate_gain(wadc, case, areas, path, follow=()):
    """Q = R = I cost and closed-loop inter-area modes of a gain file (16 or 19 rows)."""
    row = design_summary(wadc, case, path)
    row.update(closed_loop_inter_area(wadc, case, areas, path, follow))
    return row


def structured_designs(wadc, case, areas, work, follow):
    """`wadc lqr --structured [--sg-only] --r R` for each R of STRUCTURED_R, evaluated at Q = R = I."""
    out = []
    for r_weight in STRUCTURED_R:
        for name, flags in (("with_vsc", []), ("sg_only", ["--sg-only"])):
            path = work / f"wadc_lqr_structured_r{r_weight:g}_{name}.csv"
            args = ["lqr", case, "--structured", "--r", r_weight, "--out", path] + flags
            ok, _, err = run_wadc(wadc, args)
            row = {"design": name, "r_weight": r_weight}
            out.append({**row, "error": err} if not ok else
                       {**row, **evaluate_gain(wadc, case, areas, path, follow)})
    return out


def shipped_gains(wadc, case, areas, work, follow):
    """The gains of SHIPPED found in scenarios/gains, evaluated at Q = R = I."""
    out = []
    for name in SHIPPED:
        path = ROOT / "scenarios/gains" / name
        if path.exists():
            copy = work / f"shipped_{name}"
            copy.write_text(path.read_text())
            out.append({"gain": f"scenarios/gains/{name}",
                        **evaluate_gain(wadc, case, areas, copy, follow)})
    return out


def open_loop_summary(wadc, model, work):
    """Cost of K = 0 (no WADC) from the same x0, and tr(Q Sigma0)."""
    path = write_gain(np.zeros((NUM_SG, model["A"].shape[0])), work / "K_zero.csv")
    return design_summary(wadc, CASE, path)


def sensitivity_row(designs):
    """The figures of one sensitivity case: costs, least and followed inter-area damping."""
    row = {}
    for n in ("with_vsc", "sg_only"):
        d = designs[n]
        keys = ("cost", "changeable", "least_damping", "inter_area_count")
        row.update({f"{n}_{key}": d[key] for key in keys})
        row[f"{n}_followed"] = d.get("followed", [])
        row[f"{n}_followed_damping"] = [f["damping"] for f in row[f"{n}_followed"]]
    row["vsc_row_norm"] = designs["with_vsc"]["vsc_row_norm"]
    row["vsc_input_cost_share"] = designs["with_vsc"]["vsc_input_cost_share"]
    return row


def weight_sensitivity(wadc, case, areas, work, follow):
    """DARE designs for each r_vsc and each rating scale s (equivalent r_vsc = 1 / s^2)."""
    rows = []
    entries = [("r_vsc", r, r) for r in R_VSC] + [("rating_scale", s, 1.0 / s ** 2) for s in RATING_SCALE]
    for kind, value, r_vsc in entries:
        d = dare_designs(wadc, case, areas, work, r_vsc, tag=f"{kind}_{value:g}", follow=follow)
        rows.append({"kind": kind, "value": value, "r_vsc": r_vsc, **sensitivity_row(d)})
    return rows


def swing_weight_sensitivity(wadc, case, areas, work, follow):
    """DARE designs with the omega weight raised (Q = diag(1, q_omega, 1, 1) per generator, R = I):
    whether the VSCs matter more when the cost prices the swings."""
    rows = []
    for q_omega in Q_OMEGA:
        d = dare_designs(wadc, case, areas, work, tag=f"q_omega_{q_omega:g}", follow=follow,
                         q_weights=(1.0, q_omega, 1.0, 1.0))
        rows.append({"q_omega": q_omega, **sensitivity_row(d)})
    return rows


def placement_sensitivity(wadc, case_text, areas, work):
    """Each VSC moved alone to each alternative bus: power flow, DARE costs, inter-area damping
    (modes followed from that case's own open-loop inter-area modes)."""
    rows = []
    base = vsc_buses(case_text)
    for vsc, buses in PLACEMENTS.items():
        for bus in [base[vsc]] + buses:
            tag = f"{vsc}_bus{bus}"
            case = work / f"case_{tag}.yaml"
            case.write_text(moved_case(case_text, vsc, bus))
            model = linearize(wadc, case, work / f"lin_{tag}")
            row = {"vsc": vsc, "bus": bus, "shipped": bus == base[vsc]}
            if "error" in model:
                rows.append({**row, "error": model["error"]})
                continue
            follow = inter_area_modes(modes(wadc, case), areas)
            d = dare_designs(wadc, case, areas, work, tag=tag, follow=follow)
            rows.append({**row, **sensitivity_row(d),
                         "open_loop_modes_hz": [m["freq_hz"] for m in follow]})
    return rows


def input_columns(model):
    """Norm of each continuous input column b_j and the states it enters most."""
    out = []
    for j, name in enumerate(model["inputs"]):
        col = model["Bc"][:, j]
        top = np.argsort(-abs(col))[:2]
        out.append({"input": name, "norm": float(np.linalg.norm(col)),
                    "largest": [[model["states"][i], float(col[i])] for i in top if col[i] != 0.0]})
    return out


# ---------------------------------------------------------------------------- output

def finite_or_null(obj):
    """obj with every non-finite float (an unstable loop's cost) as None, for strict JSON."""
    if isinstance(obj, dict):
        return {k: finite_or_null(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [finite_or_null(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def fmt(x, spec=".5g"):
    """A number for a table cell, '-' for none."""
    return "-" if x is None else f"{x:{spec}}"


def table(header, rows):
    """Markdown table lines from a header list and rows of cell strings."""
    return ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"] + \
           ["| " + " | ".join(r) + " |" for r in rows]


def cost_cells(d, ref):
    """Cost, changeable part and its ratio to ref; an unstable loop's growth rate instead."""
    if "error" in d:
        return ["failed: " + d["error"], "-", "-"]
    if not math.isfinite(d["cost"]):
        return [f"unstable (max Re log(z)/dt = {d['unstable_growth_rate_per_s']:+.4f} 1/s; mostly "
                f"{', '.join(d['unstable_mode_states'])})", "-", "-"]
    return [f"{d['cost']:.5g}", f"{d['changeable']:.5g}", f"{d['changeable'] / ref:.4f}"]


def design_rows(res):
    """(label, summary) of every gain in table 1."""
    rows = [("no WADC (K = 0)", {**res["open_loop"], "least_damping": res["open_loop_least_damping"],
                                 "at_hz": res["open_loop_least_at_hz"]}),
            ("DARE, 16 exciters", res["designs"]["sg_only"]),
            ("DARE, 16 exciters + 3 VSCs", res["designs"]["with_vsc"])]
    for s in res["structured"]:
        inputs = "16 exciters + 3 VSCs" if s["design"] == "with_vsc" else "16 exciters"
        rows.append((f"`wadc lqr --structured --r {s['r_weight']:g}`, {inputs}", s))
    return rows + [(f"`{g['gain']}` (as found)", g) for g in res["shipped"]]


def md_designs(res):
    """Section 1: costs, damping, where the cost is paid, followed modes."""
    ref = res["designs"]["with_vsc"]["changeable"]
    rows = [[label] + cost_cells(d, ref) +
            [f"{fmt(d.get('least_damping'), '.4f')} ({fmt(d.get('at_hz'), '.3f')})",
             fmt(d.get("vsc_input_cost_share"), ".3g"), fmt(d.get("vsc_row_norm"), ".3g"),
             fmt(d.get("sg_row_norm"), ".3g")] for label, d in design_rows(res)]
    g, ol = res["gain_from_vsc"], res["open_loop"]
    by = {n: res["designs"][n]["changeable_by_kind"] for n in ("sg_only", "with_vsc")}
    pct = {n: {k: 100 * v / res["designs"][n]["changeable"] for k, v in b.items()} for n, b in by.items()}
    shares = "; ".join(f"{n}: swings (delta + omega) {p['delta'] + p['omega']:.3g} %, Efd {p['Efd']:.3g} %, "
                       f"inputs {p['inputs']:.3g} %" for n, p in pct.items())
    followers = [("DARE, 16 exciters", res["designs"]["sg_only"]),
                 ("DARE, + 3 VSCs", res["designs"]["with_vsc"])] + \
                [(f"`{s['gain']}`", s) for s in res["shipped"]]
    followed = [[f"{m['damping']:.4f} ({m['freq_hz']:.3f}, {m['areas']})"] +
                [f"{f['damping']:.4f} ({f['freq_hz']:.3f})" for f in (d["followed"][i] for _, d in followers)]
                for i, m in enumerate(res["open_loop_inter_area_modes"])]
    return (["## 1. Q = R = I, x0 = B_V w: expected cost, changeable part, least inter-area damping", ""] +
            table(["gain", "E cost tr(P Sigma0)", "changeable part", "changeable / DARE with VSCs",
                   "least inter-area damping of A - B K (Hz)", "VSC share of input cost",
                   "norm of VSC rows", "norm of SG rows"], rows) +
            ["", f"tr(Q Sigma0) = {ol['fixed_x0Qx0']:.5g} (x0'Q x0, the t = 0 term no gain changes). "
             f"The VSCs lower the DARE cost by {g['cost_reduction']:.4g}: "
             f"{100 * g['cost_reduction_rel']:.3g} % of the cost, "
             f"{100 * g['changeable_reduction_rel']:.3g} % of the changeable part.", "",
             "Changeable part by where it is paid (states over t >= 1, inputs over t >= 0):", ""] +
            table(["DARE design", *STATE_KINDS, "inputs"],
                  [[n] + [f"{b[k]:.4g}" for k in STATE_KINDS + ("inputs",)] for n, b in by.items()]) +
            ["", f"Shares of the changeable part: {shares}.", "",
             "Each open-loop inter-area mode followed into the closed loop (one to one, largest total "
             "cosine of the generator participations): damping ratio (closed-loop Hz):", ""] +
            table(["open loop"] + [label for label, _ in followers], followed))


def md_controllability(res):
    """Section 2: |w_i' b_j| per open-loop inter-area mode, and the input columns of B_c."""
    vscs = res["inputs"][NUM_SG:]
    rows = [[f"{m['freq_hz']:.3f} ({m['areas']})", f"{m['damping']:.4f}",
             f"{m['exciter_best']:.4g} ({m['exciter_best_input']})", f"{m['exciter_median']:.4g}"] +
            [f"{m['per_input'][v]:.4g}" for v in vscs] +
            [f"{m['vsc_best_over_exciter_best']:.3g}", f"{m['vsc_best_over_exciter_median']:.3g}"]
            for m in res["controllability"]]
    cols = res["input_columns"]
    exc = sorted(c["norm"] for c in cols[:NUM_SG])
    span = f"{exc[0]:.4g}" if math.isclose(exc[0], exc[-1]) else f"{exc[0]:.4g} to {exc[-1]:.4g}"
    vsc_cols = ", ".join(f"{c['input']} {c['norm']:.4g} (largest: " +
                         ", ".join(f"{s} {v:+.3g}" for s, v in c["largest"]) + ")" for c in cols[NUM_SG:])
    return (["## 2. Modal controllability |w_i' b_j| of the open-loop inter-area modes "
             "(continuous A_c, B_c; per pu of input; ||v_i|| = 1, w_i' v_i = 1)", ""] +
            table(["mode Hz (areas)", "damping", "exciter best (input)", "exciter median", *vscs,
                   "VSC best / exciter best", "VSC best / exciter median"], rows) +
            ["", f"Input columns of B_c (norms): every exciter's is {span} (Ka/Ta on its own Efd); "
             f"{vsc_cols}."])


def followed_cells(followed):
    """Damping (closed-loop Hz, cosine) of each followed mode."""
    return [f"{f['damping']:.4f} ({f['freq_hz']:.3f}, {f['cosine']:.2f})" for f in followed]


def md_weight(res):
    """Section 3a: the DARE optimum against r_vsc and the rating scale."""
    s0 = res["weight_sensitivity"][0]
    rows = [["16 exciters only", "-", "-", f"{s0['sg_only_changeable']:.5g}", "1"] +
            followed_cells(s0["sg_only_followed"]) +
            [f"{fmt(s0['sg_only_least_damping'], '.4f')} ({s0['sg_only_inter_area_count']})", "0", "0"]]
    rows += [[s["kind"], f"{s['value']:g}", f"{s['r_vsc']:g}", f"{s['with_vsc_changeable']:.5g}",
              f"{s['with_vsc_changeable'] / s['sg_only_changeable']:.4f}"] +
             followed_cells(s["with_vsc_followed"]) +
             [f"{fmt(s['with_vsc_least_damping'], '.4f')} ({s['with_vsc_inter_area_count']})",
              f"{s['vsc_input_cost_share']:.3g}", f"{s['vsc_row_norm']:.3g}"]
             for s in res["weight_sensitivity"]]
    heads = [f"zeta {m['freq_hz']:.3f} Hz" for m in res["open_loop_inter_area_modes"]]
    return (["## 3a. DARE optimum against the VSC input weight r_vsc and the VSC rating scale s "
             "(r_vsc = 1/s^2)", "",
             "Damping ratios of the open-loop inter-area modes followed into A - B K: damping "
             "(closed-loop Hz, cosine of the participations); a low cosine means the mode mixed with "
             "others and the match is loose. Least: over the closed loop's own inter-area modes "
             "(how many found).", ""] +
            table(["varied", "value", "r_vsc", "changeable", "changeable / exciters only", *heads,
                   "least inter-area damping (modes)", "VSC share of input cost", "norm of VSC rows"],
                  rows))


def md_swing_weight(res):
    """Section 3c: the DARE optimum with the omega weight raised."""
    rows = [[f"{s['q_omega']:g}", f"{s['with_vsc_changeable']:.5g}", f"{s['sg_only_changeable']:.5g}",
             f"{s['with_vsc_changeable'] / s['sg_only_changeable']:.4f}",
             f"{fmt(s['with_vsc_least_damping'], '.4f')} ({s['with_vsc_inter_area_count']})",
             f"{fmt(s['sg_only_least_damping'], '.4f')} ({s['sg_only_inter_area_count']})",
             f"{s['vsc_input_cost_share']:.3g}"] for s in res["swing_weight_sensitivity"]]
    return (["## 3c. Side study: the DARE optimum with the omega weight raised "
             "(Q = diag(1, q_omega, 1, 1) per generator, R = I)", "",
             "Least damping: over the closed loop's own inter-area modes (how many found); with strong "
             "feedback the open-loop modes mix and are not followed here.", ""] +
            table(["q_omega", "changeable, + 3 VSCs", "changeable, 16 exciters", "ratio",
                   "least inter-area damping, + 3 VSCs", "least inter-area damping, 16 exciters",
                   "VSC share of input cost"], rows))


def md_placement(res):
    """Section 3b: the DARE optimum with one VSC moved."""
    failed = [p for p in res["placement"] if "error" in p]
    status = (f"Power flow and linearization: {len(res['placement']) - len(failed)} of "
              f"{len(res['placement'])} placements converged." +
              "".join(f" Failed: {p['vsc']} at bus {p['bus']} ({p['error']})." for p in failed))
    rows = []
    for p in res["placement"]:
        bus = f"{p['bus']}{' (case)' if p['shipped'] else ''}"
        if "error" in p:
            rows.append([p["vsc"], bus, "power flow or linearization failed"] + ["-"] * 5)
            continue
        rows.append([p["vsc"], bus, f"{p['with_vsc_changeable']:.5g}", f"{p['sg_only_changeable']:.5g}",
                     f"{p['with_vsc_changeable'] / p['sg_only_changeable']:.4f}",
                     fmt(min(p["with_vsc_followed_damping"], default=None), ".4f"),
                     fmt(min(p["sg_only_followed_damping"], default=None), ".4f"),
                     f"{p['vsc_input_cost_share']:.3g}"])
    return (["## 3b. DARE optimum against placement (one VSC moved, the others at their buses; R = I)", "",
             "The exciters-only design changes too: the VSC's p0 moves the operating point. Damping: the "
             "least over the followed open-loop inter-area modes of that case.", "", status, ""] +
            table(["VSC", "bus", "changeable, + 3 VSCs", "changeable, 16 exciters", "ratio",
                   "least followed damping, + 3 VSCs", "least followed damping, 16 exciters",
                   "VSC share of input cost"], rows))


def markdown(res):
    """The study's tables as markdown."""
    sections = [md_designs(res), md_controllability(res), md_weight(res), md_placement(res),
                md_swing_weight(res)]
    return "\n".join(line for s in sections for line in s + [""])


def plot(res, path):
    """Controllability per inter-area mode; changeable cost and followed damping against r_vsc;
    the changeable-cost ratio of each placement."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    c = res["controllability"]
    x = np.arange(len(c))
    for off, key, label in ((-0.27, "exciter_best", "exciters: best"),
                            (0.0, "exciter_median", "exciters: median"), (0.27, "vsc_best", "VSCs: best")):
        ax[0, 0].bar(x + off, [m[key] for m in c], 0.27, label=label)
    ax[0, 0].set_yscale("log")
    ax[0, 0].set_xticks(x, [f"{m['freq_hz']:.3f} Hz\n{m['areas']}" for m in c])
    ax[0, 0].set_ylabel("|w_i' b_j| per pu of input")
    ax[0, 0].set_title("modal controllability of the open-loop inter-area modes")
    ax[0, 0].legend()
    s = [r for r in res["weight_sensitivity"] if r["kind"] == "r_vsc"]
    rs = [r["r_vsc"] for r in s]
    ax[0, 1].semilogx(rs, [r["with_vsc_changeable"] for r in s], "o-", label="16 exciters + 3 VSCs")
    ax[0, 1].axhline(s[0]["sg_only_changeable"], color="k", ls="--", label="16 exciters only")
    ax[0, 1].set_xlabel("VSC input weight r_vsc (= 1/s^2 for a rating scale s)")
    ax[0, 1].set_ylabel("tr(P Sigma0) - tr(Q Sigma0)")
    ax[0, 1].set_title("changeable DARE cost, Q = I, R = diag(I, r_vsc I)")
    ax[0, 1].legend()
    for i, m in enumerate(res["open_loop_inter_area_modes"]):
        line, = ax[1, 0].semilogx(rs, [r["with_vsc_followed_damping"][i] for r in s], "o-",
                                  label=f"{m['freq_hz']:.3f} Hz ({m['areas']})")
        ax[1, 0].axhline(s[0]["sg_only_followed_damping"][i], color=line.get_color(), ls="--")
    ax[1, 0].set_xlabel("VSC input weight r_vsc")
    ax[1, 0].set_ylabel("damping ratio in A - B K")
    ax[1, 0].set_title("inter-area modes of the DARE optimum (dashed: exciters only)")
    ax[1, 0].legend(fontsize=8)
    p = [r for r in res["placement"] if "error" not in r]
    ratios = [r["with_vsc_changeable"] / r["sg_only_changeable"] for r in p]
    ax[1, 1].bar(range(len(p)), ratios, color=["C3" if r["shipped"] else "C0" for r in p])
    ax[1, 1].set_xticks(range(len(p)), [f"{r['vsc']}@{r['bus']}" for r in p], rotation=60, fontsize=8)
    ax[1, 1].set_ylim(min(ratios) - 0.01, 1.0)
    ax[1, 1].set_ylabel("changeable cost, with VSCs / exciters only")
    ax[1, 1].set_title("placement (red: the case's buses), R = I")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def base_study(wadc, model, areas, work):
    """Items 1, 2 and 4 on the case as it is."""
    ol_modes = inter_area_modes(modes(wadc, CASE), areas)
    designs = dare_designs(wadc, CASE, areas, work, follow=ol_modes)
    w, s = designs["with_vsc"], designs["sg_only"]
    saved = s["changeable"] - w["changeable"]
    worst = min(ol_modes, key=lambda m: m["damping"])
    return {"case": str(CASE.relative_to(ROOT)), "dt_s": model["dt"], "inputs": model["inputs"],
            "open_loop": open_loop_summary(wadc, model, work), "open_loop_inter_area_modes": ol_modes,
            "open_loop_least_damping": worst["damping"], "open_loop_least_at_hz": worst["freq_hz"],
            "designs": designs,
            "gain_from_vsc": {"cost_reduction": s["cost"] - w["cost"],
                              "cost_reduction_rel": (s["cost"] - w["cost"]) / s["cost"],
                              "changeable_reduction_rel": saved / s["changeable"]},
            "structured": structured_designs(wadc, CASE, areas, work, ol_modes),
            "shipped": shipped_gains(wadc, CASE, areas, work, ol_modes),
            "controllability": modal_controllability(model, ol_modes),
            "input_columns": input_columns(model)}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    wadc, out = str(pathlib.Path(sys.argv[1]).resolve()), pathlib.Path(sys.argv[2])
    work = out / "work"
    work.mkdir(parents=True, exist_ok=True)
    start = time.time()
    case_text = CASE.read_text()
    areas = generator_areas(case_text)
    model = linearize(wadc, CASE, work / "lin_case")
    if "error" in model:
        sys.exit(f"wadc linearize {CASE}: {model['error']}")
    res = base_study(wadc, model, areas, work)
    res["weight_sensitivity"] = weight_sensitivity(wadc, CASE, areas, work,
                                                   res["open_loop_inter_area_modes"])
    res["swing_weight_sensitivity"] = swing_weight_sensitivity(wadc, CASE, areas, work,
                                                               res["open_loop_inter_area_modes"])
    res["placement"] = placement_sensitivity(wadc, case_text, areas, work)
    res["runtime_s"] = time.time() - start
    (out / "vsc_authority.json").write_text(json.dumps(finite_or_null(res), indent=2) + "\n")
    text = markdown(res)
    (out / "vsc_authority.md").write_text(text)
    plot(res, out / "vsc_authority.png")
    print(text)
    print(f"wrote {out}/vsc_authority.json, .md, .png in {res['runtime_s']:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
