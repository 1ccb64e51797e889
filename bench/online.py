#!/usr/bin/env python3
"""
Plans from a moving start (issue 24) side by side with Ruckig: arrival, limits, cost.

Limits |omega| <= 1 rad/s, |alpha| <= 2 rad/s^2 and a jerk of 10 rad/s^3 (Euclidean norms,
fixed frame); every plan of so3_interp comes from ``plan()`` (geodesic, timing optimal,
N = 200 samples).  Ruckig (``pip install ruckig``) is a benchmark and test dependency only.

1. Aligned re-targets: moving along an axis at 0.05 to 1 rad/s towards a goal further
   along it (0.05 to 3 rad), Ruckig's one-DoF time-optimal result with the same limits is
   the optimum.  Goal: arrival within 1e-3 relative of it, every case.
2. 200 seeded random re-targets: a Haar-random start moving at up to omega_max in a random
   direction (alpha_0 = 0: a motion at constant omega), a Haar-random goal.  Checked on
   every sample of the plan: |omega|, |alpha| and the jerk (differences of alpha) within
   the limits, omega(0) = omega_0 and alpha(0) = 0 (continuous across the switch), the
   last sample at the goal at rest.  Ruckig's baseline is what an engineer gets from it
   without a method for SO(3): its three DoFs are the rotation vector r = log(R_goal^T R),
   from r, r' and r'' at the start (central differences of the motion at constant omega)
   to rest at 0, with per-axis limits omega_max / sqrt(3), alpha_max / sqrt(3) and
   j_max / sqrt(3) (a box inside each ball), time-synchronized (its default).  Goals: the
   ratio of arrivals, ours over Ruckig's, median <= 0.85 and max <= 1.0.
3. Cost: ``plan()``'s own time per re-plan (median and p99 over the random re-targets, N =
   100) and Ruckig's ``calculate`` for the same three DoFs, for scale; the node's figures
   are in bench/online_node.py.

It prints figures and verdicts and asserts only that the plans are served.  ``--quick``
runs 20 random re-targets and 5 aligned ones, a CI smoke, not for quoting:

    python3 bench/online.py [--quick]
"""

import argparse
import math
import sys
import time

# First: common puts this checkout on sys.path.
from common import machine, percentile, table, verdict

import numpy as np  # noqa: I100
from scipy.spatial.transform import Rotation
from so3_interp import plan, PlanRequest

try:
    import ruckig
except ImportError:  # the benchmark says so instead
    ruckig = None

V, A, J = 1.0, 2.0, 10.0
SAMPLES = 200
#: Central difference step (s) of the baseline's start state in the rotation-vector chart.
STEP = 1e-5


def ruckig_arrival(position, velocity, acceleration, limits):
    """Return Ruckig's time-synchronized arrival at rest at 0 and its calculate time (s)."""
    dofs = len(position)
    given = ruckig.InputParameter(dofs)
    given.current_position = list(position)
    given.current_velocity = list(velocity)
    given.current_acceleration = list(acceleration)
    given.target_position = [0.0] * dofs
    given.target_velocity = [0.0] * dofs
    given.target_acceleration = [0.0] * dofs
    given.max_velocity = [limits[0]] * dofs
    given.max_acceleration = [limits[1]] * dofs
    given.max_jerk = [limits[2]] * dofs
    trajectory = ruckig.Trajectory(dofs)
    generator = ruckig.Ruckig(dofs)
    start = time.perf_counter()
    result = generator.calculate(given, trajectory)
    spent = time.perf_counter() - start
    if result != ruckig.Result.Working:
        raise RuntimeError(f'ruckig: {result}')
    return trajectory.duration, spent


def request(start, goal, omega, samples=SAMPLES):
    return PlanRequest(start=start, goal=goal, timing='optimal', max_angular_velocity=V,
                       max_angular_acceleration=A, max_angular_jerk=J, samples=samples,
                       start_angular_velocity=tuple(omega))


def served(result):
    if not result.ok:
        raise SystemExit(f'online: a plan was refused: {result.message}')
    return result


def checks(result, start, goal, omega):
    """Return the worst of each check of one plan (limits as ratios, errors as numbers)."""
    tau = result.tau
    dt = np.diff(tau)
    rates = np.linalg.norm(result.angular_velocity, axis=-1)
    accelerations = np.linalg.norm(result.angular_acceleration, axis=-1)
    jerks = np.linalg.norm(np.diff(result.angular_acceleration, axis=0), axis=-1) / dt
    arrival = (Rotation.from_quat(goal).inv()
               * Rotation.from_quat(result.quaternions[-1])).magnitude()
    return {'omega / limit': rates.max() / V, 'alpha / limit': accelerations.max() / A,
            'jerk / limit': jerks.max() / J,
            'omega(0) error': float(np.max(np.abs(result.angular_velocity[0] - omega))),
            'alpha(0)': float(np.max(np.abs(result.angular_acceleration[0]))),
            'goal angle': arrival, 'omega at the end': rates[-1]}


