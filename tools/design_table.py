#!/usr/bin/python3
"""Tables II and III of the paper for the shipped designs (scenarios/gains/), with what
issue 9 asks besides: the cost a gain can change against the DARE gain's, the least
inter-area damping and the delay margins.

Rows: no WADC (K = 0, a 16 x 64 zero gain written to OUT_DIR), SG, SG-Risk, VSC,
VSC-Risk (scenarios/gains/{sg,sg-risk,vsc,vsc-risk}.csv) and the paper's formulation of the
two risk designs, SG-Risk-offline and VSC-Risk-offline (statistics frozen at the start
gain). Columns:

* R0: exact expected cost over x0 on the design model, no delay (`wadc evaluate` R0).
* Rc +- its standard error: `wadc evaluate` defaults, i.e. the statistics of xi' that the
  gain itself causes through delays U[0, 0.1 s] (no --statistics).
* c: `risk: c:` of the pair's risk design, scenarios/train/<design>.yaml ("-" when
  that file or field is absent), and whether Rc <= c.
* Rc by the statistics the design was trained on (risk designs): its K.json's
  `Rc_training_statistics`, else the last pool rebuild's `Rc_trained` (<design>.refreshes.csv);
  for the offline designs the statistics frozen at the start gain, for the others the pool
  at the design.
* R0 through sampled channels with delays U[0, 0.1 s] +- standard error (`wadc evaluate`).
* The changeable cost against the unstructured DARE gain: (T R0 - tr(Q Sigma0)) of the
  design over the same of `wadc lqr CASE --r 100` (`--sg-only` for no WADC and the SG
  designs), T = 2000 steps, Q = I, Sigma0 = B_V B_V' (x0 = B_V w, w ~ N(0, I), B_V the 16
  exciter columns of the discrete B), so tr(Q Sigma0) = ||B_V||_F^2. The DARE gains' R0
  is computed here on the linear model by the same recursion that reproduces evaluate's
  R0 of every design (checked per row, `R0_recomputed`).
* The least damping among the inter-area modes of A - B K: each open-loop inter-area mode
  (0.3-0.85 Hz, damping < 0.5 in `wadc modes CASE`) is followed to the closed-loop mode
  in 0.2-1.0 Hz of most similar participation (cosine); every followed mode is listed in a
  second table.
* Delay margins (`wadc margin`): the largest fixed, equal delay on every WAMS link the
  gain keeps stable, on the linear model (exact) and on the 6th-order plant (by the
  envelope test and by the stricter decay test), by bisection over [0, 1 s] in 0.01 s
  steps.

Usage: tools/design_table.py WADC OUT_DIR
Writes OUT_DIR/table.json and OUT_DIR/table.md (and the zero gain, the DARE gains, the
linear model and the margins' runs under OUT_DIR); progress goes to stderr.
"""
import json
import math
import pathlib
import re
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE = ROOT / "scenarios/cases/ieee68.yaml"
GAINS = ROOT / "scenarios/gains"
TRAIN = ROOT / "scenarios/train"
WINDOW_STEPS = 2000       # T: the training window, 20 s of 0.01 s steps
NUM_GENERATORS = 16
STEP_S = 0.01             # the design model's step
MAX_DELAY_S = 1.0         # delay margins searched over [0, 1.0 s]
# design, gain file (None: K = 0), its risk pair's training scenario, its DARE reference
R_WEIGHT = 100.0  # R = 100 I, the shipped designs' (docs/training-format.md, "Weights")
DESIGNS = [
    ("no WADC", None, None, "sg"),
    ("SG", "sg.csv", "sg-risk", "sg"),
    ("SG-Risk", "sg-risk.csv", "sg-risk", "sg"),
    ("SG-Risk-offline", "sg-risk-offline.csv", "sg-risk-offline", "sg"),
    ("VSC", "vsc.csv", "vsc-risk", "vsc"),
    ("VSC-Risk", "vsc-risk.csv", "vsc-risk", "vsc"),
    ("VSC-Risk-offline", "vsc-risk-offline.csv", "vsc-risk-offline", "vsc"),
]


START = time.monotonic()


def log(message):
    """Progress to stderr, with the wall time since the start."""
    print(f"[{time.monotonic() - START:6.1f} s] {message}", file=sys.stderr, flush=True)


def run_json(args):
    """The JSON a wadc subcommand prints."""
    return json.loads(subprocess.run([str(a) for a in args], check=True, capture_output=True,
                                     text=True).stdout)


def load_linear_model(wadc, work_dir):
    """Discrete A, B of the design model, from `wadc linearize CASE --out work_dir`."""
    work_dir = pathlib.Path(work_dir)
    subprocess.run([str(wadc), "linearize", str(CASE), "--out", str(work_dir)], check=True,
                   capture_output=True, text=True)
    return (np.loadtxt(work_dir / "A.csv", delimiter=","),
            np.loadtxt(work_dir / "B.csv", delimiter=","))


