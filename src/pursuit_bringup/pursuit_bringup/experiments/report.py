"""``report.md``: every claim of the paper's Simulation section beside our number, its
95% interval and whether it holds.

A claim about a direction ("A is better", "association rules are fastest") holds when
the paired 95% interval of the difference lies on the claimed side of zero; when the
point estimate is on that side but the interval crosses zero it is "not shown"; the
other way round it is "no". A claimed size (18%) holds when it lies inside our
interval. A comparison over fewer than ``MIN_PAIRS`` (10) seeds gets no verdict: "too
few seeds (n) for a verdict" (``statistics``: why 10), and the report says so at its
top. Censored episodes are counted in every table.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from pursuit_sim.atomic_file import write_text_atomic

from .analysis import Arm, Fig2, Fig3, Table3
from .conditions import FIG3_STRATEGIES
from .statistics import MIN_PAIRS, Interval

PAPER_GAIN = 18.0
PAPER_THREE = ("random", "cbr", "association")


@dataclass
class RunInfo:
    """The runs that wrote the CSVs: each one's ``timing-<command>.json`` record
    (command, settings, policies, episode counts, wall time)."""

    runs: list[dict] = field(default_factory=list)


def too_few(n: int) -> str | None:
    """The verdict of a comparison over ``n`` seeds when they are too few for one."""
    return f"too few seeds ({n}) for a verdict" if n < MIN_PAIRS else None


def direction(better: Interval) -> str:
    """Verdict on "better" given an interval of (how much better), > 0 meaning better."""
    if too_few(better.n):
        return too_few(better.n)
    if better.low > 0:
        return "yes"
    if better.high < 0:
        return "no (the opposite, significant)"
    return "not shown (interval crosses 0)" if better.value > 0 else "no (interval crosses 0)"


def size(gain: Interval, claimed: float) -> str:
    """Verdict on a claimed gain: "yes" only when the interval holds the claim and
    excludes no gain at all; an interval holding both cannot tell them apart."""
    if too_few(gain.n):
        return too_few(gain.n)
    if gain.contains(claimed) and gain.contains(0.0):
        return f"not shown ({claimed:g}% is inside our interval, and so is 0%)"
    if gain.contains(claimed):
        return f"yes ({claimed:g}% is inside our interval, 0% is not)"
    return f"no ({claimed:g}% is outside our interval)"


def _row(*cells: object) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _head(*cells: str) -> list[str]:
    return [_row(*cells), _row(*("---" for _ in cells))]


def _arm_cells(arm: Arm) -> list[str]:
    ct = arm.frame["capture_time"].astype(float)
    return [arm.mean("capture_time").text(1), f"{ct.std(ddof=1):.1f}" if arm.n > 1 else "-",
            arm.mean("total_reward").text(1), arm.mean("pursuit_benefit").text(4),
            f"{arm.censored} of {arm.n}"]


def fig2_section(r: Fig2, a_label: str) -> list[str]:
    out = ["## Fig. 2: A against B (10 predators, 4 evaders, paired by seed)", "",
           f"{a_label}; B: case-based reasoning teams, random-walk forecast, greedy "
           "motion.", "",
           *_head("arm", "capture time (ticks)", "sd", "team reward", "pursuit benefit",
                  "censored"),
           _row("A", *_arm_cells(r.a)), _row("B", *_arm_cells(r.b)), ""]
    sd = max(r.a.frame["capture_time"].std(ddof=1), r.b.frame["capture_time"].std(ddof=1))
    spread_holds = abs(r.capture_time_difference.value) > sd and \
        r.capture_time_difference.excludes_zero()
    out += [
        "\"Performance\": the paper's evaluation index is the capture time, so our "
        "improvement is the share of B's mean capture time that A saves, 100 (mean B - "
        "mean A) / mean B; we give the team reward's and the pursuit benefit's "
        "improvement, 100 (mean A - mean B) / mean B, beside it. Intervals: paired "
        "bootstrap over seeds (BCa, unless an interval says otherwise).", "",
        *_head("paper's claim", "ours", "95% interval", "holds"),
        _row("A is better than B (capture time)",
             f"A saves {r.capture_time_gain.value:.1f}%",
             r.capture_time_gain.text(1, "%"), direction(r.capture_time_gain)),
        _row("18% holistic increase (capture time)", f"{r.capture_time_gain.value:.1f}%",
             r.capture_time_gain.text(1, "%"), size(r.capture_time_gain, PAPER_GAIN)),
        _row("18% holistic increase (team reward)", f"{r.reward_gain.value:.1f}%",
             r.reward_gain.text(1, "%"), size(r.reward_gain, PAPER_GAIN)),
        _row("18% holistic increase (pursuit benefit)", f"{r.benefit_gain.value:.1f}%",
             r.benefit_gain.text(1, "%"), size(r.benefit_gain, PAPER_GAIN)),
        _row("capture time differs little between experiments, much between A and B "
             "(read: abs(mean A - mean B) > each one's sd)",
             f"A - B = {r.capture_time_difference.value:.1f} ticks, larger sd {sd:.1f}",
             r.capture_time_difference.text(1),
             too_few(r.capture_time_difference.n) or ("yes" if spread_holds else "no")),
        ""]
    return out


def _best(arms: dict[str, Arm], among: Sequence[str]) -> tuple[str, str]:
    means = {s: arms[s].mean("capture_time").value for s in among}
    ranked = sorted(means, key=means.get)
    return ranked[0], ranked[-1]


def fig3_section(r: Fig3) -> list[str]:
    out = ["## Fig. 3: team formation against the number of evaders (mean capture time)", "",
           *_head("evaders", *(f"{s} (censored)" for s in FIG3_STRATEGIES))]
    for n in r.evaders:
        out.append(_row(n, *(f"{r.arms[(s, n)].mean('capture_time').text(1)} "
                             f"({r.arms[(s, n)].censored})" for s in FIG3_STRATEGIES)))
    out += ["", "Paired differences of capture time (ticks, 95% t interval over seeds). "
            "\"Fastest\" and \"slowest\" are among the paper's three strategies (random, "
            "cbr, association); Hungarian is ours and shown beside them.", "",
            *_head("evaders", "fastest / slowest (means)", "cbr - association",
                   "random - association", "random - cbr", "hungarian - association",
                   "association fastest", "random slowest")]
    fastest_held = slowest_held = fastest_by_mean = slowest_by_mean = 0
    few = None  # the verdict of every row when the seeds are too few
    for n in r.evaders:
        arms = {s: r.arms[(s, n)] for s in FIG3_STRATEGIES}
        fast, slow = _best(arms, PAPER_THREE)
        vs_assoc, rand = r.against_association[n], r.random_against[n]
        fast_ok = fast == "association" and all(vs_assoc[s].low > 0 for s in ("cbr", "random"))
        slow_ok = slow == "random" and all(rand[s].low > 0 for s in ("cbr", "association"))
        fastest_held += fast_ok
        slowest_held += slow_ok
        fastest_by_mean += fast == "association"
        slowest_by_mean += slow == "random"
        few = few or too_few(min(i.n for i in (*vs_assoc.values(), *rand.values())))
        out.append(_row(n, f"{fast} / {slow}", vs_assoc["cbr"].text(1),
                        vs_assoc["random"].text(1), rand["cbr"].text(1),
                        vs_assoc["hungarian"].text(1),
                        few or _verdict(fast_ok, fast == "association"),
                        few or _verdict(slow_ok, slow == "random")))
    k = len(r.evaders)
    fastest = f"fastest by mean at {fastest_by_mean}" if few else \
        f"significantly fastest at {fastest_held}"
    slowest = f"slowest by mean at {slowest_by_mean}" if few else \
        f"significantly slowest at {slowest_held}"
    out += ["", *_head("paper's claim", "ours", "holds"),
            _row("association rules take the least time", f"{fastest} of {k} evader counts",
                 few or ("yes" if fastest_held == k else
                         ("partly" if fastest_held else "no"))),
            _row("random selection is the worst", f"{slowest} of {k} evader counts",
                 few or ("yes" if slowest_held == k else
                         ("partly" if slowest_held else "no"))),
            ""]
    return out


def _verdict(significant: bool, by_mean: bool) -> str:
    if significant:
        return "yes"
    return "not shown (by mean only)" if by_mean else "no"


def table3_section(r: Table3) -> list[str]:
    out = ["## Table 3: the same teams (association rules), Q-learning against greedy", "",
           "Average pursuit benefit: the team reward of an episode divided by the cells "
           "all predators moved in it.", "",
           *_head("motion", "capture time (ticks)", "sd", "team reward", "pursuit benefit",
                  "censored")]
    out += [_row(m, *_arm_cells(arm)) for m, arm in r.arms.items()]
    out += ["", *_head("paper's claim", "ours (learner - greedy)", "95% interval", "gain",
                       "holds")]
    for learner, (diff, gain) in r.against_greedy.items():
        out.append(_row(f"Q-learning ({learner}) has a higher pursuit benefit than greedy",
                        f"{diff.value:+.4f}", diff.text(4), gain.text(1, "%"),
                        direction(diff)))
    return out + [""]


def censored_section(rows: Sequence[dict]) -> list[str]:
    counts: dict[tuple[str, str, int], list[int]] = {}
    for row in rows:
        key = (row["experiment"], row["condition"], int(row["n_evaders"]))
        c = counts.setdefault(key, [0, 0, int(row["max_ticks"])])
        c[0] += bool(row["censored"])
        c[1] += 1
    total = sum(c[0] for c in counts.values())
    out = ["## Censored episodes", "",
           f"{total} of {len(rows)} episodes reached their tick limit; each is kept, with "
           "the tick limit as its capture time (a lower bound), so a mean with censored "
           "episodes understates the true one.", ""]
    hit = [(k, c) for k, c in counts.items() if c[0]]
    if hit:
        out += _head("experiment", "condition", "evaders", "censored", "tick limit")
        out += [_row(k[0], k[1], k[2], f"{c[0]} of {c[1]}", c[2]) for k, c in hit]
        out.append("")
    return out


def fewest_seeds(fig2: Fig2 | None, fig3: Fig3 | None, table3: Table3 | None) -> int | None:
    """The fewest seeds any of the report's comparisons rests on (None: none made)."""
    counts = []
    if fig2 is not None:
        counts.append(fig2.capture_time_difference.n)
    if fig3 is not None:
        counts += [i.n for d in (*fig3.against_association.values(),
                                 *fig3.random_against.values()) for i in d.values()]
    if table3 is not None:
        counts += [i.n for pair in table3.against_greedy.values() for i in pair]
    return min(counts) if counts else None


