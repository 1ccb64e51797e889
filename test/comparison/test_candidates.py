"""
The 32-candidate table (thesis Table 5.1) and the single-candidate parameterizations.

Every expected total comes from an oracle written here the way the thesis's MATLAB does it
(Chapter 4): per sample, the angles by the short/long rules with mod 2 pi, the matrix by
scipy's from_euler, the geodesic by scipy's from_rotvec, the distance by numpy's norm.  The
boundary solution sets come from the generating angles and the hand formula for set 2.
"""

from hypothesis import assume, given, settings
from hypothesis import strategies as st
import numpy as np
from oracles import matlab_short_long
import pytest
from scipy.spatial.transform import Rotation, Slerp
import so3_interp
from so3_interp import compare

TWO_PI = 2.0 * np.pi
SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
ABA = {'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ'}
CYCLIC_ABC = {'XYZ', 'YZX', 'ZXY'}
COMBINATIONS = ('SSS', 'SSL', 'SLS', 'SLL', 'LSS', 'LSL', 'LLS', 'LLL')
TRANSITIONS = (('1A1B', 0, 0), ('1A2B', 0, 1), ('2A1B', 1, 0), ('2A2B', 1, 1))
THESIS_A = np.radians([30.0, 50.0, 70.0])
THESIS_B = np.radians([70.0, 150.0, 80.0])
# Hand: set 2 = (alpha + 180, 360 - beta, phi + 180) degrees for ZYZ.
THESIS_SETS_A = np.radians([[30.0, 50.0, 70.0], [210.0, 310.0, 250.0]])
THESIS_SETS_B = np.radians([[70.0, 150.0, 80.0], [250.0, 210.0, 260.0]])

angle = st.floats(0.0, TWO_PI, exclude_max=True)
unit = st.floats(0.0, 1.0)


# --- the oracle -------------------------------------------------------------------------

def scipy_name(sequence, extrinsic):
    return sequence.lower() if extrinsic else sequence


def euler(angles, sequence, extrinsic=False):
    return Rotation.from_euler(scipy_name(sequence, extrinsic), angles).as_matrix()


def matrix_norm(difference, norm):
    if norm == 'angle':
        return None
    return np.linalg.norm(difference, {'1': 1, '2': 2, 'inf': np.inf, 'fro': 'fro'}[norm])


def oracle_path(ra, rb, start, goal, combination, sequence, extrinsic, samples):
    """Sample the Euler line and the geodesic one t_i at a time, MATLAB style."""
    start, goal = np.mod(start, TWO_PI), np.mod(goal, TWO_PI)
    step = []
    for k in range(3):
        short, long = matlab_short_long(start[k], goal[k])
        step.append(long if combination[k] == 'L' else short)
    relative = Rotation.from_matrix(ra.T @ rb).as_rotvec()
    path, geodesic = [], []
    for i in range(samples):
        t = i / (samples - 1)
        angles = np.mod(start + t * np.array(step), TWO_PI)
        path.append(euler(angles, sequence, extrinsic))
        geodesic.append(ra @ Rotation.from_rotvec(t * relative).as_matrix())
    return np.array(path), np.array(geodesic)


def oracle_distances(path, geodesic, norm='1'):
    if norm == 'angle':
        return (Rotation.from_matrix(path).inv() * Rotation.from_matrix(geodesic)).magnitude()
    return np.array([matrix_norm(r - g, norm) for r, g in zip(path, geodesic)])


def oracle_total(ra, rb, start, goal, combination, sequence, extrinsic, samples, norm='1'):
    path, geodesic = oracle_path(ra, rb, start, goal, combination, sequence, extrinsic, samples)
    return float(np.sum(oracle_distances(path, geodesic, norm)))


def oracle_table(ra, rb, sets_a, sets_b, sequence, extrinsic, samples, norm='1'):
    table = np.zeros((4, 8))
    for i, (_, sa, sb) in enumerate(TRANSITIONS):
        for j, combination in enumerate(COMBINATIONS):
            table[i, j] = oracle_total(ra, rb, sets_a[sa], sets_b[sb], combination, sequence,
                                       extrinsic, samples, norm)
    return table


def oracle_length(path):
    steps = Rotation.from_matrix(path[:-1]).inv() * Rotation.from_matrix(path[1:])
    return float(np.sum(steps.magnitude()))


