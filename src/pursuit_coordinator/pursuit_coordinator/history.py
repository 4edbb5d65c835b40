"""Per-(predator, evader) experience that makes the mined rules improve across runs.

Holds C_s, C_f, C_t and Cre per pair, C_a and accrued penalties per predator, t0 per
evader, and the cbr baseline's case base (section "cbr_cases" of the same file, so one
file carries all that the coordinator learns).

Time: ticks restart every episode, but t0 must stay comparable across episodes, so
the history keeps a clock offset; `end_episode(tick)` advances it. t0 is stored on
this absolute clock.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from .attributes import Team
from .cases import CaseBase
from .history_schema import parse_document
from .jsonfile import JsonFileError, read_json, set_aside, write_json_atomic
from .params import CoordinatorParams

FORMAT = "pursuit_coordinator.history"
VERSION = 1


class HistoryFileError(JsonFileError):
    """The history file cannot be used; str() is one line fit for a log."""


@dataclass
class PairRecord:
    """Counters of one (predator, evader) pair: C_s, C_f, C_t and Cre_ij."""

    successes: int
    failures: int
    hunts: int
    credibility: float


@dataclass(frozen=True)
class LoadResult:
    """What `History.load` found: warning is one line, or None when all was well."""

    history: History
    warning: str | None = None
    moved_to: Path | None = None


class History:
    """Counters, credibility and capture probability; events; JSON persistence."""

    def __init__(self, params: CoordinatorParams | None = None) -> None:
        self.params = params or CoordinatorParams()
        self._pairs: dict[tuple[int, int], PairRecord] = {}
        self._hunts_all: dict[int, int] = {}
        self._penalty: dict[int, float] = {}
        self._last_capture: dict[int, int] = {}
        self.clock_offset = 0
        self.case_base = CaseBase(self.params.cbr_max_cases)

    # ----------------------------------------------------------------- queries
    def _pair(self, predator_id: int, evader_id: int) -> PairRecord:
        key = (predator_id, evader_id)
        if key not in self._pairs:
            self._pairs[key] = PairRecord(0, 0, 0, self.params.cre0)
        return self._pairs[key]

    def record(self, predator_id: int, evader_id: int) -> PairRecord:
        """A copy of the pair's counters (defaults when never seen)."""
        found = self._pairs.get((predator_id, evader_id))
        if found is None:
            return PairRecord(0, 0, 0, self.params.cre0)
        return PairRecord(found.successes, found.failures, found.hunts, found.credibility)

    def credibility(self, predator_id: int, evader_id: int) -> float:
        """k2, Cre_ij; cre0 (0.7) for a pair with no experience. (Read in place, not
        from a ``record`` copy: every sample set asks it of hundreds of pairs.)"""
        found = self._pairs.get((predator_id, evader_id))
        return self.params.cre0 if found is None else found.credibility

    def hunts_all(self, predator_id: int) -> int:
        """C_a: teams predator_id joined, over all evaders."""
        return self._hunts_all.get(predator_id, 0)

    def penalty(self, predator_id: int) -> float:
        """Penalty accrued by the predator (e.g. a dissolved cbr alliance)."""
        return self._penalty.get(predator_id, 0.0)

    def last_capture(self, evader_id: int) -> int | None:
        """t0 of the evader on the absolute clock, None if never captured."""
        return self._last_capture.get(evader_id)

    def now(self, tick: int) -> int:
        """Episode tick -> absolute tick."""
        return self.clock_offset + tick

    def time_factor(self, evader_id: int, tick: int) -> float:
        """max(0, 1 - (t - t0)/T); 0.0 when E_j was never captured.

        With no capture of E_j there is no "actual effect" to decay, so the factor
        is 0; C_s is then 0 as well, so Pro_ij is 0 either way.
        """
        t0 = self._last_capture.get(evader_id)
        if t0 is None:
            return 0.0
        elapsed = max(0, self.now(tick) - t0)
        return max(0.0, 1.0 - elapsed / self.params.effect_ticks)

    def capture_probability(self, predator_id: int, evader_id: int, tick: int) -> float:
        """k3, Pro_ij = (C_s / max(1, C_a)) * max(0, 1 - (t - t0)/T), in [0, 1].

        Our reconstruction of the paper's lost Eq. (8) from its text.
        """
        found = self._pairs.get((predator_id, evader_id))  # in place, as credibility
        successes = 0 if found is None else found.successes
        ratio = successes / max(1, self.hunts_all(predator_id))
        return min(1.0, ratio * self.time_factor(evader_id, tick))

    # ------------------------------------------------------------------ events
    def on_team_formed(self, team: Team) -> None:
        """Each member: C_t(i, j) += 1 and C_a(i) += 1."""
        for member in team.members:
            self._pair(member, team.evader_id).hunts += 1
            self._hunts_all[member] = self._hunts_all.get(member, 0) + 1

    def on_capture(self, team: Team, tick: int) -> None:
        """Each member: C_s += 1, Cre += eps1 (1 - Cre); the evader's t0 = tick.

        The Cre update is the spec's reading; the paper's Eq. (7) was lost.
        """
        for member in team.members:
            pair = self._pair(member, team.evader_id)
            pair.successes += 1
            gain = self.params.eps1 * (1 - pair.credibility)
            pair.credibility = self._clip(pair.credibility + gain)
        self.on_evader_captured(team.evader_id, tick)

    def on_evader_captured(self, evader_id: int, tick: int) -> None:
        """Record t0 alone: a capture by predators that were not its team."""
        self._last_capture[evader_id] = self.now(tick)

    def on_failure(self, team: Team, members: Iterable[int] | None = None) -> None:
        """The given members (default all): C_f += 1, Cre -= eps2 Cre (spec's reading)."""
        for member in sorted(team.members if members is None else members):
            pair = self._pair(member, team.evader_id)
            pair.failures += 1
            pair.credibility = self._clip(pair.credibility - self.params.eps2 * pair.credibility)

    def add_penalty(self, predator_id: int, amount: float) -> None:
        self._penalty[predator_id] = self.penalty(predator_id) + float(amount)

    def end_episode(self, final_tick: int) -> None:
        """Advance the absolute clock past the episode that ended at final_tick."""
        self.clock_offset += max(0, final_tick) + 1

    def _clip(self, value: float) -> float:
        return min(self.params.cre_max, max(self.params.cre_min, value))

    # ------------------------------------------------------------- persistence
    def to_dict(self) -> dict[str, object]:
        pairs = [
            {"predator": i, "evader": j, "successes": r.successes, "failures": r.failures,
             "hunts": r.hunts, "credibility": r.credibility}
            for (i, j), r in sorted(self._pairs.items())
        ]
        predators = [
            {"predator": i, "hunts": self.hunts_all(i), "penalty": self.penalty(i)}
            for i in sorted(set(self._hunts_all) | set(self._penalty))
        ]
        evaders = [{"evader": j, "last_capture": t} for j, t in sorted(self._last_capture.items())]
        return {
            "format": FORMAT,
            "version": VERSION,
            "clock_offset": self.clock_offset,
            "pairs": pairs,
            "predators": predators,
            "evaders": evaders,
            "cbr_cases": self.case_base.to_list(),
        }

    @classmethod
    def from_dict(cls, raw: object, params: CoordinatorParams | None = None) -> History:
        """Strict parse of `to_dict` output; raises HistoryFileError (one line)."""
        history = cls(params)
        try:
            parsed = parse_document(raw, FORMAT, VERSION, history.params.cbr_max_cases)
        except (ValueError, TypeError) as exc:
            raise HistoryFileError(str(exc)) from None
        history._pairs = {
            key: PairRecord(s, f, h, history._clip(cre))
            for key, (s, f, h, cre) in parsed.pairs.items()
        }
        history._hunts_all = parsed.hunts_all
        history._penalty = parsed.penalty
        history._last_capture = parsed.last_capture
        history.clock_offset = parsed.clock_offset
        history.case_base = parsed.case_base
        return history

    def save(self, path: str | Path) -> None:
        """Atomic write (temp file in the same directory, then os.replace)."""
        write_json_atomic(Path(path), self.to_dict())

    @classmethod
    def load(
        cls, path: str | Path, params: CoordinatorParams | None = None, strict: bool = False
    ) -> LoadResult:
        """Load, or start fresh when the file is missing.

        A corrupt or foreign file is renamed to `<name>.corrupt-<n>` (never
        overwritten) and a fresh history is returned with a one-line warning; with
        strict=True a HistoryFileError carrying that line is raised instead. An
        unreadable file (permissions, a directory) raises HistoryFileError and is left
        where it is.
        """
        path = Path(path)
        if not path.exists():
            return LoadResult(cls(params))
        try:
            return LoadResult(cls.from_dict(read_json(path), params))
        except JsonFileError as exc:
            reason = str(exc)
        except OSError as exc:
            raise HistoryFileError(f"history file {path} unreadable: {exc.strerror}") from None
        moved = set_aside(path)
        warning = (
            f"history file {path} unusable ({reason}); moved to {moved.name}, "
            "starting from a fresh history"
        )
        if strict:
            raise HistoryFileError(warning)
        return LoadResult(cls(params), warning, moved)
