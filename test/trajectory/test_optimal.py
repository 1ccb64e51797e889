"""
The time-optimal timing: closed forms, independence from the samples, the limits everywhere.

Oracles: the closed forms of rest-to-rest motion (bang-coast-bang, and the seven phases
under a jerk limit, against Ruckig's one-axis result), a brute-force reachability written
here on a grid fifty times finer, and central differences of the sampled orientations.
"""

from functools import partial
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison.candidates import compare
from so3_interp.planner import plan, PlanRequest
from so3_interp.rotations.euler import euler_to_matrix
from so3_interp.rotations.quaternions import quaternion_from_matrix
from so3_interp.trajectory.optimal import (Filtered, GRID, Limits, reachability, seven_phase,
                                           Unreachable)
from so3_interp.trajectory.rates import candidate_rates
from so3_interp.trajectory.timing import time_path

W = math.radians(90.0)  # the issue's limits: 90 deg/s, 180 deg/s^2, 720 deg/s^3
A = math.radians(180.0)
J = math.radians(720.0)
START = euler_to_matrix(np.radians([30, 50, 70]), 'ZYZ')
GOAL = euler_to_matrix(np.radians([70, 150, 80]), 'ZYZ')
QA, QB = quaternion_from_matrix(START), quaternion_from_matrix(GOAL)
VIAS = [quaternion_from_matrix(euler_to_matrix(np.radians(a), 'ZYZ'))
        for a in ([-40, 100, 20], [10, 60, -90], [120, 30, 45])]
CURVED = ('ZYZ', 'XYZ', 'rotation_vector', 'quaternion')


def rates_of(parameterization, start=START, goal=GOAL, pick=None):
    comparison = compare(start, goal, parameterization, 100)
    candidate = comparison.best if pick is None else comparison.select(*pick)
    return comparison, partial(candidate_rates, comparison, candidate)


def optimal(parameterization='ZYZ', **fields):
    result = plan(PlanRequest(start=QA, goal=QB, parameterization=parameterization,
                              timing='optimal', max_angular_velocity=W,
                              max_angular_acceleration=A, **fields))
    assert result.ok, result.message
    return result


# --- closed forms ---------------------------------------------------------------------------

@pytest.mark.parametrize('theta, velocity, acceleration', [
    (1.8373, W, A), (0.3, W, A), (math.pi, 0.5, 0.2), (1e-3, 10.0, 1.0), (2.0, 1e-3, 1e6)])
def test_the_geodesic_takes_the_bang_coast_bang_time(theta, velocity, acceleration):
    goal = Rotation.from_rotvec([theta * 0.6, 0.0, theta * 0.8]).as_matrix()
    _, rates = rates_of('geodesic', np.eye(3), goal)
    timed = time_path(rates, 'optimal', np.linspace(0, 1, 50), 1.0, velocity, acceleration)
    expected = (theta / velocity + velocity / acceleration
                if theta * acceleration > velocity**2 else 2 * math.sqrt(theta / acceleration))
    assert timed.duration == pytest.approx(expected, rel=1e-12)
    trapezoid = time_path(rates, 'trapezoidal', np.linspace(0, 1, 50), 1e-6, velocity,
                          acceleration)
    assert trapezoid.duration == pytest.approx(timed.duration, rel=1e-12)
    np.testing.assert_allclose(trapezoid.angular_velocity, timed.angular_velocity,
                               atol=1e-12 * velocity)


def test_the_thesis_pairs_geodesic_takes_the_issues_time():
    result = optimal('geodesic')
    assert result.duration == pytest.approx(1.8373 / W + W / A, rel=1e-4)  # 1.6697 s
    assert result.duration == pytest.approx(1.6697, abs=1e-4)


@pytest.mark.parametrize('theta, velocity, acceleration, jerk', [
    (1.8373, W, A, J), (0.2, W, A, J), (0.05, W, A, J), (3.0, 1.0, 0.5, 100.0),
    (1.0, 100.0, 100.0, 1.0), (2.0, 0.3, 50.0, 50.0)])
