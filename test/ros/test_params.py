"""The node's parameter table and rules, without ROS."""

import math
from pathlib import Path

import pytest

from so3_interp.comparison.candidates import MAX_SAMPLES, PARAMETERIZATIONS
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.paths.metrics import NORMS
from so3_interp.planner import PLAN_PARAMETERIZATIONS, PlanRequest
from so3_interp.ros.params import canonical, constraints, PARAMETERS, STREAMS, validate
from so3_interp.ros.profiles import check_profiles
from so3_interp.trajectory.timing import MAX_DURATION

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'so3_interp.yaml'
SPECS = {spec.name: spec for spec in PARAMETERS}


def test_the_issue_lists_every_parameter():
    assert list(SPECS) == ['parameterization', 'combination', 'transition', 'samples',
                           'duration', 'norm', 'stream', 'frame_id', 'timing',
                           'max_angular_velocity', 'max_angular_acceleration', 'joint_name',
                           'lock_tolerance', 'max_angular_jerk', 'max_angle_rate',
                           'max_angle_acceleration', 'initial_orientation']


def test_choices_come_from_the_core():
    assert SPECS['parameterization'].choices == PLAN_PARAMETERIZATIONS
    assert PLAN_PARAMETERIZATIONS == PARAMETERIZATIONS + ('spline',)
    assert len(PARAMETERIZATIONS) == 15
    assert SPECS['combination'].choices == COMBINATIONS + ('best',)
    assert SPECS['transition'].choices == TRANSITIONS + ('best',)
    assert SPECS['norm'].choices == NORMS
    assert SPECS['stream'].choices == STREAMS == ('realtime', 'burst', 'off')
    assert (SPECS['samples'].low, SPECS['samples'].high) == (2, MAX_SAMPLES)


def test_defaults_are_valid_and_match_the_planner():
    for spec in PARAMETERS:
        assert validate(spec.name, spec.default) is None, spec.name
        assert spec.description
        assert constraints(spec)
    request = PlanRequest(start=(0, 0, 0, 1), goal=(0, 0, 0, 1))
    for name in ('parameterization', 'combination', 'transition', 'samples', 'norm'):
        assert SPECS[name].default == getattr(request, name)
    assert SPECS['duration'].default == 1.0


def test_config_file_holds_every_parameter_with_a_valid_value():
    yaml = pytest.importorskip('yaml', reason='PyYAML is needed to read the config file')
    parameters = yaml.safe_load(CONFIG.read_text())['/**/so3_interp']['ros__parameters']
    assert set(parameters) == set(SPECS)
    for name, value in parameters.items():
        assert validate(name, value) is None, (name, value)


@pytest.mark.parametrize('name, value', [
    ('parameterization', 'zyz'), ('parameterization', 'ZYZ '), ('combination', 'SSSS'),
    ('combination', 'sss'), ('transition', '1A1A'), ('norm', 'max'), ('stream', 'on'),
    ('samples', 1), ('samples', MAX_SAMPLES + 1), ('samples', -5),
    ('duration', 0.0), ('duration', -1.0), ('duration', math.nan), ('duration', math.inf),
    ('duration', MAX_DURATION * 2), ('frame_id', ''), ('frame_id', '/map'),
    ('frame_id', 'base link'),
])
def test_invalid_values_are_rejected_with_a_reason_naming_the_parameter(name, value):
    reason = validate(name, value)
    assert reason is not None and reason.startswith(name)
    assert repr(value) in reason


@pytest.mark.parametrize('name, value', [
    ('samples', 100.0), ('samples', True), ('samples', '100'), ('duration', 1),
    ('frame_id', 5),
])
def test_wrong_types_are_rejected(name, value):
    assert 'must be of type' in validate(name, value)


@pytest.mark.parametrize('name, value', [
    ('parameterization', None), ('parameterization', 12), ('stream', True), ('stream', 0),
    ('norm', 3), ('norm', True), ('norm', 1.5),
])
def test_other_types_are_not_among_the_choices(name, value):
    assert 'must be one of' in validate(name, value)


