"""Several hosts: network namespaces joined by veth links on a bridge.

Host ``w`` runs the world and the coordinator, hosts ``a`` and ``b`` two robots each;
each host is a network namespace with one veth link to a bridge (in a namespace of its
own, so nothing touches the machine's network). DDS runs over UDP only (the containers'
profile, docker/fastdds_udp.xml: the namespaces share /dev/shm, so shared memory would
bypass the network), discovers over the subnet (ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET,
ROS_STATIC_PEERS). The run's trajectory equals the headless run's; then host b's link is
cut mid-run and the run goes on with the robots of host a. Last, with multicast dropped,
six processes on each of two hosts find each other through ROS_STATIC_PEERS with either
of the stack's profiles (and do not with Fast DDS's defaults). Where network namespaces
are not permitted the tests skip with the reason. Namespaces are removed even on failure.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pursuit_bringup.dds_profiles import PROFILE_VARIABLES
from pursuit_bringup.episode import run_headless
from pursuit_bringup.launch_processes import Managed, ProcessGroup
from pursuit_bringup.launch_pursuit import _commands
from pursuit_bringup.params_file import node_parameters, write_params_file
from pursuit_bringup.run_config import RunConfig
from pursuit_sim.summary import comparable

pytestmark = [pytest.mark.ros, pytest.mark.faults, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
TAG = f"{os.getpid() % 100000}"
HOSTS = {"w": "10.77.0.1", "a": "10.77.0.2", "b": "10.77.0.3"}
ROBOTS = {"a": (0, 1), "b": (2, 3)}
CONFIG = RunConfig().with_world(width=16, height=12, n_predators=4, n_evaders=2,
                                evader_types=(3, 4), max_ticks=80, seed=11)


def ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check,
                          timeout=20)


def ns(host: str) -> str:
    return f"pursuit{TAG}{host}"


def build_network() -> None:
    """Three hosts on one bridge; each with lo, one veth and a multicast route."""
    ip("netns", "add", ns("br"))
    ip("-n", ns("br"), "link", "add", "br0", "type", "bridge")
    ip("-n", ns("br"), "link", "set", "br0", "up")
    for host, address in HOSTS.items():
        ip("netns", "add", ns(host))
        outer, inner = f"pv{TAG}{host}", f"pe{TAG}{host}"
        ip("link", "add", outer, "type", "veth", "peer", "name", inner)
        ip("link", "set", outer, "netns", ns("br"))
        ip("link", "set", inner, "netns", ns(host))
        ip("-n", ns("br"), "link", "set", outer, "master", "br0")
        ip("-n", ns("br"), "link", "set", outer, "up")
        ip("-n", ns(host), "link", "set", "lo", "up")
        ip("-n", ns(host), "link", "set", inner, "name", "eth0")
        ip("-n", ns(host), "addr", "add", f"{address}/24", "dev", "eth0")
        ip("-n", ns(host), "link", "set", "eth0", "up")
        ip("-n", ns(host), "route", "add", "224.0.0.0/4", "dev", "eth0")


def remove_network() -> None:
    for host in (*HOSTS, "br"):
        ip("netns", "del", ns(host), check=False)


def netns_unavailable() -> str | None:
    if shutil.which("ip") is None:
        return "no ip command (iproute2)"
    probe = f"pursuit{TAG}probe"
    result = ip("netns", "add", probe, check=False)
    if result.returncode != 0:
        return f"network namespaces not permitted here: {result.stderr.strip()}"
    ip("netns", "del", probe, check=False)
    return None


@pytest.fixture(scope="module")
def network():
    reason = netns_unavailable()
    if reason:
        pytest.skip(reason)
    try:
        build_network()
        yield
    finally:
        remove_network()


UDP_PROFILE = ROOT / "docker" / "fastdds_udp.xml"


def environment() -> dict[str, str]:
    """SUBNET discovery with static peers, over UDP only: the namespaces share /dev/shm,
    so shared memory would bypass the links. The stack's own SUBNET profile
    (config/fastdds_subnet.xml) keeps Fast DDS's shared memory, so the runs take the
    containers' one, the same heartbeats over UDPv4 alone."""
    env = dict(os.environ)
    env.update(ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET",
               ROS_STATIC_PEERS=";".join(HOSTS.values()),
               FASTRTPS_DEFAULT_PROFILES_FILE=str(UDP_PROFILE),
               FASTDDS_DEFAULT_PROFILES_FILE=str(UDP_PROFILE), PYTHONUNBUFFERED="1")
    env.pop("FASTDDS_BUILTIN_TRANSPORTS", None)  # the profile names the transports
    return env


