"""
The environment that keeps ROS 2 on this machine, for tests, benchmarks and examples.

ROS-free: it only computes variables, which must be in ``os.environ`` before rclpy loads
(child processes inherit them).  FastDDS's default discovery multicasts on every interface;
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` keeps it on loopback, and CycloneDDS users get
the loopback configuration file where it exists.
"""

from pathlib import Path
from typing import Dict, Mapping

#: Names a domain id to use instead of the derived one.
DOMAIN_VARIABLE = 'SO3_INTERP_DOMAIN_ID'
#: Derived ids lie in [FIRST_DOMAIN, FIRST_DOMAIN + DOMAINS): valid for FastDDS and CycloneDDS
#: ports on Linux (0 ... 101), clear of the default 0 and of ids people pick by hand (< 30).
FIRST_DOMAIN = 30
DOMAINS = 70


def loopback_file(root: Path) -> Path:
    """Return the CycloneDDS loopback file: ``shared/ros/cyclonedds_lo.xml`` beside ``root``."""
    return root.parent / 'shared' / 'ros' / 'cyclonedds_lo.xml'


def local_ros_environment(root: Path, pid: int, environ: Mapping[str, str]) -> Dict[str, str]:
    """
    Return the variables for a ROS run of process ``pid`` from the repository at ``root``.

    The domain id is ``environ[DOMAIN_VARIABLE]`` if set, else derived from ``pid``, so runs
    of two people on one machine are apart (the ids of two runs collide 1 time in DOMAINS).
    The result sets ``DOMAIN_VARIABLE`` too, so that processes started with it that compute
    their own environment again stay in the same domain.  A ``CYCLONEDDS_URI`` already set
    is kept.
    """
    domain = environ.get(DOMAIN_VARIABLE, '') or str(FIRST_DOMAIN + pid % DOMAINS)
    if not domain.isdigit() or int(domain) > 232:
        raise ValueError(f'{DOMAIN_VARIABLE} must be a ROS domain id in [0, 232], got {domain!r}')
    result = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'ROS_DOMAIN_ID': domain,
              DOMAIN_VARIABLE: domain}
    xml = loopback_file(root)
    if 'CYCLONEDDS_URI' not in environ and xml.is_file():
        result['CYCLONEDDS_URI'] = xml.as_uri()
    return result