def delay_margins(wadc, gain_path, work_dir):
    """`wadc margin`'s record of a gain: the linear and both 6th-order plant margins, with
    every probe; its plant runs' scenarios kept in work_dir."""
    return run_json([wadc, "margin", CASE, "--gain", gain_path, "--max-delay", MAX_DELAY_S,
                     "--work", work_dir, "--json"])


def load_gain(path):
    """A gain CSV as a matrix (inputs x 64)."""
    return np.loadtxt(path, delimiter=",", ndmin=2)


def write_zero_gain(out):
    """The 16 x 64 zero gain of no WADC, written to out/zero_gain.csv."""
    path = out / "zero_gain.csv"
    np.savetxt(path, np.zeros((NUM_GENERATORS, 4 * NUM_GENERATORS)), delimiter=",", fmt="%g")
    return path


# ---------------------------------------------------------------------------------------
# Risk tolerance
# ---------------------------------------------------------------------------------------

def risk_tolerance(design):
    """`risk: c:` of scenarios/train/<design>.yaml, or None if the file or field is absent.

    Reads the block form (`risk:` then an indented `c: ...`) and the flow form
    (`risk: {c: ..., ...}`) without a YAML library.
    """
    path = TRAIN / f"{design}.yaml" if design else None
    if path is None or not path.exists():
        return None
    lines = [l.split("#", 1)[0].rstrip() for l in path.read_text().splitlines()]
    for i, line in enumerate(lines):
        if not re.match(r"^risk:", line):
            continue
        flow = re.search(r"[{,]\s*c:\s*([^,}\s]+)", line)
        if flow:
            return float(flow.group(1))
        for inner in lines[i + 1:]:
            if inner and not inner[0].isspace():
                break
            match = re.match(r"^\s+c:\s*(\S+)", inner)
            if match:
                return float(match.group(1))
    return None


# ---------------------------------------------------------------------------------------
# Costs on the linear model
# ---------------------------------------------------------------------------------------

def initial_covariance(b):
    """Sigma0 = E[x0 x0'] = B_V B_V' of x0 = B_V w, w ~ N(0, I)."""
    b_v = b[:, :NUM_GENERATORS]
    return b_v @ b_v.T


def window_r0(a, b, k, steps=WINDOW_STEPS):
    """R0 = 1/T sum_{t<T} E[x_t'Q x_t + u_t'R u_t], Q = I, R = R_WEIGHT I, u = -K x, x0 ~ (0, Sigma0)."""
    closed = a - b[:, :k.shape[0]] @ k
    weight = np.eye(a.shape[0]) + R_WEIGHT * k.T @ k
    sigma = initial_covariance(b)
    total = 0.0
    for _ in range(steps):
        total += np.sum(weight * sigma)
        sigma = closed @ sigma @ closed.T
    return total / steps


def changeable_cost(r0, b):
    """T R0 - tr(Q Sigma0): the part of the window's cost that a gain can change."""
    return WINDOW_STEPS * r0 - np.trace(initial_covariance(b))


def dare_references(wadc, out, a, b):
    """{"sg": ..., "vsc": ...}: path, R0 and changeable cost of the unstructured DARE gains."""
    references = {}
    for name, extra in (("vsc", []), ("sg", ["--sg-only"])):
        path = out / f"dare-{name}.csv"
        subprocess.run([str(wadc), "lqr", str(CASE), "--r", str(R_WEIGHT), "--out", str(path)] + extra,
                       check=True, capture_output=True, text=True)
        r0 = window_r0(a, b, load_gain(path))
        references[name] = {"gain": shown(path), "R0": r0, "changeable_cost": changeable_cost(r0, b)}
    return references


# ---------------------------------------------------------------------------------------
# Inter-area modes
# ---------------------------------------------------------------------------------------

def inter_area_modes(modes_json):
    """The open loop's inter-area modes: 0.3-0.85 Hz, damping below 0.5."""
    return [m for m in modes_json["modes"] if 0.3 <= m["freq_hz"] <= 0.85 and m["damping"] < 0.5]


def cosine(a, b):
    """Cosine similarity of two participation dictionaries (generator -> factor)."""
    keys = set(a) | set(b)
    dot = sum(a.get(k, 0) * b.get(k, 0) for k in keys)
    return dot / math.sqrt(sum(v * v for v in a.values()) * sum(v * v for v in b.values()))


