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
UDP loopback only (participant-udp.xml), reliable heartbeats at 100 ms instead of 10 ms, and
the shipped profiles with every process under SCHED_FIFO (launch.scheduling, needs root or
CAP_SYS_NICE). Realtime as shipped (SCHED_FIFO where allowed), under the default scheduler and
under SCHED_FIFO (the same as shipped for this tree; another tree's may differ).
Usage: bench/launch_bench.py WADC WORK_DIR [REPEATS] [--source TREE] [--only VARIANT,...]
--source: the source tree whose scenarios and profiles to run (default: this one), so that a
build of another commit runs its own files: before and after in one sitting. Figures an older
build does not report are left out.
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIFO = "{policy: fifo, priority: 10}"
DEFAULT_SCHEDULER = "{policy: default}"


def variant_profiles(work, root):
    """{variant: {participant, topics, links[, scheduling]}}: the shipped files, some edited."""
    qos = root / "scenarios/qos"
    shipped = {"participant": qos / "participant-loopback.xml", "topics": qos / "topics.xml",
               "links": qos / "wams-h100ms-loss5.xml"}
    def heartbeat_100ms(text):
        return text.replace("<nanosec>10000000</nanosec></heartbeatPeriod>", "<nanosec>100000000</nanosec></heartbeatPeriod>")

    def sharing_automatic(text):
        return text.replace("<data_sharing><kind>OFF</kind></data_sharing>", "")
    variants = {"shipped": dict(shipped),
                "UDP loopback only": dict(shipped, participant=qos / "participant-udp.xml")}
    for name, edit in {"data sharing automatic": sharing_automatic, "heartbeat 100 ms": heartbeat_100ms}.items():
        files = {}
        for role in ("topics", "links"):
            files[role] = work / f"{name.replace(' ', '_')}_{role}.xml"
            files[role].write_text(edit(shipped[role].read_text()))
        variants[name] = dict(shipped, **files)
    variants["SCHED_FIFO"] = dict(shipped, scheduling=FIFO)
    return variants


def scenario_with_profiles(work, root, scenario, name, files):
    """The scenario with its relative paths made absolute, the variant's files and scheduling."""
    text = (root / "scenarios/launch" / scenario).read_text()
    text = text.replace("case: ../", f"case: {root}/scenarios/").replace("gain: ../", f"gain: {root}/scenarios/")
    text = text.replace("qos: ../", f"qos: {root}/scenarios/").replace("participant: ../", f"participant: {root}/scenarios/")
    if "links" in files:
        text = text.replace("channel: {qos: " + f"{root}/scenarios/qos/wams-h100ms-loss5.xml" + "}",
                            f"channel: {{qos: {files['links']}}}")
    launch = "".join(f"{key}: {files[key]}, " for key in ("participant", "topics") if key in files)
    if "scheduling" in files:
        text = re.sub(r",?\s*scheduling: \{[^}]*\}", "", text)
        launch += f"scheduling: {files['scheduling']}, "
    text = text.replace("launch: {", "launch: {" + launch)
    path = work / f"{name.replace(' ', '_')}.yaml"
    path.write_text(text)
    return path


def launch(wadc, scenario, out):
    """Runs `wadc launch`; its summary and the launch's wall time as this script saw it."""
    began = time.monotonic()
    subprocess.run([wadc, "launch", str(scenario), "--out", str(out), "--domain", "47", "--no-plot"],
                   check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text()), time.monotonic() - began


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("wadc")
    parser.add_argument("work", type=pathlib.Path)
    parser.add_argument("repeats", type=int, nargs="?", default=3)
    parser.add_argument("--source", type=pathlib.Path, default=ROOT)
    parser.add_argument("--only", default="", help="comma-separated variants (default: all)")
    args = parser.parse_args()
    work, root, repeats = args.work.resolve(), args.source.resolve(), args.repeats
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    simulate = []
    for r in range(repeats):
        out = work / f"simulate{r}"
        subprocess.run([args.wadc, "simulate", str(root / "scenarios/launch/equivalence.yaml"), "--out", str(out),
                        "--no-plot"], check=True, capture_output=True)
        simulate.append(json.loads((out / "summary.json").read_text())["wall_time_s"])
    sim_s = statistics.median(simulate)
    print(f"in-process (wadc simulate): {sim_s:.3f} s for 2000 steps (median of {repeats})")
    results = {"source": str(root), "load_average": list(os.getloadavg()), "simulate_wall_s": sim_s,
               "variants": {}, "realtime": {}}
    only = [v for v in args.only.split(",") if v]
    for name, profiles in variant_profiles(work, root).items():
        if only and name not in only:
            continue
        scenario = scenario_with_profiles(work, root, "equivalence.yaml", name, profiles)
        runs = []
        for r in range(repeats):
            runs.append(launch(args.wadc, scenario, work / f"{name.replace(' ', '_')}{r}"))
            time.sleep(1)
        results["variants"][name] = lockstep_figures(name, runs, sim_s)
    for name, files in {"shipped": {}, "default scheduler": {"scheduling": DEFAULT_SCHEDULER},
                        "SCHED_FIFO": {"scheduling": FIFO}}.items():
        if only and name not in only:
            continue
        scenario = scenario_with_profiles(work, root, "realtime.yaml", f"realtime_{name}", files)
        results["realtime"][name] = realtime(args.wadc, scenario, work / f"realtime_{name}", repeats)
    (work / "launch_bench.json").write_text(json.dumps(results, indent=2) + "\n")


def lockstep_figures(name, runs, sim_s):
    """Medians over the runs of one variant, printed and returned."""
    summaries = [s for s, _ in runs]
    walls = [s["grid_sim"]["wall_s"] for s in summaries]
    outside = [launch_s - s["grid_sim"]["wall_s"] for s, launch_s in runs]
    steps = summaries[-1]["grid_sim"]["steps"]
    deliveries = [s["messages_taken_per_s"] * s["grid_sim"]["wall_s"] / steps for s in summaries]
    wall = statistics.median(walls)
    figures = {"wall_s": walls, "median_wall_s": wall, "overhead_ms_per_step": 1e3 * (wall - sim_s) / steps,
               "outside_steps_s": outside, "deliveries_per_step": statistics.median(deliveries),
               "written_per_s": statistics.median(s["messages_written_per_s"] for s in summaries),
               "peak_rss_kib": summaries[-1]["peak_rss_kib"],
               "timeline_s": summaries[-1].get("timeline_s"),
               "grid_sim_step_profile": summaries[-1]["grid_sim"].get("step_profile"),
               "agents_step_profile": summaries[-1].get("agents_step_profile"),
               "cpu": summaries[-1].get("cpu")}
    print(f"{name}: lockstep {wall:.3f} s (median of {len(runs)}: {', '.join(f'{w:.2f}' for w in walls)}), "
          f"{figures['overhead_ms_per_step']:.3f} ms/step over in-process")
    print(f"    whole launch outside the steps: {statistics.median(outside):.2f} s (median; "
          f"{', '.join(f'{o:.2f}' for o in outside)}); {figures['deliveries_per_step']:.1f} deliveries a step")
    if figures["timeline_s"]:
        tl = figures["timeline_s"]
        print(f"    start-up: grid_sim up {tl['grid_sim_up']:.2f} s, agents ready {tl['agents_ready']:.2f} s, "
              f"first step {tl['steps_began']:.2f} s; stop {tl['stop']:.2f} s")
    if figures["grid_sim_step_profile"]:
        print(f"    grid_sim: {profile_line(figures['grid_sim_step_profile'])}")
        print(f"    agents (mean): {profile_line(figures['agents_step_profile'])}")
    if figures["cpu"]:
        cpu = figures["cpu"]
        print(f"    CPU: {cpu['all_ms_per_step']:.3f} ms a step in all processes (grid_sim "
              f"{cpu['grid_sim_ms_per_step']:.3f}, agents {cpu['agents_ms_per_step']:.3f}), "
              f"{cpu['context_switches_per_step']:.1f} context switches a step; on {cpu['cores']} cores "
              f"at least {cpu['least_wall_ms_per_step']:.3f} ms a step")
    print(f"    peak RSS KiB: {figures['peak_rss_kib']}")
    return figures


def profile_line(profile):
    phases = ", ".join(f"{phase} {ms:.3f}" for phase, ms in profile["ms_per_step"].items())
    arrivals = ", ".join(f"{source} p50 {a['p50']:.3f}" for source, a in profile["arrival_ms"].items())
    return f"{phases} ms a step" + (f"; inputs in after (ms): {arrivals}" if arrivals else "")


def realtime(wadc, scenario, work, repeats):
    """PMU-to-actuator latency per agent and tick lateness of REPEATS realtime runs."""
    runs = []
    for r in range(repeats):
        out = work.with_name(f"{work.name}{r}")
        launch(wadc, scenario, out)
        grid = json.loads((out / "grid_sim.json").read_text())
        agents = {p.stem: json.loads(p.read_text())["pmu_to_actuator_latency_ms"]
                  for p in sorted(out.glob("*.json")) if p.stem.startswith(("area-", "vsc-"))}
        run = {"tick_lateness_ms_p99": grid["realtime"]["tick_lateness_ms_p99"], "latency_ms": agents}
        runs.append(run)
        p999 = [a["p999"] for a in agents.values() if "p999" in a]
        print(f"realtime {scenario.stem} run {r}: tick lateness p99 {run['tick_lateness_ms_p99']:.3f} ms; "
              f"PMU-to-actuator p50 {statistics.median(a['p50'] for a in agents.values()):.3f} ms (median over "
              f"agents), p99 up to {max(a['p99'] for a in agents.values()):.3f} ms"
              + (f", p99.9 up to {max(p999):.3f} ms" if p999 else ""))
        time.sleep(1)
    return runs


if __name__ == "__main__":
    main()
