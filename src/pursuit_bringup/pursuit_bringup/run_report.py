"""The end of a ``run_pursuit.sh`` run in words: the episode (ticks, captures, offline
robots), what ended before it, which outputs were written and which not, and why; the
exit status. Also what a recorder killed mid-run left readable (``readable_messages``),
and episode.png drawn from the bag, or from a headless re-run when the bag is lost.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .run_config import RunConfig

EXIT_STATUSES = """exit status:
  0    the episode ran to its end; summary.json, episode.png and bag/ written
  1    the run failed: the world died, a process died before tick 0, no end
       within --timeout, or the world wrote no summary (the last lines say why)
  2    a bad option, or another pursuit's world on this ROS_DOMAIN_ID
  3    the episode ran to its end and summary.json is written, but a process
       (a robot, the coordinator or the recorder) ended before it: the final
       lines name it and what it cost (offline robots, a lost bag)
  130  interrupted (Ctrl-C, SIGTERM): the episode was ended at a tick boundary;
       summary.json of the ticks played ("interrupted": true) if it had begun"""
STATUS_ENDED_EARLY = 3
STATUS_INTERRUPTED = 130


@dataclass
class Ended:
    """A process of the run that ended before the world did."""

    name: str
    status: int  # Popen's returncode: negative for a signal
    tick: int | None  # the latest tick the progress line had seen; None before tick 0

    def how(self) -> str:
        if self.status < 0:
            return f"died (signal {-self.status})"
        return f"exited with status {self.status}"

    def when(self) -> str:
        return "before tick 0" if self.tick is None else f"at about tick {self.tick}"

    def cost(self) -> str:
        if self.name == "coordinator":
            return "the run goes on with the last teams"
        if self.name == "recorder":
            return "the run goes on without a recording (the bag will be incomplete)"
        if self.name.startswith("predators_"):
            return "the run goes on without its robots"
        return "the run goes on without it"


def _rejoined(summary: dict | None, name: str) -> str:
    """", and a robot of its id rejoined at tick N" when one started by hand (say) took
    the dead robot's place, from the world's fault events; else ""."""
    if summary is None or not name.startswith("predator_"):
        return ""
    robot = int(name.removeprefix("predator_"))
    if robot in (summary.get("offline_predators") or []):
        return ""  # offline at the end: whatever came back before has gone again
    events = [e for e in summary.get("fault_events") or []
              if e.get("who") == robot and e.get("event") in ("offline", "rejoined")]
    last = events[-1] if events else None
    if last is None or last["event"] != "rejoined":
        return ""
    return f", and a robot of its id rejoined at tick {last['tick']}"


def read_summary(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def partial_recordings(folder: Path) -> list[Path]:
    """What an unfinished recording left: the files in ``BagWriter``'s hidden staging
    folders (``.bag.*.recording``), which a recorder moves to ``bag/`` only on close."""
    return sorted(f for d in folder.glob(".bag.*.recording") for f in d.rglob("*")
                  if f.is_file())


MCAP_MAGIC = b"\x89MCAP0\r\n"
MCAP_MESSAGE, MCAP_CHUNK = 0x05, 0x06  # record opcodes (mcap.dev/spec)


def readable_messages(path: Path) -> int | None:
    """The messages in the whole records of an unfinished MCAP file, up to the cut: what
    the mcap library's stream reader reads from it (a real ROS install may not have that
    library, so the records are walked here). None when it is no MCAP file, or holds a
    compressed chunk (rosbags writes them uncompressed unless asked)."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if not data.startswith(MCAP_MAGIC):
        return None
    count, records = 0, _records(data, len(MCAP_MAGIC))
    for opcode, start, end in records:
        if opcode == MCAP_MESSAGE:
            count += 1
        elif opcode == MCAP_CHUNK:
            # start, end time, uncompressed size (u64 each), crc (u32), compression
            # (u32 length + text), records (u64 length + bytes)
            text = int.from_bytes(data[start + 28:start + 32], "little")
            if data[start + 32:start + 32 + text]:
                return None
            first = start + 32 + text + 8
            count += sum(op == MCAP_MESSAGE for op, _, _ in _records(data[first:end], 0))
    return count


def _records(data: bytes, at: int):
    """(opcode, content start, content end) of each whole record from ``at`` on."""
    while at + 9 <= len(data):
        end = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        if end > len(data):
            return  # the cut: the rest was never written
        yield data[at], at + 9, end
        at = end


def bag_report(folder: Path, record: bool, ended: Sequence[Ended]) -> tuple[bool, str]:
    """(a complete bag, the bag in words for the final lines)."""
    if not record:
        return False, "no bag (--no-record)"
    if (folder / "bag" / "metadata.yaml").exists():
        return True, "bag/ (complete, readable)"
    recorder = next((e for e in ended if e.name == "recorder"), None)
    why = (f"the recorder {recorder.how()} {recorder.when()}" if recorder
           else "the recorder never closed it (see logs/recorder.log)")
    parts = [f for f in partial_recordings(folder) if f.stat().st_size > 0]
    if not parts:
        return False, f"no bag: {why}, and it left nothing readable"
    left = []
    for part in parts:
        messages = readable_messages(part) if part.suffix == ".mcap" else None
        readable = "" if messages is None else f", {messages} messages readable"
        left.append(f"{part} ({part.stat().st_size} bytes{readable})")
    return False, (f"no complete bag: {why}; what it wrote up to its last flush is in "
                   f"{', '.join(left)}: the mcap library's stream reader reads it, no "
                   f"rosbag2 reader opens it")


