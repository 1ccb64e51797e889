"""
Euler/RPY angles: the forward map, both inverse solution sets, and gimbal lock.

Expectations come from scipy (upper-case names intrinsic, lower-case extrinsic), from the
thesis's own example (Section 4.1.2) and from hand derivations, never from the code under test.
"""

import zlib

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from oracles import thesis_elementary
import pytest
from scipy.spatial.transform import Rotation
import so3_interp
from so3_interp import euler_to_matrix, gimbal_family, gimbal_lock, matrix_to_euler

SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
ABA = {'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ'}
CYCLIC_ABC = {'XYZ', 'YZX', 'ZXY'}
TWO_PI = 2.0 * np.pi
CASES = [(seq, ext) for seq in SEQUENCES for ext in (False, True)]
# Away from gimbal lock: |sin b| (ABA) or |cos b| (ABC) at least about this.
MARGIN = 1e-3

wide = st.floats(-4 * np.pi, 4 * np.pi, allow_nan=False, allow_infinity=False)


def scipy_name(sequence, extrinsic):
    return sequence.lower() if extrinsic else sequence


def scipy_matrix(angles, sequence, extrinsic):
    return Rotation.from_euler(scipy_name(sequence, extrinsic), angles).as_matrix()


def wrap(angle):
    """Wrap into [-pi, pi): the circular difference when applied to a difference."""
    return np.remainder(np.asarray(angle) + np.pi, TWO_PI) - np.pi


def assert_same_angles(got, expected, atol=1e-12):
    """Assert equality modulo 2 pi, element by element."""
    diff = np.abs(wrap(np.asarray(got) - np.asarray(expected)))
    assert np.all(diff <= atol), f'angles differ by {diff.max():.3g} rad: {got} vs {expected}'


def set_two(angles, sequence):
    """Hand formula of the other solution: ABA (a+pi, -b, c+pi), ABC (a+pi, pi-b, c+pi)."""
    a, b, c = np.moveaxis(np.asarray(angles, dtype=float), -1, 0)
    middle = -b if sequence in ABA else np.pi - b
    return np.stack([a + np.pi, middle, c + np.pi], axis=-1)


def middle_in_principal_range(middle, sequence):
    """Check set 1's middle: ABA [0, pi]; ABC [-pi/2, pi/2] before normalizing."""
    middle = np.asarray(middle)
    if sequence in ABA:
        return np.all((middle >= 0.0) & (middle <= np.pi))
    return np.all(np.abs(wrap(middle)) <= np.pi / 2)


def composed(angles, sequence, extrinsic):
    """Compose brute force: intrinsic R_A(a) R_B(b) R_C(c), extrinsic R_C(c) R_B(b) R_A(a)."""
    factors = [thesis_elementary(axis, angle) for axis, angle in zip(sequence, angles)]
    if extrinsic:
        factors = factors[::-1]
    return factors[0] @ factors[1] @ factors[2]


def regular_middle(sequence, draw_unit, second_set=False):
    """Map a number in [0, 1] to a middle angle at least MARGIN inside set 1's (or 2's) range."""
    if sequence in ABA:
        low, high = MARGIN, np.pi - MARGIN
        shift = np.pi
    else:
        low, high = -np.pi / 2 + MARGIN, np.pi / 2 - MARGIN
        shift = np.pi
    return low + draw_unit * (high - low) + (shift if second_set else 0.0)


def lock_middles(sequence):
    return (0.0, np.pi) if sequence in ABA else (np.pi / 2, -np.pi / 2)


def hand_sign(sequence, extrinsic, middle):
    """
    Which combination is fixed at lock, derived by hand (see the comments in the tests).

    ABA: R_A(a) R_B(0) R_A(c) = R_A(a + c); R_B(pi) R_A(c) = R_A(-c) R_B(pi), so a - c at pi,
    for either composition order.  ABC intrinsic: R_B(+-pi/2) carries the C axis onto +-e A
    (+ for a cyclic order at +pi/2), extrinsic R_B carries the A axis onto -+e C: the sign flips.
    """
    if sequence in ABA:
        return 1.0 if np.cos(middle) > 0 else -1.0
    cyclic = 1.0 if sequence in CYCLIC_ABC else -1.0
    sign = cyclic * np.sign(np.sin(middle))
    return -sign if extrinsic else sign


