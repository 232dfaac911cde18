#!/usr/bin/python3
"""Cyber perturbations of the WAMS and what the designs do under them (README, issue 13).

Runs `wadc simulate` of scenarios/attacks/none.yaml and of each attack-*.yaml (the paper's
fault at bus 29, 15 s on the 6th-order plant, the 0.1 s links, one attack each: false-data
bias, ramp and replay, denial of service, moved time stamps) with each design's gain (VSC
and VSC-Risk by default), and writes OUT/attacks.csv, OUT/attacks.md (per attack and design:
the least-damped inter-area mode seen after the fault (Prony of the bus frequencies), MSFD, peak frequency deviation,
each against the same design without the attack) and OUT/attacks.png (MSFD per attack).
Usage: tools/attack_report.py WADC OUT [--designs vsc,vsc-risk]
"""
import argparse
import csv
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ATTACKS = ROOT / "scenarios/attacks"


def scenario_with_gain(source, gain, path):
    """The attack scenario with its paths absolute and the design's gain."""
    lines = []
    for line in source.read_text().splitlines():
        if line.startswith("gain:"):
            line = f"gain: {gain}"
        lines.append(line.replace("../", f"{ROOT}/scenarios/"))
    path.write_text("\n".join(lines) + "\n")
    return path


def measures(wadc, scenario, out):
    run = subprocess.run([wadc, "simulate", str(scenario), "--out", str(out), "--no-plot"],
                         capture_output=True, text=True)
    if run.returncode not in (0, 3):  # 3: the plant lost synchronism, itself a result
        sys.exit(f"wadc simulate {scenario} exited with {run.returncode}: {run.stderr[-2000:]}")
    summary = json.loads((out / "summary.json").read_text())
    m = summary["measures"]
    modes = m["inter_area_modes_seen"]  # Prony of the bus frequencies after the fault
    least = min(modes, key=lambda x: x["damping"]) if modes else {}
    return {"damping": least.get("damping"), "frequency_hz": least.get("freq_hz"),
            "msfd_hz2": m["msfd_hz2"], "peak_hz": m["max_frequency_deviation_hz"],
            "failure": summary.get("failure", "")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("wadc")
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--designs", default="vsc,vsc-risk")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    attacks = ["none"] + sorted(p.stem.removeprefix("attack-") for p in ATTACKS.glob("attack-*.yaml"))
    rows = []
    for design in args.designs.split(","):
        gain = ROOT / "scenarios/gains" / f"{design}.csv"
        for attack in attacks:
            source = ATTACKS / ("none.yaml" if attack == "none" else f"attack-{attack}.yaml")
            scenario = scenario_with_gain(source, gain, args.out / f"{design}-{attack}.yaml")
            m = measures(args.wadc, scenario, args.out / f"{design}-{attack}")
            rows.append({"design": design, "attack": attack, **m})
            print(f"{design:9s} {attack:10s} damping {m['damping']}, MSFD {m['msfd_hz2']:.4g} Hz^2, "
                  f"peak {m['peak_hz']:.4g} Hz {m['failure']}", flush=True)
    with open(args.out / "attacks.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    write_markdown(rows, args.out / "attacks.md")
    plot(rows, attacks, args.out / "attacks.png")
    print(f"wrote {args.out / 'attacks.csv'}, attacks.md, attacks.png")


def write_markdown(rows, path):
    base = {r["design"]: r for r in rows if r["attack"] == "none"}
    lines = ["| attack | design | least inter-area damping (Prony) | MSFD (Hz^2) | x no attack | peak |df| (Hz) | x no attack |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        b = base[r["design"]]
        damping = "-" if r["damping"] is None else f"{r['damping']:.3f}"
        lines.append(f"| {r['attack']} | {r['design']} | {damping} | {r['msfd_hz2']:.3g} | "
                     f"{r['msfd_hz2'] / b['msfd_hz2']:.2f} | {r['peak_hz']:.3g} | {r['peak_hz'] / b['peak_hz']:.2f} |"
                     + (f" {r['failure']}" if r["failure"] else ""))
    path.write_text("\n".join(lines) + "\n")


def plot(rows, attacks, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    designs = sorted({r["design"] for r in rows})
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.8 / len(designs)
    for k, design in enumerate(designs):
        values = [next(r["msfd_hz2"] for r in rows if r["design"] == design and r["attack"] == a) for a in attacks]
        ax.bar([i + k * width for i in range(len(attacks))], values, width, label=design)
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(attacks))], attacks)
    ax.set_ylabel("MSFD (Hz$^2$)")
    ax.set_yscale("log")
    ax.set_title("Fault at bus 29 under WAMS attacks")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