def episode_figure(folder: Path, summary: dict, complete_bag: bool, record: bool,
            config: RunConfig) -> str | None:
    """Draw episode.png: from the bag, or, when the bag is lost, from a headless re-run of
    the same configuration if its trajectory is the run's (the hashes agree: no fault
    changed it). The problem in one line, or None."""
    from .figures import episode_figure_from_run, plot_log

    if complete_bag or not record:
        return episode_figure_from_run(folder, record)
    from .episode import HeadlessEpisode

    print("run_pursuit: the bag is lost: drawing episode.png from a headless re-run of "
          "the same configuration", file=sys.stderr, flush=True)
    try:
        episode = HeadlessEpisode(config)
        while episode.metrics.ticks < summary["ticks"] and not episode.done:
            episode.step()
    except Exception as error:  # the run's outputs are written: say it, no traceback
        return f"episode.png not drawn: the headless re-run failed ({error})"
    if episode.metrics.summary()["trajectory_hash"] != summary["trajectory_sha256"]:
        return ("episode.png not drawn: the bag is lost and the run's trajectory is not the "
                "headless one (its faults changed it)")
    plot_log(episode.log, folder / "episode.png", summary)
    return None


def finish(folder: Path, status: int, summary_path: Path, *, record: bool,
            config: RunConfig, ended: Sequence[Ended], interrupted: str | None) -> int:
    """The final lines: the episode (ticks, captures, offline robots), what ended before
    it, which outputs were written and which not, and why; the exit status."""
    summary = read_summary(summary_path)
    if status == 0 and summary is None:
        print("run_pursuit: the world ended without writing summary.json", file=sys.stderr)
        status = 1
    if status == 0 and summary.get("interrupted"):  # a signal to the world itself
        status, interrupted = STATUS_INTERRUPTED, interrupted or "the world was stopped"
    complete_bag, bag = bag_report(folder, record, ended)
    figure = None
    if summary is not None and status in (0, STATUS_INTERRUPTED):
        figure = episode_figure(folder, summary, complete_bag, record, config)
    if status == 0 and not ended and (complete_bag or not record):
        if figure:
            print(f"run_pursuit: {figure}", file=sys.stderr)
        print(f"run_pursuit: {_episode_words(summary)}; {summary_path}")
        return 0
    lines = []
    if interrupted and summary is not None:
        lines.append(f"interrupted ({interrupted}): {_episode_words(summary)}")
    elif interrupted:
        lines.append(f"interrupted ({interrupted}) before the episode's end: "
                     f"{_no_summary_why(folder)}")
    elif summary is not None:
        lines.append(_episode_words(summary))
    if ended:
        lines.append("ended before the episode: " + "; ".join(
            f"{e.name} {e.how()} {e.when()}{_rejoined(summary, e.name)}" for e in ended))
    written = [f"summary.json{' (interrupted: true)' if summary.get('interrupted') else ''}"
               ] if summary is not None else []
    missing = [] if summary is not None or interrupted else ["summary.json"]
    if complete_bag:
        written.append(bag)
    else:
        missing.append(bag)
    if (folder / "episode.png").exists():
        written.append("episode.png")
    elif figure:
        missing.append(figure)
    elif summary is None:
        missing.append("episode.png (no summary)")
    lines.append(f"written: {', '.join(written) or 'none'} in {folder}")
    if missing:
        lines.append(f"not written: {'; '.join(missing)}")
    if status == 0:  # the episode ran to its end, but not with every process
        status = STATUS_ENDED_EARLY
    lines.append(f"exit status {status}")
    out = sys.stdout if status in (0, STATUS_ENDED_EARLY) else sys.stderr
    for line in lines:
        print(f"run_pursuit: {line}", file=out)
    return status


def _episode_words(summary: dict) -> str:
    offline = summary.get("offline_predators") or []
    of = (f" of {summary['config']['world']['max_ticks']}" if summary.get("interrupted")
          and "max_ticks" in summary.get("config", {}).get("world", {}) else "")
    return (f"{summary['ticks']}{of} ticks, {summary['n_captures']} captures, capture_time "
            f"{summary['capture_time']}, total reward {summary['total_reward']:g}"
            + (f", offline predators {offline}" if offline else "") + _drop_words(summary))


def _drop_words(summary: dict) -> str:
    """", messages dropped by ..." when any node dropped some (the world's by reason,
    the others' own counts), else nothing; each node's log names the first of each
    reason."""
    counts = dict(summary.get("dropped_by_nodes") or {})
    world = sum((summary.get("dropped_messages") or {}).values())
    if world:
        counts = {"world": world, **counts}
    if not counts:
        return ""
    named = ", ".join(f"{name} {count}" for name, count in counts.items())
    return f", messages dropped by {named} (the nodes' logs in logs/ name the first of each reason)"


def _no_summary_why(folder: Path) -> str:
    log = folder / "logs" / "world.log"
    text = log.read_text(errors="replace") if log.exists() else ""
    if "tick 0" not in text:
        return "it had not begun (no tick 0), so there is no summary.json"
    return "the world did not end it in time (see logs/world.log): no summary.json"