# --- forward map ------------------------------------------------------------------------

@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, b=wide, c=wide)
@settings(max_examples=15)
def test_euler_to_matrix_matches_scipy_and_brute_composition(sequence, extrinsic, a, b, c):
    got = euler_to_matrix([a, b, c], sequence, extrinsic)
    assert got.shape == (3, 3)
    np.testing.assert_allclose(got, scipy_matrix([a, b, c], sequence, extrinsic), atol=1e-14)
    np.testing.assert_allclose(got, composed([a, b, c], sequence, extrinsic), atol=1e-14)


def test_euler_to_matrix_default_is_intrinsic():
    angles = [0.3, -1.2, 2.2]
    np.testing.assert_allclose(euler_to_matrix(angles, 'ZYX'),
                               scipy_matrix(angles, 'ZYX', False), atol=1e-15)
    assert not np.allclose(euler_to_matrix(angles, 'ZYX'), scipy_matrix(angles, 'ZYX', True))


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_extrinsic_is_the_reversed_intrinsic_product(sequence):
    # R_C(c) R_B(b) R_A(a) read as the intrinsic sequence C-B-A with angles (c, b, a).
    angles = np.array([[0.4, 1.3, -2.1], [5.0, 0.2, 3.3]])
    np.testing.assert_allclose(euler_to_matrix(angles, sequence, extrinsic=True),
                               euler_to_matrix(angles[:, ::-1], sequence[::-1]), atol=1e-15)


def test_thesis_example_matrices_match_the_printed_ones():
    # Thesis 4.1.2, printed to four decimals.
    printed_a = [[-0.2795, -0.6941, 0.6634], [0.9237, -0.0058, 0.3830],
                 [-0.2620, 0.7198, 0.6428]]
    printed_b = [[-0.9769, 0.1285, 0.1710], [0.1955, 0.8608, 0.4698],
                 [-0.0868, 0.4924, -0.8660]]
    got_a = euler_to_matrix(np.radians([30, 50, 70]), 'ZYZ')
    got_b = euler_to_matrix(np.radians([70, 150, 80]), 'ZYZ')
    np.testing.assert_allclose(got_a, printed_a, atol=5e-5)
    np.testing.assert_allclose(got_b, printed_b, atol=5e-5)


@pytest.mark.parametrize('shape', [(), (1,), (5,), (2, 4), (2, 1, 3)])
def test_shapes_are_vectorized(shape):
    rng = np.random.default_rng(7)
    angles = rng.uniform(-4, 4, shape + (3,))
    matrices = euler_to_matrix(angles, 'YXY', extrinsic=True)
    assert matrices.shape == shape + (3, 3)
    flat = angles.reshape(-1, 3)
    np.testing.assert_allclose(matrices.reshape(-1, 3, 3),
                               scipy_matrix(flat, 'YXY', True), atol=1e-14)
    sets = matrix_to_euler(matrices, 'YXY', extrinsic=True)
    assert sets.shape == shape + (2, 3)
    lock = gimbal_lock(matrices, 'YXY', extrinsic=True)
    assert lock.singular.shape == shape
    assert lock.invariant.shape == shape


def test_public_api_exports_the_euler_functions():
    assert so3_interp.euler_to_matrix is euler_to_matrix
    assert so3_interp.matrix_to_euler is matrix_to_euler
    assert so3_interp.gimbal_lock is gimbal_lock
    assert so3_interp.gimbal_family is gimbal_family


# --- inverse: both solution sets ---------------------------------------------------------

