"""The rules of the parameter ``profiles`` and the names of profile parameters, without ROS."""

import pytest

from so3_interp.ros.profiles import check_profiles, qualified


@pytest.mark.parametrize('names', [
    [], ['geo'], ['zyz_best'], ['A1', 'b2_c3', 'Fast'], ('a', 'b'), ['a', 'A'],
    ['x' + 'y' * 200], [f'p{k}' for k in range(32)],
])
def test_valid_profiles_are_accepted(names):
    assert check_profiles(names) is None


@pytest.mark.parametrize('name', [
    '1a', '9', '_a', 'a__b', '__a', 'a__', '', ' a', 'a b', 'a-b', 'a.b', 'a/b', '~a',
    'a\n', 'é',
])
def test_a_name_that_is_no_ros_name_token_is_refused_by_name(name):
    reason = check_profiles(['fine', name])
    assert reason is not None
    assert repr(name) in reason and 'not a ROS name token' in reason


@pytest.mark.parametrize('names', ['geo', 'a, b', None, 3, {'a': 1}, ['a', 1], [None],
                                   [b'a'], [['a']]])
def test_anything_but_a_list_of_strings_is_refused_with_the_value(names):
    reason = check_profiles(names)
    assert reason is not None
    assert 'list of strings' in reason and repr(names) in reason


def test_at_most_32_profiles():
    assert check_profiles([f'p{k}' for k in range(32)]) is None
    reason = check_profiles([f'p{k}' for k in range(33)])
    assert reason is not None and '32' in reason and '33' in reason


def test_a_name_given_twice_is_refused_by_name():
    reason = check_profiles(['geo', 'zyz', 'geo'])
    assert reason is not None and "'geo'" in reason and 'twice' in reason
    assert "'zyz'" not in reason


def test_the_names_rclpy_uses_itself_are_reserved():
    reason = check_profiles(['geo', 'qos_overrides'])
    assert reason is not None and "'qos_overrides'" in reason and 'reserved' in reason
    # Only that exact namespace: names that merely contain it are ordinary tokens.
    assert check_profiles(['qos_overrides_b', 'my_qos_overrides', 'QOS_OVERRIDES']) is None


def test_qualified_names_a_profiles_parameter():
    assert qualified('zyz_best', 'samples') == 'zyz_best.samples'
    assert qualified('geo', 'max_angular_velocity') == 'geo.max_angular_velocity'
    assert qualified('', 'samples') == 'samples'  # the node's own
