"""
Near gimbal lock: a boundary within the lock tolerance is handled as locked, steadily.

Orientations come from scipy's from_euler; the middle angle's distance from the lock is
measured here from the matrix's own axes (atan2, accurate next to the lock), and the
distance between orientations as the angle of the relative rotation.
"""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp import compare, matrix_from_quaternion, plan, PlanRequest
from so3_interp.comparison.candidates import LOCK_TOLERANCE, tied_best

TWO_PI = 2.0 * np.pi
SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
ABA = ('XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
#: float32 keeps 24 bits: a unit quaternion's components move by up to 2^-25 each.
FLOAT32_ROUNDING = 2.0 ** -25


def scipy_name(sequence, extrinsic):
    return sequence.lower() if extrinsic else sequence


def euler(angles, sequence, extrinsic=False):
    return Rotation.from_euler(scipy_name(sequence, extrinsic), angles).as_matrix()


def quaternion(matrix):
    """(x, y, z, w), as the planner takes it."""
    return tuple(Rotation.from_matrix(matrix).as_quat())


def lock_values(sequence):
    return (0.0, np.pi) if sequence in ABA else (0.5 * np.pi, -0.5 * np.pi)


def near_lock(sequence, middle, offset):
    """Return the middle angle ``offset`` (rad) from lock value ``middle``, inside its range."""
    lock = lock_values(sequence)[middle]
    return lock + offset if lock in (0.0, -0.5 * np.pi) else lock - offset


def angle_between(r1, r2):
    """Angle (rad) of r1^T r2, by atan2 of its axis part and trace: accurate near 0."""
    m = np.asarray(r1).T @ np.asarray(r2)
    axis = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    return float(np.arctan2(0.5 * np.linalg.norm(axis), 0.5 * (np.trace(m) - 1.0)))


def quaternion_angle(q1, q2):
    return angle_between(matrix_from_quaternion(q1), matrix_from_quaternion(q2))


def lock_offset(matrix, sequence, extrinsic):
    """
    Distance (rad) of the middle angle from the nearer lock value, from the matrix's axes.

    Intrinsic R = R_A(a) R_B(b) R_C(c): the angle between e_A and R e_C is that between e_A
    and R_B(b) e_C, 0 or pi exactly at the lock (b = 0, pi for ABA; +-pi/2 for ABC, where
    R_B(b) turns e_C onto +-e_A); extrinsic swaps the roles of the first and the last axis.
    """
    first, last = 'XYZ'.index(sequence[0]), 'XYZ'.index(sequence[2])
    if extrinsic:
        first, last = last, first
    u, v = np.eye(3)[first], np.asarray(matrix) @ np.eye(3)[last]
    angle = np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v)
    return float(min(angle, np.pi - angle))


def report(result):
    return dict(result.report)


def regular_goal(sequence, extrinsic):
    middle = 1.1 if sequence in ABA else 0.4
    return euler([4.1, middle, 5.2], sequence, extrinsic)


# --- the default -----------------------------------------------------------------------

def test_default_tolerance_is_documented_and_covers_float32_rounding():
    assert 0.0 < LOCK_TOLERANCE <= 0.1
    assert compare.__doc__ and 'lock_tolerance' in compare.__doc__
    rng = np.random.default_rng(5)
    for sequence in SEQUENCES:
        for middle in (0, 1):
            exact = euler([rng.uniform(0, TWO_PI), lock_values(sequence)[middle],
                           rng.uniform(0, TWO_PI)], sequence)
            q = np.array(quaternion(exact))
            # The worst float32 rounding: every component moved by half a unit in the last place.
            for signs in ([1, 1, 1, 1], [1, -1, 1, -1], [-1, 1, 1, -1]):
                rounded = matrix_from_quaternion(q + np.multiply(signs, FLOAT32_ROUNDING))
                assert lock_offset(rounded, sequence, False) <= LOCK_TOLERANCE
                c = compare(rounded, regular_goal(sequence, False), sequence, samples=4)
                assert bool(c.start_lock.singular), (sequence, middle, signs)