@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, b=wide, c=wide)
@settings(max_examples=15)
def test_both_sets_round_trip_anywhere(sequence, extrinsic, a, b, c):
    matrix = scipy_matrix([a, b, c], sequence, extrinsic)
    sets = matrix_to_euler(matrix, sequence, extrinsic)
    assert sets.shape == (2, 3)
    assert np.all((sets >= 0.0) & (sets < TWO_PI))
    for solution in sets:
        np.testing.assert_allclose(scipy_matrix(solution, sequence, extrinsic), matrix,
                                   atol=1e-12)
        np.testing.assert_allclose(composed(solution, sequence, extrinsic), matrix, atol=1e-12)
    assert_same_angles(sets[1], set_two(sets[0], sequence))


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, b=wide, c=wide)
@settings(max_examples=15)
def test_set_one_has_the_middle_angle_in_its_principal_range(sequence, extrinsic, a, b, c):
    sets = matrix_to_euler(scipy_matrix([a, b, c], sequence, extrinsic), sequence, extrinsic)
    assert middle_in_principal_range(sets[0, 1], sequence), sets


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, unit=st.floats(0.0, 1.0), c=wide)
@settings(max_examples=15)
def test_angles_are_recovered_away_from_gimbal_lock(sequence, extrinsic, a, unit, c):
    angles = np.array([a, regular_middle(sequence, unit), c])
    sets = matrix_to_euler(scipy_matrix(angles, sequence, extrinsic), sequence, extrinsic)
    assert_same_angles(sets[0], angles, atol=1e-12)
    assert_same_angles(sets[1], set_two(angles, sequence), atol=1e-12)
    assert not gimbal_lock(scipy_matrix(angles, sequence, extrinsic), sequence,
                           extrinsic).singular


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, unit=st.floats(0.0, 1.0), c=wide)
@settings(max_examples=15)
def test_angles_with_the_other_middle_come_back_as_set_two(sequence, extrinsic, a, unit, c):
    angles = np.array([a, regular_middle(sequence, unit, second_set=True), c])
    sets = matrix_to_euler(scipy_matrix(angles, sequence, extrinsic), sequence, extrinsic)
    assert_same_angles(sets[1], angles, atol=1e-12)


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, unit=st.floats(0.0, 1.0), c=wide)
@settings(max_examples=15)
def test_set_one_agrees_with_scipy_as_euler(sequence, extrinsic, a, unit, c):
    angles = np.array([a, regular_middle(sequence, unit), c])
    rotation = Rotation.from_euler(scipy_name(sequence, extrinsic), angles)
    oracle = rotation.as_euler(scipy_name(sequence, extrinsic))
    sets = matrix_to_euler(rotation.as_matrix(), sequence, extrinsic)
    assert_same_angles(sets[0], oracle, atol=1e-12)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_extrinsic_inverse_is_the_reversed_intrinsic_inverse(sequence):
    angles = np.array([[0.4, 1.3, -2.1], [5.0, 0.2, 3.3], [1.0, 1.0, 1.0]])
    matrices = scipy_matrix(angles, sequence, True)
    np.testing.assert_allclose(matrix_to_euler(matrices, sequence, extrinsic=True),
                               matrix_to_euler(matrices, sequence[::-1])[..., ::-1], atol=1e-13)


def test_thesis_example_second_solution_sets():
    # Thesis 4.1.2 by hand: set 2 = (alpha + 180, 360 - beta, phi + 180) degrees.
    ra = scipy_matrix(np.radians([30, 50, 70]), 'ZYZ', False)
    rb = scipy_matrix(np.radians([70, 150, 80]), 'ZYZ', False)
    assert_same_angles(matrix_to_euler(ra, 'ZYZ'), np.radians([[30, 50, 70], [210, 310, 250]]))
    assert_same_angles(matrix_to_euler(rb, 'ZYZ'), np.radians([[70, 150, 80], [250, 210, 260]]))
    # Angles in [0, 2 pi): compare the plain values too (none is near the 0/360 seam).
    np.testing.assert_allclose(np.degrees(matrix_to_euler(rb, 'ZYZ')),
                               [[70, 150, 80], [250, 210, 260]], atol=1e-10)