def followed_modes(open_loop, closed_loop_json):
    """Each open-loop inter-area mode followed to the closed-loop mode in 0.2-1.0 Hz with
    the most similar participation."""
    candidates = [m for m in closed_loop_json["modes"] if 0.2 <= m["freq_hz"] <= 1.0]
    followed = []
    for ol in open_loop:
        best = max(candidates, key=lambda m: cosine(ol["participation"], m["participation"]))
        followed.append({"open_loop_hz": ol["freq_hz"], "freq_hz": best["freq_hz"],
                         "damping": best["damping"]})
    return followed


# ---------------------------------------------------------------------------------------
# One row
# ---------------------------------------------------------------------------------------

def cost_columns(ev, a, b, k, name, reference):
    """R0 (evaluate's, and recomputed here as a check of the ratio's definition), R0 through
    the channel and the changeable cost against the DARE reference."""
    r0_recomputed = window_r0(a, b, k)
    if abs(r0_recomputed - ev["R0"]) > 1e-6 * abs(ev["R0"]):
        log(f"{name}: WARNING R0 recomputed on the linear model {r0_recomputed:.9g} differs from "
            f"evaluate's {ev['R0']:.9g}: the cost ratio's definition does not match evaluate's")
    changeable = changeable_cost(ev["R0"], b)
    return {"R0": ev["R0"], "R0_recomputed": r0_recomputed,
            "R0_through_channel": ev["R0_through_channel"],
            "R0_through_channel_standard_error": ev["R0_through_channel_standard_error"],
            "dare_reference": reference["gain"], "changeable_cost": changeable,
            "changeable_cost_ratio_to_dare": changeable / reference["changeable_cost"]}


def training_risk(gain_file):
    """Rc by the statistics a risk design was trained on (None for the others)."""
    stem = pathlib.Path(gain_file).stem if gain_file else None
    meta = GAINS / f"{stem}.json" if stem else None
    if meta is None or not meta.exists() or not json.loads(meta.read_text())["risk_constrained"]:
        return None
    trained = json.loads(meta.read_text()).get("Rc_training_statistics")
    if trained is not None:
        return trained
    rows = (GAINS / f"{stem}.refreshes.csv").read_text().split()
    header = rows[0].split(",")
    return float(rows[-1].split(",")[header.index("Rc_trained")])


def risk_columns(ev, risk_design, gain_file):
    """Rc with its standard error (the gain's own statistics), Rc by the training's
    statistics, c of the risk pair and whether Rc <= c (None without c)."""
    c = risk_tolerance(risk_design)
    return {"Rc": ev["Rc"], "Rc_standard_error": ev["Rc_standard_error"],
            "Rc_training_statistics": training_risk(gain_file),
            "Rc_statistics": ev.get("statistics"), "Rc_channel_draws": ev.get("channel_draws"),
            "c": c, "c_source": f"scenarios/train/{risk_design}.yaml" if c is not None else None,
            "meets_c": None if c is None else ev["Rc"] <= c}


def mode_columns(wadc, gain_path, open_loop):
    """The followed inter-area modes of A - B K and the least damping among them."""
    modes = followed_modes(open_loop, run_json([wadc, "modes", CASE, "--json", "--gain", gain_path]))
    return {"inter_area_modes": modes, "least_inter_area_damping": min(m["damping"] for m in modes)}


def design_row(wadc, out, a, b, open_loop, dare, design):
    """Every column of one design's row."""
    name, gain_file, risk_design, reference = design
    gain_path = GAINS / gain_file if gain_file else out / "zero_gain.csv"
    ev = run_json([wadc, "evaluate", CASE, "--gain", gain_path, "--json"])
    log(f"{name}: evaluated (R0 {ev['R0']:.6g}, Rc {ev['Rc']:.4g} +- {ev['Rc_standard_error']:.2g})")
    margins = delay_margins(wadc, gain_path, out / "margins" / name.replace(" ", "-"))
    del margins["gain"]
    log(f"{name}: delay margin linear {margins['linear']['text']}, 6th-order plant "
        f"{margins['plant_envelope']['text']} (decay test {margins['plant_decay']['text']})")
    return {"design": name,
            "gain": shown(gain_path),
            **cost_columns(ev, a, b, load_gain(gain_path), name, dare[reference]),
            **risk_columns(ev, risk_design, gain_file),
            **mode_columns(wadc, gain_path, open_loop),
            "delay_margin": margins}


# ---------------------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------------------

def plus_minus(value, error, fmt):
    """'value +- error' in the given format."""
    return f"{value:{fmt}} ± {error:.2g}"


