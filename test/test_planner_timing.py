"""The planner's timing: profiles, limits, the rates of the plan and the new report rows."""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp import plan, PlanRequest

THESIS_QA, THESIS_QB = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]],
                                           degrees=True).as_quat()
PARAMETERIZATIONS = ('ZYZ', 'XYZ', 'geodesic', 'rotation_vector', 'quaternion')


def thesis(**options) -> PlanRequest:
    return PlanRequest(start=THESIS_QA, goal=THESIS_QB, **options)


def rows(result) -> dict:
    return dict(result.report)


def body_fd_omega(quaternions, tau):
    """Fixed-frame omega by central differences of sampled quaternions in time."""
    rotations = Rotation.from_quat(quaternions)
    step = (rotations[2:] * rotations[:-2].inv()).as_rotvec()
    return step / (tau[2:] - tau[:-2])[:, None]


def test_linear_default_reports_duration_1_and_its_rates():
    result = plan(thesis(parameterization='ZYZ'))
    values = rows(result)
    assert values['timing'] == 'linear' and float(values['duration']) == 1.0
    np.testing.assert_array_equal(result.tau, result.t)
    assert result.duration == 1.0
    assert result.angular_velocity.shape == result.angular_acceleration.shape == (100, 3)
    peak = np.max(np.linalg.norm(result.angular_velocity, axis=-1))
    assert float(values['peak_angular_velocity']) == peak


@pytest.mark.parametrize('parameterization', PARAMETERIZATIONS)
@pytest.mark.parametrize('timing', ('cubic', 'quintic', 'trapezoidal'))
def test_timed_plan_samples_the_same_path_in_time(parameterization, timing):
    linear = plan(thesis(parameterization=parameterization, samples=401, duration=2.0))
    result = plan(thesis(parameterization=parameterization, samples=401, duration=2.0,
                         timing=timing))
    assert result.level == 'OK', result.message
    # The thesis's D and the table stay on the grid t_i.
    np.testing.assert_array_equal(result.distances, linear.distances)
    skip = {'timing', 'peak_angular_velocity', 'peak_angular_acceleration', 'peak_angle_rates',
            'peak_angle_accelerations'}
    assert {k: v for k, v in result.report if k not in skip} == \
        {k: v for k, v in linear.report if k not in skip}
    np.testing.assert_allclose(result.tau, np.linspace(0.0, 2.0, 401), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(result.quaternions[[0, -1]], linear.quaternions[[0, -1]])
    np.testing.assert_array_equal(result.angular_velocity[[0, -1]], 0.0)
    # Rates against differences of the served quaternions (h = 5 ms: 1e-4 relative).
    fd = body_fd_omega(result.quaternions, result.tau)
    scale = np.max(np.linalg.norm(fd, axis=-1))
    assert np.max(np.abs(fd - result.angular_velocity[1:-1])) < 1e-3 * scale
    # The same path: the timed samples' rotations are those of the linear one at s(tau_i).
    deviation = Rotation.from_quat(result.quaternions[200]).inv() * Rotation.from_quat(
        plan(thesis(parameterization=parameterization, samples=3)).quaternions[1])
    assert deviation.magnitude() < 1e-12


@settings(max_examples=10)
@given(parameterization=st.sampled_from(PARAMETERIZATIONS),
       timing=st.sampled_from(('cubic', 'quintic', 'trapezoidal')),
       velocity=st.floats(0.1, 10.0), acceleration=st.sampled_from((0.0, 0.5, 5.0)),
       duration=st.floats(0.1, 5.0))
def test_limits_hold_in_the_plan_and_its_report(parameterization, timing, velocity,
                                                acceleration, duration):
    result = plan(thesis(parameterization=parameterization, timing=timing, duration=duration,
                         max_angular_velocity=velocity,
                         max_angular_acceleration=acceleration))
    values = rows(result)
    assert result.duration == float(values['duration']) >= duration
    assert result.tau[-1] == pytest.approx(result.duration, rel=1e-15)
    w = np.linalg.norm(result.angular_velocity, axis=-1)
    a = np.linalg.norm(result.angular_acceleration, axis=-1)
    assert np.max(w) <= float(values['peak_angular_velocity']) <= velocity * (1 + 1e-12)
    assert np.max(a) <= float(values['peak_angular_acceleration'])
    if acceleration:
        assert float(values['peak_angular_acceleration']) <= acceleration * (1 + 1e-12)


def test_positions_follow_the_timing_with_their_rates():
    result = plan(thesis(timing='quintic', duration=2.0, start_position=(0.0, 0.0, 0.0),
                         goal_position=(2.0, -4.0, 1.0)))
    delta = np.array([2.0, -4.0, 1.0])
    u = result.t
    np.testing.assert_allclose(result.positions, (10 * u**3 - 15 * u**4 + 6 * u**5)[:, None]
                               * delta, atol=1e-14)
    np.testing.assert_allclose(result.linear_velocity,
                               (30 * u**2 * (1 - u)**2 / 2.0)[:, None] * delta, atol=1e-14)
    np.testing.assert_allclose(result.linear_acceleration,
                               (60 * u * (1 - u) * (1 - 2 * u) / 4.0)[:, None] * delta,
                               atol=1e-13)


def test_velocity_limit_stretches_the_geodesic_to_its_angle_over_the_limit():
    angle = float(rows(plan(thesis()))['geodesic_angle'])
    result = plan(thesis(max_angular_velocity=0.5))
    # linear geodesic: |omega| = angle / T everywhere.
    assert result.duration == pytest.approx(angle / 0.5, rel=1e-12)
    np.testing.assert_allclose(np.linalg.norm(result.angular_velocity, axis=-1), 0.5,
                               rtol=1e-12)
    assert plan(thesis(max_angular_velocity=100.0)).duration == 1.0


@pytest.mark.parametrize('options, argument', [
    ({'timing': 'smooth'}, 'timing must be one of linear, cubic, quintic, trapezoidal,'
                           " optimal; got 'smooth'"),
    ({'duration': 0.0}, 'duration must be seconds in [1e-06, 86400], got 0.0'),
    ({'duration': float('nan')}, 'duration must be seconds in [1e-06, 86400], got nan'),
    ({'duration': 'long'}, "duration must be seconds in [1e-06, 86400], got 'long'"),
    ({'max_angular_velocity': -1.0}, 'max_angular_velocity must be rad/s in [1e-06, 1e+06], or'
                                     ' 0: no limit, got -1.0'),
    ({'max_angular_acceleration': float('inf')}, 'max_angular_acceleration must be rad/s^2 in'
                                                 ' [1e-06, 1e+06], or 0: no limit, got inf'),
    ({'max_angular_acceleration': 1.0}, 'max_angular_acceleration 1.0 needs a timing'),
])
def test_bad_timing_arguments_are_refused_by_name(options, argument):
    result = plan(thesis(**options))
    assert result.level == 'ERROR'
    assert argument in result.message, result.message
    assert result.tau.shape == (0,) and result.angular_velocity.shape == (0, 3)