def test_thesis_example_from_the_printed_four_decimal_matrices():
    printed_a = np.array([[-0.2795, -0.6941, 0.6634], [0.9237, -0.0058, 0.3830],
                          [-0.2620, 0.7198, 0.6428]])
    printed_b = np.array([[-0.9769, 0.1285, 0.1710], [0.1955, 0.8608, 0.4698],
                          [-0.0868, 0.4924, -0.8660]])
    # Four decimals are a rotation to within 1e-4, so project first (scipy, not the core).
    for printed, expected in ((printed_a, [[30, 50, 70], [210, 310, 250]]),
                              (printed_b, [[70, 150, 80], [250, 210, 260]])):
        rotation = Rotation.from_matrix(printed).as_matrix()
        assert_same_angles(matrix_to_euler(rotation, 'ZYZ'), np.radians(expected), atol=5e-4)


@pytest.mark.parametrize('sequence, expected', [
    ('ZYZ', [[0, 0, 0], [np.pi, 0, np.pi]]),
    ('XYX', [[0, 0, 0], [np.pi, 0, np.pi]]),
    ('XYZ', [[0, 0, 0], [np.pi, np.pi, np.pi]]),
    ('ZYX', [[0, 0, 0], [np.pi, np.pi, np.pi]]),
])
def test_identity_by_hand(sequence, expected):
    # ABA at the identity is locked (b = 0, third angle 0); ABC is regular with b = 0, and
    # R_A(pi) R_B(pi) R_C(pi) = I is its second set.
    got = matrix_to_euler(np.eye(3), sequence)
    assert_same_angles(got, expected, atol=1e-15)
    assert np.all(got < TWO_PI)


# --- gimbal lock ------------------------------------------------------------------------

LOCK_CASES = [(seq, ext, middle) for seq, ext in CASES for middle in lock_middles(seq)]


@pytest.mark.parametrize('sequence, extrinsic, middle', LOCK_CASES)
def test_hand_sign_table_is_confirmed_by_scipy(sequence, extrinsic, middle):
    # A check of this file's own oracle: moving a and c so that a + sign c stays fixed
    # leaves the matrix unchanged, moving them the other way does not.
    a, c, d = 0.7, -1.9, 0.45
    sign = hand_sign(sequence, extrinsic, middle)
    base = scipy_matrix([a, middle, c], sequence, extrinsic)
    kept = scipy_matrix([a + sign * d, middle, c - d], sequence, extrinsic)
    moved = scipy_matrix([a - sign * d, middle, c - d], sequence, extrinsic)
    np.testing.assert_allclose(kept, base, atol=1e-14)
    assert np.abs(moved - base).max() > 0.1


@pytest.mark.parametrize('sequence, extrinsic, middle', LOCK_CASES)
@given(a=wide, c=wide)
@settings(max_examples=8)
def test_exact_gimbal_lock(sequence, extrinsic, middle, a, c):
    matrix = scipy_matrix([a, middle, c], sequence, extrinsic)
    sign = hand_sign(sequence, extrinsic, middle)
    lock = gimbal_lock(matrix, sequence, extrinsic)
    assert bool(lock.singular)
    assert_same_angles(lock.middle, middle, atol=1e-12)
    assert 0.0 <= lock.middle < TWO_PI
    assert lock.sign == sign
    assert_same_angles(lock.invariant, a + sign * c, atol=1e-12)
    assert 0.0 <= lock.invariant < TWO_PI

    sets = matrix_to_euler(matrix, sequence, extrinsic)
    for solution in sets:
        # Every set is a member of the family and reproduces the matrix.
        assert_same_angles(solution[1], middle, atol=1e-12)
        assert_same_angles(solution[0] + sign * solution[2], a + sign * c, atol=1e-12)
        np.testing.assert_allclose(scipy_matrix(solution, sequence, extrinsic), matrix,
                                   atol=1e-12)
    # The plain inverse: the rightmost factor's angle is 0 (c intrinsic, a extrinsic).
    assert sets[0, 0 if extrinsic else 2] == 0.0
    assert middle_in_principal_range(sets[0, 1], sequence)


