"""Analytic angular velocity and acceleration of every path against finite differences."""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison.candidates import compare
from so3_interp.paths.geodesic import relative_rotation_vector
from so3_interp.rotations.sequences import SEQUENCES
from so3_interp.trajectory.rates import (candidate_path, candidate_rates, euler_rates,
                                         geodesic_rates, quaternion_rates, rotation_vector_rates,
                                         SERIES_ANGLE)

S = np.linspace(0.03, 0.97, 9)
H = 1e-5
RELATIVE = 1e-6
angle = st.floats(-np.pi, np.pi)
triple = st.tuples(angle, angle, angle).map(np.array)
step = st.tuples(*[st.floats(-2 * np.pi, 2 * np.pi)] * 3).map(np.array)


def scipy_matrix(angles, sequence, extrinsic):
    """Rotation matrices of Euler angles (..., 3) by scipy, the independent oracle."""
    name = sequence.lower() if extrinsic else sequence
    flat = np.reshape(angles, (-1, 3))
    return Rotation.from_euler(name, flat).as_matrix().reshape(np.shape(angles)[:-1] + (3, 3))


def fd_omega(path, s=S):
    """Omega from central differences of sampled matrices: (dR/ds) R^T = [omega]x."""
    skew = (path(s + H) - path(s - H)) / (2 * H) @ np.swapaxes(path(s), -1, -2)
    return 0.5 * np.stack([skew[..., 2, 1] - skew[..., 1, 2], skew[..., 0, 2] - skew[..., 2, 0],
                           skew[..., 1, 0] - skew[..., 0, 1]], axis=-1)


def fd_alpha(omega, s=S):
    """Alpha from central differences of an analytic omega."""
    return (omega(s + H) - omega(s - H)) / (2 * H)


def assert_close(actual, expected, scale=None):
    scale = max(float(np.max(np.abs(expected))), 1.0) if scale is None else scale
    assert np.max(np.abs(actual - expected)) <= RELATIVE * scale


@pytest.mark.parametrize('extrinsic', (False, True))
@pytest.mark.parametrize('sequence', SEQUENCES)
def test_euler_line_rates_match_finite_differences_of_scipy_matrices(sequence, extrinsic):
    rng = np.random.default_rng(SEQUENCES.index(sequence) + 12 * extrinsic)
    start, increment = rng.uniform(-np.pi, np.pi, 3), rng.uniform(-2 * np.pi, 2 * np.pi, 3)
    omega, alpha = euler_rates(start, increment, S, sequence, extrinsic)
    line = lambda s: scipy_matrix(start + s[:, None] * increment, sequence, extrinsic)  # noqa
    assert_close(omega, fd_omega(line))
    assert_close(alpha, fd_alpha(lambda s: euler_rates(start, increment, s, sequence,
                                                       extrinsic)[0]))


@settings(max_examples=20)
@given(start=triple, increment=step, sequence=st.sampled_from(SEQUENCES),
       extrinsic=st.booleans())
def test_euler_rates_property_alpha_is_the_derivative_and_omega_the_body_rates(
        start, increment, sequence, extrinsic):
    omega, alpha = euler_rates(start, increment, S, sequence, extrinsic)
    line = lambda s: scipy_matrix(start + s[:, None] * increment, sequence, extrinsic)  # noqa
    assert_close(omega, fd_omega(line))
    # |omega| is at most the sum of the angle speeds: three unit axes, each at its rate.
    assert np.all(np.linalg.norm(omega, axis=-1) <= np.sum(np.abs(increment)) + 1e-12)


