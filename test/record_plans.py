"""
Record plan()'s answers to a few hundred varied requests, for test_recorded_plans.py.

The answers were recorded at commit f53f705, before issue 25 made the small plans lean, so
that test checks that the lean path changed no answer.  Run it again only to record anew,
from a checkout whose answers are trusted::

    python3 test/record_plans.py

The requests are drawn here (scipy builds the gimbal-locked ends, not the package) and stored
with the answers, so the test does not depend on this script or on a random generator.
"""

import json
import math
from pathlib import Path
import sys

import numpy as np
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from so3_interp.planner import plan, PlanRequest  # noqa: E402

#: Where the answers are kept: the requests and reports as JSON, the arrays in one npz.
RECORDED = Path(__file__).resolve().parent / 'data' / 'recorded_plans'
#: The array fields of a Plan that are recorded (None is recorded as absent).
ARRAYS = ('t', 'quaternions', 'positions', 'angles', 'distances', 'tau', 'angular_velocity',
          'angular_acceleration', 'linear_velocity', 'linear_acceleration', 's',
          'peak_angle_rates', 'peak_angle_accelerations', 'knots')
#: The scalar fields of a Plan that are recorded.
SCALARS = ('duration', 'peak_angular_velocity', 'peak_angular_acceleration',
           'peak_angular_jerk')
SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ',
             'ZYZ')
OTHERS = ('geodesic', 'rotation_vector', 'quaternion')
COMBINATIONS = ('SSS', 'SSL', 'SLS', 'SLL', 'LSS', 'LSL', 'LLS', 'LLL')
TRANSITIONS = ('1A1B', '1A2B', '2A1B', '2A2B')
NORMS = ('1', '2', 'inf', 'fro', 'angle')
PROFILES = ('linear', 'cubic', 'quintic', 'trapezoidal', 'optimal')


def quaternion(rng) -> list:
    """Return a random unit quaternion, in the order x, y, z, w."""
    q = rng.normal(size=4)
    return list(q / np.linalg.norm(q))


def locked(rng, sequence: str, offset: float = 0.0) -> list:
    """Return a quaternion at (or ``offset`` from) the gimbal lock of ``sequence``."""
    symmetric = sequence[0] == sequence[2]
    beta = (rng.choice([0.0, math.pi]) if symmetric
            else rng.choice([math.pi / 2, -math.pi / 2])) + offset
    angles = [rng.uniform(-math.pi, math.pi), beta, rng.uniform(-math.pi, math.pi)]
    return list(Rotation.from_euler(sequence, angles).as_quat())


def near(q: list, angle: float, rng) -> list:
    """Return a quaternion ``angle`` away from ``q`` about a random axis."""
    axis = rng.normal(size=3)
    step = Rotation.from_rotvec(angle * axis / np.linalg.norm(axis))
    return list((step * Rotation.from_quat(q)).as_quat())


def limits(rng, timing: str) -> dict:
    """Return rate limits for ``timing``: none, or some of velocity, acceleration, jerk."""
    fields = {}
    if timing == 'linear':  # it steps its velocity: an acceleration limit is refused
        return {'max_angular_velocity': 2.0} if rng.random() < 0.5 else {}
    if rng.random() < 0.5:
        fields['max_angular_velocity'] = float(rng.choice([0.5, 2.0]))
    if timing == 'optimal' or rng.random() < 0.4:
        fields['max_angular_acceleration'] = float(rng.choice([1.0, 5.0]))
    if timing in ('optimal', 'quintic') and rng.random() < 0.4:
        fields['max_angular_jerk'] = float(rng.choice([10.0, 50.0]))
    if timing == 'optimal' and 'max_angular_velocity' not in fields:
        fields['max_angular_velocity'] = 1.5
    return fields


def two_orientation(rng) -> list:
    """Draw plans of two orientations: every parameterization, choice, norm and timing."""
    requests = []
    for k in range(150):
        parameterization = (SEQUENCES + OTHERS)[k % 15]
        euler = parameterization in SEQUENCES
        start = quaternion(rng)
        kind = k // 15 % 5
        if kind == 1:  # theta near 0, or exactly 0
            goal = near(start, float(rng.choice([0.0, 1e-9, 1e-5])), rng)
        elif kind == 2:  # theta near pi
            goal = near(start, math.pi - float(rng.choice([0.0, 1e-9, 1e-4])), rng)
        elif kind == 3 and euler:  # an end at (or near) gimbal lock
            offset = float(rng.choice([0.0, 0.0, 1e-8, 1e-4]))
            goal = locked(rng, parameterization, offset)
            if rng.random() < 0.5:
                start, goal = goal, start
        else:
            goal = quaternion(rng)
        timing = PROFILES[int(rng.integers(5))]
        fields = dict(start=start, goal=goal, parameterization=parameterization,
                      samples=int(rng.choice([2, 3, 17, 40, 100])),
                      norm=NORMS[int(rng.integers(5))], timing=timing,
                      duration=float(rng.choice([0.5, 1.0, 3.0])), **limits(rng, timing))
        if euler and rng.random() < 0.6:
            fields['combination'] = COMBINATIONS[int(rng.integers(8))]
        if euler and rng.random() < 0.6:
            fields['transition'] = TRANSITIONS[int(rng.integers(4))]
        if euler and rng.random() < 0.25:
            fields['max_angle_rate'] = 3.0
            fields['max_angle_acceleration'] = 8.0
        if rng.random() < 0.2:
            fields['start_position'] = list(rng.normal(size=3))
            fields['goal_position'] = list(rng.normal(size=3))
        if rng.random() < 0.1:  # normalized, with a warning
            fields['start'] = list(1.5 * np.asarray(fields['start']))
        if rng.random() < 0.1:
            fields['lock_tolerance'] = 1e-3
        requests.append(fields)
    return requests


