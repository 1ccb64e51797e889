"""
The spline through waypoints from a moving start: omega(0), the limits, the waypoints, rest.

Oracles: the start and the limits as given, the waypoints as given, the rotation between
consecutive samples (scipy's log) against their omega, and the plan from rest, unchanged.
"""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.paths.waypoints import knot_times, sample_grid, segment_samples
from so3_interp.trajectory.spline import RotationSpline
from so3_interp.trajectory.through import time_spline

W = math.pi / 2
A = math.pi


def haar(count: int, seed: int) -> np.ndarray:
    """Return ``count`` Haar-random rotation matrices (scipy's)."""
    return Rotation.random(count, random_state=seed).as_matrix()


def walk(count: int, seed: int) -> np.ndarray:
    """Return a random walk of rotations, steps of about 0.9 rad."""
    steps = np.random.default_rng(seed).normal(scale=0.5, size=(count, 3))
    return Rotation.from_rotvec(np.cumsum(steps, axis=0)).as_matrix()


def direction(matrices: np.ndarray, kind: str, seed: int) -> np.ndarray:
    """Return a unit vector along, against or across the first segment, or at random."""
    along = matrices[0] @ Rotation.from_matrix(matrices[0].T @ matrices[1]).as_rotvec()
    along /= np.linalg.norm(along)
    other = np.random.default_rng(seed).normal(size=3)
    other /= np.linalg.norm(other)
    across = np.cross(along, other)
    return {'along': along, 'against': -along, 'across': across / np.linalg.norm(across),
            'random': other}[kind]


def plan(matrices: np.ndarray, start=None, velocity: float = W, acceleration: float = A,
         duration: float = 1.0, samples: int = 400, **options):
    """Return the grid and the optimal timing of the spline through ``matrices``."""
    knots = knot_times(matrices, duration)
    grid = sample_grid(knots, segment_samples(knots, samples))
    return grid, time_spline(RotationSpline(knots, matrices), grid.tau, velocity, acceleration,
                             timing=options.pop('timing', 'optimal'),
                             start_angular_velocity=start, **options)


#: (waypoints, direction of the start, its speed over the velocity limit, limits W and A).
#: W = 0 is no velocity limit: the start's speed is then 1 rad/s.
CASES = [
    (haar(3, 1), 'random', 0.5, W, A),
    (walk(4, 2), 'along', 0.9, W, A),
    (haar(5, 3), 'against', 0.5, 1.0, 0.5),
    (haar(6, 4), 'across', 1.0, W, A),
    (walk(3, 5), 'against', 0.3, 2.0, 8.0),
    (haar(4, 6), 'random', 1.0, 0.0, 1.0),
    (walk(6, 7), 'across', 0.7, W, A),
    (haar(4, 8), 'against', 1.0, W, A),
]
IDS = [f'K={len(m)} {kind} {speed:g} W={w:.3g} A={a:.3g}' for m, kind, speed, w, a in CASES]


@pytest.fixture(scope='module', params=range(len(CASES)), ids=IDS)
def moving(request):
    matrices, kind, speed, velocity, acceleration = CASES[request.param]
    start = direction(matrices, kind, request.param) * (speed * velocity if velocity else 1.0)
    grid, through = plan(matrices, start, velocity, acceleration)
    return matrices, start, velocity, acceleration, grid, through


def test_it_leaves_at_the_start_rate(moving):
    _, start, _, _, _, through = moving
    assert through.tau[0] == 0.0
    assert np.max(np.abs(through.angular_velocity[0] - start)) <= 1e-9 * np.linalg.norm(start)


def test_every_sample_is_within_the_limits(moving):
    _, _, velocity, acceleration, _, through = moving
    if velocity:
        assert np.max(np.linalg.norm(through.angular_velocity, axis=-1)) <= velocity * (1 + 1e-9)
        assert through.peak_angular_velocity <= velocity * (1 + 1e-9)
    assert (np.max(np.linalg.norm(through.angular_acceleration, axis=-1))
            <= acceleration * (1 + 1e-6))
    assert through.peak_angular_acceleration <= acceleration * (1 + 1e-6)