def hand_sets(angles, sequence):
    """Set 1 = the generating angles (middle in its principal range), set 2 by hand."""
    a, b, c = angles
    middle = -b if sequence in ABA else np.pi - b
    return np.mod(np.array([[a, b, c], [a + np.pi, middle, c + np.pi]]), TWO_PI)


def regular_angles(sequence, a, unit_b, c, margin=1e-2):
    if sequence in ABA:
        b = margin + unit_b * (np.pi - 2 * margin)
    else:
        b = -np.pi / 2 + margin + unit_b * (np.pi - 2 * margin)
    return np.array([a, b, c])


def away_from_jumps(sets_a, sets_b, margin=1e-6):
    """Check no boundary difference is near 0 or pi, where the short/long rules jump."""
    for sa in sets_a:
        for sb in sets_b:
            d = np.mod(sb - sa, TWO_PI)
            if np.any(np.minimum(d, TWO_PI - d) < margin) or np.any(np.abs(d - np.pi) < margin):
                return False
    return True


def hand_sign(sequence, extrinsic, middle):
    """Return the combination fixed at lock, derived by hand (see test_euler.hand_sign)."""
    if sequence in ABA:
        return 1.0 if np.cos(middle) > 0 else -1.0
    sign = (1.0 if sequence in CYCLIC_ABC else -1.0) * np.sign(np.sin(middle))
    return -sign if extrinsic else sign


def thesis_boundaries():
    return euler(THESIS_A, 'ZYZ'), euler(THESIS_B, 'ZYZ')


@pytest.fixture(scope='module')
def thesis_comparison():
    ra, rb = thesis_boundaries()
    return compare(ra, rb, 'ZYZ', samples=100, norm='1')


@pytest.fixture(scope='module')
def thesis_oracle_table():
    ra, rb = thesis_boundaries()
    return oracle_table(ra, rb, THESIS_SETS_A, THESIS_SETS_B, 'ZYZ', False, 100)


# --- the thesis's own example (Section 4.1.2, Table 5.1) ---------------------------------

def test_thesis_example_second_sets_and_boundaries(thesis_comparison):
    c = thesis_comparison
    np.testing.assert_allclose(c.start_sets, THESIS_SETS_A, atol=1e-12)
    np.testing.assert_allclose(c.goal_sets, THESIS_SETS_B, atol=1e-12)
    printed_a = [[-0.2795, -0.6941, 0.6634], [0.9237, -0.0058, 0.3830],
                 [-0.2620, 0.7198, 0.6428]]
    printed_b = [[-0.9769, 0.1285, 0.1710], [0.1955, 0.8608, 0.4698],
                 [-0.0868, 0.4924, -0.8660]]
    np.testing.assert_allclose(c.start, printed_a, atol=5e-5)
    np.testing.assert_allclose(c.goal, printed_b, atol=5e-5)
    assert not bool(c.start_lock.singular) and not bool(c.goal_lock.singular)


def test_thesis_example_geodesic_endpoints(thesis_comparison):
    c = thesis_comparison
    ra, rb = thesis_boundaries()
    reference = c.reference()
    assert reference.shape == (100, 3, 3)
    np.testing.assert_allclose(reference[0], ra, atol=1e-14)
    np.testing.assert_allclose(reference[-1], rb, atol=1e-12)
    slerp = Slerp([0, 1], Rotation.from_matrix(np.stack([ra, rb])))(c.t).as_matrix()
    np.testing.assert_allclose(reference, slerp, atol=1e-12)
    theta = Rotation.from_matrix(ra.T @ rb).magnitude()
    assert c.geodesic_angle == pytest.approx(theta, abs=1e-12)
    assert not c.antipodal


def test_thesis_example_all_32_totals(thesis_comparison, thesis_oracle_table):
    c = thesis_comparison
    assert c.table.shape == (4, 8)
    np.testing.assert_allclose(c.table, thesis_oracle_table, rtol=0, atol=1e-9)
    for candidate in c.candidates:
        i = [name for name, _, _ in TRANSITIONS].index(candidate.transition)
        j = COMBINATIONS.index(candidate.combination)
        assert candidate.total == pytest.approx(thesis_oracle_table[i, j], abs=1e-9)


