"""
Plans from a moving start (so3_interp.trajectory.online), against independent oracles.

Ruckig (the jerk-limited online trajectory generator, a test dependency) gives the optimal
arrival of one axis; scipy's Rotation gives the orientations' differences, from which the
angular velocity is recomputed; nothing expected is computed by the code under test.
"""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
import ruckig
from scipy.spatial.transform import Rotation

from so3_interp.trajectory.online import _plan_axis, moving_start

V, A, J = 1.0, 2.0, 10.0


def ruckig_arrival(distance, speed, acceleration, velocity, limit, jerk):
    """Return Ruckig's time-optimal arrival of one axis at rest at ``distance``."""
    given_ = ruckig.InputParameter(1)
    given_.current_position, given_.current_velocity = [0.0], [speed]
    given_.current_acceleration = [acceleration]
    given_.target_position, given_.target_velocity, given_.target_acceleration = \
        [distance], [0.0], [0.0]
    given_.max_velocity, given_.max_acceleration, given_.max_jerk = [velocity], [limit], [jerk]
    trajectory = ruckig.Trajectory(1)
    assert ruckig.Ruckig(1).calculate(given_, trajectory) == ruckig.Result.Working
    return trajectory.duration


def axis_cases(count, jerk, seed):
    """Random one-axis problems whose start can be ramped out within the velocity limit."""
    rng = np.random.default_rng(seed)
    cases = []
    while len(cases) < count:
        distance = rng.uniform(-3, 3) if len(cases) % 4 else rng.uniform(-0.05, 0.05)
        speed = rng.uniform(-V, V)
        start = rng.uniform(-A, A) if jerk < math.inf else 0.0
        if abs(speed + start * abs(start) / (2 * jerk)) <= V:
            cases.append((distance, speed, start))
    return cases


