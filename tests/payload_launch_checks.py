#!/usr/bin/python3
"""The payload checks stop what a rogue participant writes (ctest: launch.payload_checks and
launch.payload_checks_secure; docs/security.md, "Threat model").

A short lockstep run of scenarios/launch/equivalence.yaml (1 s, 9 processes) with
tests/rogue_publisher.cpp on its domain, against `wadc simulate` of the same scenario:
  - plain, checks off (the test-only switch WADC_TEST_ONLY_NO_PAYLOAD_CHECKS=1), one run per
    bogus kind: the trajectory moves (or the plant fails): the attack is real;
  - plain, checks on, every bogus kind in one run: the trajectory equals `wadc simulate` to
    the last digit, and the launch's summary counts each kind's refusals under the topic it
    came on and its reason (and prints them);
  - plain, checks on, impersonation (well-formed commands for the nodes of the topic's own
    agent): passes every payload check and moves the trajectory: only --secure stops it;
  - with SECURITY_DIR ROGUE_DIR: --secure, with one rogue of no identity and one of the other
    CA (every kind and impersonation: neither matches), and one with area-3's own identity
    (every bogus kind on the topics area-3 may write): only area-3's topics have refusals,
    among them its commands for area 1's node, and the run equals `wadc simulate`.
Usage: payload_launch_checks.py WADC ROGUE SCENARIO WORK_DIR DOMAIN [SECURITY_DIR ROGUE_DIR]
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import absolute_paths, expect_nothing_left, fail, shm_files

BOGUS = ["not_owned", "other_area", "wrong_area", "out_of_window", "values", "flood"]
COMMANDS = [f"wadc/control/command/{a}" for a in
            ["area-1", "area-2", "area-3", "area-4", "area-5", "vsc-V1", "vsc-V2", "vsc-V3"]]
PMUS = [f"wadc/wams/pmu/area-{k}" for k in range(1, 6)]
# The (topics, reasons) under which each kind must be refused.
REFUSED_AS = {
    "not_owned": (["wadc/control/command/area-3"], ["not_owned"]),
    "other_area": (PMUS, ["other_area"]),
    "wrong_area": (PMUS, ["wrong_area"]),
    "out_of_window": (COMMANDS + PMUS, ["out_of_window"]),
    "values": (COMMANDS + PMUS, ["not_finite", "huge"]),
    "flood": (PMUS, ["flood"]),
}


def short_scenario(source, work, name, deadline_s=None):
    """The scenario 1 s long; with `deadline_s`, deadline lockstep, grid_sim waiting that long
    for a command: an attack that holds the agents back (checks off) then costs 30 ms a step,
    not 2 s, and strict lockstep's wait for every command."""
    text = absolute_paths(source)
    for line in ["horizon_s: 20\n", "command_deadline_s: 2.0,"]:
        if line not in text:
            fail(f"{source} has no '{line.strip()}' to change")
    text = text.replace("horizon_s: 20\n", "horizon_s: 1\n")
    if deadline_s is not None:
        text = text.replace("command_deadline_s: 2.0,", f"lockstep: deadline, command_deadline_s: {deadline_s},")
    path = work / name
    path.write_text(text)
    return str(path)


def states(csv_text):
    rows = csv_text.strip().splitlines()[1:]
    return [[float(x) for x in row.split(",")] for row in rows]


def largest_difference(a, b):
    """Over the rows both have: the largest state difference; inf when one ends early."""
    x, y = states(a), states(b)
    if len(x) != len(y):
        return float("inf")
    return max(abs(p - q) for rx, ry in zip(x, y) for p, q in zip(rx, ry))