def test_thesis_example_best_is_1a1b_sss(thesis_comparison, thesis_oracle_table):
    # Thesis Chapter 5: the smallest totals are 1A1B and 2A2B with all short angles.
    c = thesis_comparison
    flat = thesis_oracle_table.ravel()
    assert set(np.argsort(flat)[:2]) == {0, 24}
    assert c.best.label == '1A1B SSS'
    assert c.best.transition == '1A1B' and c.best.combination == 'SSS'
    assert c.best.total == pytest.approx(thesis_oracle_table[0, 0], abs=1e-9)
    # 1A1B SSS and 2A2B SSS tie (one path, two spellings): the first in table order wins.
    assert c.table[3, 0] == pytest.approx(c.table[0, 0], rel=1e-12)
    assert c.select('best', 'SSS').transition == '1A1B'


@pytest.mark.parametrize('norm', ['2', 'inf', 'fro', 'angle'])
def test_thesis_example_other_norms(norm):
    ra, rb = thesis_boundaries()
    c = compare(ra, rb, 'ZYZ', samples=30, norm=norm)
    expected = oracle_table(ra, rb, THESIS_SETS_A, THESIS_SETS_B, 'ZYZ', False, 30, norm)
    np.testing.assert_allclose(c.table, expected, rtol=0, atol=1e-9)
    assert c.norm == norm


def test_thesis_example_candidate_details(thesis_comparison):
    c = thesis_comparison
    ra, rb = thesis_boundaries()
    assert c.samples == 100 and c.parameterization == 'ZYZ' and c.norm == '1'
    np.testing.assert_allclose(c.t, np.arange(100) / 99.0, atol=1e-16)
    for transition, combination in [('1A1B', 'SSS'), ('1A2B', 'LSL'), ('2A1B', 'SLL'),
                                    ('2A2B', 'LLL')]:
        candidate = c.select(transition, combination)
        assert candidate.label == f'{transition} {combination}'
        _, sa, sb = next(row for row in TRANSITIONS if row[0] == transition)
        path, geodesic = oracle_path(ra, rb, THESIS_SETS_A[sa], THESIS_SETS_B[sb], combination,
                                     'ZYZ', False, 100)
        distances = oracle_distances(path, geodesic)
        angles, matrices = c.path(candidate)
        assert angles.shape == (100, 3)
        np.testing.assert_allclose(matrices, path, atol=1e-12)
        np.testing.assert_allclose(candidate.distances, distances, atol=1e-12)
        assert candidate.total == pytest.approx(np.sum(distances), abs=1e-9)
        assert candidate.max == pytest.approx(np.max(distances), abs=1e-12)
        assert candidate.mean == pytest.approx(np.mean(distances), abs=1e-12)
        assert candidate.length == pytest.approx(oracle_length(path), abs=1e-9)
        np.testing.assert_allclose(candidate.start, THESIS_SETS_A[sa], atol=1e-12)


def test_compare_defaults_are_100_samples_and_norm_1(thesis_comparison):
    ra, rb = thesis_boundaries()
    c = compare(ra, rb, 'ZYZ')
    assert c.samples == 100 and c.norm == '1' and not c.extrinsic
    np.testing.assert_array_equal(c.table, thesis_comparison.table)


def test_select_picks_the_best_of_the_matching_candidates(thesis_comparison):
    c = thesis_comparison
    table = c.table
    for i, (transition, _, _) in enumerate(TRANSITIONS):
        assert c.select(transition, 'best').total == pytest.approx(table[i].min(), abs=1e-12)
    for j, combination in enumerate(COMBINATIONS):
        assert c.select('best', combination).total == pytest.approx(table[:, j].min(),
                                                                    abs=1e-12)
    assert c.select() is c.best
    with pytest.raises(ValueError, match='transition'):
        c.select('3A1B', 'SSS')
    with pytest.raises(ValueError, match='combination'):
        c.select('1A1B', 'sss')


# --- property tests over all sequences --------------------------------------------------

@pytest.mark.parametrize('sequence', SEQUENCES)
@given(extrinsic=st.booleans(), a1=angle, b1=unit, c1=angle, a2=angle, b2=unit, c2=angle,
       norm=st.sampled_from(so3_interp.NORMS))