def header(info: RunInfo, fewest: int | None = None) -> list[str]:
    out = ["# Reproducing the paper's Simulation section", ""]
    if fewest is not None and fewest < MIN_PAIRS:
        out += [f"**Too few seeds for a verdict:** comparisons here rest on as few as "
                f"{fewest} seeds (fewer than {MIN_PAIRS}; `--quick` runs 2): those say so "
                "instead of yes or no, and their numbers are a first look, not evidence.",
                ""]
    if info.runs:
        out += ["The runs that made these files (wall times on a 2-core machine; "
                "other work may have shared it):", ""]
    for run in info.runs:
        resumed = run.get("resumed", 0)
        taken = f", {resumed} of them taken from the journal" if resumed else ""
        out.append(f"- `{run['command']}`: {run['episodes']} rows, "
                   f"{run['unique_episodes']} episodes run (an arm two experiments share "
                   f"runs once){taken}, {run['jobs']} processes, wall time "
                   f"{run['wall_seconds']:.0f} s ({run['episode_seconds']:.0f} s inside "
                   "episodes)")
        out += [f"  - {k}: {v}" for k, v in run["settings"].items()]
        out += [f"  - policy ({m}): {p}" for m, p in run["policies"].items()]
    return out + [""]


def write_report(path: Path, info: RunInfo, rows: Sequence[dict], a_label: str,
                 fig2: Fig2 | None, fig3: Fig3 | None, table3: Table3 | None) -> Path:
    lines = header(info, fewest_seeds(fig2, fig3, table3))
    if fig2 is not None:
        lines += fig2_section(fig2, a_label) + ["![Fig. 2](fig2.png)", ""]
    if fig3 is not None:
        lines += fig3_section(fig3) + ["![Fig. 3](fig3.png)", ""]
    if table3 is not None:
        lines += table3_section(table3) + ["![Table 3](table3.png)", ""]
    lines += censored_section(rows)
    return write_text_atomic(path, "\n".join(lines).rstrip() + "\n")