def test_it_passes_every_waypoint_at_its_knot_time_and_arrives_at_rest(moving):
    matrices, _, _, _, grid, through = moving
    np.testing.assert_array_equal(through.tau[grid.knots], through.knots)
    assert np.all(np.diff(through.knots) > 0)
    assert np.max(np.abs(through.matrices[grid.knots] - matrices)) <= 1e-12
    np.testing.assert_array_equal(through.angular_velocity[-1], 0.0)
    assert through.duration == through.tau[-1]


def test_omega_is_continuous_and_is_the_rate_of_the_orientations(moving):
    _, _, velocity, acceleration, _, through = moving
    dt = np.diff(through.tau)
    omega = through.angular_velocity
    steps = np.linalg.norm(np.diff(omega, axis=0), axis=-1)
    assert np.all(steps <= acceleration * dt * (1 + 1e-6))
    # The rotation from each sample to the next over dt is the mean of their omegas, to
    # the trapezoid's error for an omega of slope at most A (A dt / 4) and Magnus's term.
    matrices = through.matrices
    turned = Rotation.from_matrix(matrices[1:] @ np.swapaxes(matrices[:-1], -1, -2)).as_rotvec()
    mean = 0.5 * (omega[1:] + omega[:-1])
    peak = float(np.max(np.linalg.norm(omega, axis=-1)))
    error = np.linalg.norm(turned / dt[:, None] - mean, axis=-1)
    assert np.all(error <= acceleration * dt / 4 + peak * acceleration * dt**2 + 1e-9)


def test_a_start_of_zero_is_the_plan_from_rest_exactly():
    matrices = haar(5, 9)
    _, rest = plan(matrices)
    for zero in (np.zeros(3), [0.0, -0.0, 0.0]):
        _, still = plan(matrices, zero)
        for field in ('tau', 'knots', 's', 'speed', 'acceleration', 'matrices',
                      'angular_velocity', 'angular_acceleration'):
            np.testing.assert_array_equal(getattr(still, field), getattr(rest, field))
        assert still.peak_angular_velocity == rest.peak_angular_velocity
        assert still.peak_angular_acceleration == rest.peak_angular_acceleration


def test_the_plan_does_not_depend_on_the_scale_of_the_knot_times():
    # Timing optimal keeps the knots' proportions only, from rest or moving.
    matrices = haar(4, 10)
    start = direction(matrices, 'across', 10) * 0.8 * W
    _, short = plan(matrices, start, duration=0.5)
    _, long = plan(matrices, start, duration=20.0)
    assert long.duration == pytest.approx(short.duration, rel=1e-9)
    np.testing.assert_allclose(long.angular_velocity, short.angular_velocity, rtol=0,
                               atol=1e-9)
    np.testing.assert_allclose(long.matrices, short.matrices, rtol=0, atol=1e-9)


def test_a_start_too_fast_to_stop_within_the_spline_is_refused():
    # 0.014 rad of waypoints, and 500 rad to brake from 1 rad/s at 1e-3 rad/s^2.
    matrices = Rotation.from_rotvec([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0],
                                     [0.01, 0.01, 0.0]]).as_matrix()
    start = direction(matrices, 'along', 11)
    with pytest.raises(ValueError, match='start_angular_velocity of norm 1 rad/s: the spline'
                       ' cannot stop within its length from that speed'):
        plan(matrices, start, 1.0, 1e-3)
    # The same start at a limit it can stop within is planned.
    _, through = plan(matrices, start, 1.0, 1.0)
    np.testing.assert_allclose(through.angular_velocity[0], start, rtol=0, atol=1e-9)


@pytest.mark.parametrize('start, options, message', [
    ([0.3, 0.0, 0.0], {'max_angular_jerk': 10.0},
     'max_angular_jerk with a moving start is planned on the geodesic only'),
    ([0.3, 0.0, 0.0], {'timing': 'linear', 'acceleration': 0.0},
     'needs timing optimal on the spline: timing linear starts at rest'),
    ([W, 0.0, 0.01], {}, 'has norm 1.57083, more than max_angular_velocity 1.5707963'),
    ([0.3, 0.0], {}, r'start_angular_velocity must be shape \(3,\)'),
    ([0.3, np.inf, 0.0], {}, 'start_angular_velocity must be finite'),
])
def test_a_start_it_cannot_take_is_refused_with_the_reason(start, options, message):
    with pytest.raises(ValueError, match=message):
        plan(haar(4, 12), np.array(start, dtype=float), **options)
