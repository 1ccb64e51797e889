"""The 32 candidates' lines and the near-lock snapping of both ends at once (issue 25)."""

import numpy as np
import pytest
from so3_interp.comparison.near_lock import snap_ends, snap_to_lock
from so3_interp.paths.lines import (candidate_lines, GOAL_ROWS, LONG_WAY, short_and_long,
                                    START_ROWS)
from so3_interp.rotations.euler import euler_to_matrix, solve_euler
from so3_interp.rotations.sequences import SEQUENCES


# The 32 candidates' lines as they were built before issue 25, in three steps: the oracle of
# candidate_lines, which builds them in one pass (test_lines.py tests their rules).

def steps(start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Return the increments (..., 4, 8, 3) of the 32 candidates between their boundaries."""
    short, long = short_and_long(start, goal)
    return np.where(LONG_WAY, long, short)


def transition_boundaries(start_sets: np.ndarray, goal_sets: np.ndarray):
    """Return the start and goal angles (..., 4, 8, 3) of the 32 candidates from the sets."""
    shape = np.broadcast_shapes(start_sets.shape[:-2], goal_sets.shape[:-2]) + (4, 8, 3)
    start = np.broadcast_to(start_sets[..., START_ROWS, None, :], shape)
    goal = np.broadcast_to(goal_sets[..., GOAL_ROWS, None, :], shape)
    return start, goal


def shared_lines(start: np.ndarray, step: np.ndarray):
    """
    Reduce the 32 candidates' starts and steps (..., 4, 8, 3) to 8 lines per angle.

    A candidate's angle depends only on its transition and on its own way (S or L): return
    starts (3, ..., 4, 1) and steps (3, ..., 4, 2), angle first, and the shapes in which
    angle m's lines broadcast to (..., 4, 2, 2, 2), the ways of alpha, beta, phi last (the
    COMBINATIONS order).
    """
    lead = start.shape[:-3]
    step = step.reshape(lead + (4, 2, 2, 2, 3))
    ways = (step[..., :, 0, 0, 0], step[..., 0, :, 0, 1], step[..., 0, 0, :, 2])
    shapes = [lead + (4,) + tuple(2 if k == m else 1 for k in range(3)) for m in range(3)]
    return np.moveaxis(start[..., 0, :], -1, 0)[..., None], np.stack(ways), shapes


@pytest.mark.parametrize('lead', [(), (5,), (2, 3)])
def test_candidate_lines_equal_the_boundaries_steps_and_shared_lines_to_the_bit(lead):
    rng = np.random.default_rng(25)
    start_sets, goal_sets = rng.uniform(0.0, 2.0 * np.pi, (2,) + lead + (2, 3))
    # Equal angles and differences of exactly pi, where the short and long ways are ties.
    goal_sets[..., 0, 0] = start_sets[..., 0, 0]
    goal_sets[..., 1, 1] = np.mod(start_sets[..., 1, 1] + np.pi, 2.0 * np.pi)
    starts, step, line_start, line_step, shapes = candidate_lines(start_sets, goal_sets)
    a, b = transition_boundaries(start_sets, goal_sets)
    expected_step = steps(a, b)
    expected_start, expected_line_step, expected_shapes = shared_lines(np.array(a),
                                                                       expected_step)
    assert np.array_equal(starts, a) and np.array_equal(step, expected_step)
    assert np.array_equal(line_start, expected_start)
    assert np.array_equal(line_step, expected_line_step)
    assert shapes == expected_shapes


@pytest.mark.parametrize('sequence', SEQUENCES)
@pytest.mark.parametrize('extrinsic', [False, True])
def test_snap_ends_snaps_as_snap_to_lock_and_solves_what_it_returns(sequence, extrinsic):
    lock = 0.0 if sequence[0] == sequence[2] else 0.5 * np.pi
    start = euler_to_matrix([0.9, lock + 3e-7, 2.3], sequence, extrinsic)  # near the lock
    goal = euler_to_matrix([1.7, 1.1, 0.4], sequence, extrinsic)  # far from it
    ends, offsets, (sets, locks) = snap_ends(start, goal, sequence, extrinsic, 1e-6)
    for end, offset, given in zip(ends, offsets, (start, goal)):
        snapped, expected = snap_to_lock(given, sequence, extrinsic, 1e-6)
        assert np.array_equal(end, snapped) and offset == expected
    assert offsets[0] > 0.0 and offsets[1] == 0.0
    solved, lock_of_ends = solve_euler(np.array(ends), sequence, extrinsic)
    assert np.array_equal(sets, solved)
    assert all(np.array_equal(x, y) for x, y in zip(locks, lock_of_ends))
