"""Obstacle generation: ratio, determinism, connectivity, blob shapes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from pursuit_sim.obstacles import free_components, free_space_connected, generate_obstacles

pytestmark = pytest.mark.unit


def _gen(seed, ratio=0.1, width=36, height=25, torus=True, **kw):
    return generate_obstacles(width, height, ratio, np.random.default_rng(seed), torus, **kw)


def test_default_map_reaches_the_target_count():
    blocked = _gen(0)
    assert blocked.shape == (25, 36)
    assert int(blocked.sum()) == 90


def test_ratio_zero_gives_an_empty_map():
    assert not _gen(3, ratio=0.0).any()


def test_same_generator_state_gives_the_same_map():
    assert np.array_equal(_gen(7), _gen(7))
    assert not np.array_equal(_gen(7), _gen(8))


def test_free_components_counts_torus_seams():
    wall = np.zeros((4, 5), dtype=bool)
    wall[:, 2] = True  # one full column: two halves when bounded, one ring on a torus
    assert free_components(wall, torus=False) == 2
    assert free_components(wall, torus=True) == 1
    wall[:, 0] = True  # two columns cut the torus into two bands as well
    assert free_components(wall, torus=True) == 2
    assert not free_space_connected(wall, torus=True)


def test_free_components_sees_a_pocket():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[1:4, 1:4] = True
    blocked[2, 2] = False  # an enclosed hole
    assert free_components(blocked, torus=True) == 2


def test_blob_size_bounds_shape_the_map():
    # bounded, so that ndimage.label (which does not wrap) counts whole blobs
    singles = _gen(1, ratio=0.2, torus=False, min_blob=1, max_blob=1)
    blobs = _gen(1, ratio=0.2, torus=False, min_blob=20, max_blob=20)
    n_single = ndimage.label(singles)[1]
    n_blob = ndimage.label(blobs)[1]
    assert n_blob < n_single
    assert ndimage.label(blobs)[0].max() <= 180 // 20 + 1


def test_blobs_are_4_connected_when_apart():
    blocked = _gen(2, ratio=0.06, torus=False, min_blob=6, max_blob=6)  # 54 = 9 blobs
    labels, count = ndimage.label(blocked)
    sizes = np.bincount(labels.ravel())[1:]
    # blobs may touch and merge, but no component is smaller than one blob
    assert count >= 1 and sizes.min() >= 6


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), ratio=st.floats(0.0, 0.6),
       torus=st.booleans(), width=st.integers(3, 20), height=st.integers(3, 20))
def test_free_space_stays_one_component(seed, ratio, torus, width, height):
    blocked = _gen(seed, ratio=ratio, width=width, height=height, torus=torus)
    assert free_space_connected(blocked, torus)
    assert blocked.sum() <= round(ratio * width * height)
