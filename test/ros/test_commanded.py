"""The commanded state of a channel, without ROS: the latest plan's state at any time."""

import math

import numpy as np
import pytest

from so3_interp.planner import plan, PlanRequest
from so3_interp.ros.commanded import (at_rest, Commanded, numbers_text, slerp, TAKEOVER_LEAD,
                                      takeover_rows, takeover_time)
from so3_interp.ros.schedule import NS_PER_S, stamp_times

T0 = 1_700_000_000 * NS_PER_S + 123
START = (0.0, 0.0, 0.0, 1.0)
GOAL = (0.0, math.sin(0.6), 0.0, math.cos(0.6))  # 1.2 rad about y


def optimal_plan(samples: int = 11):
    result = plan(PlanRequest(start=START, goal=GOAL, samples=samples, timing='optimal',
                              max_angular_velocity=1.0, max_angular_acceleration=2.0,
                              start_position=(0.0, 0.0, 0.0), goal_position=(1.0, 2.0, 3.0)))
    assert result.ok, result.message
    return result


def following(result, frame: str = 'odom') -> Commanded:
    commanded = Commanded()
    commanded.follow(result, stamp_times(T0, result.tau), frame)
    return commanded


def angle(a, b) -> float:
    """Return the rotation angle between two unit quaternions (rad)."""
    return 2.0 * math.atan2(np.linalg.norm(a - b), np.linalg.norm(a + b))


def test_before_any_plan_the_initial_orientation_at_rest():
    commanded = Commanded()
    assert commanded.frame is None
    state = commanded.state(T0, (0.0, 0.0, 2.0, 2.0))  # normalized
    np.testing.assert_allclose(state.orientation, (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)),
                               rtol=0, atol=1e-15)
    assert not state.moving
    assert state.angular_velocity.tolist() == [0.0] * 3
    assert state.angular_acceleration.tolist() == [0.0] * 3
    assert state.position.tolist() == [0.0] * 3
    # Any time: there is no motion to follow yet.
    assert commanded.state(0, START).orientation.tolist() == list(START)


def test_at_each_stamp_the_state_is_that_sample():
    result = optimal_plan()
    commanded = following(result)
    assert commanded.frame == 'odom'
    for i, t in enumerate(stamp_times(T0, result.tau)[:-1].tolist()):
        state = commanded.state(t, START)
        np.testing.assert_allclose(state.orientation, result.quaternions[i], rtol=0, atol=1e-15)
        np.testing.assert_allclose(state.angular_velocity, result.angular_velocity[i], rtol=0,
                                   atol=1e-15)
        np.testing.assert_allclose(state.angular_acceleration, result.angular_acceleration[i],
                                   rtol=0, atol=1e-15)
        np.testing.assert_allclose(state.position, result.positions[i], rtol=0, atol=1e-15)


def test_between_two_samples_slerp_and_linear_rates():
    result = optimal_plan()
    commanded = following(result)
    times = stamp_times(T0, result.tau)
    i = 3
    for fraction in (0.25, 0.5, 0.9):
        t = int(times[i] + round(fraction * (times[i + 1] - times[i])))
        f = (t - times[i]) / (times[i + 1] - times[i])
        state = commanded.state(t, START)
        a, b = result.quaternions[i], result.quaternions[i + 1]
        assert np.linalg.norm(state.orientation) == pytest.approx(1.0, abs=1e-15)
        # On the arc from a to b, the fraction f of the way.
        assert angle(a, state.orientation) == pytest.approx(f * angle(a, b), rel=1e-12)
        assert angle(state.orientation, b) == pytest.approx((1 - f) * angle(a, b), rel=1e-12)
        for values, got in ((result.angular_velocity, state.angular_velocity),
                            (result.angular_acceleration, state.angular_acceleration),
                            (result.positions, state.position)):
            np.testing.assert_allclose(got, (1 - f) * values[i] + f * values[i + 1], rtol=0,
                                       atol=1e-15)
        assert state.moving


