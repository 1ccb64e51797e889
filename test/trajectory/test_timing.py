"""Timing profiles s(tau), the shortest duration under limits, and the chain rule."""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison.candidates import compare
from so3_interp.trajectory.rates import candidate_rates
from so3_interp.trajectory.timing import (ACCEL_FRACTION, profile, PROFILES, shortest_duration,
                                          time_path)

U = np.linspace(0.0, 1.0, 201)
H = 1e-6


@pytest.mark.parametrize('name', PROFILES)
def test_profiles_go_from_0_to_1_and_their_derivatives_are_consistent(name):
    sigma, speed, acceleration = profile(name, U)
    assert sigma[0] == 0.0 and sigma[-1] == pytest.approx(1.0, abs=1e-15)
    assert np.all(np.diff(sigma) >= 0)
    inner = U[1:-1]
    # Central differences of sigma and sigma' away from the trapezoid's corners.
    corners = np.abs(inner[:, None] - [ACCEL_FRACTION, 1 - ACCEL_FRACTION]).min(axis=1) > 2 * H
    fd_speed = (profile(name, inner + H)[0] - profile(name, inner - H)[0]) / (2 * H)
    fd_acceleration = (profile(name, inner + H)[1] - profile(name, inner - H)[1]) / (2 * H)
    np.testing.assert_allclose(fd_speed, speed[1:-1], atol=1e-7)
    np.testing.assert_allclose(fd_acceleration[corners], acceleration[1:-1][corners], atol=1e-5)
    # The area under sigma' is the whole path.
    # The trapezoidal rule by hand: numpy 1.26 (Jazzy's) has no np.trapezoid.
    assert np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(U)) == pytest.approx(1.0, abs=1e-4)


@pytest.mark.parametrize('name', ('cubic', 'quintic', 'trapezoidal'))
def test_smooth_profiles_start_and_stop_at_rest(name):
    _, speed, acceleration = profile(name, np.array([0.0, 1.0]))
    np.testing.assert_array_equal(speed, [0.0, 0.0])
    if name == 'quintic':
        np.testing.assert_array_equal(acceleration, [0.0, 0.0])


def test_profile_peaks_are_the_documented_ones():
    u = np.linspace(0, 1, 100001)
    peaks = {name: (np.max(profile(name, u)[1]), np.max(np.abs(profile(name, u)[2])))
             for name in PROFILES}
    assert peaks['cubic'] == pytest.approx((1.5, 6.0))
    assert peaks['quintic'] == pytest.approx((1.875, 10 / np.sqrt(3)), rel=1e-6)
    assert peaks['trapezoidal'] == pytest.approx((1.5, 4.5))


def test_unknown_profile_is_refused_by_name():
    with pytest.raises(ValueError, match="timing must be one of .*'jerk'"):
        profile('jerk', U)


def test_shortest_duration():
    assert shortest_duration(2.0, 8.0, 1.0, 0.0, 0.0) == 1.0
    assert shortest_duration(2.0, 8.0, 1.0, 0.5, 0.0) == 4.0
    assert shortest_duration(2.0, 8.0, 1.0, 0.0, 0.5) == 4.0
    assert shortest_duration(2.0, 8.0, 5.0, 1.0, 2.0) == 5.0
    assert shortest_duration(2.0, 8.0, 1.0, 1.0, 0.08) == 10.0


def thesis_rates(parameterization):
    a, b = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]], degrees=True).as_matrix()
    comparison = compare(a, b, parameterization, 100)
    return comparison, (lambda s: candidate_rates(comparison, comparison.best, s))


