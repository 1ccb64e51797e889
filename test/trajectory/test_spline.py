"""The C2 rotation spline: waypoints, continuity, finite differences and scipy as the oracle."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipySpline
from so3_interp.trajectory import spline
from so3_interp.trajectory.spline import RotationSpline

#: Central-difference step (s): truncation (h^2 / 6) |R'''| and rounding eps / h leave the
#: differences within 5e-9 of the rates (measured 4.2e-9 over this file's waypoints).
H = 1e-5
#: Against scipy iterated to convergence, both solutions converged: measured at most 5e-15
#: for rotations, 1.4e-15 for omega and 1.6e-14 for alpha (relative) over this file's
#: waypoints, the rounding of two different solvers (Newton and cyclic reduction here, a
#: fixed point and solve_banded there) through the knot equations.  60 times the worst.
SCIPY_BOUND = 1e-12


class ConvergedScipySpline(ScipySpline):
    """scipy's spline with its fixed point iterated until it stops moving (not 10 at 1e-9)."""

    MAX_ITER = 1000
    TOL = 1e-15


def haar(count: int, seed: int) -> np.ndarray:
    """Return ``count`` Haar-random rotation matrices (scipy's, independent of the package)."""
    return Rotation.random(count, random_state=seed).as_matrix()


def uneven_times(count: int, seed: int) -> np.ndarray:
    """Return knot times from 0 with spacings drawn in [0.3, 2] s."""
    steps = np.random.default_rng(seed).uniform(0.3, 2.0, count - 1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def half_turns(count: int, seed: int) -> np.ndarray:
    """Return rotations whose neighbours are pi - 1e-6 apart about random axes (body frame)."""
    axes = np.random.default_rng(seed).normal(size=(count - 1, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    steps = Rotation.from_rotvec((np.pi - 1e-6) * axes).as_matrix()
    matrices = [np.eye(3)]
    for step in steps:
        matrices.append(matrices[-1] @ step)
    return np.array(matrices)


def repeated(count: int, seed: int) -> np.ndarray:
    """Return Haar-random rotations with waypoint 1 repeated as waypoint 2."""
    matrices = haar(count, seed)
    matrices[2] = matrices[1]
    return matrices


#: (name, times, matrices): K = 2, unit and uneven spacing, a repeated waypoint, near half
#: turns between all neighbours, and K = 100 (cyclic reduction above DENSE_BLOCKS rows).
CASES = [
    ('one segment', np.array([0.0, 1.5]), haar(2, 1)),
    ('unit spacing', np.arange(6.0), haar(6, 2)),
    ('uneven spacing', uneven_times(7, 3), haar(7, 3)),
    ('ten to one spacing', np.array([0.0, 0.2, 2.2, 2.4, 4.4]), haar(5, 4)),
    ('repeated waypoint', uneven_times(6, 5), repeated(6, 5)),
    ('half turns', uneven_times(6, 6), half_turns(6, 6)),
    ('K = 100', uneven_times(100, 7), haar(100, 7)),
]
IDS = [case[0] for case in CASES]


def interior_samples(times: np.ndarray, per_segment: int = 7) -> np.ndarray:
    """Return sample times inside every segment, at least 2 H from its knots."""
    u = np.linspace(0.05, 0.95, per_segment)
    return (times[:-1, None] + u * np.diff(times)[:, None]).ravel()


def skew_vector(m: np.ndarray) -> np.ndarray:
    """Return the vector of the skew part of matrices (..., 3, 3)."""
    return 0.5 * np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0],
                           m[..., 1, 0] - m[..., 0, 1]], axis=-1)


def scipy_fixed_frame(reference, t: np.ndarray):
    """Return scipy's matrices, and its rates turned into the fixed frame (R times its own)."""
    matrices = reference(t).as_matrix()
    return (matrices, np.einsum('nij,nj->ni', matrices, reference(t, 1)),
            np.einsum('nij,nj->ni', matrices, reference(t, 2)))


