#!/usr/bin/python3
"""Lockstep over DDS against the in-process run, and realtime latency.

For scenarios/launch/equivalence.yaml (20 s, 2000 steps, 9 processes): the wall time of
grid_sim's stepping loop and of `wadc simulate`'s whole run, medians of REPEATS runs, the
per-step overhead (launch - simulate) / steps, the launch's time outside the steps (process
start, discovery, ready handshake, stop), deliveries per step, DDS samples written and
taken per second, each process's peak memory and where a step's time goes (the step
profiles of grid_sim and of the agents, as the launch summary prints them). Then
scenarios/launch/realtime.yaml, REPEATS runs: PMU-to-actuator latency p50/p99/p99.9 per
agent and grid_sim's tick lateness p99. Variants of the shipped profiles (scenarios/qos/): as shipped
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
        walls, written, taken, outside, rss, summary = [], [], [], [], None, None
        for r in range(repeats):
            out = work / f"{name.replace(' ', '_')}{r}"
            subprocess.run([wadc, "launch", str(scenario), "--out", str(out), "--domain", "47", "--no-plot"],
                           check=True, capture_output=True)
            summary = json.loads((out / "summary.json").read_text())
            walls.append(summary["grid_sim"]["wall_s"])
            written.append(summary["messages_written_per_s"])
            taken.append(summary["messages_taken_per_s"])
            outside.append(summary["outside_steps_s"])
            rss = summary["peak_rss_kib"]
            time.sleep(1)
        wall = statistics.median(walls)
        overhead_ms = 1e3 * (wall - sim_s) / 2000
        results["variants"][name] = {"wall_s": walls, "median_wall_s": wall, "overhead_ms_per_step": overhead_ms,
                                     "written_per_s": statistics.median(written),
                                     "taken_per_s": statistics.median(taken), "peak_rss_kib": rss,
                                     "outside_steps_s": outside, "deliveries_per_step": summary["deliveries_per_step"],
                                     "grid_sim_step_profile": summary["grid_sim"]["step_profile"],
                                     "agents_step_profile": summary["agents_step_profile"]}
        print(f"{name}: lockstep {wall:.3f} s (median of {repeats}: {', '.join(f'{w:.2f}' for w in walls)}), "
              f"{overhead_ms:.3f} ms/step over in-process, {statistics.median(written):.0f} samples written/s, "
              f"{statistics.median(taken):.0f} taken/s")
        print(f"    outside the steps: {statistics.median(outside):.2f} s (median); "
              f"{summary['deliveries_per_step']:.1f} deliveries a step")
        print(f"    grid_sim: {profile_line(summary['grid_sim']['step_profile'])}")
        print(f"    agents (mean): {profile_line(summary['agents_step_profile'])}")
        print(f"    peak RSS KiB: {rss}")
    results["realtime"] = realtime(wadc, work, repeats)
    (work / "launch_bench.json").write_text(json.dumps(results, indent=2) + "\n")


def profile_line(profile):
    phases = ", ".join(f"{phase} {ms:.3f}" for phase, ms in profile["ms_per_step"].items())
    arrivals = ", ".join(f"{source} p50 {a['p50']:.3f}" for source, a in profile["arrival_ms"].items())
    return f"{phases} ms a step" + (f"; inputs in after (ms): {arrivals}" if arrivals else "")


def realtime(wadc, work, repeats):
    """PMU-to-actuator latency per agent and tick lateness of REPEATS realtime runs."""
    runs = []
    for r in range(repeats):
        out = work / f"realtime{r}"
        subprocess.run([wadc, "launch", str(ROOT / "scenarios/launch/realtime.yaml"), "--out", str(out),
                        "--domain", "47", "--no-plot"], check=True, capture_output=True)
        grid = json.loads((out / "grid_sim.json").read_text())
        agents = {p.stem: json.loads(p.read_text())["pmu_to_actuator_latency_ms"]
                  for p in sorted(out.glob("*.json")) if p.stem.startswith(("area-", "vsc-"))}
        run = {"tick_lateness_ms_p99": grid["realtime"]["tick_lateness_ms_p99"], "latency_ms": agents}
        runs.append(run)
        worst = max(agents.values(), key=lambda a: a["p99"])
        print(f"realtime run {r}: tick lateness p99 {run['tick_lateness_ms_p99']:.3f} ms; PMU-to-actuator "
              f"p50 {statistics.median(a['p50'] for a in agents.values()):.3f} ms (median over agents), "
              f"p99 up to {worst['p99']:.3f}, p99.9 up to {max(a['p999'] for a in agents.values()):.3f} ms")
        time.sleep(1)
    return runs


if __name__ == "__main__":
    main()
