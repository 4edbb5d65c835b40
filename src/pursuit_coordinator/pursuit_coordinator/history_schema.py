"""Strict schema of the history file, so a corrupt or foreign file is caught on load.

Every check raises ValueError with a short reason; History turns it into one line.
Kept apart from history.py so the event logic reads on its own.

File layout (JSON object, version 1):
  format: "pursuit_coordinator.history", version: 1, clock_offset: int >= 0,
  pairs: [{predator, evader, successes, failures, hunts, credibility in [0, 1]}],
  predators: [{predator, hunts, penalty >= 0}], evaders: [{evader, last_capture}],
  cbr_cases: [case objects, see cases.Case].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .cases import CaseBase

TOP_KEYS = frozenset(
    {"format", "version", "clock_offset", "pairs", "predators", "evaders", "cbr_cases"}
)


@dataclass(frozen=True)
class ParsedHistory:
    """Plain values read from a valid file."""

    pairs: dict[tuple[int, int], tuple[int, int, int, float]]
    hunts_all: dict[int, int]
    penalty: dict[int, float]
    last_capture: dict[int, int]
    clock_offset: int
    case_base: CaseBase


def parse_document(raw: object, fmt: str, version: int, max_cases: int) -> ParsedHistory:
    """Validate the whole document; the first problem found is raised."""
    if not isinstance(raw, dict):
        raise ValueError(f"foreign file: top level is {type(raw).__name__}, not an object")
    if raw.get("format") != fmt:
        raise ValueError(f"foreign file: format {raw.get('format')!r}, expected {fmt!r}")
    if raw.get("version") != version:
        raise ValueError(f"unsupported version {raw.get('version')!r}, expected {version}")
    if set(raw) != TOP_KEYS:
        missing = sorted(TOP_KEYS - set(raw))
        extra = sorted(set(raw) - TOP_KEYS)
        raise ValueError(f"wrong keys (missing {missing}, unexpected {extra})")
    return ParsedHistory(
        pairs=_pairs(raw["pairs"]),
        hunts_all=_per_id(raw["predators"], "predator", "hunts", _count),
        penalty=_per_id(raw["predators"], "predator", "penalty", _nonnegative),
        last_capture=_per_id(raw["evaders"], "evader", "last_capture", _count),
        clock_offset=_count(raw["clock_offset"], "clock_offset"),
        case_base=CaseBase.from_list(raw["cbr_cases"], max_cases),
    )


def _pairs(raw: object) -> dict[tuple[int, int], tuple[int, int, int, float]]:
    keys = {"predator", "evader", "successes", "failures", "hunts", "credibility"}
    out: dict[tuple[int, int], tuple[int, int, int, float]] = {}
    for entry in _entries(raw, "pairs", keys):
        key = (_ident(entry["predator"], "pairs.predator"), _ident(entry["evader"], "pairs.evader"))
        if key in out:
            raise ValueError(f"pairs: duplicate entry for predator {key[0]}, evader {key[1]}")
        cre = _number(entry["credibility"], "pairs.credibility")
        if not 0.0 <= cre <= 1.0:
            raise ValueError(f"pairs.credibility {cre} outside [0, 1]")
        out[key] = (
            _count(entry["successes"], "pairs.successes"),
            _count(entry["failures"], "pairs.failures"),
            _count(entry["hunts"], "pairs.hunts"),
            cre,
        )
    return out


def _per_id(raw: object, id_key: str, value_key: str, check) -> dict:
    section = "predators" if id_key == "predator" else "evaders"
    if section == "predators":
        keys = {"predator", "hunts", "penalty"}
    else:
        keys = {"evader", "last_capture"}
    out: dict = {}
    for entry in _entries(raw, section, keys):
        ident = _ident(entry[id_key], f"{section}.{id_key}")
        if ident in out:
            raise ValueError(f"{section}: duplicate entry for {id_key} {ident}")
        out[ident] = check(entry[value_key], f"{section}.{value_key}")
    return out


def _entries(raw: object, section: str, keys: set[str]) -> list[dict]:
    if not isinstance(raw, list):
        raise ValueError(f"{section} is {type(raw).__name__}, not a list")
    for entry in raw:
        if not isinstance(entry, dict) or set(entry) != keys:
            raise ValueError(f"{section}: an entry is not an object with keys {sorted(keys)}")
    return raw


def _ident(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{name} {value!r} is not an integer id")
    return value


def _count(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"{name} {value!r} is not an integer >= 0")
    return value


def _number(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} {value!r} is not a finite number")
    return float(value)


def _nonnegative(value: object, name: str) -> float:
    number = _number(value, name)
    if number < 0:
        raise ValueError(f"{name} {number} is negative")
    return number