def relative(actual: np.ndarray, expected: np.ndarray) -> float:
    """Return the largest difference over the largest |expected| (1 if that is below 1)."""
    return float(np.max(np.abs(actual - expected))) / max(float(np.max(np.abs(expected))), 1.0)


def check_waypoints(times, matrices):
    spline_ = RotationSpline(times, matrices)
    assert np.max(np.abs(spline_(times)[0] - matrices)) <= 1e-12


def check_continuity(times, matrices):
    spline_ = RotationSpline(times, matrices)
    inner = times[1:-1]
    # Just left of each knot the piece that ends there; at the knot the one that starts there.
    left, right = spline_(np.nextafter(inner, -np.inf)), spline_(inner)
    for k in (1, 2):
        scale = max(float(np.max(np.linalg.norm(right[k], axis=-1), initial=0.0)), 1.0)
        assert np.all(np.linalg.norm(left[k] - right[k], axis=-1) <= 1e-9 * scale)
    np.testing.assert_allclose(spline_(times)[1], spline_.knot_angular_velocities, rtol=0,
                               atol=1e-12 * max(np.max(np.abs(right[1]), initial=0.0), 1.0))


def check_finite_differences(times, matrices):
    spline_ = RotationSpline(times, matrices)
    t = interior_samples(times)
    matrix, omega, alpha = spline_(t)
    # dR/dt R^T = [omega]x; the difference quotient's skew part, as its symmetric part is
    # O(h^2).
    quotient = (spline_(t + H)[0] - spline_(t - H)[0]) / (2 * H)
    assert relative(omega, skew_vector(quotient @ np.swapaxes(matrix, -1, -2))) <= 1e-6
    assert relative(alpha, (spline_(t + H)[1] - spline_(t - H)[1]) / (2 * H)) <= 1e-6


def check_scipy(times, matrices):
    spline_ = RotationSpline(times, matrices)
    t = np.concatenate([times, interior_samples(times)])
    ours = spline_(t)
    theirs = scipy_fixed_frame(ConvergedScipySpline(times, Rotation.from_matrix(matrices)), t)
    assert np.max(np.abs(ours[0] - theirs[0])) <= SCIPY_BOUND
    for mine, other in zip(ours[1:], theirs[1:]):
        assert relative(mine, other) <= SCIPY_BOUND


@pytest.mark.parametrize('times, matrices', [case[1:] for case in CASES], ids=IDS)
def test_passes_through_every_waypoint_at_its_knot_time(times, matrices):
    check_waypoints(times, matrices)


@pytest.mark.parametrize('times, matrices', [case[1:] for case in CASES], ids=IDS)
def test_omega_and_alpha_are_continuous_across_every_interior_knot(times, matrices):
    check_continuity(times, matrices)


@pytest.mark.parametrize('times, matrices', [case[1:] for case in CASES], ids=IDS)
def test_rates_match_central_differences_of_the_sampled_rotations(times, matrices):
    check_finite_differences(times, matrices)


@pytest.mark.parametrize('times, matrices', [case[1:] for case in CASES], ids=IDS)
def test_agrees_with_scipy_iterated_to_convergence(times, matrices):
    check_scipy(times, matrices)


@given(count=st.integers(2, 8), seed=st.integers(0, 2**32 - 1),
       spacing=st.lists(st.floats(0.3, 3.0), min_size=7, max_size=7))
def test_property_haar_random_waypoints(count, seed, spacing):
    times = np.concatenate([[0.0], np.cumsum(spacing[:count - 1])])
    matrices = haar(count, seed)
    check_waypoints(times, matrices)
    check_continuity(times, matrices)
    check_finite_differences(times, matrices)
    check_scipy(times, matrices)