def main_table(rows):
    """The markdown lines of the design table."""
    lines = ["| design | R0 | Rc ± SE (own statistics) | Rc (training statistics) | c | "
             "Rc <= c | R0 through 0.1 s delays ± SE | "
             "changeable cost / DARE's | least inter-area ζ (f) | delay margin, linear | "
             "delay margin, 6th-order | 6th-order, decay test |",
             "|---" * 12 + "|"]
    for r in rows:
        least = min(r["inter_area_modes"], key=lambda m: m["damping"])
        lines.append(" | ".join([
            f"| {r['design']}", f"{r['R0']:.6g}",
            plus_minus(r["Rc"], r["Rc_standard_error"], ".3e"),
            "-" if r["Rc_training_statistics"] is None else f"{r['Rc_training_statistics']:.3e}",
            "-" if r["c"] is None else f"{r['c']:.3e}",
            "-" if r["meets_c"] is None else ("yes" if r["meets_c"] else "no"),
            plus_minus(r["R0_through_channel"], r["R0_through_channel_standard_error"], ".6g"),
            f"{r['changeable_cost_ratio_to_dare']:.3g} ({pathlib.Path(r['dare_reference']).stem})",
            f"{least['damping']:.3f} ({least['freq_hz']:.3f} Hz)",
            r["delay_margin"]["linear"]["text"], r["delay_margin"]["plant_envelope"]["text"],
            r["delay_margin"]["plant_decay"]["text"]]) + " |")
    return lines


def modes_table(rows, open_loop):
    """The markdown lines of the followed inter-area modes per design."""
    lines = ["| design | " + " | ".join(f"mode {m['freq_hz']:.3f} Hz: f, ζ" for m in open_loop) + " |",
             "|---" * (1 + len(open_loop)) + "|"]
    for r in rows:
        lines.append(f"| {r['design']} | " + " | ".join(
            f"{m['freq_hz']:.3f}, {m['damping']:.3f}" for m in r["inter_area_modes"]) + " |")
    return lines


def notes(dare, trace_sigma0):
    """The markdown notes under the tables."""
    return [
        "",
        f"T = {WINDOW_STEPS} steps, tr(Q Σ0) = ||B_V||_F² = {trace_sigma0:.6g}; DARE references "
        f"(`wadc lqr --r {R_WEIGHT:g}`): R0 {dare['vsc']['R0']:.6g} (VSC, 19 inputs), "
        f"{dare['sg']['R0']:.6g} (SG only); changeable cost T R0 - tr(Q Σ0) "
        f"{dare['vsc']['changeable_cost']:.6g} and {dare['sg']['changeable_cost']:.6g}.",
        "Rc: `wadc evaluate` defaults (the gain's own statistics of xi', delays U[0, 0.1 s]); "
        "by the training statistics: those the risk design was trained on (-offline: frozen "
        "at the start gain, the paper's; the others: the pool at the design). "
        "c: `risk: c:` of scenarios/train/<risk design>.yaml, '-' when absent.",
        "Delay margin: largest fixed delay on every WAMS link (own SG undelayed) kept stable, "
        f"bisection over [0, {MAX_DELAY_S:.1f} s] in {STEP_S} s steps (`wadc margin`). "
        "Linear: exact (argument principle on det(z^{h+1} I - z^h A1 - A2)). 6th-order: "
        "runs of 30 s after a random speed impulse on every SG; stable when synchronism "
        "is kept and the bus-frequency deviation envelope of the last 5 s is below that of the "
        "first 5 s after the impulse; the decay test asks besides that it be below that of the "
        "5 s before (the first 5 s hold the kick itself, so a slowly growing oscillation passes "
        "the envelope test for a few steps past the onset of growth).",
    ]


def shown(path):
    """A path as the table prints it: from the repository's root when inside it."""
    path = pathlib.Path(path).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.split("Usage: ", 1)[1].split("\n")[0])
    wadc, out = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
    out.mkdir(parents=True, exist_ok=True)
    write_zero_gain(out)
    a, b = load_linear_model(wadc, out / "linear")
    dare = dare_references(wadc, out, a, b)
    open_loop = inter_area_modes(run_json([wadc, "modes", CASE, "--json"]))
    log(f"linear model, DARE references and {len(open_loop)} open-loop inter-area modes ready")
    rows = [design_row(wadc, out, a, b, open_loop, dare, design) for design in DESIGNS]
    trace_sigma0 = float(np.trace(initial_covariance(b)))
    table = {"case": str(CASE.relative_to(ROOT)), "window_steps": WINDOW_STEPS,
             "trace_Q_Sigma0": trace_sigma0, "dare": dare,
             "open_loop_inter_area_modes": [{"freq_hz": m["freq_hz"], "damping": m["damping"]}
                                            for m in open_loop],
             "designs": rows}
    (out / "table.json").write_text(json.dumps(table, indent=2) + "\n")
    lines = main_table(rows) + [""] + modes_table(rows, open_loop) + notes(dare, trace_sigma0)
    (out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    log(f"wrote {out / 'table.json'} and {out / 'table.md'}")


if __name__ == "__main__":
    main()
