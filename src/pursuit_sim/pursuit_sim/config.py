"""The world's parameters, one frozen dataclass with the spec's defaults.

Every constant of the world (spec sections 1, 5 and 6) lives here so that a headless run
and the world node are configured from the same object; ``validate()`` is the single
place that says what a legal value is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from .capture_probability import CaptureWeights
from .grid import TOPOLOGIES
from .perception import SAMPLES_PER_CELL

EVADER_POLICIES = ("intelligent", "random")
EVADER_TYPES = (1, 2, 3, 4)
MAX_OBSTACLE_RATIO = 0.6
MAX_SEED = 2**63 - 1  # the ROS runner passes the seed as an int64 parameter
# The largest map: its diameter (for Cab) is a BFS from every free cell, about 2 s at
# 128 x 128 here and growing with the cells squared (about a minute at 256 x 256), in
# every robot process of a ROS run.
MAX_CELLS = 256 * 256
# The sight table every process holds: one set of visible cells per cell, built from
# every cell's disc of offsets (and, with line of sight, samples along each). 2^23
# entries are some 1 GB to build (a radius of 12 at 128 x 128 took 987 MB; 18, 16.5
# million entries, 1.5 GB).
MAX_SIGHT_ENTRIES = 2**23


@dataclass(frozen=True)
class WorldConfig:
    """Parameters of one world (defaults: the paper's 10 predators, 4 evaders, 36 x 25).

    ``evader_types`` empty means types 1, 2, 3, 4 repeated over the ``n_evaders`` slots.
    ``max_ticks`` = 1500 is our choice (the paper states no limit): an omniscient greedy
    chase (every predator steps towards its nearest evader) on the default map needs a
    median of about 200 ticks for the 4 captures (seeds 0..19: 82 to 1373, 2 censored),
    so 1500 leaves searching predators room while bounding a stuck run.
    ``reward_exponent`` gives S_E = R ** 3 by default (the paper's "third power").
    ``obstacle_min_blob``/``obstacle_max_blob`` bound the size of one obstacle blob.
    """

    width: int = 36
    height: int = 25
    topology: str = "torus"
    obstacle_ratio: float = 0.10
    n_predators: int = 10
    n_evaders: int = 4
    evader_types: tuple[int, ...] = ()
    radius: float = 3.0
    sight_through_obstacles: bool = True
    evader_policy: str = "intelligent"
    max_ticks: int = 1500
    seed: int = 0
    l1: float = 0.4
    l2: float = 0.2
    l3: float = 0.2
    l4: float = 0.2
    reward_exponent: float = 3.0
    obstacle_min_blob: int = 3
    obstacle_max_blob: int = 24

    def __post_init__(self) -> None:
        # ROS parameters arrive as lists; keep the dataclass hashable and frozen.
        object.__setattr__(self, "evader_types", tuple(self.evader_types))

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> WorldConfig:
        """Build from a dict (e.g. node parameters); unknown keys are an error."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            raise ValueError(f"unknown world parameter(s): {', '.join(unknown)}")
        return cls(**dict(values))

    @property
    def weights(self) -> CaptureWeights:
        return CaptureWeights(self.l1, self.l2, self.l3, self.l4)

    @property
    def n_cells(self) -> int:
        return self.width * self.height

    @property
    def n_obstacle_target(self) -> int:
        """Obstacle cells the generator aims for (it never exceeds this)."""
        return int(round(self.obstacle_ratio * self.n_cells))

    def resolved_evader_types(self) -> tuple[int, ...]:
        """The type of every evader slot, ``evader_types`` or 1, 2, 3, 4 repeated."""
        if self.evader_types:
            return tuple(int(t) for t in self.evader_types)
        return tuple(EVADER_TYPES[i % len(EVADER_TYPES)] for i in range(self.n_evaders))

    def validate(self) -> WorldConfig:
        """Raise ValueError (one line: parameter and allowed range); return self if ok."""
        _check_int("width", self.width, 3)
        _check_int("height", self.height, 3)
        if self.n_cells > MAX_CELLS:
            _fail(f"width x height must be <= {MAX_CELLS} cells (256 x 256; the set-up grows "
                  f"with the cells squared), got {self.width} x {self.height} = {self.n_cells}")
        if self.topology not in TOPOLOGIES:
            _fail(f"topology must be one of {', '.join(TOPOLOGIES)}, got {self.topology!r}")
        _check_real("obstacle_ratio", self.obstacle_ratio, 0.0, MAX_OBSTACLE_RATIO)
        _check_int("n_predators", self.n_predators, 1)
        _check_int("n_evaders", self.n_evaders, 1)
        self._validate_agents_fit()
        self._validate_types()
        _check_positive("radius", self.radius)
        if not isinstance(self.sight_through_obstacles, bool):
            _fail(f"sight_through_obstacles must be true or false, got "
                  f"{self.sight_through_obstacles!r}")
        self._validate_radius_fits()
        if self.evader_policy not in EVADER_POLICIES:
            _fail(f"evader_policy must be one of {', '.join(EVADER_POLICIES)}, got "
                  f"{self.evader_policy!r}")
        _check_int("max_ticks", self.max_ticks, 1)
        _check_int("seed", self.seed, 0)
        if self.seed > MAX_SEED:
            _fail(f"seed must be an integer <= {MAX_SEED} (a ROS integer parameter is 64-bit), "
                  f"got {self.seed!r}")
        self._validate_weights()
        _check_positive("reward_exponent", self.reward_exponent)
        _check_int("obstacle_min_blob", self.obstacle_min_blob, 1)
        _check_int("obstacle_max_blob", self.obstacle_max_blob, self.obstacle_min_blob)
        return self

    def _validate_agents_fit(self) -> None:
        free = self.n_cells - self.n_obstacle_target
        agents = self.n_predators + self.n_evaders
        if agents > free:
            _fail(f"n_predators + n_evaders must be <= {free} free cells "
                  f"({self.width} x {self.height}, obstacle_ratio {self.obstacle_ratio}), "
                  f"got {agents}")

    def _validate_radius_fits(self) -> None:
        """The sight table (every cell's disc of offsets, then its visible cells) must fit
        its budget: a huge radius would otherwise exhaust the memory while it is built."""
        def entries(radius: float) -> float:
            return _sight_entries(self.n_cells, radius, self.sight_through_obstacles)

        if entries(self.radius) <= MAX_SIGHT_ENTRIES:
            return
        low, high = 0, _RADIUS_SCAN  # the largest integer radius within the budget
        while low < high:
            mid = (low + high + 1) // 2
            low, high = (mid, high) if entries(mid) <= MAX_SIGHT_ENTRIES else (low, mid - 1)
        if self.topology == "torus":
            whole = math.hypot(self.width // 2, self.height // 2)
        else:
            whole = math.hypot(self.width - 1, self.height - 1)
        seen = f"; {math.ceil(whole * 100) / 100:g} already sees the whole map" if whole <= low \
            else ""
        _fail(f"radius must be <= {low} on a {self.width} x {self.height} map (its sight table "
              f"would pass {MAX_SIGHT_ENTRIES} entries{seen}), got {self.radius!r}")

    def _validate_types(self) -> None:
        types = self.evader_types
        if types and len(types) != self.n_evaders:
            _fail(f"evader_types must be empty or have n_evaders = {self.n_evaders} "
                  f"entries, got {len(types)}")
        bad = [t for t in types if isinstance(t, bool) or t not in EVADER_TYPES]
        if bad:
            _fail(f"evader_types entries must be in 1..4, got {bad[0]!r}")

    def _validate_weights(self) -> None:
        for name in ("l1", "l2", "l3", "l4"):
            _check_real(name, getattr(self, name), 0.0, 1.0)
        total = self.l1 + self.l2 + self.l3 + self.l4
        if not math.isclose(total, 1.0, abs_tol=1e-6):
            _fail(f"l1 + l2 + l3 + l4 must sum to 1, got {total:g}")


def _fail(message: str) -> None:
    raise ValueError(message)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_real(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


_RADIUS_SCAN = 4096  # past this radius every map's table is over budget (4096^2 > 2^23)


def _sight_entries(n_cells: int, radius: float, through_obstacles: bool = True) -> float:
    """The entries of the sight table's build: every cell's disc of offsets, and with
    line of sight the samples along each offset (``SightTable._clear``)."""
    if radius > _RADIUS_SCAN:
        return math.inf
    samples = 1 if through_obstacles else max(1, SAMPLES_PER_CELL * math.floor(radius))
    return n_cells * _disc_size(radius) * samples


def _disc_size(radius: float) -> int:
    """``len(disc_offsets(radius))`` without building it: the integer points of the disc,
    column by column."""
    r = math.floor(radius)
    limit = radius * radius + 1e-9
    return sum(2 * math.isqrt(math.floor(limit - dx * dx)) + 1 for dx in range(-r, r + 1))


def _check_int(name: str, value: Any, low: int) -> None:
    if not _is_int(value) or value < low:
        _fail(f"{name} must be an integer >= {low}, got {value!r}")


def _check_real(name: str, value: Any, low: float, high: float) -> None:
    if not _is_real(value) or not low <= value <= high:
        _fail(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")


def _check_positive(name: str, value: Any) -> None:
    if not _is_real(value) or value <= 0:
        _fail(f"{name} must be a number > 0, got {value!r}")