def test_scipy_rates_are_body_frame_and_ours_fixed_frame():
    # The frame of scipy's rates, from central differences of scipy's own rotations.
    times, matrices = uneven_times(5, 8), haar(5, 8)
    reference = ScipySpline(times, Rotation.from_matrix(matrices))
    t = interior_samples(times)
    matrix = reference(t).as_matrix()
    quotient = (reference(t + H).as_matrix() - reference(t - H).as_matrix()) / (2 * H)
    transposed = np.swapaxes(matrix, -1, -2)
    body, fixed = skew_vector(transposed @ quotient), skew_vector(quotient @ transposed)
    assert relative(reference(t, 1), body) <= 1e-6
    assert relative(reference(t, 1), fixed) > 1e-2
    omega = RotationSpline(times, matrices)(t)[1]
    assert relative(omega, fixed) <= 1e-6


def test_end_rates_are_those_of_the_first_and_last_geodesic():
    # scipy's end conditions: the end knots turn at their segment's mean rate.
    times, matrices = uneven_times(6, 9), haar(6, 9)
    rates = RotationSpline(times, matrices).knot_angular_velocities
    for knot, (a, b) in ((0, (0, 1)), (-1, (-2, -1))):
        body = Rotation.from_matrix(matrices[a].T @ matrices[b]).as_rotvec()
        expected = matrices[a] @ body / (times[b] - times[a])
        np.testing.assert_allclose(rates[knot], expected, rtol=0, atol=1e-12)


def test_one_segment_is_the_geodesic_at_constant_speed():
    times, matrices = np.array([1.0, 3.0]), haar(2, 10)
    t = np.linspace(1.0, 3.0, 9)
    matrix, omega, alpha = RotationSpline(times, matrices)(t)
    body = Rotation.from_matrix(matrices[0].T @ matrices[1]).as_rotvec()
    geodesic = matrices[0] @ Rotation.from_rotvec(np.outer((t - 1.0) / 2.0, body)).as_matrix()
    assert np.max(np.abs(matrix - geodesic)) <= 1e-14
    np.testing.assert_allclose(omega, np.broadcast_to(matrices[0] @ body / 2.0, omega.shape),
                               rtol=0, atol=1e-14)
    assert np.max(np.abs(alpha)) <= 1e-14


def test_agrees_with_scipy_as_shipped_where_its_iteration_converges():
    # A random walk of 0.24 to 0.73 rad steps: scipy's fixed point meets its 1e-9 within its
    # 10 iterations (5 here), and the two agree to its tolerance (5.6e-12 measured, alpha).
    rng = np.random.default_rng(11)
    rotations = Rotation.from_rotvec(np.cumsum(rng.normal(scale=0.3, size=(8, 3)), axis=0))
    times = uneven_times(8, 11)
    t = np.linspace(times[0], times[-1], 200)
    ours = RotationSpline(times, rotations.as_matrix())(t)
    theirs = scipy_fixed_frame(ScipySpline(times, rotations), t)
    assert np.max(np.abs(ours[0] - theirs[0])) <= 1e-10
    for mine, other in zip(ours[1:], theirs[1:]):
        assert relative(mine, other) <= 1e-10


def test_samples_keep_the_shape_of_t():
    spline_ = RotationSpline(uneven_times(4, 12), haar(4, 12))
    matrix, omega, alpha = spline_(1.0)
    assert matrix.shape == (3, 3) and omega.shape == alpha.shape == (3,)
    t = np.linspace(0.0, spline_.times[-1], 6).reshape(2, 3)
    matrix, omega, alpha = spline_(t)
    assert matrix.shape == (2, 3, 3, 3) and omega.shape == alpha.shape == (2, 3, 3)
    np.testing.assert_array_equal(matrix[1, 2], spline_(t[1, 2])[0])