def host_of(name: str) -> str:
    if name.startswith("predator_"):
        robot = int(name.split("_")[1])
        return next(h for h, ids in ROBOTS.items() if robot in ids)
    return "w"


def run(folder: Path, during=None, timeout: float = 50.0) -> dict:
    """One pursuit across the hosts; ``during(group)`` acts on it while it runs."""
    summary_path = folder / "summary.json"
    params = write_params_file(folder / "params.yaml", node_parameters(
        CONFIG, "/pursuit", summary_path=str(summary_path)))
    group = ProcessGroup(folder / "logs", environment())
    try:
        for name, command in _commands(ROOT, CONFIG, folder, params, record=False):
            group.start(name, ["ip", "netns", "exec", ns(host_of(name)), *command])
        world = group.members[-1]
        if during is not None:
            during(group)
        end = time.monotonic() + timeout
        while world.running and time.monotonic() < end:
            time.sleep(0.1)
        assert not world.running, "the world did not finish:\n" + group.last_lines(world, 20)
        assert world.process.returncode == 0, group.last_lines(world, 20)
    finally:
        group.stop_all(grace=2.0)
    return json.loads(summary_path.read_text())


def wait_for_line(path: Path, text: str, timeout: float = 40.0) -> float:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if path.exists() and text in path.read_text(errors="replace"):
            return time.monotonic()
        time.sleep(0.02)
    raise AssertionError(f"{path.name} never said {text!r}")


def test_a_pursuit_across_three_hosts_equals_the_single_host_run(network, tmp_path):
    started = time.monotonic()
    summary = run(tmp_path)
    assert summary["missed_actions"] == 0 and summary["offline_predators"] == []
    assert comparable(summary) == comparable(run_headless(CONFIG))
    print(f"\nFIGURE multihost: {summary['ticks']} ticks over UDP across 3 namespaces in "
          f"{summary['wall_seconds']} s ({time.monotonic() - started:.1f} s with start-up), "
          f"trajectory {summary['trajectory_sha256'][:12]} = headless")


def test_cutting_one_hosts_link_leaves_the_run_going_with_the_others(network, tmp_path):
    cut = {}

    def cut_host_b(group):
        log = tmp_path / "logs" / "world.log"
        tick0 = wait_for_line(log, "tick 0")
        # Soon after tick 0: the whole run is 80 ticks, which took 0.44 s here at the
        # fastest (the FIGURE line of the test above); a cut 0.5 s in once came after
        # the end, and nobody went offline.
        time.sleep(0.1)
        ip("-n", ns("b"), "link", "set", "eth0", "down")
        cut["at"] = time.monotonic() - tick0

    try:
        summary = run(tmp_path, cut_host_b)
    finally:
        ip("-n", ns("b"), "link", "set", "eth0", "up", check=False)
    lost = {e["who"]: e for e in summary["fault_events"] if e["event"] == "liveliness_lost"}
    offline = {e["who"]: e for e in summary["fault_events"] if e["event"] == "offline"}
    assert summary["offline_predators"] == [2, 3]
    assert not summary["censored"] or summary["ticks"] == CONFIG.world.max_ticks
    assert summary["ticks"] > max(e["tick"] for e in offline.values())  # it went on
    latency = {who: round(e["wall"] - cut["at"], 2) for who, e in lost.items()}
    print(f"\nFIGURE link cut: host b down {cut['at']:.2f} s after tick 0; liveliness lost "
          f"after {latency} s; offline at ticks {[offline[w]['tick'] for w in sorted(offline)]};"
          f" {summary['ticks']} ticks, censored {summary['censored']}, "
          f"captures {summary['n_captures']}")


PROBES_A_HOST = 6  # more than Fast DDS's default maxInitialPeersRange of 4


def multicast_dropped(host: str, drop: bool) -> str | None:
    """Drop (or stop dropping) every multicast datagram leaving ``host``; None when every
    step worked, else what the first failing one said. With tc, as iproute2 has it (this
    kernel has no tc drop action and there is no iptables here): multicast out of eth0
    is redirected to a veth whose peer is down, which discards it. Multicast between the
    processes of one host still loops back."""
    sink = "mcsink0"
    steps = ([["ip", "link", "add", sink, "type", "veth", "peer", "name", "mcsink1"],
              ["ip", "link", "set", sink, "up"],
              ["tc", "qdisc", "add", "dev", "eth0", "clsact"],
              ["tc", "filter", "add", "dev", "eth0", "egress", "protocol", "ip", "u32",
               "match", "ip", "dst", "224.0.0.0/4", "action", "mirred", "egress",
               "redirect", "dev", sink]] if drop else
             [["tc", "qdisc", "del", "dev", "eth0", "clsact"], ["ip", "link", "del", sink]])
    failure = None
    for step in steps:
        result = subprocess.run(["ip", "netns", "exec", ns(host), *step],
                                capture_output=True, text=True, timeout=20)
        if result.returncode != 0 and failure is None:
            failure = f"{' '.join(step)}: {result.stderr.strip()}"
    return failure


