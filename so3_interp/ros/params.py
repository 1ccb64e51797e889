"""
The parameters of the so3_interp node as plain data, and the rules that check a new value.

ROS-free: ``node.py`` turns each :class:`ParameterSpec` into a declaration with a
``ParameterDescriptor`` and calls :func:`validate` from its set-parameters callback, so the
rules are tested without rclpy.
"""

import array
from dataclasses import dataclass
import math
from typing import Any, Optional, Tuple, Union

from ..comparison.near_lock import LOCK_TOLERANCE, LOCK_TOLERANCES
from ..paths.geodesic import SAMPLES
from ..paths.lines import COMBINATIONS, TRANSITIONS
from ..paths.metrics import NORMS
from ..planner import PLAN_PARAMETERIZATIONS
from ..rotations.quaternions import normalize_quaternion
from ..rotations.validation import describe, Number
from ..trajectory.timing import (ANGLE_ACCELERATION, ANGLE_RATE, ANGULAR_ACCELERATION,
                                 ANGULAR_JERK, ANGULAR_VELOCITY, DURATION, PROFILES)

#: How the node publishes ``~/orientation``: one message every duration / (N - 1), all at
#: once, or not at all.
STREAMS = ('realtime', 'burst', 'off')


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter: its name, default (which fixes its type) and what values it accepts."""

    name: str
    default: Union[str, int, float, Tuple[float, ...]]
    description: str
    choices: Tuple[str, ...] = ()  # the allowed strings; empty: see number or constraints
    number: Optional[Number] = None  # a numeric parameter's rule, the core's own
    constraints: str = ''  # in words, for a string that is not a choice
    dynamic_typing: bool = False  # YAML may type a documented value otherwise: see canonical

    @property
    def low(self) -> Optional[float]:
        """Return the least value of the descriptor's range (0 where 0 means no limit)."""
        if self.number is None:
            return None
        return 0.0 if self.number.off else self.number.low

    @property
    def high(self) -> Optional[float]:
        """Return the largest value of the descriptor's range."""
        return None if self.number is None else self.number.high


def _one_of(choices: Tuple[str, ...]) -> str:
    return 'one of: ' + ', '.join(choices)


PARAMETERS = (
    ParameterSpec(
        'parameterization', 'geodesic',
        'The path in which the orientation is interpolated: a straight line in one of the 12'
        ' Euler/RPY sequences, the geodesic, a line of rotation vectors or of quaternions'
        ' (through waypoints: one per segment), or the C2 spline through the orientations.',
        choices=PLAN_PARAMETERIZATIONS),
    ParameterSpec(
        'combination', 'best',
        'Euler sequences: short (S) or long (L) way for each of the three angles, or the'
        ' candidate closest to the geodesic.',
        choices=COMBINATIONS + ('best',)),
    ParameterSpec(
        'transition', 'best',
        'Euler sequences: solution sets of the start (1A/2A) and goal (1B/2B), or the'
        ' candidate closest to the geodesic.',
        choices=TRANSITIONS + ('best',)),
    ParameterSpec(
        'samples', 100, 'Number of samples N of the path, both boundaries included.',
        number=SAMPLES),
    ParameterSpec(
        'duration', 1.0, 'Seconds from the first to the last sample (stamps and stream);'
        ' with a rate limit, the least: the plan lasts longer where the limit needs it.',
        number=DURATION),
    ParameterSpec(
        'norm', '1', 'Matrix norm of the distance d(t) = ||R(t) - G(t)|| to the geodesic;'
        ' angle: the geodesic angle between them.',
        choices=NORMS, dynamic_typing=True),
    ParameterSpec(
        'stream', 'realtime',
        'The ~/orientation and ~/angular_velocity stream: one message every duration/(N-1),'
        ' all at once, or none.',
        choices=STREAMS, dynamic_typing=True),
    ParameterSpec(
        'frame_id', 'map', 'Frame of the answer when the request header has none.',
        constraints='a tf2 frame id: not empty, no whitespace, no leading /'),
    ParameterSpec(
        'timing', 'linear', 'The motion along the path in time: linear (uniform speed), cubic'
        ' (at rest at both ends), quintic (minimum jerk), trapezoidal (accelerate, cruise,'
        ' decelerate: a third of the duration each, or as the two rate limits allow when both'
        ' are set), optimal (as fast as the limits allow).',
        choices=PROFILES),
    ParameterSpec(
        'max_angular_velocity', 0.0, 'Largest |angular velocity| (rad/s) of the timed path;'
        ' 0: no limit.', number=ANGULAR_VELOCITY),
    ParameterSpec(
        'max_angular_acceleration', 0.0, 'Largest |angular acceleration| (rad/s^2) of the'
        ' timed path; 0: no limit. Needs a timing other than linear.',
        number=ANGULAR_ACCELERATION),
    ParameterSpec(
        'joint_name', 'orientation', 'Name of the one joint of ~/trajectory.',
        constraints='not empty, no whitespace'),
    ParameterSpec(
        'lock_tolerance', LOCK_TOLERANCE, 'Euler sequences: a boundary this close (rad) to'
        ' gimbal lock is handled as locked, moved onto the lock by at most this much.',
        number=LOCK_TOLERANCES),
    ParameterSpec(
        'max_angular_jerk', 0.0, 'Largest |d alpha / dt| (rad/s^3) of the timed path; 0: no'
        ' limit. Needs timing quintic or optimal.', number=ANGULAR_JERK),
    ParameterSpec(
        'max_angle_rate', 0.0, 'Euler sequences: largest rate (rad/s) of each of the three'
        ' angles, the joint limits of a gimbal; 0: no limit.', number=ANGLE_RATE),
    ParameterSpec(
        'max_angle_acceleration', 0.0, 'Euler sequences: largest acceleration (rad/s^2) of'
        ' each of the three angles; 0: no limit. Not with timing linear.',
        number=ANGLE_ACCELERATION),
    ParameterSpec(
        'initial_orientation', (0.0, 0.0, 0.0, 1.0), 'The commanded orientation (x, y, z, w)'
        " before the channel's first plan, at rest: where its first ~/goal starts from.",
        constraints='a quaternion (x, y, z, w): 4 finite doubles, not all 0; normalized when'
                    ' used',
        dynamic_typing=True),
)