def test_the_seven_phases_match_ruckig(theta, velocity, acceleration, jerk):
    import ruckig  # a test dependency (the test extra): the one-axis oracle
    generator = ruckig.Ruckig(1)
    state = ruckig.InputParameter(1)
    state.current_position, state.target_position = [0.0], [theta]
    state.max_velocity = [velocity]
    state.max_acceleration, state.max_jerk = [acceleration], [jerk]
    trajectory = ruckig.Trajectory(1)
    assert generator.calculate(state, trajectory) == ruckig.Result.Working
    law = seven_phase(theta, velocity, acceleration, jerk)
    assert law.duration == pytest.approx(trajectory.duration, rel=1e-6)
    tau = np.linspace(0, law.duration, 2001)
    s, speed, accel, third = law(tau)
    assert s[-1] == 1.0 and abs(speed[-1]) < 1e-12
    assert np.max(np.abs(speed)) * theta <= velocity * (1 + 1e-12)
    assert np.max(np.abs(accel)) * theta <= acceleration * (1 + 1e-12)
    assert np.max(np.abs(third)) * theta <= jerk * (1 + 1e-12)
    # Ruckig's position at each time, against the law's.
    positions = [trajectory.at_time(t)[0][0] for t in tau[::50] * trajectory.duration
                 / law.duration]
    np.testing.assert_allclose(s[::50] * theta, positions, atol=1e-6 * theta)


@pytest.mark.parametrize('theta, velocity, acceleration, jerk', [
    (1.8373, W, A, J), (3.0, 1.0, 0.5, 100.0), (0.5, 0.4, 1.0, 20.0)])
def test_a_filtered_bang_coast_bang_is_the_seven_phase_law(theta, velocity, acceleration, jerk):
    # Where the acceleration limit is reached, a box filter A / J wide over the jerk-free law
    # is the time-optimal jerk-limited one: the closed form checks the filter.
    filtered = Filtered(seven_phase(theta, velocity, acceleration), acceleration / jerk)
    law = seven_phase(theta, velocity, acceleration, jerk)
    assert filtered.duration == pytest.approx(law.duration, rel=1e-12)
    tau = np.linspace(0.0, law.duration, 777)
    for ours, theirs in zip(filtered(tau), law(tau)):
        np.testing.assert_allclose(ours, theirs, atol=1e-9 * max(1.0, np.max(np.abs(theirs))))


def test_the_geodesic_with_a_jerk_limit_is_seven_phase():
    result = optimal('geodesic', max_angular_jerk=J)
    assert result.duration == pytest.approx(1.8373 / W + W / A + A / J, rel=1e-4)  # 1.9197
    assert result.peak_angular_jerk <= J * (1 + 1e-12)


# --- curved paths ---------------------------------------------------------------------------

def brute_force(rates, velocity, acceleration, grid=20000):
    """Reachability of x = s'^2 on a fine grid, u per interval found by bisection (slow)."""
    s = np.linspace(0.0, 1.0, grid + 1)
    omega, alpha = rates(s)
    bb = np.sum(omega**2, axis=1)
    cross = np.linalg.norm(np.cross(alpha, omega), axis=1)
    # x is capped by the velocity limit and where no u keeps |alpha| <= A.
    cap = np.minimum(velocity**2 / np.maximum(bb, 1e-300),
                     acceleration * np.sqrt(bb) / np.maximum(cross, 1e-300))
    step = 1.0 / grid

    def largest(x, i, sign):
        # The largest (sign 1) or least (sign -1) u with |alpha x + omega u| <= A at node i.
        a, b = alpha[i] * x, omega[i]
        bb, ab = b @ b, a @ b
        root = ab * ab - bb * (a @ a - acceleration**2)
        return (-ab + sign * math.sqrt(max(root, 0.0))) / bb
    top = np.zeros(grid + 1)
    for i in range(grid - 1, -1, -1):
        top[i] = min(cap[i], top[i + 1] - 2 * step * largest(top[i + 1], i + 1, -1))
    x = np.zeros(grid + 1)
    for i in range(grid):
        x[i + 1] = min(top[i + 1], x[i] + 2 * step * largest(x[i], i, 1))
    root = np.sqrt(x)
    return float(np.sum(2 * step / (root[:-1] + root[1:])))


@pytest.mark.parametrize('parameterization', CURVED)
def test_curved_paths_take_the_brute_force_time(parameterization):
    _, rates = rates_of(parameterization)
    timed = time_path(rates, 'optimal', np.linspace(0, 1, 100), 1.0, W, A)
    reference = brute_force(rates, W, A)
    # Ours is the coarser grid: slower by its discretization (most on nlerp, whose law rides
    # its velocity limit), never faster than the optimum.
    assert 1.0 - 1e-4 <= timed.duration / reference <= 1.001


