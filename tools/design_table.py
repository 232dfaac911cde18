#!/usr/bin/python3
"""Tables II and III of the paper for the shipped designs (scenarios/gains/).

For no WADC (K = 0) and each of SG, SG-Risk, VSC, VSC-Risk: the exact expected R0, Rc and L
of the training window (`wadc evaluate`, with the statistics of xi' that the design's risk
pair was trained with, scenarios/gains/statistics/), R0 through sampled channels with
delays U[0, 0.1 s], and the four inter-area modes of A_c - B_c K: each open-loop inter-area
mode is followed to the closed-loop mode with the most similar participation (cosine).

Usage: tools/design_table.py WADC OUT_DIR
Writes OUT_DIR/table.json and OUT_DIR/table.md.
"""
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE = ROOT / "scenarios/cases/ieee68.yaml"
GAINS = ROOT / "scenarios/gains"
# design, gain file, statistics folder, (c, Lambda) of its risk pair
DESIGNS = [
    ("no WADC", None, "sg", "sg-risk"),
    ("SG", "sg.csv", "sg", "sg-risk"),
    ("SG-Risk", "sg-risk.csv", "sg", "sg-risk"),
    ("VSC", "vsc.csv", "vsc", "vsc-risk"),
    ("VSC-Risk", "vsc-risk.csv", "vsc", "vsc-risk"),
]


def run_json(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def risk_settings(design):
    """c and Lambda from the training scenario of the risk design."""
    text = (ROOT / "scenarios/train" / f"{design}.yaml").read_text()
    values = {}
    for key in ("c", "lambda_max"):
        line = next(l for l in text.splitlines() if l.strip().startswith(f"{key}:"))
        values[key] = float(line.split(":", 1)[1])
    return values["c"], values["lambda_max"]


def cosine(a, b):
    keys = set(a) | set(b)
    dot = sum(a.get(k, 0) * b.get(k, 0) for k in keys)
    return dot / math.sqrt(sum(v * v for v in a.values()) * sum(v * v for v in b.values()))


def inter_area_modes(modes_json):
    return [m for m in modes_json["modes"] if 0.3 <= m["freq_hz"] <= 0.85 and m["damping"] < 0.5]


def main():
    wadc, out = sys.argv[1], pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    zero = out / "zero_gain.csv"
    zero.write_text("\n".join(",".join(["0"] * 64) for _ in range(16)) + "\n")
    open_loop = inter_area_modes(run_json([wadc, "modes", str(CASE), "--json"]))
    rows = []
    for name, gain, statistics, risk_design in DESIGNS:
        c, lam = risk_settings(risk_design)
        gain_path = GAINS / gain if gain else zero
        ev = run_json([wadc, "evaluate", str(CASE), "--gain", str(gain_path), "--statistics",
                       str(GAINS / "statistics" / statistics), "--c", str(c), "--lambda-max", str(lam),
                       "--json"])
        modes = run_json([wadc, "modes", str(CASE), "--json"] + (["--gain", str(gain_path)] if gain else []))
        candidates = [m for m in modes["modes"] if 0.2 <= m["freq_hz"] <= 1.0]
        followed = []
        for ol in open_loop:
            best = max(candidates, key=lambda m: cosine(ol["participation"], m["participation"]))
            followed.append({"open_loop_hz": ol["freq_hz"], "freq_hz": best["freq_hz"], "damping": best["damping"]})
        rows.append({"design": name, "gain": str(gain_path.relative_to(ROOT)) if gain else "K = 0",
                     "c": c, "R0": ev["R0"], "Rc": ev["Rc"], "L": ev["L"], "meets_c": ev["Rc"] <= c,
                     "R0_through_channel": ev.get("R0_through_channel"), "inter_area_modes": followed})
        print(f"{name}: R0 {ev['R0']:.4f}, Rc {ev['Rc']:.4g} (c {c:.4g})", file=sys.stderr)
    (out / "table.json").write_text(json.dumps(rows, indent=2) + "\n")
    lines = ["| design | R0 | R0 through 0.1 s delays | Rc | c | Rc <= c | " +
             " | ".join(f"mode {m['freq_hz']:.3f} Hz: f, zeta" for m in open_loop) + " |",
             "|---" * (6 + len(open_loop)) + "|"]
    for r in rows:
        modes = " | ".join(f"{m['freq_hz']:.3f}, {m['damping']:.3f}" for m in r["inter_area_modes"])
        through = f"{r['R0_through_channel']:.4f}" if r["R0_through_channel"] is not None else "-"
        lines.append(f"| {r['design']} | {r['R0']:.4f} | {through} | {r['Rc']:.3e} | {r['c']:.3e} | "
                     f"{'yes' if r['meets_c'] else 'no'} | {modes} |")
    (out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
