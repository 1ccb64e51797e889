"""Shared pytest configuration: DDS on loopback, one reproducible hypothesis profile."""

import os
from pathlib import Path

from hypothesis import HealthCheck, Phase, settings
import pytest
from so3_interp.ros.environment import local_ros_environment

# Before any test module loads rclpy, and inherited by the nodes the tests start: DDS on
# loopback, in a domain of this run's own (SO3_INTERP_DOMAIN_ID chooses one).
os.environ.update(local_ros_environment(Path(__file__).resolve().parents[1], os.getpid(),
                                        os.environ))

# derandomize: every run (CI or local) draws the same examples, so a failure reproduces.
# deadline=None: timings on a loaded CI machine are no test of correctness.
# max_examples is moderate so the whole suite stays well under a minute on 2 cores; the
# costlier property tests lower it further with their own @settings.
settings.register_profile(
    'so3_interp',
    deadline=None,
    max_examples=40,
    derandomize=True,
    database=None,
    # No example database to reuse, and no 'explain' phase (slow, and it needs libcst).
    phases=(Phase.explicit, Phase.generate, Phase.shrink),
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
# A longer exploratory run: HYPOTHESIS_PROFILE=so3_interp_long python3 -m pytest test
settings.register_profile(
    'so3_interp_long',
    parent=settings.get_profile('so3_interp'),
    max_examples=400,
    derandomize=False,
)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'so3_interp'))


@pytest.fixture
def context():
    """Give the test an rclpy Context of its own (node tests only: rclpy loads here)."""
    from rclpy.context import Context
    import rclpy
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    ctx.try_shutdown()