def test_before_the_first_sample_its_state_and_after_the_last_at_rest_there():
    # Linear timing moves at once: sample 0 has its omega, which the state before t0 keeps.
    result = plan(PlanRequest(start=START, goal=GOAL, samples=5, duration=2.0,
                              goal_position=(1.0, 0.0, 0.0)))
    assert np.any(result.angular_velocity[0]) and np.any(result.angular_velocity[-1])
    commanded = following(result)
    before = commanded.state(T0 - NS_PER_S, START)
    assert before.orientation.tolist() == result.quaternions[0].tolist()
    assert before.angular_velocity.tolist() == result.angular_velocity[0].tolist()
    assert before.moving
    end = T0 + 2 * NS_PER_S
    for t in (end, end + 1, end + 3600 * NS_PER_S):
        after = commanded.state(t, START)
        np.testing.assert_allclose(after.orientation, result.quaternions[-1], rtol=0,
                                   atol=1e-15)
        assert after.position.tolist() == [1.0, 0.0, 0.0]
        assert not after.moving
        assert after.angular_velocity.tolist() == after.angular_acceleration.tolist() == [0.0] * 3
    assert commanded.state(end - 1, START).moving  # the last instant before the end moves


def test_a_new_plan_replaces_the_old_one():
    commanded = following(optimal_plan())
    result = plan(PlanRequest(start=GOAL, goal=START, samples=3))
    commanded.follow(result, stamp_times(5 * NS_PER_S, result.tau), 'map')
    assert commanded.frame == 'map'
    np.testing.assert_allclose(commanded.state(0, START).orientation, result.quaternions[0],
                               rtol=0, atol=1e-15)


def test_slerp_keeps_the_sign_and_is_exact_for_tiny_angles():
    a = np.array(START)
    b = -np.array(GOAL)  # the other hemisphere: not flipped, the arc goes the long way
    assert np.dot(slerp(a, b, 1.0), b) == pytest.approx(1.0)
    tiny = np.array([0.0, math.sin(1e-12), 0.0, math.cos(1e-12)])
    q = slerp(a, tiny, 0.5)
    assert angle(a, q) == pytest.approx(1e-12, rel=1e-6)
    assert slerp(a, a, 0.3).tolist() == list(START)
    half = slerp(a, np.array(GOAL), 0.5)
    np.testing.assert_allclose(half, (0.0, math.sin(0.3), 0.0, math.cos(0.3)), rtol=0,
                               atol=1e-15)


def test_takeover_time_and_rows():
    assert 0 < TAKEOVER_LEAD < 0.05  # ahead of the planning, not a delay anyone would see
    assert takeover_time(T0) == T0 + round(TAKEOVER_LEAD * NS_PER_S)
    # A channel whose goals took longer to plan leads by 1.5 times the longest, up to 50 ms.
    assert takeover_time(T0, [0.001, 0.010, 0.004]) == T0 + 15_000_000
    assert takeover_time(T0, [0.0001]) == T0 + round(TAKEOVER_LEAD * NS_PER_S)
    assert takeover_time(T0, [1.0]) == T0 + 50_000_000
    state = at_rest((0.0, 0.0, 0.0, 1.0), (1.5, 0.0, -2.0))
    rows = dict(takeover_rows(7 * NS_PER_S + 42, state))
    assert rows == {'takeover_time': '7.000000042', 'takeover_orientation': '0.0 0.0 0.0 1.0',
                    'takeover_angular_velocity': '0.0 0.0 0.0',
                    'takeover_angular_acceleration': '0.0 0.0 0.0'}
    assert numbers_text([0.1, 1 / 3]) == '0.1 0.3333333333333333'  # full precision
    with pytest.raises(ValueError, match='zero length'):
        at_rest((0.0, 0.0, 0.0, 0.0))