@pytest.mark.parametrize('parameterization', CURVED + ('geodesic', 'spline'))
def test_the_duration_does_not_depend_on_the_samples(parameterization):
    vias = VIAS if parameterization == 'spline' else ()
    durations = [optimal(parameterization, samples=n, waypoints=vias).duration
                 for n in (10, 100, 1001)]
    assert max(durations) / min(durations) - 1.0 <= 1e-6


def limits_hold(result, velocity=W, acceleration=A, jerk=0.0, slack=1e-9):
    w = np.linalg.norm(result.angular_velocity, axis=-1)
    a = np.linalg.norm(result.angular_acceleration, axis=-1)
    assert np.max(w) <= velocity * (1 + slack)
    assert np.max(a) <= acceleration * (1 + slack)
    assert result.peak_angular_velocity <= velocity * (1 + 1e-12)
    assert result.peak_angular_acceleration <= acceleration * (1 + 1e-12)
    if jerk:
        assert result.peak_angular_jerk <= jerk * (1 + 1e-12)


@pytest.mark.parametrize('parameterization', CURVED + ('geodesic',))
def test_the_limits_hold_at_the_samples_and_between(parameterization):
    result = optimal(parameterization, samples=100)
    limits_hold(result)
    # One of the two is met: the law is as fast as they allow.
    assert max(result.peak_angular_velocity / W, result.peak_angular_acceleration / A) \
        == pytest.approx(1.0, rel=1e-9)
    dense = optimal(parameterization, samples=20001)
    assert dense.duration == pytest.approx(result.duration, rel=1e-6)
    limits_hold(dense, slack=1e-7)


def test_through_waypoints_the_limits_hold_and_lines_stop_only_at_corners():
    for parameterization in ('spline', 'ZYZ', 'geodesic'):
        result = optimal(parameterization, samples=400, waypoints=VIAS)
        limits_hold(result)
        speed = np.linalg.norm(result.angular_velocity, axis=-1)
        at_knots = np.isin(result.tau, result.knots)
        assert np.all(speed[~at_knots][1:-1] > 0)
        if parameterization == 'spline':  # never stops inside
            assert np.all(speed[1:-1] > 0)
        else:  # a piecewise line stops at each corner
            assert np.allclose(speed[at_knots], 0.0, atol=1e-12)


@pytest.mark.parametrize('parameterization', ('ZYZ', 'rotation_vector', 'spline'))
def test_a_jerk_limit_holds_on_curved_paths(parameterization):
    vias = VIAS if parameterization == 'spline' else ()
    result = optimal(parameterization, samples=2001, waypoints=vias, max_angular_jerk=J)
    limits_hold(result, jerk=J)
    dt = np.diff(result.tau)
    jerk = np.linalg.norm(np.diff(result.angular_acceleration, axis=0), axis=-1) / dt
    assert np.max(jerk) <= J * (1 + 1e-3)  # differences of the analytic alpha
    free = optimal(parameterization, samples=2001, waypoints=vias)
    assert free.duration < result.duration <= 1.2 * free.duration


@pytest.mark.parametrize('parameterization', ('ZYZ', 'quaternion', 'spline'))
def test_rates_agree_with_central_differences(parameterization):
    vias = VIAS if parameterization == 'spline' else ()
    result = optimal(parameterization, samples=4001, waypoints=vias)
    rotations = Rotation.from_quat(result.quaternions)
    tau, h = result.tau, np.diff(result.tau)
    # omega (fixed frame) from R(t+) R(t-)^T over 2h, alpha from omega's differences, inside
    # the intervals of constant s'' (the law's corners are where alpha steps).
    omega = (rotations[2:] * rotations[:-2].inv()).as_rotvec() / (tau[2:] - tau[:-2])[:, None]
    error = np.linalg.norm(omega - result.angular_velocity[1:-1], axis=-1)
    assert np.median(error) < 1e-5 * W and np.max(error) < 1e-3 * W
    alpha = (result.angular_velocity[2:] - result.angular_velocity[:-2]) / (
        tau[2:] - tau[:-2])[:, None]
    error = np.linalg.norm(alpha - result.angular_acceleration[1:-1], axis=-1)
    assert np.median(error) < 1e-3 * A
    assert np.all(h > 0)