@settings(max_examples=6)
def test_table_matches_the_oracle(sequence, extrinsic, a1, b1, c1, a2, b2, c2, norm):
    start = regular_angles(sequence, a1, b1, c1)
    goal = regular_angles(sequence, a2, b2, c2)
    sets_a, sets_b = hand_sets(start, sequence), hand_sets(goal, sequence)
    assume(away_from_jumps(sets_a, sets_b))
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    assume(Rotation.from_matrix(ra.T @ rb).magnitude() < np.pi - 1e-6)
    c = compare(ra, rb, sequence, samples=8, norm=norm, extrinsic=extrinsic)
    expected = oracle_table(ra, rb, sets_a, sets_b, sequence, extrinsic, 8, norm)
    np.testing.assert_allclose(c.table, expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize('sequence', SEQUENCES)
@given(extrinsic=st.booleans(), a1=angle, b1=unit, c1=angle, a2=angle, b2=unit, c2=angle)
@settings(max_examples=8)
def test_set_two_map_leaves_the_paths_unchanged(sequence, extrinsic, a1, b1, c1, a2, b2, c2):
    # 2A2B is 1A1B written with the other sets, 2A1B is 1A2B: rows equal, except where an
    # angle difference is exactly 0 or pi (there the short/long rules pick a direction).
    start = regular_angles(sequence, a1, b1, c1)
    goal = regular_angles(sequence, a2, b2, c2)
    assume(away_from_jumps(hand_sets(start, sequence), hand_sets(goal, sequence)))
    c = compare(euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic), sequence,
                samples=12, extrinsic=extrinsic)
    table = c.table
    np.testing.assert_allclose(table[3], table[0], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(table[2], table[1], rtol=1e-9, atol=1e-12)


@given(sequence=st.sampled_from(SEQUENCES), extrinsic=st.booleans(), a1=angle, b1=angle,
       c1=angle, a2=angle, b2=angle, c2=angle, norm=st.sampled_from(so3_interp.NORMS))
@settings(max_examples=30)
def test_best_is_the_first_smallest(sequence, extrinsic, a1, b1, c1, a2, b2, c2, norm):
    ra = euler([a1, b1, c1], sequence, extrinsic)
    rb = euler([a2, b2, c2], sequence, extrinsic)
    c = compare(ra, rb, sequence, samples=10, norm=norm, extrinsic=extrinsic)
    totals = np.array([candidate.total for candidate in c.candidates])
    best = c.best
    tie = 1e-9 * max(1.0, totals.min())
    assert np.all(best.total <= totals + tie)
    # Ties (relative 1e-9) go to the first in table order.
    first = int(np.flatnonzero(totals <= totals.min() + tie)[0])
    assert best is c.candidates[first]
    assert best.total == pytest.approx(totals.min(), rel=1e-9, abs=1e-12)


@given(sequence=st.sampled_from(SEQUENCES), extrinsic=st.booleans(), a1=angle, b1=angle,
       c1=angle, a2=angle, b2=angle, c2=angle)
@settings(max_examples=15)
def test_every_candidate_joins_the_boundaries(sequence, extrinsic, a1, b1, c1, a2, b2, c2):
    ra = euler([a1, b1, c1], sequence, extrinsic)
    rb = euler([a2, b2, c2], sequence, extrinsic)
    # Without a lock tolerance every boundary is joined exactly, even 1e-9 from a lock.
    c = compare(ra, rb, sequence, samples=5, extrinsic=extrinsic, lock_tolerance=0.0)
    assert len(c.candidates) == 32
    for candidate in c.candidates:
        _, matrices = c.path(candidate)
        np.testing.assert_allclose(matrices[0], ra, atol=1e-12)
        np.testing.assert_allclose(matrices[-1], rb, atol=1e-12)
        assert candidate.distances[0] == pytest.approx(0.0, abs=1e-12)
        assert candidate.distances[-1] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize('sequence', SEQUENCES)
@pytest.mark.parametrize('extrinsic', [False, True])
@pytest.mark.parametrize('moved', [0, 2])
def test_moving_one_outer_angle_follows_the_geodesic(sequence, extrinsic, moved):
    # Changing only the first or the third angle is a rotation about a body (or fixed)
    # axis, composed on one side: exactly the geodesic.  So 1A1B SSS has D = 0, and wins.
    start = regular_angles(sequence, 0.4, 0.37, 1.1)
    goal = start.copy()
    goal[moved] += 1.3
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    c = compare(ra, rb, sequence, samples=20, extrinsic=extrinsic)
    assert c.select('1A1B', 'SSS').total < 1e-12
    assert c.best.label == '1A1B SSS'
    assert c.table[3, 0] < 1e-12


def test_two_samples_only_see_the_boundaries():
    ra, rb = thesis_boundaries()
    c = compare(ra, rb, 'ZXY', samples=2)
    np.testing.assert_array_equal(c.t, [0.0, 1.0])
    assert np.all(c.table < 1e-12)


# --- the other parameterizations ---------------------------------------------------------

component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
rotations = st.tuples(component, component, component, component).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(Rotation.from_quat)


@given(start=rotations, goal=rotations, norm=st.sampled_from(so3_interp.NORMS))
def test_geodesic_parameterization_has_zero_distance(start, goal, norm):
    c = compare(start.as_matrix(), goal.as_matrix(), 'geodesic', samples=9, norm=norm)
    assert c.table is None and c.start_sets is None
    assert len(c.candidates) == 1
    only = c.best
    assert only.label == '' and only.start is None
    assert only.distances.shape == (9,)
    assert only.total == pytest.approx(0.0, abs=1e-11)
    theta = (start.inv() * goal).magnitude()
    assert c.geodesic_angle == pytest.approx(theta, abs=1e-12)
    assert only.length == pytest.approx(theta, abs=1e-9)


@given(start=rotations, goal=rotations)
def test_rotation_vector_parameterization_matches_an_oracle(start, goal):
    assume(start.magnitude() < np.pi - 1e-6 and goal.magnitude() < np.pi - 1e-6)
    assume((start.inv() * goal).magnitude() < np.pi - 1e-6)
    ra, rb = start.as_matrix(), goal.as_matrix()
    t = np.arange(11) / 10.0
    va, vb = start.as_rotvec(), goal.as_rotvec()
    path = Rotation.from_rotvec(va + t[:, None] * (vb - va)).as_matrix()
    geodesic = Slerp([0, 1], Rotation.concatenate([start, goal]))(t).as_matrix()
    c = compare(ra, rb, 'rotation_vector', samples=11)
    np.testing.assert_allclose(c.best.distances, oracle_distances(path, geodesic), atol=1e-11)
    _, matrices = c.path(c.best)
    np.testing.assert_allclose(matrices, path, atol=1e-12)
    assert c.best.length == pytest.approx(oracle_length(path), abs=1e-9)


def test_rotation_vector_from_the_identity_is_the_geodesic():
    goal = Rotation.from_rotvec([0.5, -2.0, 1.0]).as_matrix()
    assert compare(np.eye(3), goal, 'rotation_vector').best.total < 1e-12


@given(start=rotations, goal=rotations)
def test_quaternion_parameterization_matches_an_nlerp_oracle(start, goal):
    theta = (start.inv() * goal).magnitude()
    assume(theta < np.pi - 1e-6)
    qa, qb = start.as_quat(), goal.as_quat()
    if np.dot(qa, qb) < 0:
        qb = -qb  # the shortest hemisphere
    t = np.arange(11) / 10.0
    q = qa + t[:, None] * (qb - qa)
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    assert np.all(np.sum(q[1:] * q[:-1], axis=-1) > 0)
    path = Rotation.from_quat(q).as_matrix()
    geodesic = Slerp([0, 1], Rotation.concatenate([start, goal]))(t).as_matrix()
    c = compare(start.as_matrix(), goal.as_matrix(), 'quaternion', samples=11)
    np.testing.assert_allclose(c.best.distances, oracle_distances(path, geodesic), atol=1e-11)
    # nlerp stays on the geodesic arc: the halfway sample is on it and the length is theta.
    assert c.best.distances[5] == pytest.approx(0.0, abs=1e-12)
    assert c.best.length == pytest.approx(theta, abs=1e-9)


# --- gimbal-locked boundaries ------------------------------------------------------------

LOCKED = [('ZYZ', False, 0.0), ('ZYZ', True, np.pi), ('XZX', False, np.pi),
          ('XYX', True, 0.0), ('XYZ', False, np.pi / 2), ('ZYX', True, -np.pi / 2),
          ('YXZ', False, -np.pi / 2), ('ZXY', True, np.pi / 2)]


def locked_case(sequence, extrinsic, middle, goal_locked=False):
    locked = np.array([0.9, middle, 2.3])
    other = regular_angles(sequence, 4.1, 0.62, 5.2)
    if goal_locked:
        return other, locked
    return locked, other


def family_plain_members(locked, sequence, extrinsic):
    """
    Return members of the locked boundary's family that a plain inverse would give.

    (k, middle, 0), the third angle 0, and (0, middle, sign k), the first angle 0 (the
    README's plain inverse for extrinsic), each with its set-2 image.
    """
    sign = hand_sign(sequence, extrinsic, locked[1])
    k = locked[0] + sign * locked[2]
    return np.concatenate([hand_sets(np.array([k, locked[1], 0.0]), sequence),
                           hand_sets(np.array([0.0, locked[1], sign * k]), sequence)])


@pytest.mark.parametrize('sequence, extrinsic, middle', LOCKED)
def test_locked_start(sequence, extrinsic, middle):
    start, goal = locked_case(sequence, extrinsic, middle)
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    samples = 16
    c = compare(ra, rb, sequence, samples=samples, extrinsic=extrinsic)
    assert bool(c.start_lock.singular) and not bool(c.goal_lock.singular)
    table = c.table
    # A locked start has one family, not two sets: rows 1X and 2X coincide.
    np.testing.assert_allclose(table[2], table[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(table[3], table[1], rtol=1e-12, atol=1e-12)
    plain = family_plain_members(start, sequence, extrinsic)
    sets_b = hand_sets(goal, sequence)
    for candidate in c.candidates:
        _, matrices = c.path(candidate)
        np.testing.assert_allclose(matrices[0], ra, atol=1e-12)
        np.testing.assert_allclose(matrices[-1], rb, atol=1e-12)
        goal_set = sets_b[int(candidate.transition[2]) - 1]
        for member in plain:
            bound = oracle_total(ra, rb, member, goal_set, candidate.combination, sequence,
                                 extrinsic, samples)
            assert candidate.total <= bound + 1e-9, (candidate.label, candidate.total, bound)
    best = c.best
    _, matrices = c.path(best)
    np.testing.assert_allclose(matrices[0], ra, atol=1e-12)
    np.testing.assert_allclose(matrices[-1], rb, atol=1e-12)


@pytest.mark.parametrize('sequence, extrinsic, middle', LOCKED[::2])
def test_locked_goal(sequence, extrinsic, middle):
    start, goal = locked_case(sequence, extrinsic, middle, goal_locked=True)
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    samples = 16
    c = compare(ra, rb, sequence, samples=samples, extrinsic=extrinsic)
    assert not bool(c.start_lock.singular) and bool(c.goal_lock.singular)
    table = c.table
    np.testing.assert_allclose(table[1], table[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(table[3], table[2], rtol=1e-12, atol=1e-12)
    plain = family_plain_members(goal, sequence, extrinsic)
    sets_a = hand_sets(start, sequence)
    for candidate in c.candidates:
        _, matrices = c.path(candidate)
        np.testing.assert_allclose(matrices[0], ra, atol=1e-12)
        np.testing.assert_allclose(matrices[-1], rb, atol=1e-12)
        start_set = sets_a[int(candidate.transition[0]) - 1]
        for member in plain:
            bound = oracle_total(ra, rb, start_set, member, candidate.combination, sequence,
                                 extrinsic, samples)
            assert candidate.total <= bound + 1e-9, (candidate.label, candidate.total, bound)


@pytest.mark.parametrize('sequence, extrinsic', [('ZYZ', False), ('XYZ', True)])
def test_both_ends_locked(sequence, extrinsic):
    middles = (0.0, np.pi) if sequence in ABA else (np.pi / 2, -np.pi / 2)
    start = np.array([0.9, middles[0], 2.3])
    goal = np.array([4.0, middles[1], 1.0])
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    c = compare(ra, rb, sequence, samples=8, extrinsic=extrinsic)
    assert bool(c.start_lock.singular) and bool(c.goal_lock.singular)
    table = c.table
    for row in table[1:]:
        np.testing.assert_allclose(row, table[0], rtol=1e-12, atol=1e-12)
    plain_a = family_plain_members(start, sequence, extrinsic)
    plain_b = family_plain_members(goal, sequence, extrinsic)
    for candidate in c.candidates[:8]:
        _, matrices = c.path(candidate)
        np.testing.assert_allclose(matrices[0], ra, atol=1e-12)
        np.testing.assert_allclose(matrices[-1], rb, atol=1e-12)
        bound = oracle_total(ra, rb, plain_a[0], plain_b[0], candidate.combination, sequence,
                             extrinsic, 8)
        assert candidate.total <= bound + 1e-9


@pytest.mark.parametrize('offset', [1e-14, -1e-13, 7e-13, 1e-9])
@pytest.mark.parametrize('sequence, extrinsic, middle', LOCKED[:4])
def test_near_locked_start_paths_still_start_at_the_boundary(sequence, extrinsic, middle,
                                                             offset):
    start = np.array([0.9, middle + offset, 2.3])
    goal = regular_angles(sequence, 4.1, 0.62, 5.2)
    ra, rb = euler(start, sequence, extrinsic), euler(goal, sequence, extrinsic)
    c = compare(ra, rb, sequence, samples=6, extrinsic=extrinsic, lock_tolerance=0.0)
    worst = max(np.abs(c.path(candidate)[1][0] - ra).max() for candidate in c.candidates)
    assert worst <= 1e-12, f'a path starts {worst:.3g} away from the start matrix'


# --- flags and bad input ----------------------------------------------------------------

@pytest.mark.parametrize('parameterization', ['geodesic', 'quaternion', 'ZYZ'])
def test_antipodal_boundaries_are_flagged(parameterization):
    ra = Rotation.from_rotvec([0.3, 0.2, -0.1])
    rb = ra * Rotation.from_rotvec(np.pi * np.array([0.0, 0.6, 0.8]))
    c = compare(ra.as_matrix(), rb.as_matrix(), parameterization, samples=7)
    assert c.antipodal
    assert c.geodesic_angle == pytest.approx(np.pi, abs=1e-12)
    reference = c.reference()
    np.testing.assert_allclose(reference[-1], rb.as_matrix(), atol=1e-12)
    # Either shortest path is fine, but it must be one of the two.
    t = c.t[:, None]
    plus = (ra * Rotation.from_rotvec(np.pi * t * [0.0, 0.6, 0.8])).as_matrix()
    minus = (ra * Rotation.from_rotvec(-np.pi * t * [0.0, 0.6, 0.8])).as_matrix()
    assert min(np.abs(reference - plus).max(), np.abs(reference - minus).max()) < 1e-12


def test_not_antipodal_just_below_pi():
    rb = Rotation.from_rotvec((np.pi - 1e-6) * np.array([1.0, 0.0, 0.0])).as_matrix()
    assert not compare(np.eye(3), rb, 'geodesic').antipodal


def test_public_compare():
    assert so3_interp.compare is compare
    assert so3_interp.PARAMETERIZATIONS == SEQUENCES + ('geodesic', 'rotation_vector',
                                                        'quaternion')


@pytest.mark.parametrize('kwargs, argument, value', [
    ({'parameterization': 'zyz'}, 'parameterization', "'zyz'"),
    ({'parameterization': 'slerp'}, 'parameterization', "'slerp'"),
    ({'parameterization': None}, 'parameterization', 'None'),
    ({'samples': 1}, 'samples', '1'),
    ({'samples': 0}, 'samples', '0'),
    ({'samples': -5}, 'samples', '-5'),
    ({'samples': 2.5}, 'samples', '2.5'),
    ({'samples': True}, 'samples', 'True'),
    ({'samples': '100'}, 'samples', "'100'"),
    ({'norm': 'nuc'}, 'norm', "'nuc'"),
    ({'norm': 1}, 'norm', '1'),
    ({'start': np.diag([1.0, 1.0, -1.0])}, 'start', '-1'),
    ({'goal': 2 * np.eye(3)}, 'goal', '2'),
    ({'start': np.full((3, 3), np.nan)}, 'start', 'nan'),
    ({'goal': np.eye(2)}, 'goal', '(2, 2)'),
    ({'start': np.stack([np.eye(3), np.eye(3)])}, 'start', '(2, 3, 3)'),
])
def test_bad_input_names_the_argument_and_value(kwargs, argument, value):
    arguments = {'start': np.eye(3), 'goal': np.eye(3), 'parameterization': 'ZYZ',
                 'samples': 10, 'norm': '1'}
    arguments.update(kwargs)
    with pytest.raises(ValueError) as info:
        compare(**arguments)
    message = str(info.value)
    assert argument in message
    assert value in message