class Rogue:
    def __init__(self, rogue, scenario, domain, kinds, extra=()):
        self.process = subprocess.Popen(
            [rogue, scenario, "--domain", domain, "--kinds", ",".join(kinds), "--timeout", "60", *extra],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def written(self, stop=False):
        """What it wrote of each kind, and "matched": the most readers it reached."""
        if stop:
            self.process.send_signal(signal.SIGTERM)
        try:
            out, _ = self.process.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            self.process.kill()
            out, _ = self.process.communicate()
            fail(f"the rogue did not end with the run: {out[-2000:]}")
        counts = {line.split()[1]: int(line.split()[2]) for line in out.splitlines()
                  if line.startswith("rogue: ") and (line.endswith(" samples") or "matched" in line)}
        if "matched" not in counts:
            fail(f"the rogue did not say what it matched: {out[-2000:]}")
        return counts


def launch(wadc, scenario, out, domain, rogues, checks_on=True, extra=()):
    """`wadc launch` with the rogues on its domain; (exit code, stdout, what each wrote)."""
    env = dict(os.environ)
    env.pop("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS", None)
    if not checks_on:
        env["WADC_TEST_ONLY_NO_PAYLOAD_CHECKS"] = "1"
    shm_before = shm_files()
    started = [Rogue(*r[:3], r[3], r[4] if len(r) > 4 else ()) for r in rogues]
    time.sleep(0.3)  # the rogues' endpoints before the run's: they match at discovery
    run = subprocess.run([wadc, "launch", scenario, "--out", str(out), "--domain", domain, "--no-plot",
                          *extra], capture_output=True, text=True, timeout=300, env=env)
    written = [r.written(stop="--secure" in extra) for r in started]
    expect_nothing_left(out, shm_before)
    grid = json.loads((out / "grid_sim.json").read_text())
    if grid["payload_checks"] != checks_on:
        fail(f"{out}: grid_sim's payload checks {grid['payload_checks']}, expected {checks_on}")
    return run, written


def expect_refused(summary, stdout, written):
    refused = summary["refused"]
    for kind, (topics, reasons) in REFUSED_AS.items():
        if written.get(kind, 0) == 0:
            fail(f"the rogue wrote no sample of {kind}")
        for topic in topics:
            for reason in reasons:
                n = refused.get(topic, {}).get(reason, 0)
                if n == 0:
                    fail(f"{kind}: nothing refused as {reason} on {topic}: {refused}")
                if f"{topic} {reason} {n}" not in stdout:
                    fail(f"the launch's console does not say '{topic} {reason} {n}'")
    for topic, reasons in refused.items():
        if topic in COMMANDS and sum(reasons.values()) > sum(written.values()):
            fail(f"{topic}: {reasons} refused, more than the rogue wrote ({written})")


def main():
    wadc, rogue, source, work, domain = sys.argv[1:6]
    secure = sys.argv[6:8]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scenario = short_scenario(pathlib.Path(source), work, "short.yaml")
    impatient = short_scenario(pathlib.Path(source), work, "short-deadline.yaml", 0.03)
    subprocess.run([wadc, "simulate", scenario, "--out", str(work / "simulate"), "--no-plot"], check=True,
                   capture_output=True)
    reference = (work / "simulate/trajectory.csv").read_text()

    def trajectory(name):
        return (work / name / "trajectory.csv").read_text()

    if secure:
        project, other_ca = secure
        rogues = [(rogue, scenario, domain, BOGUS + ["impersonation"]),
                  (rogue, scenario, domain, BOGUS + ["impersonation"], ("--secure", other_ca, "--identity", "area-3")),
                  (rogue, scenario, domain, BOGUS, ("--secure", project, "--identity", "area-3"))]
        run, written = launch(wadc, scenario, work / "secure", domain, rogues, extra=("--secure", project))
        if any(w["matched"] != 0 for w in written[:2]):
            fail(f"a rogue without the project's identity matched the secure run's readers: {written}")
        if run.returncode != 0:
            fail(f"the secure run exited with {run.returncode}: {run.stdout[-2000:]}")
        refused = json.loads((work / "secure/summary.json").read_text())["refused"]
        own = {"wadc/control/command/area-3", "wadc/wams/pmu/area-3"}
        if set(refused) - own:
            fail(f"refusals on topics area-3 may not write: {refused}")
        if refused.get("wadc/control/command/area-3", {}).get("not_owned", 0) == 0:
            fail(f"area-3's identity commanded area 1's node and nothing was refused: {refused}")
        if trajectory("secure") != reference:
            fail("the secure run with rogues differs from wadc simulate")
        print("secure: the rogues of no identity and of another CA never matched; area-3's own "
              f"identity's bogus samples refused {json.dumps(refused)}; the run equals wadc simulate")
        print("payload launch checks passed")
        return

    for kind in BOGUS:
        run, _ = launch(wadc, impatient, work / f"off-{kind}", domain, [(rogue, impatient, domain, [kind])],
                        checks_on=False)
        moved = largest_difference(reference, trajectory(f"off-{kind}"))
        if moved == 0.0:
            fail(f"checks off, {kind}: the trajectory equals wadc simulate: the attack moved nothing")
        print(f"checks off, {kind}: largest state difference {moved:.3g} (exit {run.returncode})")

    run, written = launch(wadc, scenario, work / "on", domain, [(rogue, scenario, domain, BOGUS)])
    if run.returncode != 0:
        fail(f"checks on: the run exited with {run.returncode}: {run.stdout[-2000:]}")
    if trajectory("on") != reference:
        fail(f"checks on: the trajectory differs by {largest_difference(reference, trajectory('on')):.3g}")
    summary = json.loads((work / "on/summary.json").read_text())
    expect_refused(summary, run.stdout, written[0])
    print(f"checks on, every kind: the run equals wadc simulate; the rogue wrote {written[0]}")
    print(f"refused: {json.dumps(summary['refused'])}")

    launch(wadc, scenario, work / "impersonation", domain, [(rogue, scenario, domain, ["impersonation"])])
    moved = largest_difference(reference, trajectory("impersonation"))
    if moved == 0.0:
        fail("impersonation moved nothing: a plain run cannot tell the topic's agent from a rogue")
    print(f"checks on, impersonation: largest state difference {moved:.3g}: only --secure stops it")
    print("payload launch checks passed")


if __name__ == "__main__":
    main()