def through(rng) -> list:
    """Draw plans through waypoints: piecewise lines and the spline, with or without times."""
    requests = []
    names = ('ZYZ', 'XYZ', 'ZYX', 'geodesic', 'quaternion', 'rotation_vector', 'spline')
    for k in range(70):
        parameterization = names[k % len(names)]
        count = int(rng.integers(1, 5))
        waypoints = [quaternion(rng) for _ in range(count)]
        if parameterization in SEQUENCES and rng.random() < 0.3:
            waypoints[0] = locked(rng, parameterization)
        timing = 'optimal' if parameterization == 'spline' and rng.random() < 0.5 else (
            'linear' if parameterization == 'spline' else PROFILES[int(rng.integers(5))])
        fields = dict(start=quaternion(rng), goal=quaternion(rng), waypoints=waypoints,
                      parameterization=parameterization,
                      samples=int(rng.choice([count + 2, 20, 60, 100])),
                      norm=NORMS[int(rng.integers(5))], timing=timing, **limits(rng, timing))
        if parameterization == 'spline':
            fields.pop('max_angular_jerk', None)
        if rng.random() < 0.4:
            fields['times'] = list(np.cumsum(rng.uniform(0.3, 1.5, size=count + 2)) - 0.3)
            fields['times'][0] = 0.0
        if rng.random() < 0.3:
            fields['waypoint_positions'] = [list(rng.normal(size=3)) for _ in range(count)]
        if parameterization in SEQUENCES and rng.random() < 0.4:
            fields['combination'] = COMBINATIONS[int(rng.integers(8))]
        requests.append(fields)
    return requests


def moving(rng) -> list:
    """Draw plans from a moving start: the geodesic's optimal timing, and the spline's."""
    requests = []
    for k in range(50):
        start, goal = quaternion(rng), quaternion(rng)
        velocity = 2.0
        omega = rng.normal(size=3)
        omega *= rng.uniform(0.0, 0.9) * velocity / np.linalg.norm(omega)
        fields = {'start': start, 'goal': goal, 'parameterization': 'geodesic',
                  'timing': 'optimal', 'samples': int(rng.choice([10, 50, 100])),
                  'max_angular_velocity': velocity, 'max_angular_acceleration': 4.0,
                  'start_angular_velocity': list(omega), 'norm': NORMS[int(rng.integers(5))]}
        if k % 5 == 4:
            fields.update(parameterization='spline', waypoints=[quaternion(rng)],
                          max_angular_acceleration=4.0)
        else:
            if k % 2:
                fields['max_angular_jerk'] = float(rng.choice([20.0, 80.0]))
            if k % 3 == 0 and 'max_angular_jerk' in fields:
                alpha = rng.normal(size=3)
                fields['start_angular_acceleration'] = list(alpha * 2.0 / np.linalg.norm(alpha))
            elif k % 3 == 1:  # along the geodesic, towards the goal or away
                axis = (Rotation.from_quat(goal) * Rotation.from_quat(start).inv()).as_rotvec()
                fields['start_angular_velocity'] = list(
                    axis * rng.uniform(-1.0, 1.0) / np.linalg.norm(axis))
        requests.append(fields)
    return requests


def refused(rng) -> list:
    """Return requests plan() refuses: the reason must stay word for word."""
    q = quaternion(rng)
    return [
        {'start': q, 'goal': [0.0, 0.0, 0.0, 0.0]},
        {'start': q, 'goal': q, 'parameterization': 'ABC'},
        {'start': q, 'goal': q, 'samples': 1},
        {'start': q, 'goal': quaternion(rng), 'parameterization': 'ZYZ', 'tolerance': 1e-6},
        {'start': q, 'goal': quaternion(rng), 'timing': 'optimal'},
        {'start': q, 'goal': q, 'max_angle_rate': 1.0},
        {'start': q, 'goal': q, 'start_angular_velocity': [1.0, 0.0, 0.0]},
        {'start': q, 'goal': q, 'duration': -1.0},
        {'start': q, 'goal': q, 'waypoints': [[1.0, 2.0]]},
        {'start': q, 'goal': quaternion(rng), 'max_angular_velocity': 1e-9,
         'max_angular_acceleration': 1e-9},
    ]


def requests() -> list:
    """Return every request recorded, in order."""
    rng = np.random.default_rng(20261222)
    return two_orientation(rng) + through(rng) + moving(rng) + refused(rng)


def answer(fields: dict) -> tuple:
    """Return the plan's JSON-able part and its arrays (name: array) for ``fields``."""
    result = plan(PlanRequest(**fields))
    text = {'level': result.level, 'message': result.message,
            'report': [list(row) for row in result.report],
            'scalars': {name: float(getattr(result, name)) for name in SCALARS}}
    arrays = {name: np.asarray(getattr(result, name), dtype=float) for name in ARRAYS
              if getattr(result, name) is not None}
    return text, arrays


def main() -> int:
    drawn = requests()
    records, arrays = [], {}
    for i, fields in enumerate(drawn):
        text, values = answer(fields)
        records.append({'request': fields, 'answer': text})
        arrays.update({f'{i}.{name}': value for name, value in values.items()})
    RECORDED.parent.mkdir(exist_ok=True)
    RECORDED.with_suffix('.json').write_text(json.dumps(records, indent=0) + '\n')
    np.savez_compressed(RECORDED.with_suffix('.npz'), **arrays)
    served = sum(r['answer']['level'] != 'ERROR' for r in records)
    print(f'{len(records)} requests recorded ({served} served) in {RECORDED}.json and .npz')
    return 0


if __name__ == '__main__':
    sys.exit(main())
