"""
Profiles: named configurations of the node, each with its own service and topics.

ROS-free, so the rules are tested without rclpy.  The parameter ``profiles`` names them; each
profile ``<name>`` has every parameter of :data:`~so3_interp.ros.params.PARAMETERS` again as
``<name>.<parameter>``, checked by the same rules, and serves ``~/<name>/interpolate`` and
``~/<name>/waypoints`` with its outputs under ``~/<name>/``.
"""

import re
from typing import Any, Optional

#: The parameter that names the profiles, read once at start.
PROFILES = 'profiles'
#: The most profiles a node serves: each costs a service, a subscription, seven publishers
#: and an executor thread.
MAX_PROFILES = 32
#: A ROS name token: a letter, then letters, digits and single underscores.
_TOKEN = re.compile(r'[A-Za-z][A-Za-z0-9_]*\Z')
#: Parameter namespaces rclpy uses itself (qos_overrides.<topic>.publisher.depth ...).
RESERVED = ('qos_overrides',)
DESCRIPTION = ('Names of profiles: configurations with their own parameters <name>.<parameter>'
               " (unset ones follow the node's), service ~/<name>/interpolate, waypoint input"
               ' ~/<name>/waypoints and topics under ~/<name>/. Read once, at start.')
CONSTRAINTS = (f'at most {MAX_PROFILES} distinct ROS name tokens (a letter, then letters,'
               ' digits, single underscores); set at start only')
RUNTIME_REFUSAL = (f'{PROFILES} is read once, at start: restart the node with the new list'
                   ' (a params file, or -p "profiles:=[a, b]")')


def check_profiles(names: Any) -> Optional[str]:
    """Return why ``names`` cannot be the node's profiles, or None if they can."""
    if not isinstance(names, (list, tuple)) or not all(isinstance(n, str) for n in names):
        return f'{PROFILES} must be a list of strings, got {names!r}'
    if len(names) > MAX_PROFILES:
        return f'{PROFILES} must name at most {MAX_PROFILES} profiles, got {len(names)}'
    seen = set()
    for name in names:
        if not _TOKEN.match(name) or '__' in name:
            return (f'{PROFILES}: {name!r} is not a ROS name token (a letter, then letters,'
                    ' digits and single underscores)')
        if name in RESERVED:
            return f'{PROFILES}: {name!r} is reserved by ROS for its own parameters'
        if name in seen:
            return f'{PROFILES}: {name!r} is named twice'
        seen.add(name)
    return None


def qualified(profile: str, name: str) -> str:
    """Return the name of parameter ``name`` of ``profile``: itself for the node's own ('')."""
    return f'{profile}.{name}' if profile else name