_SPECS = {spec.name: spec for spec in PARAMETERS}


def constraints(spec: ParameterSpec) -> str:
    """Describe the accepted values in words, for the parameter descriptor."""
    if spec.choices:
        return _one_of(spec.choices)
    return spec.number.words() if spec.number is not None else spec.constraints


def canonical(name: str, value: Any) -> Any:
    """
    Return the documented string for a value that YAML typed as a bool or a number.

    Unquoted, ``stream: off`` is false, ``norm: 2`` an integer and ``norm: inf`` a double
    (to ROS's params-file and ``-p`` parser); ``ros2 param set`` reads YAML too.  Likewise
    ``initial_orientation: [0, 0, 0, 1]`` is an integer array: it is taken as the doubles it
    spells.  Any other value is returned as it is.
    """
    if name == 'stream' and value is False:
        return 'off'
    if name == 'norm' and type(value) in (int, float) and value in (1, 2, math.inf):
        return {1: '1', 2: '2', math.inf: 'inf'}[value]
    if (name == 'initial_orientation' and isinstance(value, (list, tuple)) and value
            and all(type(v) is int for v in value)):
        return [float(v) for v in value]
    return value


def _orientation_refusal(spec: ParameterSpec, value: Any) -> Optional[str]:
    """Return why ``value`` is not a quaternion parameter's value, or None if it is one."""
    wanted = f'{spec.name} must be {spec.constraints}; got {describe(value)}'
    if (not isinstance(value, (list, tuple, array.array)) or len(value) != 4
            or any(type(v) is not float for v in value)):
        return wanted
    try:
        normalize_quaternion(list(value), spec.name)
    except ValueError:
        return wanted
    return None


def validate(name: str, value: Any) -> Optional[str]:
    """
    Return why ``value`` is not acceptable for parameter ``name``, or None if it is.

    Values are taken as :func:`canonical` makes them.  Names that are not in
    :data:`PARAMETERS` (``use_sim_time``, ...) are not ours: None.
    """
    spec = _SPECS.get(name)
    if spec is None:
        return None
    value = canonical(name, value)
    if isinstance(spec.default, tuple):
        return _orientation_refusal(spec, value)
    if spec.choices:
        if value not in spec.choices:
            return f'{name} must be {_one_of(spec.choices)}; got {value!r}'
        return None
    expected = type(spec.default)
    if type(value) is not expected:
        return f'{name} must be of type {expected.__name__}, got {value!r}'
    if spec.number is not None:
        try:
            spec.number.check(value, name)
        except ValueError as error:
            return str(error)
    if name in ('frame_id', 'joint_name') and (
            not value or any(c.isspace() for c in value)
            or (name == 'frame_id' and value.startswith('/'))):
        return f'{name} must be {spec.constraints}; got {value!r}'
    return None