# --- within and outside the tolerance ----------------------------------------------------

CASES = [('ZYZ', False, 0), ('XYX', True, 1), ('YZY', False, 1), ('XYZ', False, 0),
         ('ZYX', True, 1), ('YXZ', False, 1), ('ZXY', True, 0)]


@pytest.mark.parametrize('fraction', [1e-6, 0.3, 0.99])
@pytest.mark.parametrize('sequence, extrinsic, middle', CASES)
def test_within_the_tolerance_an_end_is_locked_and_moves_at_most_that(sequence, extrinsic,
                                                                      middle, fraction):
    tolerance = 1e-5
    start = euler([0.9, near_lock(sequence, middle, fraction * tolerance), 2.3], sequence,
                  extrinsic)
    goal = euler([1.7, near_lock(sequence, 1 - middle, 0.5 * fraction * tolerance), 0.4],
                 sequence, extrinsic)
    assert lock_offset(start, sequence, extrinsic) == pytest.approx(fraction * tolerance,
                                                                    rel=1e-4, abs=1e-15)
    c = compare(start, goal, sequence, samples=6, extrinsic=extrinsic, lock_tolerance=tolerance)
    assert bool(c.start_lock.singular) and bool(c.goal_lock.singular)
    for candidate in c.candidates:
        _, matrices = c.path(candidate)
        assert angle_between(matrices[0], start) <= tolerance
        assert angle_between(matrices[-1], goal) <= tolerance


@pytest.mark.parametrize('sequence, extrinsic, middle', CASES)
def test_outside_the_tolerance_paths_start_and_end_exactly(sequence, extrinsic, middle):
    tolerance = 1e-6
    start = euler([0.9, near_lock(sequence, middle, 3 * tolerance), 2.3], sequence, extrinsic)
    goal = regular_goal(sequence, extrinsic)
    c = compare(start, goal, sequence, samples=6, extrinsic=extrinsic, lock_tolerance=tolerance)
    assert not bool(c.start_lock.singular)
    for candidate in c.candidates:
        _, matrices = c.path(candidate)
        assert np.abs(matrices[0] - start).max() <= 1e-12
        assert np.abs(matrices[-1] - goal).max() <= 1e-12


@pytest.mark.parametrize('offset', [0.0, 1e-9, 4e-7, 6e-6])
@pytest.mark.parametrize('sequence, middle', [(s, m) for s, e, m in CASES if not e])
def test_plan_reports_the_lock_and_how_far_the_path_begins(sequence, middle, offset):
    tolerance = 1e-5
    start = quaternion(euler([0.9, near_lock(sequence, middle, offset), 2.3], sequence))
    goal = quaternion(euler([1.7, near_lock(sequence, 1 - middle, 1.5 * offset), 0.4],
                            sequence))
    result = plan(PlanRequest(start=start, goal=goal, parameterization=sequence, samples=20,
                              lock_tolerance=tolerance))
    assert result.ok, result.message
    rows = report(result)
    assert rows['start_singular'] == 'true' and rows['goal_singular'] == 'true'
    for end, q, sample in (('start', start, 0), ('goal', goal, -1)):
        moved = float(rows[f'{end}_lock_offset'])
        assert 0.0 <= moved <= tolerance
        assert quaternion_angle(result.quaternions[sample], q) <= moved + 1e-12
    # The member's matrix is the lock's nearest one: it moves by the middle angle's offset.
    assert float(rows['start_lock_offset']) == pytest.approx(offset, rel=1e-3, abs=1e-12)