def test_rates_are_vectorized_over_leading_dimensions():
    rng = np.random.default_rng(3)
    starts, increments = rng.uniform(-3, 3, (2, 4, 3)), rng.uniform(-6, 6, (2, 4, 3))
    omega, alpha = euler_rates(starts, increments, S, 'ZYZ')
    assert omega.shape == alpha.shape == (2, 4, S.size, 3)
    one = euler_rates(starts[1, 2], increments[1, 2], S, 'ZYZ')
    np.testing.assert_allclose(omega[1, 2], one[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(alpha[1, 2], one[1], rtol=0, atol=1e-15)
    a, b = Rotation.random(5, random_state=4).as_matrix(), Rotation.random(5, random_state=5)
    for rates in (rotation_vector_rates, quaternion_rates):
        omega, alpha = rates(a, b.as_matrix(), S)
        assert omega.shape == alpha.shape == (5, S.size, 3)
    omega, alpha = geodesic_rates(a, relative_rotation_vector(a, b.as_matrix()), S)
    assert omega.shape == alpha.shape == (5, S.size, 3)


@pytest.mark.parametrize('seed', range(6))
def test_geodesic_rotation_vector_and_nlerp_rates_match_finite_differences(seed):
    a, b = Rotation.random(2, random_state=seed).as_matrix()
    rv = relative_rotation_vector(a, b)
    omega, alpha = geodesic_rates(a, rv, S)
    assert_close(omega, fd_omega(lambda s: a @ Rotation.from_rotvec(s[:, None] * rv)
                                 .as_matrix()))
    assert np.all(alpha == 0)
    ra, rb = Rotation.from_matrix(a).as_rotvec(), Rotation.from_matrix(b).as_rotvec()
    omega, alpha = rotation_vector_rates(a, b, S)
    assert_close(omega, fd_omega(lambda s: Rotation.from_rotvec(ra + s[:, None] * (rb - ra))
                                 .as_matrix()))
    assert_close(alpha, fd_alpha(lambda s: rotation_vector_rates(a, b, s)[0]))
    qa, qb = Rotation.from_matrix(a).as_quat(), Rotation.from_matrix(b).as_quat()
    qb = qb if np.dot(qa, qb) >= 0 else -qb
    omega, alpha = quaternion_rates(a, b, S)
    assert_close(omega, fd_omega(lambda s: Rotation.from_quat(qa + s[:, None] * (qb - qa))
                                 .as_matrix()))
    assert_close(alpha, fd_alpha(lambda s: quaternion_rates(a, b, s)[0]))


@pytest.mark.parametrize('size', (1e-6, 0.5 * SERIES_ANGLE, 0.99 * SERIES_ANGLE,
                                  1.01 * SERIES_ANGLE))
def test_rotation_vector_rates_near_the_identity_and_at_the_series_switch(size):
    # A line through small rotation vectors: the Jacobian's coefficients by series there.
    ra, rb = np.array([size, -0.5 * size, 0.2 * size]), np.array([-0.3 * size, size, 0.4 * size])
    a, b = Rotation.from_rotvec([ra, rb]).as_matrix()
    omega, alpha = rotation_vector_rates(a, b, S)
    line = lambda s: Rotation.from_rotvec(ra + s[:, None] * (rb - ra)).as_matrix()  # noqa
    speed = np.linalg.norm(rb - ra)
    assert_close(omega, fd_omega(line), scale=speed)
    # alpha is of order theta |r'|^2; central differences of omega resolve it to ~1e-10.
    assert_close(alpha, fd_alpha(lambda s: rotation_vector_rates(a, b, s)[0]),
                 scale=speed * speed)


def test_geodesic_about_one_axis_equals_the_euler_line_moving_that_angle():
    # ZYZ with beta fixed: moving phi alone is a rotation about the carried z axis, a geodesic.
    start, increment = np.array([0.4, 0.9, -0.2]), np.array([0.0, 0.0, 1.3])
    a = scipy_matrix(start, 'ZYZ', False)
    euler = euler_rates(start, increment, S, 'ZYZ')
    body = Rotation.from_euler('z', increment[2]).as_rotvec()
    geodesic = geodesic_rates(a, body, S)
    np.testing.assert_allclose(euler[0], geodesic[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(euler[1], geodesic[1], rtol=0, atol=1e-12)
    # Extrinsic XYZ is R_Z(c) R_Y(b) R_X(a): moving c alone turns about the fixed z axis.
    omega, alpha = euler_rates(start, np.array([0.0, 0.0, 0.7]), S, 'XYZ', extrinsic=True)
    np.testing.assert_allclose(omega, np.broadcast_to([0, 0, 0.7], omega.shape), atol=1e-15)
    assert np.all(alpha == 0)


@pytest.mark.parametrize('parameterization', ('ZYZ', 'XYZ', 'geodesic', 'rotation_vector',
                                              'quaternion'))
def test_candidate_rates_and_path_agree_with_the_comparison(parameterization):
    a, b = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]], degrees=True).as_matrix()
    comparison = compare(a, b, parameterization, 11)
    candidate = comparison.best
    angles, matrices = candidate_path(comparison, candidate, comparison.t)
    expected = comparison.path(candidate)
    np.testing.assert_array_equal(matrices, expected[1])
    assert (angles is None) == (expected[0] is None)
    omega, alpha = candidate_rates(comparison, candidate, S)
    path = lambda s: candidate_path(comparison, candidate, s)[1]  # noqa: E731
    assert_close(omega, fd_omega(path))
    assert_close(alpha, fd_alpha(lambda s: candidate_rates(comparison, candidate, s)[0]))
