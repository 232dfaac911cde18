#!/usr/bin/python3
"""Lockstep over DDS against the in-process run (issue 4's benchmark).

For scenarios/launch/equivalence.yaml (20 s, 2000 steps, 9 processes): the wall time of
grid_sim's stepping loop and of `wadc simulate`'s whole run, medians of REPEATS runs, the
per-step overhead (launch - simulate) / steps, DDS samples written and taken per second,
and each process's peak memory. Variants of the shipped profiles (scenarios/qos/): as shipped
(shared memory + UDP loopback, data sharing off), data sharing automatic (Fast DDS's default),
UDP loopback only (participant-udp.xml), reliable heartbeats at 100 ms instead of 10 ms.
Usage: bench/launch_bench.py WADC WORK_DIR [REPEATS]
"""
import json
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios/launch/equivalence.yaml"
QOS = ROOT / "scenarios/qos"
LINKS = QOS / "wams-h100ms-loss5.xml"
SHIPPED = {"participant": QOS / "participant-loopback.xml", "topics": QOS / "topics.xml", "links": LINKS}


def variant_profiles(work):
    """{variant: {participant, topics, links}}: the shipped files, some edited."""
    def heartbeat_100ms(text):
        return text.replace("<nanosec>10000000</nanosec></heartbeatPeriod>", "<nanosec>100000000</nanosec></heartbeatPeriod>")

    def sharing_automatic(text):
        return text.replace("<data_sharing><kind>OFF</kind></data_sharing>", "")
    variants = {"shipped": dict(SHIPPED),
                "UDP loopback only": dict(SHIPPED, participant=QOS / "participant-udp.xml")}
    for name, edit in {"data sharing automatic": sharing_automatic, "heartbeat 100 ms": heartbeat_100ms}.items():
        files = {}
        for role in ("topics", "links"):
            files[role] = work / f"{name.replace(' ', '_')}_{role}.xml"
            files[role].write_text(edit(SHIPPED[role].read_text()))
        variants[name] = dict(SHIPPED, **files)
    return variants


def scenario_with_profiles(work, name, files):
    text = SCENARIO.read_text().replace("channel: {qos: ../qos/wams-h100ms-loss5.xml}", f"channel: {{qos: {files['links']}}}")
    text = text.replace("case: ../", f"case: {ROOT}/scenarios/").replace("gain: ../", f"gain: {ROOT}/scenarios/")
    text = text.replace("launch: {", f"launch: {{participant: {files['participant']}, topics: {files['topics']}, ")
    path = work / f"{name.replace(' ', '_')}.yaml"
    path.write_text(text)
    return path


def main():
    wadc, work = sys.argv[1], pathlib.Path(sys.argv[2])
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    simulate = []
    for r in range(repeats):
        out = work / f"simulate{r}"
        subprocess.run([wadc, "simulate", str(SCENARIO), "--out", str(out), "--no-plot"], check=True,
                       capture_output=True)
        simulate.append(json.loads((out / "summary.json").read_text())["wall_time_s"])
    sim_s = statistics.median(simulate)
    print(f"in-process (wadc simulate): {sim_s:.3f} s for 2000 steps (median of {repeats})")
    results = {"simulate_wall_s": sim_s, "variants": {}}
    for name, profiles in variant_profiles(work).items():
        scenario = scenario_with_profiles(work, name, profiles)
        walls, written, taken, rss = [], [], [], None
        for r in range(repeats):
            out = work / f"{name.replace(' ', '_')}{r}"
            subprocess.run([wadc, "launch", str(scenario), "--out", str(out), "--domain", "47", "--no-plot"],
                           check=True, capture_output=True)
            summary = json.loads((out / "summary.json").read_text())
            walls.append(summary["grid_sim"]["wall_s"])
            written.append(summary["messages_written_per_s"])
            taken.append(summary["messages_taken_per_s"])
            rss = summary["peak_rss_kib"]
            time.sleep(1)
        wall = statistics.median(walls)
        overhead_ms = 1e3 * (wall - sim_s) / 2000
        results["variants"][name] = {"wall_s": walls, "median_wall_s": wall, "overhead_ms_per_step": overhead_ms,
                                     "written_per_s": statistics.median(written),
                                     "taken_per_s": statistics.median(taken), "peak_rss_kib": rss}
        print(f"{name}: lockstep {wall:.3f} s (median of {repeats}: {', '.join(f'{w:.2f}' for w in walls)}), "
              f"{overhead_ms:.3f} ms/step over in-process, {statistics.median(written):.0f} samples written/s, "
              f"{statistics.median(taken):.0f} taken/s")
        print(f"    peak RSS KiB: {rss}")
    (work / "launch_bench.json").write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
