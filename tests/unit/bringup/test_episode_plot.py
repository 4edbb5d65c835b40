"""episode_plot: a PNG of an episode, from a log or (command line) from a bag."""

from __future__ import annotations

import pytest
from bag_helpers import episode_to_bag, small_log
from matplotlib.image import imread

from pursuit_bringup.episode_plot import default_title, main, plot_episode

pytestmark = pytest.mark.unit

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_plot_episode_writes_a_png(tmp_path):
    out = plot_episode(small_log(), tmp_path / "figs" / "episode.png", title="seed 3")
    data = out.read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    height, width, _ = imread(out).shape
    assert width > height > 300


def test_default_title_counts_ticks_and_captures():
    assert default_title(small_log()) == "2 predators, 2 evaders: 4 ticks, 1 captures"


def test_command_line_draws_a_bag(tmp_path):
    bag = episode_to_bag(small_log(), tmp_path / "bag")
    assert main([str(bag), str(tmp_path / "out.png")]) == 0
    assert (tmp_path / "out.png").read_bytes().startswith(PNG_MAGIC)


def test_command_line_bad_bag_is_one_line(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main([str(tmp_path / "empty"), str(tmp_path / "out.png")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("episode_plot: ") and err.count("\n") == 1
    assert not (tmp_path / "out.png").exists()