@pytest.mark.parametrize('jerk', [math.inf, J, 100.0])
def test_one_axis_is_ruckigs_optimum(jerk):
    for distance, speed, start in axis_cases(300, jerk, 1):
        axis = _plan_axis(distance, speed, start, V, A, jerk)
        expected = ruckig_arrival(distance, speed, start, V, A, jerk)
        assert axis.duration == pytest.approx(expected, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize('jerk', [math.inf, J])
def test_one_axis_starts_in_its_state_and_rests_at_its_target(jerk):
    for distance, speed, start in axis_cases(100, jerk, 2):
        axis = _plan_axis(distance, speed, start, V, A, jerk)
        tau = np.linspace(0.0, axis.duration, 3001)
        p, v, a = axis(tau)
        assert (p[0], v[0]) == (0.0, speed)
        if jerk < math.inf:
            assert a[0] == pytest.approx(start, abs=1e-12)
            assert np.all(np.abs(np.diff(a)) <= jerk * np.diff(tau) * (1 + 1e-9) + 1e-12)
        assert p[-1] == pytest.approx(distance, abs=1e-10)
        assert (v[-1], a[-1]) == (0.0, 0.0)
        assert np.max(np.abs(v)) <= V * (1 + 1e-9)
        assert np.max(np.abs(a)) <= A * (1 + 1e-9)


def random_unit(rng):
    vector = rng.normal(size=3)
    return vector / np.linalg.norm(vector)


def check_motion(start, goal, omega, alpha, jerk, samples=801):
    """Plan and check against scipy: start state, limits, continuity, rest at the goal."""
    t = np.linspace(0.0, 1.0, samples)
    motion, sampled = moving_start(start, goal, omega, alpha, V, A, jerk, t)
    q, tau = sampled.quaternions, sampled.tau
    rotations = Rotation.from_quat(q)
    # The start, and the goal at rest.
    assert np.allclose(q[0], start, atol=1e-15)
    assert (Rotation.from_quat(goal).inv() * rotations[-1]).magnitude() < 1e-9
    assert np.allclose(sampled.omega[0], omega, atol=1e-12)
    assert np.allclose(sampled.omega[-1], 0.0, atol=1e-12)
    if jerk:
        assert np.allclose(sampled.alpha[0], alpha, atol=1e-6)
    dt = tau[1] - tau[0]
    if dt == 0.0:  # at rest at the goal already: nothing moves
        assert not np.any(omega) and motion.duration == 0.0
        return motion, sampled
    # omega from scipy's central differences of the orientations (fixed frame).
    steps = (rotations[2:] * rotations[:-2].inv()).as_rotvec() / (2 * dt)
    scale = max(np.max(np.abs(steps)), 1e-9)
    assert np.max(np.abs(steps - sampled.omega[1:-1])) <= 5e-3 * scale
    # Limits at every sample, and no jump: |omega| and the change of omega between samples.
    assert np.max(np.linalg.norm(sampled.omega, axis=-1)) <= V * (1 + 1e-9)
    assert np.max(np.linalg.norm(sampled.alpha, axis=-1)) <= A * (1 + 1e-6)
    change = np.linalg.norm(np.diff(sampled.omega, axis=0), axis=-1)
    assert np.all(change <= A * dt * (1 + 1e-6))
    return motion, sampled


def test_along_the_geodesic_is_the_geodesic_at_ruckigs_optimum():
    rng = np.random.default_rng(3)
    for _ in range(20):
        start = Rotation.random(random_state=rng.integers(1 << 30)).as_quat()
        axis = random_unit(rng)
        angle = rng.uniform(0.2, 3.0)
        goal = (Rotation.from_rotvec(angle * axis) * Rotation.from_quat(start)).as_quat()
        speed = rng.uniform(-V, V)
        for jerk in (0.0, J):
            motion, sampled = check_motion(start, goal, speed * axis, np.zeros(3), jerk)
            assert motion.geodesic
            expected = ruckig_arrival(angle, speed, 0.0, V, A, jerk or math.inf)
            assert motion.duration == pytest.approx(expected, rel=1e-9)
            # On the geodesic: every sample's rotation vector from the start lies on its axis.
            steps = (Rotation.from_quat(sampled.quaternions)
                     * Rotation.from_quat(start).inv()).as_rotvec()
            assert np.max(np.linalg.norm(np.cross(steps, axis), axis=-1)) < 1e-9


@pytest.mark.parametrize('jerk', [0.0, J])
def test_any_start_leaves_in_its_state_and_arrives_at_rest(jerk):
    rng = np.random.default_rng(4)
    for _ in range(25):
        start = Rotation.random(random_state=rng.integers(1 << 30)).as_quat()
        goal = Rotation.random(random_state=rng.integers(1 << 30)).as_quat()
        omega = random_unit(rng) * rng.uniform(0.0, V)
        alpha = random_unit(rng) * rng.uniform(0.0, 0.5 * A) if jerk else np.zeros(3)
        motion, sampled = check_motion(start, goal, omega, alpha, jerk)
        assert not motion.geodesic
        if jerk:
            tau = sampled.tau
            jumps = np.linalg.norm(np.diff(sampled.alpha, axis=0), axis=-1)
            assert np.all(jumps <= J * np.diff(tau) * (1 + 1e-3) + 1e-9)


@settings(max_examples=40, deadline=None)
@given(angle=st.sampled_from([0.0, 1e-9, 1e-4, 1.0, math.pi - 1e-6, math.pi]),
       along=st.floats(-1.0, 1.0), across=st.floats(0.0, 1.0))
def test_angles_near_zero_and_half_turn(angle, along, across):
    start = np.array([0.0, 0.0, 0.0, 1.0])
    goal = Rotation.from_rotvec([0.0, 0.0, angle]).as_quat()
    omega = np.array([across * 0.6, 0.0, along * 0.8])
    check_motion(start, goal, omega, np.zeros(3), J, samples=401)


def test_a_start_at_rest_on_the_geodesic_is_the_seven_phase_law():
    start = np.array([0.0, 0.0, 0.0, 1.0])
    goal = Rotation.from_rotvec([0.0, 2.0, 0.0]).as_quat()
    motion, _ = check_motion(start, goal, np.zeros(3), np.zeros(3), J)
    assert motion.geodesic
    assert motion.duration == pytest.approx(ruckig_arrival(2.0, 0.0, 0.0, V, A, J), rel=1e-12)


def test_starts_with_any_acceleration_within_the_limits_are_served():
    rng = np.random.default_rng(6)
    t = np.linspace(0.0, 1.0, 400)
    for k in range(40):
        start = Rotation.random(random_state=rng.integers(1 << 30)).as_quat()
        goal = Rotation.random(random_state=rng.integers(1 << 30)).as_quat()
        omega = random_unit(rng) * rng.uniform(0.0, V)
        alpha = random_unit(rng) * (A if k % 4 == 0 else rng.uniform(0.0, A))
        motion, sampled = moving_start(start, goal, omega, alpha, V, A, J, t)
        assert np.allclose(sampled.omega[0], omega, atol=1e-12)
        assert np.allclose(sampled.alpha[0], alpha, atol=1e-6)
        assert (Rotation.from_quat(goal).inv()
                * Rotation.from_quat(sampled.quaternions[-1])).magnitude() < 1e-9
        assert np.max(np.linalg.norm(sampled.alpha, axis=-1)) <= A * (1 + 1e-6)
        # Where alpha_0 pushes |omega| up, ramping it out at the jerk limit overshoots
        # by at most |alpha_0|^2 / (2 J); otherwise omega keeps within its limit.
        push = max(float(alpha @ omega) / max(np.linalg.norm(omega), 1e-300), 0.0)
        bound = V if push == 0.0 else V + A * A / (2 * J)
        assert np.max(np.linalg.norm(sampled.omega, axis=-1)) <= bound * (1 + 1e-9)