@pytest.mark.parametrize('sequence', ['ZYZ', 'XYZ'])
def test_plan_outside_the_tolerance_reports_regular_ends_reached_exactly(sequence):
    start = quaternion(euler([0.9, near_lock(sequence, 0, 1e-4), 2.3], sequence))
    goal = quaternion(regular_goal(sequence, False))
    result = plan(PlanRequest(start=start, goal=goal, parameterization=sequence, samples=20,
                              lock_tolerance=1e-6))
    assert result.ok, result.message
    rows = report(result)
    assert rows['start_singular'] == 'false' and rows['goal_singular'] == 'false'
    for end in ('start', 'goal'):
        assert float(rows.get(f'{end}_lock_offset', '0.0')) <= 1e-12
    assert quaternion_angle(result.quaternions[0], start) <= 1e-12
    assert quaternion_angle(result.quaternions[-1], goal) <= 1e-12


# --- steadiness under rounding and noise -------------------------------------------------

angle = st.floats(0.0, TWO_PI, exclude_max=True)
noise = st.one_of(st.just('round'),
                  st.lists(st.floats(-1e-7, 1e-7), min_size=4, max_size=4).map(np.array))


@settings(max_examples=24)
@given(sequence=st.sampled_from(SEQUENCES), extrinsic=st.booleans(),
       middle=st.integers(0, 1), a=angle, c=angle, goal_locked=st.booleans(), noise=noise,
       goal=st.tuples(angle, st.floats(0.2, 0.8), angle))
def test_totals_are_steady_under_rounding_and_noise(sequence, extrinsic, middle, a, c,
                                                    goal_locked, noise, goal):
    locked = np.array(quaternion(euler([a, lock_values(sequence)[middle], c], sequence,
                                       extrinsic)))
    ga, unit, gc = goal
    b = unit * np.pi if sequence in ABA else (unit - 0.5) * np.pi
    other = matrix_from_quaternion(quaternion(euler([ga, b, gc], sequence, extrinsic)))
    noisy = np.round(locked, 7) if isinstance(noise, str) else locked + noise
    ends = [(matrix_from_quaternion(q), other) for q in (locked, noisy)]
    if goal_locked:
        ends = [(o, m) for m, o in ends]
    exact, moved = (compare(s, g, sequence, samples=24, extrinsic=extrinsic) for s, g in ends)
    assert bool(exact.start_lock.singular or exact.goal_lock.singular)
    assert bool(moved.start_lock.singular or moved.goal_lock.singular)
    before = np.array([cand.total for cand in exact.candidates])
    after = np.array([cand.total for cand in moved.candidates])
    change = np.abs(after - before) / np.maximum(1.0, before)
    worst = int(np.argmax(change))
    assert change[worst] <= 1e-4, (exact.candidates[worst].label, before[worst], after[worst])
    tied = [cand.label for cand, tie in zip(exact.candidates, tied_best(before)) if tie]
    assert moved.best.label in tied, (exact.best.label, moved.best.label, tied)


# --- bad lock tolerances -----------------------------------------------------------------

BAD = [(-1e-7, '-1e-07'), (float('nan'), 'nan'), (float('inf'), 'inf'), ('1e-6', "'1e-6'"),
       ('small', "'small'"), (0.2, '0.2')]


@pytest.mark.parametrize('value, shown', BAD)
def test_plan_refuses_a_bad_lock_tolerance_by_name_and_value(value, shown):
    result = plan(PlanRequest(start=(0.0, 0.0, 0.0, 1.0), goal=(0.0, 0.0, 0.6, 0.8),
                              parameterization='ZYZ', lock_tolerance=value))
    assert result.level == 'ERROR'
    assert 'lock_tolerance' in result.message and shown in result.message, result.message


@pytest.mark.parametrize('value, shown', BAD)
def test_compare_refuses_a_bad_lock_tolerance_by_name_and_value(value, shown):
    with pytest.raises(ValueError) as info:
        compare(np.eye(3), regular_goal('ZYZ', False), 'ZYZ', samples=4, lock_tolerance=value)
    assert 'lock_tolerance' in str(info.value) and shown in str(info.value)


def test_plan_takes_a_good_lock_tolerance():
    result = plan(PlanRequest(start=(0.0, 0.0, 0.0, 1.0), goal=(0.0, 0.0, 0.6, 0.8),
                              parameterization='ZYZ', lock_tolerance=1e-6))
    assert result.ok, result.message
