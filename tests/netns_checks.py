#!/usr/bin/python3
"""The experiment across hosts (tests/CMakeLists.txt: launch.across_namespaces).

Six network namespaces stand for six hosts joined by one switch: grid_sim and the 3 VSC
agents on host "grid", area agent k alone on host "area<k>". The switch is a bridge in the
grid namespace with a veth pair to each area host; each host has its own 10.77.<d>.0/24
address and no shared memory. The scenario's launch.hosts section says which host runs
what, and each host's share is started as a user would on six machines, `wadc launch
SCENARIO --host NAME` in its namespace, which gives its processes a participant profile of
the host's own (UDP on its address only, discovery by the initial peers of all six hosts)
with the links emulated in its transport (the scenario's participant profile asks for it):
there is no netem here. The run is realtime (scenarios/launch/realtime.yaml, 5 s, the 0.1 s links over
best effort with 5 % loss: wams-h100ms-best-effort.xml) at the operating point, without the fault: the
samples flow all the same, and the run does not hang on the gain's delay margin, which a
loaded machine's extra latency can cross (with the fault and reliable links, runs here lost
synchronism while other tests ran).
Each host has a run folder of its own, as on six machines: the area agents' reports reach
grid_sim's host over DDS.
Checks:
  - every host's launch and process ends with exit 0 and the run completes every step;
  - each host's generated profile binds to the host's own address;
  - grid's run folder holds every agent's report, each the one its own host wrote (not
    the one an earlier run left there, planted before the launch), and its summary misses
    none;
  - the PMU samples crossed the veth links (the area hosts' interface counters);
  - per link and actuator, the transport time of the samples follows the link's configured
    delay (never less; its median the delay plus what the path adds to every link into the
    same process, within 10 ms), and the mean age of the states used, in steps of the
    actuator's clock, is the delay's (from half a step less to 5 steps more), the node's own
    SG undelayed;
  - each link lost its datagrams with the configured probability (5 %, within 3 sigma);
  - SGDmax on host "grid" with its rollouts answered by `trainer worker`s on hosts "area1"
    and "area2" ends with the K (and curve) of in-process training with the same seed, both
    workers having served;
  - nothing is left behind (processes, namespaces, shared memory).
Skips (exit 77) where network namespaces cannot be made.
Usage: netns_checks.py BIN_DIR SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

from dds_test_support import completed_run, expect_nothing_left, fail, served, shm_files
from train_workers_checks import curve_without_time, short_scenario

HORIZON_STEPS = 500
LOSS = 0.05
SKIP = 77


def sh(*args, check=True):
    return subprocess.run(list(args), capture_output=True, text=True, check=check)


class Hosts:
    """The namespaces and the switch; removed on exit whatever happened."""

    def __init__(self, domain):
        self.prefix = f"wadc{domain}"
        self.subnet = f"10.77.{domain}"
        self.names = ["grid"] + [f"area{k}" for k in range(1, 6)]
        self.made = []

    def ns(self, host):
        return f"{self.prefix}-{host}"

    def address(self, host):
        return f"{self.subnet}.{1 + self.names.index(host)}"

    def make(self):
        for host in self.names:
            sh("ip", "netns", "add", self.ns(host))
            self.made.append(self.ns(host))
            sh("ip", "-n", self.ns(host), "link", "set", "lo", "up")
        grid = self.ns("grid")
        sh("ip", "-n", grid, "link", "add", "br0", "type", "bridge")
        sh("ip", "-n", grid, "addr", "add", f"{self.address('grid')}/24", "dev", "br0")
        sh("ip", "-n", grid, "link", "set", "br0", "up")
        for host in self.names[1:]:
            port = f"p{host}"
            sh("ip", "-n", grid, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", self.ns(host))
            sh("ip", "-n", grid, "link", "set", port, "master", "br0")
            sh("ip", "-n", grid, "link", "set", port, "up")
            sh("ip", "-n", self.ns(host), "addr", "add", f"{self.address(host)}/24", "dev", "eth0")
            sh("ip", "-n", self.ns(host), "link", "set", "eth0", "up")

    def rx_bytes(self, host):
        return int(sh("ip", "netns", "exec", self.ns(host), "cat", "/sys/class/net/eth0/statistics/rx_bytes").stdout)

    def remove(self):
        for ns in self.made:
            sh("ip", "netns", "del", ns, check=False)


def hosts_section(hosts):
    """launch.hosts: grid_sim and the VSC agents on host grid, area agent k on host area<k>."""
    def host(name, processes):
        return f"{{name: {name}, address: {hosts.address(name)}, processes: [{', '.join(processes)}]}}"
    entries = [host("grid", ["grid_sim", "vsc-V1", "vsc-V2", "vsc-V3"])]
    entries += [host(f"area{k}", [f"area-{k}"]) for k in range(1, 6)]
    return "hosts: [" + ", ".join(entries) + "]"


def scenario_for(source, work, hosts):
    root = source.resolve().parent.parent
    links = (root / "qos/wams-h100ms-best-effort.xml").read_text()
    (work / "links.xml").write_text(links.replace(
        "<name>wadc.channel.loss</name><value>0.0</value>", f"<name>wadc.channel.loss</name><value>{LOSS}</value>"))
    text = source.read_text().replace("../", f"{root}/").replace("horizon_s: 10", f"horizon_s: {HORIZON_STEPS // 100}")
    text = text[:text.index("disturbances:")]  # at the operating point: see the docstring
    text = text.replace(f"{root}/qos/wams-h100ms.xml", str(work / "links.xml"))
    text = text.replace("launch: {", "launch: {" + hosts_section(hosts) +
                        f", participant: {root}/qos/participant-emulated-links.xml, ", 1)
    path = work / "across_hosts.yaml"
    path.write_text(text)
    return path


def check_links(work):
    checked = 0
    lost_total = []
    for report in sorted(work.glob("*-*.json")):
        agent = json.loads(report.read_text())
        if not agent["actuators"]:
            continue
        if not agent["links_emulated_in_transport"]:
            fail(f"{agent['agent']}: the links were not emulated in the transport")
        # What the path adds beyond the configured delay (UDP, the processes' load on the
        # machine) is the same for every link into one process; the delay is what differs.
        links = agent["links_received"]
        excess = {l["generator"]: l["p50_ms"] - 1e3 * l["emulated_delay_s"] for l in links}
        typical = statistics.median(excess.values())
        for link in links:
            # Each datagram lost with the link's probability: 500 of them, 5 % +- 3 sigma.
            sent = link["datagrams_delayed"] + link["datagrams_dropped"]
            lost = link["datagrams_dropped"] / max(1, sent)
            if link["emulated_loss"] != LOSS or not 0.015 <= lost <= 0.09:
                fail(f"{agent['agent']}: {link['generator']}: {lost:.3f} of {sent} datagrams lost, "
                     f"configured {link['emulated_loss']}")
            lost_total.append(lost)
            delay_ms = 1e3 * link["emulated_delay_s"]
            if link["min_ms"] < delay_ms - 1.0 or abs(excess[link["generator"]] - typical) > 10.0:
                fail(f"{agent['agent']}: {link['generator']}'s samples took min {link['min_ms']:.1f} / "
                     f"median {link['p50_ms']:.1f} ms over a link of {delay_ms:.0f} ms "
                     f"(the other links add {typical:.1f} ms to their delay)")
            checked += 1
        if typical > 50.0:
            fail(f"{agent['agent']}: the path adds {typical:.1f} ms beyond the links' delays")
        print(f"{agent['agent']}: median transport time = link delay + {typical:.1f} ms "
              f"(spread over its {len(links)} links {max(excess.values()) - min(excess.values()):.1f} ms)")
        for actuator in agent["actuators"]:
            # The last step's command may still wait for its samples when grid_sim finishes.
            if actuator["steps_commanded"] < HORIZON_STEPS - 1:
                fail(f"{actuator['node']} commanded {actuator['steps_commanded']} steps")
            for link in actuator["links"]:
                # In steps of the actuator's clock, which itself comes over the network late.
                if not link["delay_s"] - 0.005 <= link["mean_age_s"] <= link["delay_s"] + 0.05:
                    fail(f"{actuator['node']}: {link['generator']}'s states {link['mean_age_s']:.4f} s old on "
                         f"average over a link of {link['delay_s']} s")
    print(f"datagrams lost per link: mean {statistics.mean(lost_total):.4f} "
          f"(min {min(lost_total):.3f}, max {max(lost_total):.3f}), configured {LOSS}")
    return checked


def check_reports_gathered(runs):
    """Each area agent wrote its report in its host's run folder only; grid_sim's host has
    the same report, sent over DDS."""
    for k in range(1, 6):
        name = f"area-{k}.json"
        own = runs[f"area{k}"] / name
        gathered = runs["grid"] / name
        if not own.exists() or not gathered.exists():
            fail(f"{name}: in area{k}'s run folder {own.exists()}, in grid's {gathered.exists()}")
        if own.read_bytes() != gathered.read_bytes():
            fail(f"{name}: the report grid_sim kept differs from the one area{k} wrote")
        elsewhere = [h for h, r in runs.items() if h not in ("grid", f"area{k}") and (r / name).exists()]
        if elsewhere:
            fail(f"{name} also in the run folders of {elsewhere}")
    print("the 5 area agents' reports reached grid's run folder over DDS, each the bytes its host wrote")


def check_training(bin_dir, source, hosts, work, runs, domain):
    """SGDmax on host grid, its rollouts answered over the switch by workers on area1 and
    area2, each on its host's profile as `wadc launch --host` wrote it: the same K as
    in-process training."""
    trainer = str(bin_dir / "trainer")
    scenario = short_scenario(source.resolve().parent.parent / "train/paper/vsc-risk.yaml", work, "train.yaml")
    subprocess.run([trainer, str(scenario), "--out", str(work / "train_in_process")], check=True, capture_output=True)

    def in_host(host, *argv):
        return ["ip", "netns", "exec", hosts.ns(host), trainer, *argv, "--domain", domain,
                "--participant", str(runs[host] / f"participant-{host}.xml"), "--startup-timeout", "60"]

    rx_before = {h: hosts.rx_bytes(h) for h in ("area1", "area2")}
    workers = [subprocess.Popen(in_host(f"area{k}", "worker", str(scenario), "--name", f"worker-{k}"),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for k in (1, 2)]
    try:
        run = subprocess.run(in_host("grid", str(scenario), "--out", str(work / "train_across_hosts"), "--workers", "2"),
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
        if run.returncode != 0:
            fail(f"the trainer across hosts exited {run.returncode}: {run.stdout[-2000:]}")
        logs = [w.communicate(timeout=60)[0] for w in workers]
    finally:
        for w in workers:
            if w.poll() is None:
                w.kill()
                w.wait()
    for k, (w, log) in enumerate(zip(workers, logs), start=1):
        if w.returncode != 0 or served(log) == 0:
            fail(f"worker-{k} on area{k}: exit {w.returncode}, {log[-1000:]}")
        print(f"area{k}: worker-{k} served {served(log)} rollouts")
    if (work / "train_in_process/K.csv").read_text() != (work / "train_across_hosts/K.csv").read_text():
        fail("K trained across hosts differs from K trained in one process")
    if curve_without_time(work / "train_in_process") != curve_without_time(work / "train_across_hosts"):
        fail("curve.csv across hosts differs from in-process training")
    crossed = {h: hosts.rx_bytes(h) - rx_before[h] for h in rx_before}
    print(f"SGDmax with workers on two other hosts: K and curve equal in-process training "
          f"(bytes received by the worker hosts: {crossed})")


def main():
    bin_dir, source, work, domain = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    hosts = Hosts(int(domain))
    try:
        hosts.make()
    except (subprocess.CalledProcessError, FileNotFoundError) as e:
        hosts.remove()
        print(f"SKIP: cannot make network namespaces here ({getattr(e, 'stderr', e)}); needs root and iproute2")
        sys.exit(SKIP)
    shm_before = shm_files()
    processes = []
    try:
        scenario = scenario_for(source, work, hosts)
        runs = {host: work / f"run-{host}" for host in hosts.names}
        run = runs["grid"]
        run.mkdir()
        (run / "area-3.json").write_text(json.dumps({"agent": "area-3", "run_end": "an earlier run"}))
        rx_before = {h: hosts.rx_bytes(h) for h in hosts.names[1:]}
        for host in hosts.names:
            argv = ["ip", "netns", "exec", hosts.ns(host), str(bin_dir / "wadc"), "launch", str(scenario),
                    "--host", host, "--out", str(runs[host]), "--domain", domain, "--no-plot"]
            log = open(work / f"launch-{host}.log", "w")
            processes.append((f"wadc launch --host {host}", subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)))
        deadline = time.time() + 180
        for name, p in processes:
            code = p.wait(timeout=max(1, deadline - time.time()))
            if code != 0:
                fail(f"{name} exited with {code} (logs in {work} and its run-*/logs)")
        for host in hosts.names:
            profile = (runs[host] / f"participant-{host}.xml").read_text()
            if f"<address>{hosts.address(host)}</address></interfaceWhiteList>" not in profile:
                fail(f"participant-{host}.xml does not bind to {hosts.address(host)}")
        summary = json.loads((run / "summary.json").read_text())
        if summary["reports_missing"] or any(code != 0 for code in summary["exit_codes"].values()):
            fail(f"grid's summary: reports missing {summary['reports_missing']}, exit codes {summary['exit_codes']}")
        check_reports_gathered(runs)
        grid = completed_run(run, HORIZON_STEPS)
        crossed = {h: hosts.rx_bytes(h) - rx_before[h] for h in hosts.names[1:]}
        if min(crossed.values()) < 100_000:
            fail(f"too little traffic crossed the veth links: {crossed}")
        print("bytes received over veth per area host:", crossed)
        print(f"{check_links(run)} links across hosts: sample transport times and ages follow the configured delays")
        rt = grid["realtime"]
        print(f"tick lateness p50 {rt['tick_lateness_ms_p50']:.3f} ms, p99 {rt['tick_lateness_ms_p99']:.3f} ms; "
              f"R0 {grid['measures']['r0']:.4g}")
        check_training(bin_dir, source, hosts, work, runs, domain)
    finally:
        for _, p in processes:
            if p.poll() is None:
                p.kill()
                p.wait()
        hosts.remove()
    for host_run in runs.values():
        expect_nothing_left(host_run, shm_before)
    left = sh("ip", "netns", "list").stdout
    if hosts.prefix in left:
        fail(f"namespaces left behind: {left}")
    print("across namespaces checks passed")


if __name__ == "__main__":
    main()