def test_keeps_copies_of_its_waypoints():
    times, matrices = uneven_times(4, 13), haar(4, 13)
    spline_ = RotationSpline(times, matrices)
    before = spline_(1.0)[0]
    times[:] = np.arange(4.0)
    matrices[:] = np.eye(3)
    np.testing.assert_array_equal(spline_(1.0)[0], before)
    with pytest.raises(ValueError):
        spline_.times[0] = 1.0


@pytest.mark.parametrize('size', (1, 2, 5, spline.DENSE_BLOCKS, spline.DENSE_BLOCKS + 1,
                                  2 * spline.DENSE_BLOCKS + 2, 150))
def test_block_tridiagonal_solve_against_a_dense_solve(size):
    rng = np.random.default_rng(size)
    rows = rng.uniform(-1, 1, (3, 10, size))
    rows[:, 7:] += 6 * np.eye(3)[..., None]
    rows[:, :3, 0] = 0.0
    rows[:, 3:6, -1] = 0.0
    dense = np.zeros((size, 3, size, 3))
    for j in range(size):
        dense[j, :, j] = rows[:, 7:, j]
        if j:
            dense[j, :, j - 1] = rows[:, :3, j]
        if j < size - 1:
            dense[j, :, j + 1] = rows[:, 3:6, j]
    expected = np.linalg.solve(dense.reshape(3 * size, 3 * size), rows[:, 6].T.ravel())
    np.testing.assert_allclose(spline._block_tridiagonal_solve(rows).T.ravel(), expected,
                               rtol=0, atol=1e-13)


def test_jacobian_coefficients_are_continuous_at_the_series_switch_and_inverse():
    # The closed forms of b' / theta and c' / theta cancel as theta falls (c' / theta is
    # 5.5e-11 off there, as in rates.py); they multiply terms of order theta^2 in alpha.
    below, above = np.nextafter(spline.SERIES_ANGLE, 0.0), spline.SERIES_ANGLE
    for near, far in zip(spline._coefficients(np.array([below])),
                         spline._coefficients(np.array([above]))):
        assert abs(near[0] - far[0]) <= 1e-10 * abs(far[0])
    # J_r(d) J_r(d)^-1 = I from the two sets of coefficients, small angles to near pi.
    angles = np.array([0.0, 1e-9, 1e-3, 0.05, below, above, 1.0, 3.0, np.pi - 1e-6, np.pi])
    vectors = angles[:, None] * np.array([0.6, -0.48, 0.64])
    b, c, _, _ = spline._coefficients(angles)
    k = spline._inverse_coefficient(angles)
    skew = np.cross(np.eye(3)[None], vectors[:, None])
    skew = -np.swapaxes(skew, -1, -2)
    square = skew @ skew
    jacobian = np.eye(3) - b[:, None, None] * skew + c[:, None, None] * square
    inverse = np.eye(3) + 0.5 * skew + k[:, None, None] * square
    assert np.max(np.abs(jacobian @ inverse - np.eye(3))) <= 1e-14


@pytest.mark.parametrize('times, matrices, message', [
    ([0.0], haar(1, 0), 'times must hold K >= 2 knots'),
    ([0.0, np.nan], haar(2, 0), 'times must be finite'),
    ([0.0, 1.0, 1.0], haar(3, 0), r'times must be strictly increasing, got times\[1\] = 1.0'),
    ([0.0, 2.0, 1.0], haar(3, 0), r'times\[1\] = 2.0 then times\[2\] = 1.0'),
    ([[0.0, 1.0]], haar(2, 0), r'times must have shape \(K,\), got shape \(1, 2\)'),
    ('0 1', haar(2, 0), 'times must be numeric'),
    ([0.0, 1.0, 2.0], haar(2, 0), r'matrices must have shape \(3, 3, 3\).*got shape \(2, 3, 3\)'),
    ([0.0, 1.0], np.full((2, 3, 3), np.nan), 'matrices must be finite'),
    ([0.0, 1.0], 2 * haar(2, 0), 'matrices is not orthonormal'),
    ([0.0, 1.0], -haar(2, 0), 'matrices is not a rotation'),
    ([0.0, 1.0], np.eye(3), r'matrices must have shape \(2, 3, 3\)'),
])
def test_bad_waypoints_are_refused_with_the_argument_named(times, matrices, message):
    with pytest.raises(ValueError, match=message):
        RotationSpline(times, matrices)