def aligned(count):
    """Part 1: moving along an axis towards a goal further along it."""
    rng = np.random.default_rng(24)
    ratios = []
    for k in range(count):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        start = Rotation.random(random_state=int(rng.integers(1 << 30)))
        speed = 0.05 + 0.95 * k / max(count - 1, 1)
        angle = rng.uniform(0.05, 3.0)
        goal = Rotation.from_rotvec(angle * axis) * start
        result = served(plan(request(start.as_quat(), goal.as_quat(), speed * axis)))
        optimum, _ = ruckig_arrival([-angle], [speed], [0.0], (V, A, J))
        ratios.append(result.duration / optimum)
        assert dict(result.report)['path'] == 'geodesic'
    worst = max(abs(r - 1.0) for r in ratios)
    print(f'{count} aligned re-targets: ours / Ruckig one-DoF, worst |ratio - 1| = {worst:.2e}'
          f' (goal <= 1e-3): {verdict(worst <= 1e-3)}')
    # For scale: the per-axis baseline on a motion along one of its axes' diagonals.
    box = ruckig_arrival([-2.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0] * 3,
                         (V / math.sqrt(3), A / math.sqrt(3), J / math.sqrt(3)))[0]
    print(f'(the per-axis baseline on an aligned 2 rad re-target at 0.5 rad/s takes'
          f' {box / ruckig_arrival([-2.0], [0.5], [0.0], (V, A, J))[0]:.3f} x the optimum)')


def random_retargets(count):
    """Part 2: random moving starts, random goals, against the per-axis baseline."""
    rng = np.random.default_rng(2024)
    ratios, worst, ours, theirs = [], {}, [], []
    for _ in range(count):
        start = Rotation.random(random_state=int(rng.integers(1 << 30)))
        goal = Rotation.random(random_state=int(rng.integers(1 << 30)))
        direction = rng.normal(size=3)
        omega = direction / np.linalg.norm(direction) * V * rng.uniform(0.0, 1.0)
        result = served(plan(request(start.as_quat(), goal.as_quat(), omega)))
        for key, value in checks(result, start.as_quat(), goal.as_quat(), omega).items():
            worst[key] = max(worst.get(key, 0.0), value)
        chart = [(goal.inv() * Rotation.from_rotvec(t * omega) * start).as_rotvec()
                 for t in (-STEP, 0.0, STEP)]
        rate = (chart[2] - chart[0]) / (2 * STEP)
        curve = (chart[2] - 2 * chart[1] + chart[0]) / STEP**2
        box = (V / math.sqrt(3), A / math.sqrt(3), J / math.sqrt(3))
        baseline, spent = ruckig_arrival(chart[1], rate, curve, box)
        ratios.append(result.duration / baseline)
        small = request(start.as_quat(), goal.as_quat(), omega, samples=100)
        begin = time.perf_counter()
        plan(small)
        ours.append(time.perf_counter() - begin)
        theirs.append(spent)
    ratios = np.array(ratios)
    median, top = float(np.median(ratios)), float(np.max(ratios))
    print(f'\n{count} random re-targets: arrival ours / per-axis Ruckig, median {median:.3f}'
          f' (goal <= 0.85): {verdict(median <= 0.85)}; max {top:.3f} (goal <= 1.0):'
          f' {verdict(top <= 1.0)}; min {float(np.min(ratios)):.3f}')
    limits = (worst['omega / limit'] <= 1 + 1e-9 and worst['alpha / limit'] <= 1 + 1e-6
              and worst['jerk / limit'] <= 1 + 1e-3)
    ends = (worst['omega(0) error'] <= 1e-12 and worst['alpha(0)'] <= 1e-6
            and worst['goal angle'] <= 1e-9 and worst['omega at the end'] <= 1e-12)
    print(table(['check, worst over the plans', 'value'],
                [(key, f'{value:.3g}') for key, value in worst.items()]))
    print(f'every sample within the limits: {verdict(limits)}; continuous at the switch and at'
          f' rest at the goal: {verdict(ends)}')
    print(f'\ncost per re-plan (N = 100): plan() median {1e6 * np.median(ours):.0f} us, p99'
          f' {1e6 * percentile(ours, 99):.0f} us; Ruckig calculate (3 DoFs) median'
          f' {1e6 * np.median(theirs):.0f} us')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--quick', action='store_true', help='a CI smoke: fewer cases')
    arguments = parser.parse_args()
    print(machine())
    if ruckig is None:
        print('ruckig is not installed (pip install ruckig): nothing to compare with')
        return 0
    aligned(5 if arguments.quick else 40)
    random_retargets(20 if arguments.quick else 200)
    return 0


if __name__ == '__main__':
    sys.exit(main())