@pytest.mark.parametrize('sequence, extrinsic, middle', LOCK_CASES)
def test_gimbal_family_members_give_the_locked_matrix(sequence, extrinsic, middle):
    a, c = 2.1, -0.6
    matrix = scipy_matrix([a, middle, c], sequence, extrinsic)
    sign = hand_sign(sequence, extrinsic, middle)
    thirds = np.array([0.0, 0.5, np.pi, 4.0, -1.0, 13.0])
    members = gimbal_family(gimbal_lock(matrix, sequence, extrinsic), thirds)
    assert members.shape == (thirds.size, 3)
    assert np.all((members >= 0.0) & (members < TWO_PI))
    assert_same_angles(members[:, 2], thirds)
    assert_same_angles(members[:, 1], np.full(thirds.size, middle))
    assert_same_angles(members[:, 0], a + sign * c - sign * thirds)
    np.testing.assert_allclose(scipy_matrix(members, sequence, extrinsic),
                               np.broadcast_to(matrix, (thirds.size, 3, 3)), atol=1e-12)


def test_gimbal_lock_is_vectorized_and_mixed():
    angles = np.array([[0.3, 0.0, 0.5], [0.3, 1.0, 0.5], [1.0, np.pi, 2.5], [0.2, 2.0, 0.1]])
    matrices = scipy_matrix(angles, 'ZXZ', False)
    lock = gimbal_lock(matrices, 'ZXZ')
    np.testing.assert_array_equal(lock.singular, [True, False, True, False])
    assert lock.sign[0] == 1.0 and lock.sign[2] == -1.0
    assert_same_angles(lock.invariant[[0, 2]], [0.8, -1.5])
    assert_same_angles(lock.middle[[0, 2]], [0.0, np.pi])
    members = gimbal_family(lock, np.array([0.0, 1.0]))
    assert members.shape == (4, 2, 3)
    np.testing.assert_allclose(scipy_matrix(members[0], 'ZXZ', False),
                               np.broadcast_to(matrices[0], (2, 3, 3)), atol=1e-12)


def test_readme_example_of_gimbal_lock():
    lock = gimbal_lock(euler_to_matrix([0.3, 0.0, 0.5], 'ZYZ'), 'ZYZ')
    assert bool(lock.singular) and lock.sign == 1.0
    assert lock.middle == pytest.approx(0.0, abs=1e-15)
    assert lock.invariant == pytest.approx(0.8, abs=1e-15)


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, unit=st.floats(0.0, 1.0), c=wide)
@settings(max_examples=15)
def test_not_locked_away_from_lock(sequence, extrinsic, a, unit, c):
    matrix = scipy_matrix([a, regular_middle(sequence, unit), c], sequence, extrinsic)
    assert not bool(gimbal_lock(matrix, sequence, extrinsic).singular)


# --- near gimbal lock -------------------------------------------------------------------

OFFSETS = [s * m for m in (1e-14, 1e-13, 7e-13, 1e-12, 3e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7,
                           1e-6) for s in (1.0, -1.0)]


def near_lock_matrices(sequence, extrinsic, offset, count=25):
    rng = np.random.default_rng(zlib.crc32(f'{sequence} {extrinsic} {offset!r}'.encode()))
    out = []
    for middle in lock_middles(sequence):
        angles = np.column_stack([rng.uniform(-7, 7, count), np.full(count, middle + offset),
                                  rng.uniform(-7, 7, count)])
        out.append(scipy_matrix(angles, sequence, extrinsic))
    return np.concatenate(out)


@pytest.mark.parametrize('offset', OFFSETS)
def test_near_lock_both_sets_round_trip_to_1e_12(offset):
    worst = {}
    for sequence, extrinsic in CASES:
        matrices = near_lock_matrices(sequence, extrinsic, offset)
        sets = matrix_to_euler(matrices, sequence, extrinsic)
        for k in (0, 1):
            error = np.abs(scipy_matrix(sets[:, k], sequence, extrinsic) - matrices).max()
            if error > 1e-12:
                worst[(sequence, extrinsic, k + 1)] = error
    if worst:
        key = max(worst, key=worst.get)
        pytest.fail(f'matrix round trip above 1e-12 for {len(worst)} of 48 (sequence, extrinsic,'
                    f' set) at middle offset {offset:g}; worst {key}: {worst[key]:.3g}')


