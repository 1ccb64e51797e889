"""
The few-object paths of the rotations layer give the vectorized code's bits (issue 25).

A plan converts a handful of quaternions and matrices; those go through Python floats
(``FEW``, a single matrix, a single rotation vector), and the small helpers replace numpy's
wrappers.  Each must agree with the vectorized code, or with numpy, to the bit: downstream,
the sign of w at a half turn decides an axis, and an Euler line between ends equal to
rounding takes its long way by the sign of that rounding.  scipy is the independent oracle.
"""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.rotations.axis_angle import log_rotation
from so3_interp.rotations.matrices import largest_norm, vector_cross, vector_norm
from so3_interp.rotations.quaternions import (FEW, matrix_from_quaternion, normalize_quaternion,
                                              quaternion_from_rotation)


def awkward_quaternions(count: int, seed: int) -> np.ndarray:
    """Return quaternions of every scale, with exact zeros, half turns and the identity."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(count, 4)) * 10.0 ** rng.uniform(-6, 6, size=(count, 1))
    q[::7, 3] = 0.0  # half turns
    q[::11] = [0.0, 0.0, 0.0, 2.0]  # the identity, up to scale
    q[::13, rng.integers(0, 3)] = 0.0
    return q


def half_turns_and_more(count: int) -> np.ndarray:
    """Return rotation matrices: random, half turns (exact and near), near the identity."""
    rng = np.random.default_rng(3)
    axes = rng.normal(size=(count, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([rng.uniform(0, np.pi, count // 4), np.full(count // 4, np.pi),
                             np.pi - rng.uniform(0, 1e-7, count // 4),
                             rng.uniform(0, 1e-7, count - 3 * (count // 4))])
    diagonal = [np.diag(d) for d in ([1.0, -1, -1], [-1.0, 1, -1], [-1.0, -1, 1], [1.0, 1, 1])]
    return np.concatenate([Rotation.from_rotvec(axes * angles[:, None]).as_matrix(),
                           np.array(diagonal)])


def test_a_few_quaternions_normalize_and_convert_to_the_vectorized_bits():
    q = awkward_quaternions(4000, 1)
    units, matrices = normalize_quaternion(q), matrix_from_quaternion(q)  # vectorized
    for start in range(0, len(q), FEW):
        few = q[start:start + FEW]
        assert np.array_equal(normalize_quaternion(few), units[start:start + FEW])
        assert np.array_equal(matrix_from_quaternion(few), matrices[start:start + FEW])
    one = [matrix_from_quaternion(row) for row in q[:200]]
    assert np.array_equal(np.array(one), matrices[:200])
    assert np.allclose(matrices, Rotation.from_quat(q).as_matrix(), atol=1e-15)


def test_a_few_zero_quaternions_are_refused_naming_them_as_many_are():
    pair = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
    for zero in (np.zeros(4), np.array([1e-13, 0.0, 0.0, 0.0]), pair):
        with pytest.raises(ValueError, match='goal quaternion has zero length'):
            normalize_quaternion(zero, 'goal quaternion')
    with pytest.raises(ValueError, match='goal quaternion has zero length'):
        normalize_quaternion(np.zeros((FEW + 1, 4)), 'goal quaternion')


def test_one_matrix_converts_to_the_vectorized_bits_at_half_turns_too():
    matrices = half_turns_and_more(4000)
    vectorized = quaternion_from_rotation(matrices)
    assert np.array_equal(np.array([quaternion_from_rotation(m) for m in matrices]), vectorized)
    assert np.all(vectorized[:, 3] >= 0.0)
    oracle = Rotation.from_matrix(matrices).as_quat()
    assert np.all(np.minimum(np.abs(vectorized - oracle).max(axis=1),
                             np.abs(vectorized + oracle).max(axis=1)) < 1e-15)


def test_one_rotation_vector_is_the_vectorized_bits_at_half_turns_too():
    matrices = half_turns_and_more(4000)
    vectorized = log_rotation(matrices)
    assert np.array_equal(np.array([log_rotation(m) for m in matrices]), vectorized)
    assert np.all(np.linalg.norm(vectorized, axis=1) <= np.pi)
    regular = np.linalg.norm(vectorized, axis=1) < np.pi - 1e-6  # the oracle's axis is its own
    assert np.allclose(vectorized[regular],
                       Rotation.from_matrix(matrices[regular]).as_rotvec(), atol=1e-14)


vectors = st.lists(st.floats(-1e150, 1e150), min_size=3, max_size=3).map(np.array)


@given(st.lists(vectors, min_size=1, max_size=5), st.lists(vectors, min_size=1, max_size=5))
def test_vector_norm_largest_norm_and_cross_are_numpys_to_the_bit(first, second):
    a, b = np.array(first), np.array(second[:1] * len(first))
    assert np.array_equal(vector_norm(a), np.linalg.norm(a, axis=-1))
    assert np.array_equal(vector_norm(a, keepdims=True),
                          np.linalg.norm(a, axis=-1, keepdims=True))
    assert largest_norm(a) == float(np.max(np.linalg.norm(a, axis=-1)))
    assert np.array_equal(vector_cross(a, b), np.cross(a, b))
    assert np.array_equal(vector_cross(a[:, None, :], b[None]), np.cross(a[:, None, :], b[None]))
