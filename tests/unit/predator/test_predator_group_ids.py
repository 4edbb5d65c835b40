"""predator_group_node's --ids: ranges and lists, bad input refused in one line."""

from __future__ import annotations

import argparse

import pytest

from pursuit_predator.predator_group_node import parse_args, parse_ids

pytestmark = pytest.mark.unit


def test_ranges_and_lists():
    assert parse_ids("0:4") == [0, 1, 2, 3]
    assert parse_ids("7,3,9") == [7, 3, 9]
    assert parse_args(["--ids", "2:4", "--prefix", "/p"]).prefix == "/p"


@pytest.mark.parametrize("text", ["", "a:b", "4:2", "1,1", "-1,2", "3:"])
def test_bad_ids_are_refused(text):
    with pytest.raises(argparse.ArgumentTypeError):
        parse_ids(text)


def test_a_bad_argument_is_one_line(capsys):
    with pytest.raises(SystemExit) as stop:
        parse_args(["--ids", "x"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err == ("predator_group_node: argument --ids: must be A:B or a comma list of "
                   "integers, got 'x'\n")