@pytest.mark.parametrize('t, message', [
    (-0.5, r't must lie in \[0.0, 2.0\], the knot times, got t = -0.5'),
    ([1.0, np.nextafter(2.0, 3.0)], r't must lie in \[0.0, 2.0\].*got t = 2.0000000000000004'),
    ([0.5, np.nan], 't must be finite'),
    ('soon', 't must be numeric'),
])
def test_bad_sample_times_are_refused(t, message):
    spline_ = RotationSpline([0.0, 1.0, 2.0], haar(3, 14))
    with pytest.raises(ValueError, match=message):
        spline_(t)


def test_no_convergence_within_max_iterations_is_a_value_error(monkeypatch):
    # One Newton step, the spline without N, cannot meet the tolerance on Haar-random
    # waypoints (spacings 0.01 s and 1 s apart do so unpatched, but only now and then).
    monkeypatch.setattr(spline, 'MAX_ITERATIONS', 1)
    with pytest.raises(ValueError, match='times and matrices: the knot rates did not converge'):
        RotationSpline(np.arange(4.0), haar(4, 15))


# --- a start rate at the first knot -------------------------------------------------------

def first_rate(times: np.ndarray, matrices: np.ndarray) -> np.ndarray:
    """Return the first segment's geodesic rate, fixed frame (scipy's, from the rotations)."""
    body = Rotation.from_matrix(matrices[0].T @ matrices[1]).as_rotvec()
    return matrices[0] @ body / (times[1] - times[0])


def start_rate(times: np.ndarray, matrices: np.ndarray, seed: int) -> np.ndarray:
    """Return a random fixed-frame rate of about the size of the first segment's rate."""
    scale = max(float(np.linalg.norm(first_rate(times, matrices))), 0.5)
    return 2 * scale * np.random.default_rng(seed).normal(size=3)


#: The cases above, each with a random start rate, and starts along and against the first
#: segment (the spline turns back within its first piece).
START_CASES = ([(times, matrices, start_rate(times, matrices, k))
                for k, (_, times, matrices) in enumerate(CASES)]
               + [(uneven_times(5, 16), haar(5, 16),
                   sign * first_rate(uneven_times(5, 16), haar(5, 16))) for sign in (3.0, -3.0)])
START_IDS = IDS + ['along the first segment', 'against the first segment']


@pytest.mark.parametrize('times, matrices, rate', START_CASES, ids=START_IDS)
def test_a_start_rate_is_omega_at_the_first_knot_and_the_rest_holds(times, matrices, rate):
    spline_ = RotationSpline(times, matrices, start_rate=rate)
    scale = max(float(np.linalg.norm(rate)), 1.0)
    assert np.max(np.abs(spline_(times[0])[1] - rate)) <= 1e-12 * scale
    assert np.max(np.abs(spline_.knot_angular_velocities[0] - rate)) <= 1e-12 * scale
    # The waypoints, and scipy's condition at the last knot, are kept.
    assert np.max(np.abs(spline_(times)[0] - matrices)) <= 1e-12
    body = Rotation.from_matrix(matrices[-2].T @ matrices[-1]).as_rotvec()
    np.testing.assert_allclose(spline_.knot_angular_velocities[-1],
                               matrices[-2] @ body / (times[-1] - times[-2]), rtol=0,
                               atol=1e-12)


