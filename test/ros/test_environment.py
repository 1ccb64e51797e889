"""The environment that keeps ROS on loopback (no ROS needed)."""

import pytest
from so3_interp.ros.environment import (DOMAIN_VARIABLE, DOMAINS, FIRST_DOMAIN,
                                        local_ros_environment, loopback_file)


def test_localhost_range_and_a_domain_from_the_pid(tmp_path):
    env = local_ros_environment(tmp_path / 'repo', 1234, {})
    domain = str(FIRST_DOMAIN + 1234 % DOMAINS)
    assert env == {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'ROS_DOMAIN_ID': domain,
                   DOMAIN_VARIABLE: domain}
    # A child computing its environment again stays in the domain.
    assert local_ros_environment(tmp_path / 'repo', 99, env)['ROS_DOMAIN_ID'] == domain
    ids = {int(local_ros_environment(tmp_path, pid, {})['ROS_DOMAIN_ID']) for pid in range(500)}
    assert ids == set(range(FIRST_DOMAIN, FIRST_DOMAIN + DOMAINS)) and max(ids) <= 101


def test_domain_override_and_its_check(tmp_path):
    assert local_ros_environment(tmp_path, 1, {DOMAIN_VARIABLE: '17'})['ROS_DOMAIN_ID'] == '17'
    for bad in ('x', '-1', '233'):
        with pytest.raises(ValueError, match=DOMAIN_VARIABLE):
            local_ros_environment(tmp_path, 1, {DOMAIN_VARIABLE: bad})


def test_cyclonedds_uri_from_the_shared_file_beside_the_repository(tmp_path):
    root = tmp_path / 'clone'
    xml = loopback_file(root)
    assert xml == tmp_path / 'shared' / 'ros' / 'cyclonedds_lo.xml'
    assert 'CYCLONEDDS_URI' not in local_ros_environment(root, 1, {})
    xml.parent.mkdir(parents=True)
    xml.write_text('<CycloneDDS/>')
    assert local_ros_environment(root, 1, {})['CYCLONEDDS_URI'] == xml.as_uri()
    mine = {'CYCLONEDDS_URI': 'file:///elsewhere.xml'}
    assert 'CYCLONEDDS_URI' not in local_ros_environment(root, 1, mine)