@settings(max_examples=15)
@given(st.lists(st.floats(-1, 1), min_size=8, max_size=8).filter(
    lambda v: np.linalg.norm(v[:4]) > 0.1 and np.linalg.norm(v[4:]) > 0.1),
    st.sampled_from(CURVED), st.sampled_from([(W, A), (0.3, 5.0), (5.0, 0.3)]))
def test_optimal_is_never_slower_than_any_other_timing(values, parameterization, limits):
    start, goal = values[:4], values[4:]
    results = {timing: plan(PlanRequest(start=start, goal=goal,
                                        parameterization=parameterization, timing=timing,
                                        duration=1e-6, max_angular_velocity=limits[0],
                                        max_angular_acceleration=limits[1]))
               for timing in ('optimal', 'trapezoidal', 'cubic', 'quintic')}
    best = results.pop('optimal')
    assert best.ok, best.message
    limits_hold(best, *limits)
    for timing, other in results.items():
        assert best.duration <= other.duration * (1 + 1e-3), timing


@pytest.mark.parametrize('parameterization', ('XYZ', 'geodesic', 'quaternion', 'spline'))
def test_a_path_that_does_not_move_rests_for_the_duration(parameterization):
    # Found by the fuzz test: the zero-length law divided by the duration optimal ignores.
    vias = [QA] if parameterization == 'spline' else ()
    result = plan(PlanRequest(start=QA, goal=QA, parameterization=parameterization,
                              timing='optimal', duration=2.0, max_angular_acceleration=A,
                              waypoints=vias))
    assert result.ok, result.message
    assert result.duration == pytest.approx(2.0) and np.all(np.diff(result.tau) > 0)
    np.testing.assert_allclose(result.angular_velocity, 0.0, atol=1e-12)


# --- joint limits and refusals ------------------------------------------------------------

def test_joint_limits_bound_each_angle_and_one_is_met():
    result = plan(PlanRequest(start=QA, goal=QB, parameterization='ZYZ', timing='optimal',
                              max_angle_rate=1.0, max_angle_acceleration=2.0))
    assert result.ok, result.message
    assert np.max(result.peak_angle_rates) == pytest.approx(1.0, rel=1e-9) or \
        np.max(result.peak_angle_accelerations) == pytest.approx(2.0, rel=1e-9)
    assert np.all(result.peak_angle_rates <= 1.0 * (1 + 1e-12))
    angles = np.unwrap(result.angles, axis=0)
    rates = np.diff(angles, axis=0) / np.diff(result.tau)[:, None]
    assert np.max(np.abs(rates)) <= 1.0 * (1 + 1e-9)
    # The angles move on one line, so the largest step is the one that binds: bang-coast-bang.
    step = np.max(np.abs(compare(START, GOAL, 'ZYZ', 100).best.step))
    expected = step / 1.0 + 1.0 / 2.0 if step * 2.0 > 1.0 else 2 * math.sqrt(step / 2.0)
    assert result.duration == pytest.approx(expected, rel=1e-9)
    for timing in ('cubic', 'quintic', 'trapezoidal'):
        other = plan(PlanRequest(start=QA, goal=QB, parameterization='ZYZ', timing=timing,
                                 max_angle_rate=1.0, max_angle_acceleration=2.0))
        assert other.ok and other.duration >= result.duration
        assert np.max(other.peak_angle_rates) <= 1.0 * (1 + 1e-9)
        assert np.max(other.peak_angle_accelerations) <= 2.0 * (1 + 1e-9)


@pytest.mark.parametrize('fields, reason', [
    ({'timing': 'optimal'}, 'timing optimal needs max_angular_acceleration'),
    ({'timing': 'optimal', 'max_angular_velocity': 1.0}, 'needs max_angular_acceleration'),
    ({'timing': 'linear', 'max_angular_jerk': 1.0}, 'max_angular_jerk 1.0 needs timing'),
    ({'timing': 'cubic', 'max_angular_jerk': 1.0}, 'the jerk of cubic is unbounded'),
    ({'timing': 'trapezoidal', 'max_angular_jerk': 1.0}, 'the jerk of trapezoidal'),
    ({'timing': 'optimal', 'max_angle_rate': 1.0, 'max_angular_acceleration': 1.0},
     'max_angle_rate 1.0 is for the angles of an Euler sequence'),
    ({'timing': 'quintic', 'max_angle_acceleration': 1.0},
     'parameterization geodesic has none'),
    ({'timing': 'optimal', 'max_angular_jerk': -1.0}, 'max_angular_jerk must be'),
])
def test_refusals_name_the_reason(fields, reason):
    result = plan(PlanRequest(start=QA, goal=QB, **fields))
    assert result.level == 'ERROR' and reason in result.message, result.message