@pytest.mark.parametrize('times, matrices, rate', START_CASES, ids=START_IDS)
def test_with_a_start_rate_omega_and_alpha_are_continuous_across_every_interior_knot(
        times, matrices, rate):
    spline_ = RotationSpline(times, matrices, start_rate=rate)
    inner = times[1:-1]
    left, right = spline_(np.nextafter(inner, -np.inf)), spline_(inner)
    for k in (1, 2):
        scale = max(float(np.max(np.linalg.norm(right[k], axis=-1), initial=0.0)), 1.0)
        assert np.all(np.linalg.norm(left[k] - right[k], axis=-1) <= 1e-9 * scale)


@pytest.mark.parametrize('times, matrices, rate', START_CASES, ids=START_IDS)
def test_with_a_start_rate_rates_match_central_differences(times, matrices, rate):
    spline_ = RotationSpline(times, matrices, start_rate=rate)
    t = interior_samples(times)
    matrix, omega, alpha = spline_(t)
    quotient = (spline_(t + H)[0] - spline_(t - H)[0]) / (2 * H)
    assert relative(omega, skew_vector(quotient @ np.swapaxes(matrix, -1, -2))) <= 1e-6
    assert relative(alpha, (spline_(t + H)[1] - spline_(t - H)[1]) / (2 * H)) <= 1e-6


@pytest.mark.parametrize('times, matrices', [case[1:] for case in CASES], ids=IDS)
def test_scipys_own_first_rate_given_as_the_start_rate_is_the_same_spline(times, matrices):
    # The start rate moves w_0 to the right-hand side: scipy's w_0 = d_0 / h_0, given so,
    # must solve to scipy's spline (checked against scipy above).
    given = RotationSpline(times, matrices, start_rate=first_rate(times, matrices))
    t = np.concatenate([times, interior_samples(times)])
    ours, theirs = given(t), scipy_fixed_frame(
        ConvergedScipySpline(times, Rotation.from_matrix(matrices)), t)
    assert np.max(np.abs(ours[0] - theirs[0])) <= SCIPY_BOUND
    for mine, other in zip(ours[1:], theirs[1:]):
        assert relative(mine, other) <= SCIPY_BOUND


def test_no_start_rate_is_the_spline_of_scipys_end_condition_bit_for_bit():
    times, matrices = uneven_times(6, 17), haar(6, 17)
    t = np.linspace(times[0], times[-1], 101)
    for default, none in zip(RotationSpline(times, matrices)(t),
                             RotationSpline(times, matrices, start_rate=None)(t)):
        np.testing.assert_array_equal(default, none)


def test_one_segment_with_a_start_rate_is_the_hermite_cubic_of_its_end_rates():
    # p(0) = 0, p'(0) = w_0, p(h) = d, p'(h) = J_r(d)^-1 d / h = d / h, in Hermite's basis.
    times, matrices = np.array([0.5, 2.5]), haar(2, 18)
    rate = np.array([0.4, -1.1, 0.7])
    d = Rotation.from_matrix(matrices[0].T @ matrices[1]).as_rotvec()
    h = times[1] - times[0]
    u = np.linspace(0.0, 1.0, 11)[:, None]
    p = ((u**3 - 2 * u**2 + u) * h * (matrices[0].T @ rate) + (-2 * u**3 + 3 * u**2) * d
         + (u**3 - u**2) * d)
    expected = matrices[0] @ Rotation.from_rotvec(p).as_matrix()
    actual = RotationSpline(times, matrices, start_rate=rate)(times[0] + u[:, 0] * h)[0]
    assert np.max(np.abs(actual - expected)) <= 1e-13


@pytest.mark.parametrize('rate, message', [
    ([1.0, 2.0], r'start_rate must be shape \(3,\)'),
    ([0.0, np.nan, 1.0], 'start_rate must be finite'),
    ('fast', 'start_rate must be numeric'),
])
def test_bad_start_rates_are_refused(rate, message):
    with pytest.raises(ValueError, match=message):
        RotationSpline([0.0, 1.0, 2.0], haar(3, 19), start_rate=rate)