HEARING_SECONDS = 15.0  # after the last probe is up: five of Fast DDS's 3 s announcement rounds


def _wait_for_line(group: ProcessGroup, member: Managed, line: str, timeout: float) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if member.log_path.is_file() and line in member.log_path.read_text(
                errors="replace").splitlines():
            return
        if not member.running:
            break
        time.sleep(0.05)
    pytest.fail(f"{member.name} did not print {line!r}:\n" + group.last_lines(member, 20))


def hear_each_other(folder: Path, profile: Path | None) -> dict[str, list[str]]:
    """Six probes on host a and six on host b, ROS_STATIC_PEERS and no multicast:
    probe name -> the probes it heard, all asked at once, HEARING_SECONDS after the last
    one is up (so that a loaded machine's slow start shortens nobody's time)."""
    env = environment()
    for key in PROFILE_VARIABLES:
        env.pop(key, None)
        if profile is not None:
            env[key] = str(profile)
    group = ProcessGroup(folder / "logs", env)
    names = [f"{host}{i}" for host in ("a", "b") for i in range(PROBES_A_HOST)]
    stop = folder / "stop"
    try:
        for name in names:
            member = group.start(name, ["ip", "netns", "exec", ns(name[0]), sys.executable,
                                        str(Path(__file__).with_name("peer_probe.py")), name,
                                        str(stop)])
            # One at a time: a participant's index is the lowest free one when it is
            # created, so the next probe starts only once this one holds its own.
            _wait_for_line(group, member, "ready", 60)
        time.sleep(HEARING_SECONDS)  # every probe, the last one too, has this long
        stop.touch()
        end = time.monotonic() + 60
        while any(m.running for m in group.members) and time.monotonic() < end:
            time.sleep(0.2)
    finally:
        group.stop_all(grace=2.0)
    heard = {}
    for name in names:
        log = (folder / "logs" / f"{name}.log").read_text(errors="replace")
        lines = [ln for ln in log.splitlines() if ln.startswith("{")]
        assert lines, f"probe {name} printed nothing:\n" + group.last_lines(
            next(m for m in group.members if m.name == name), 20)
        heard[name] = json.loads(lines[-1])["heard"]
    return heard


@pytest.mark.parametrize("profile", ["config", "docker", "fast_dds_defaults"])
def test_static_peers_without_multicast_reach_every_process_of_a_host(
        network, tmp_path, profile):
    """ROS_STATIC_PEERS gives Fast DDS hosts, not ports: it announces itself to the
    first maxInitialPeersRange participants of each. Our profiles raise that from 4 to
    32; with Fast DDS's defaults a host's fifth and sixth processes miss each other."""
    if shutil.which("tc") is None:
        pytest.skip("no tc (iproute2) to drop multicast with")
    path = {"config": ROOT / "src" / "pursuit_bringup" / "config" / "fastdds_subnet.xml",
            "docker": ROOT / "docker" / "fastdds_udp.xml", "fast_dds_defaults": None}[profile]
    try:
        failures = [f for f in [multicast_dropped(host, True) for host in ("a", "b")] if f]
        if failures:
            pytest.skip(f"tc could not drop multicast in the namespaces: {failures[0]}")
        heard = hear_each_other(tmp_path, path)
    finally:
        for host in ("a", "b"):
            multicast_dropped(host, False)
    everyone = sorted(heard)
    short = {name: len(names) for name, names in heard.items() if names != everyone}
    print(f"\nFIGURE static peers, {profile}: {len(heard) - len(short)} of {len(heard)} "
          f"probes heard all; the others heard {short}")
    if path is None:  # announced to by nobody of the other host: its 5th and 6th
        late = {f"{host}{i}" for host in ("a", "b") for i in range(4, PROBES_A_HOST)}
        assert set(short) == late, "with Fast DDS's defaults only the late ones miss"
    else:
        assert not short
