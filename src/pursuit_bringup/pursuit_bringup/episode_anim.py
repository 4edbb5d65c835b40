"""An animated GIF of one episode: the grid tick by tick, the same for bags and headless logs.

It draws an ``EpisodeLog`` (``bag_episode`` turns a bag into one), frame ``k`` showing
the world state after ``k`` ticks: obstacles, predators coloured by the team they are in
during tick ``k`` (grey while searching) with their ids, evaders coloured by type (the
predators they need) with a ring in their team's colour, every capture so far as a star,
and a tick counter. Frames are the states ``0, stride, 2 * stride, ...`` and always the
last one. Matplotlib's Agg canvas and PillowWriter; each frame is reduced to a 256-colour
palette as it is grabbed, because PillowWriter keeps every frame in memory until the end
(an RGB frame is 3 bytes a pixel, a palette frame 1).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from PIL import Image

from .episode import EpisodeLog
from .episode_plot import ROMAN, TYPE_COLOURS, draw_map

SEARCHING = "#9e9e9e"
# Team colours, keyed by the hunted evader's id; none of them is an evader type's colour.
TEAM_COLOURS = ("#1f77b4", "#8c564b", "#17becf", "#e6ab02", "#d62728", "#bcbd22",
                "#000080", "#4b0082")
LIGHT = {"#17becf", "#e6ab02", "#bcbd22", SEARCHING}  # robot ids in black on these


def team_colour(evader_id: int | None) -> str:
    return SEARCHING if evader_id is None else TEAM_COLOURS[evader_id % len(TEAM_COLOURS)]


def frame_indices(n_states: int, stride: int = 1) -> list[int]:
    """States drawn: every ``stride``-th from tick 0, and always the last."""
    if stride < 1:
        raise ValueError(f"stride must be >= 1, got {stride}")
    if n_states < 1:
        raise ValueError("the episode has no world state to draw")
    frames = list(range(0, n_states, stride))
    if frames[-1] != n_states - 1:
        frames.append(n_states - 1)
    return frames


class PaletteWriter(PillowWriter):
    """PillowWriter fed from the canvas as it stands, each frame a 256-colour palette image.

    ``grab_canvas`` takes the Agg buffer as drawn (``grab_frame`` would redraw the whole
    figure through savefig, about 0.7 s a frame here); palette frames are a third of
    the RGB frames PillowWriter would otherwise keep until ``finish``.
    """

    def grab_canvas(self, canvas: FigureCanvasAgg) -> None:
        rgb = np.asarray(canvas.buffer_rgba())[..., :3]
        self._frames.append(Image.fromarray(rgb).quantize(256, Image.Quantize.MEDIANCUT))


class _Scene:
    """The moving artists of one animation, drawn over a background rendered once.

    Everything that changes (robots, evaders, rings, ids, captures so far, the title) is
    ``animated``, so the background holds only the map, the axes and the legend; a frame
    restores it and draws the moving artists on top (blitting).
    """

    def __init__(self, ax, log: EpisodeLog):
        self.ax, self.log = ax, log
        n_pred, n_ev = len(log.predator_cells[0]), len(log.evader_types)
        zeros = np.zeros((max(n_pred, n_ev), 2))
        self.rings = ax.scatter(zeros[:n_ev, 0], zeros[:n_ev, 1], s=330, facecolors="none",
                                linewidths=2.5, animated=True)
        self.evaders = ax.scatter(zeros[:n_ev, 0], zeros[:n_ev, 1], s=140, marker="D",
                                  c=[TYPE_COLOURS.get(k, "black") for k in log.evader_types],
                                  edgecolors="black", linewidths=0.8, animated=True)
        self.robots = ax.scatter(zeros[:n_pred, 0], zeros[:n_pred, 1], s=150,
                                 edgecolors="black", linewidths=0.8, animated=True)
        self.robot_ids = [ax.text(0, 0, str(i), ha="center", va="center", fontsize=6.5,
                                  color="white", weight="bold", animated=True)
                          for i in range(n_pred)]
        self.evader_ids = [ax.text(0, 0, f"E{j}", fontsize=7, weight="bold", animated=True)
                           for j in range(n_ev)]
        self.captures = [self._capture_artists(c)
                         for c in sorted(log.captures, key=lambda c: c["tick"])]
        self.title = ax.set_title("", loc="left", fontsize=10, family="monospace",
                                  animated=True)

    def _capture_artists(self, c: dict) -> tuple[int, list]:
        x, y = c["cell"] % self.log.width, c["cell"] // self.log.width
        (star,) = self.ax.plot(x, y, "*", markersize=16, animated=True,
                               color=TYPE_COLOURS.get(c["evader_type"], "black"),
                               markeredgecolor="black", markeredgewidth=0.7)
        label = self.ax.annotate(f"t{c['tick']}", (x, y), xytext=(6, -10),
                                 textcoords="offset points", fontsize=6.5, animated=True)
        return c["tick"], [star, label]

    def draw(self, k: int) -> None:
        """Update every moving artist to state ``k`` and draw it onto the canvas."""
        log, width = self.log, self.log.width
        teams = log.teams[k] if k < len(log.teams) else {}
        team_of = {p: e for e, members in teams.items() for p in members}
        robots = np.array([divmod(c, width)[::-1] for c in log.predator_cells[k]], float)
        evaders = np.array([divmod(c, width)[::-1] for c in log.evader_cells[k]], float)
        self.robots.set_offsets(robots)
        self.robots.set_facecolors([team_colour(team_of.get(i)) for i in range(len(robots))])
        self.evaders.set_offsets(evaders)
        self.rings.set_offsets(evaders)
        self.rings.set_edgecolors([team_colour(j) if j in teams else (0, 0, 0, 0)
                                   for j in range(len(evaders))])
        for i, (text, (x, y)) in enumerate(zip(self.robot_ids, robots, strict=True)):
            text.set_position((x, y))
            text.set_color("black" if team_colour(team_of.get(i)) in LIGHT else "white")
        for text, (x, y) in zip(self.evader_ids, evaders, strict=True):
            text.set_position((x + 0.45, y + 0.3))
        shown = " ".join(f"E{e}:[{','.join(map(str, m))}]" for e, m in sorted(teams.items()))
        done = sum(tick <= k for tick, _ in self.captures)
        self.title.set_text(f"tick {k}/{len(log.predator_cells) - 1} | captures {done} | "
                            f"teams {shown or '-'}")
        artists = [a for tick, pair in self.captures if tick <= k for a in pair]
        artists += [self.rings, self.evaders, self.robots, *self.robot_ids, *self.evader_ids,
                    self.title]
        for artist in artists:
            self.ax.draw_artist(artist)


def _legend(ax, log: EpisodeLog) -> None:
    kinds = sorted(set(log.evader_types))
    handles = [Line2D([], [], ls="", marker="D", markersize=7, markeredgecolor="black",
                      color=TYPE_COLOURS.get(k, "black"), label=f"evader type {ROMAN.get(k, k)}")
               for k in kinds]
    handles += [Line2D([], [], ls="", marker="o", markersize=8, markeredgecolor="black",
                       color=SEARCHING, label="predator, searching"),
                Line2D([], [], ls="", marker="o", markersize=8, markeredgecolor="black",
                       color=TEAM_COLOURS[0], label="predator in E0's team"),
                Line2D([], [], ls="", marker="o", markersize=11, markerfacecolor="none",
                       markeredgewidth=2, color=TEAM_COLOURS[0], label="E0 has a team"),
                Line2D([], [], ls="", marker="*", markersize=11, markeredgecolor="black",
                       color="gold", label="capture (tick)")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
              frameon=False, borderaxespad=0.0)


def animate_episode(log: EpisodeLog, path: str | os.PathLike, stride: int = 1,
                    fps: float = 8.0, dpi: int = 72,
                    progress: Callable[[int], object] | None = None) -> int:
    """Write the GIF at ``path``; return the number of frames written. ``progress(1)``
    after each frame drawn (a long episode takes a while: tens of ms a frame here)."""
    frames = frame_indices(len(log.predator_cells), stride)
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    scale = 8.0 / max(log.width, 1)
    fig = Figure(figsize=(8.0 + 2.4, max(log.height * scale, 3.0) + 0.9), dpi=dpi,
                 layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_map(ax, log)
    ax.set_xlim(-0.5, log.width - 0.5)
    ax.set_ylim(-0.5, log.height - 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")
    _legend(ax, log)
    scene = _Scene(ax, log)
    canvas = fig.canvas
    scene.title.set_text("tick")  # (room for the title in the layout)
    canvas.draw()  # the background: map, axes, legend (the layout is fixed from here)
    fig.set_layout_engine("none")
    background = canvas.copy_from_bbox(fig.bbox)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # setup and finish by hand: ``writer.saving`` finishes in a ``finally``, so an
    # interrupt encoded the frames drawn so far (or, before the first, raised IndexError
    # over the KeyboardInterrupt).
    writer = PaletteWriter(fps=fps)
    writer.setup(fig, str(path), fig.dpi)
    for k in frames:
        canvas.restore_region(background)
        scene.draw(k)
        writer.grab_canvas(canvas)
        if progress is not None:
            progress(1)
    writer.finish()
    return len(frames)


def gif_frame_count(path: str | os.PathLike) -> int:
    """Frames in a GIF file, as Pillow reads them back."""
    with Image.open(path) as image:
        return int(getattr(image, "n_frames", 1))