@pytest.mark.parametrize('offset', OFFSETS)
def test_near_lock_set_one_middle_in_principal_range(offset):
    bad = {}
    for sequence, extrinsic in CASES:
        sets = matrix_to_euler(near_lock_matrices(sequence, extrinsic, offset), sequence,
                               extrinsic)
        if not middle_in_principal_range(sets[:, 0, 1], sequence):
            bad[(sequence, extrinsic)] = float(sets[:, 0, 1].max())
    assert not bad, f'set 1 middle angle out of its principal range: {bad}'


@pytest.mark.parametrize('offset', OFFSETS)
def test_near_lock_middle_of_the_lock_is_close_to_the_lock_value(offset):
    for sequence, extrinsic in CASES:
        matrices = near_lock_matrices(sequence, extrinsic, offset)
        lock = gimbal_lock(matrices, sequence, extrinsic)
        middles = np.repeat(lock_middles(sequence), len(matrices) // 2)
        # Whether or not flagged, the reported middle of set 1 is within the offset.
        assert_same_angles(lock.middle, middles, atol=abs(offset) * (1 + 1e-6) + 1e-15)
        if abs(offset) > 1e-11:
            assert not np.any(lock.singular), (sequence, extrinsic)


@pytest.mark.parametrize('sequence, extrinsic', CASES)
@given(a=wide, c=wide, exponent=st.floats(-14.0, -6.0), negative=st.booleans(),
       upper=st.booleans())
@settings(max_examples=15)
def test_near_lock_round_trip_property(sequence, extrinsic, a, c, exponent, negative, upper):
    offset = (-1.0 if negative else 1.0) * 10.0 ** exponent
    middle = lock_middles(sequence)[1 if upper else 0] + offset
    matrix = scipy_matrix([a, middle, c], sequence, extrinsic)
    for solution in matrix_to_euler(matrix, sequence, extrinsic):
        np.testing.assert_allclose(scipy_matrix(solution, sequence, extrinsic), matrix,
                                   atol=1e-12)


# --- bad input --------------------------------------------------------------------------

@pytest.mark.parametrize('angles, word', [
    ([1.0, 2.0], 'shape'), ([[1.0, 2.0]], 'shape'), (np.zeros((3, 2)), 'shape'), (1.0, 'shape'),
    ([1.0, np.nan, 2.0], 'finite'), ([np.inf, 0.0, 0.0], 'finite'), ('abc', 'numeric'),
    ([1.0, 'x', 2.0], 'numeric'),
])
def test_euler_to_matrix_rejects_bad_angles(angles, word):
    with pytest.raises(ValueError) as info:
        euler_to_matrix(angles, 'ZYZ')
    assert 'angles' in str(info.value)
    assert word in str(info.value)


@pytest.mark.parametrize('function', [euler_to_matrix, matrix_to_euler, gimbal_lock])
@pytest.mark.parametrize('sequence', ['zyz', 'xyz', 'ZZY', 'XYZX', '', None, 'rpy'])
def test_unknown_sequences_are_rejected(function, sequence):
    argument = np.zeros(3) if function is euler_to_matrix else np.eye(3)
    with pytest.raises(ValueError) as info:
        function(argument, sequence)
    assert 'sequence' in str(info.value)
    assert repr(sequence) in str(info.value)


@pytest.mark.parametrize('function', [matrix_to_euler, gimbal_lock])
@pytest.mark.parametrize('matrix, word', [
    (np.eye(2), 'shape'), (np.ones(3), 'shape'), (np.ones((3, 4)), 'shape'),
    (np.full((3, 3), np.nan), 'finite'), (np.diag([1.0, -np.inf, 1.0]), 'finite'),
])
def test_inverse_rejects_bad_matrices(function, matrix, word):
    with pytest.raises(ValueError) as info:
        function(matrix, 'XYZ')
    assert 'matrix' in str(info.value)
    assert word in str(info.value)


@pytest.mark.parametrize('function', [matrix_to_euler, gimbal_lock])
@pytest.mark.parametrize('matrix', [np.diag([1.0, 1.0, -1.0]), 2.0 * np.eye(3)])
def test_inverse_rejects_non_rotation_matrices(function, matrix):
    # The issue: non-rotation matrices are bad input and raise ValueError naming the argument.
    with pytest.raises(ValueError, match='matrix'):
        function(matrix, 'ZYZ')