# --- reachability from a moving start -------------------------------------------------------

def turn(theta: float, nodes: int = GRID + 1):
    """Return the grid of s and omega_s, alpha_s (nodes, 3) of a geodesic of angle theta."""
    return (np.linspace(0.0, 1.0, nodes), np.tile([0.0, 0.6 * theta, 0.8 * theta], (nodes, 1)),
            np.zeros((nodes, 3)))


def moving_time(theta: float, speed: float, velocity: float, acceleration: float) -> float:
    """Return the fastest time over theta from ``speed`` to rest: accelerate, cruise, brake."""
    peak = min(velocity, math.sqrt(acceleration * theta + speed**2 / 2))
    cruise = (theta - (2 * peak**2 - speed**2) / (2 * acceleration)) / peak
    return (peak - speed) / acceleration + peak / acceleration + cruise


@pytest.mark.parametrize('theta, speed, velocity, acceleration', [
    (2.0, 0.5, 1.0, 1.0), (0.3, 0.9, 1.0, 2.0), (3.0, 1.0, 1.0, 0.5), (1.0, 0.1, 5.0, 1.0),
    (1.5, W, W, A)])
def test_from_a_moving_start_the_geodesic_takes_the_closed_form_time(
        theta, speed, velocity, acceleration):
    start = (speed / theta) ** 2
    law = reachability(*turn(theta), Limits(velocity, acceleration), start=start)
    assert law.v[0] == math.sqrt(start)
    # Second order in the interval where a switch falls between nodes: 8e-7 measured.
    assert law.duration == pytest.approx(moving_time(theta, speed, velocity, acceleration),
                                         rel=2e-6)
    assert law(np.array([law.duration]))[1][0] == 0.0


def test_a_start_too_fast_to_stop_within_the_path_is_refused():
    theta, acceleration = 0.5, 2.0
    fastest = math.sqrt(2 * acceleration * theta)  # braking all the way
    nodes, omega, alpha = turn(theta)
    braking = reachability(nodes, omega, alpha, Limits(10.0, acceleration),
                           start=(fastest / theta) ** 2 * (1 - 1e-9))
    assert braking.duration == pytest.approx(fastest / acceleration, rel=1e-6)
    with pytest.raises(Unreachable, match=r'start_angular_velocity of norm 1\.41421 rad/s: the'
                       ' spline cannot stop within its length from that speed'):
        reachability(nodes, omega, alpha, Limits(10.0, acceleration),
                     start=(fastest / theta) ** 2 * (1 + 1e-9), path='the spline')
    assert issubclass(Unreachable, ValueError)


def test_a_start_faster_than_the_turn_at_the_start_allows_is_refused():
    # |alpha_s x omega_s| / |omega_s| = 2 at s = 0: x = s'^2 above A / 2 leaves no u there.
    nodes = np.linspace(0.0, 1.0, GRID + 1)
    omega = np.tile([1.0, 0.0, 0.0], (GRID + 1, 1))
    alpha = np.tile([0.0, 2.0, 0.0], (GRID + 1, 1))
    law = reachability(nodes, omega, alpha, Limits(0.0, 1.0), start=0.5 * (1 - 1e-12))
    assert law.v[0] == math.sqrt(0.5 * (1 - 1e-12))
    with pytest.raises(Unreachable, match='the path turns too sharply at its start'):
        reachability(nodes, omega, alpha, Limits(0.0, 1.0), start=0.5 * (1 + 1e-9))


def test_a_start_at_the_velocity_limit_is_not_capped_below_it_by_rounding():
    # x_0 = W^2 / |omega_s|^2 may round a step above the cap the limit puts on x at s = 0.
    theta = 1.3
    nodes, omega, alpha = turn(theta)
    start = (W / theta) ** 2 * (1 + 1e-15)
    law = reachability(nodes, omega, alpha, Limits(W, A), start=start)
    assert law.v[0] == math.sqrt(start)
    assert np.all(law.v[1:] * theta <= W * (1 + 1e-15))