@pytest.mark.parametrize('name, value, meant', [
    ('stream', False, 'off'), ('norm', 1, '1'), ('norm', 2, '2'), ('norm', 2.0, '2'),
    ('norm', math.inf, 'inf'),
])
def test_values_yaml_types_as_bool_or_number_mean_the_documented_strings(name, value, meant):
    assert canonical(name, value) == meant
    assert validate(name, value) is None
    assert any(spec.dynamic_typing for spec in PARAMETERS if spec.name == name)


@pytest.mark.parametrize('name, value', [
    ('stream', True), ('stream', 0), ('norm', True), ('norm', 3), ('samples', 2),
    ('duration', 1), ('frame_id', 'off'),
])
def test_canonical_leaves_everything_else_alone(name, value):
    assert canonical(name, value) is value


@pytest.mark.parametrize('name, value', [
    ('parameterization', 'ZYZ'), ('parameterization', 'rotation_vector'),
    ('parameterization', 'spline'),
    ('combination', 'LSL'), ('transition', '2A1B'), ('norm', 'inf'), ('norm', 'angle'),
    ('stream', 'off'), ('samples', 2), ('samples', MAX_SAMPLES), ('duration', 1e-6),
    ('duration', MAX_DURATION), ('frame_id', 'odom'), ('frame_id', 'robot/base_link'),
])
def test_valid_values_pass(name, value):
    assert validate(name, value) is None


@pytest.mark.parametrize('value', [
    [0.0, 0.0, 0.0, 1.0], (0.5, 0.5, 0.5, 0.5), [0.0, 0.0, 3.0, 0.0], [1e300, 1e300, 0.0, 0.0],
])
def test_initial_orientation_is_any_nonzero_finite_quaternion(value):
    assert validate('initial_orientation', value) is None


@pytest.mark.parametrize('value', [
    [0.0, 0.0, 0.0, 0.0], [0.0, math.nan, 0.0, 1.0], [math.inf, 0.0, 0.0, 1.0],
    [0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0, 0.0], 1.0, 'identity', [True, False, False, True],
    ['0', '0', '0', '1'],
])
def test_initial_orientation_that_is_no_rotation_is_rejected(value):
    reason = validate('initial_orientation', value)
    assert reason is not None and reason.startswith('initial_orientation must be a quaternion')


def test_initial_orientation_yaml_typed_as_integers_means_the_doubles():
    # -p initial_orientation:=[0, 0, 0, 1] gives an integer array.
    assert canonical('initial_orientation', [0, 0, 0, 1]) == [0.0, 0.0, 0.0, 1.0]
    assert all(type(v) is float for v in canonical('initial_orientation', [0, 1, 0, 0]))
    assert validate('initial_orientation', [0, 0, 0, 1]) is None
    assert validate('initial_orientation', [0, 0, 0, 0]) is not None
    doubles = [0.0, 0.0, 0.0, 1.0]
    assert canonical('initial_orientation', doubles) is doubles
    assert SPECS['initial_orientation'].dynamic_typing


def test_parameters_of_others_are_not_ours_to_reject():
    assert validate('use_sim_time', 'not even a bool') is None
    assert validate('qos_overrides./parameter_events.publisher.depth', 1) is None


def test_profiles_example_names_valid_profiles_with_valid_values():
    yaml = pytest.importorskip('yaml', reason='PyYAML is needed to read the config file')
    example = CONFIG.with_name('profiles.yaml')
    parameters = yaml.safe_load(example.read_text())['/**/so3_interp']['ros__parameters']
    profiles = parameters.pop('profiles')
    assert profiles == ['geodesic_quintic', 'zyz_best', 'zyx_sss']
    assert check_profiles(profiles) is None
    for profile in profiles:
        values = parameters.pop(profile)
        assert values and set(values) <= set(SPECS), profile
        for name, value in values.items():
            assert validate(name, value) is None, (profile, name, value)
    # What is left are the node's own parameters, which every profile follows where unset.
    assert set(parameters) <= set(SPECS)
    for name, value in parameters.items():
        assert validate(name, value) is None, (name, value)