@pytest.mark.parametrize('name', ('cubic', 'quintic', 'trapezoidal'))
@pytest.mark.parametrize('parameterization', ('ZYZ', 'quaternion'))
def test_timed_rates_are_the_derivatives_in_time(name, parameterization):
    comparison, rates = thesis_rates(parameterization)
    timed = time_path(rates, name, comparison.t, 2.0)
    assert timed.duration == 2.0
    np.testing.assert_array_equal(timed.tau, comparison.t * 2.0)
    # omega(tau) against differences in tau of omega(s) s' computed from the profile alone.
    tau = timed.tau[1:-1]

    def omega_at(times):
        s, speed, _ = profile(name, times / 2.0)
        return rates(s)[0] * (speed / 2.0)[:, None]

    np.testing.assert_allclose(timed.angular_velocity[1:-1], omega_at(tau), rtol=1e-12)
    fd = (omega_at(tau + H) - omega_at(tau - H)) / (2 * H)
    smooth = np.abs(tau[:, None] / 2.0 - [ACCEL_FRACTION, 1 - ACCEL_FRACTION]).min(1) > 1e-3
    scale = np.max(np.abs(fd))
    assert np.max(np.abs(fd - timed.angular_acceleration[1:-1])[smooth]) < 1e-6 * scale
    np.testing.assert_array_equal(timed.angular_velocity[[0, -1]], 0.0)


def test_linear_keeps_the_grid_and_its_rates_are_the_paths_over_duration():
    comparison, rates = thesis_rates('ZYZ')
    timed = time_path(rates, 'linear', comparison.t, 3.0)
    np.testing.assert_array_equal(timed.s, comparison.t)
    omega, alpha = rates(comparison.t)
    np.testing.assert_allclose(timed.angular_velocity, omega / 3.0, rtol=1e-15)
    np.testing.assert_allclose(timed.angular_acceleration, alpha / 9.0, rtol=1e-15)


@settings(max_examples=15)
@given(name=st.sampled_from(tuple(p for p in PROFILES if p != 'optimal')),
       parameterization=st.sampled_from(('ZYZ', 'geodesic', 'rotation_vector', 'quaternion')),
       velocity=st.floats(0.05, 20.0), acceleration=st.floats(0.05, 20.0),
       duration=st.floats(0.01, 10.0))
def test_limits_hold_on_the_samples_and_the_duration_is_the_shortest(
        name, parameterization, velocity, acceleration, duration):
    comparison, rates = thesis_rates(parameterization)
    if name == 'linear':
        acceleration = 0.0
    timed = time_path(rates, name, comparison.t, duration, velocity, acceleration)
    w = np.linalg.norm(timed.angular_velocity, axis=-1)
    a = np.linalg.norm(timed.angular_acceleration, axis=-1)
    assert timed.duration >= duration
    assert np.max(w) <= timed.peak_angular_velocity <= velocity * (1 + 1e-12)
    if acceleration:
        assert np.max(a) <= timed.peak_angular_acceleration
        assert timed.peak_angular_acceleration <= acceleration * (1 + 1e-12)
    # Shortest: at T > duration one of the limits is met with equality.
    if timed.duration > duration:
        assert max(timed.peak_angular_velocity / velocity,
                   timed.peak_angular_acceleration / acceleration if acceleration else 0.0
                   ) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize('name', ('cubic', 'quintic', 'trapezoidal'))
@pytest.mark.parametrize('parameterization', ('ZYZ', 'rotation_vector', 'quaternion'))
def test_reported_peaks_are_those_of_a_fine_uniform_grid_to_1e_6(name, parameterization):
    comparison, rates = thesis_rates(parameterization)
    # With both limits the trapezoid takes its phases from them (test_optimal.py): here one
    # limit keeps its fixed thirds, whose peaks are searched.
    timed = time_path(rates, name, comparison.t, 1.0, 1.0, 0.0 if name == 'trapezoidal' else 1.0)
    dense = np.concatenate([np.linspace(0, 1, 20010),
                            [np.nextafter(ACCEL_FRACTION, 0), 1 - ACCEL_FRACTION]])
    fine = time_path(rates, name, dense, timed.duration)
    assert np.max(np.linalg.norm(fine.angular_velocity, axis=-1)) == pytest.approx(
        timed.peak_angular_velocity, rel=1e-6)
    assert np.max(np.linalg.norm(fine.angular_acceleration, axis=-1)) == pytest.approx(
        timed.peak_angular_acceleration, rel=1e-6)


def test_an_acceleration_limit_with_linear_is_refused():
    comparison, rates = thesis_rates('geodesic')
    with pytest.raises(ValueError, match='max_angular_acceleration 2.0 .* linear'):
        time_path(rates, 'linear', comparison.t, 1.0, 0.0, 2.0)
