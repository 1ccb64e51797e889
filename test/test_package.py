"""The package as ROS tools see it, without ROS: package.xml and a colcon build."""

from pathlib import Path
import shutil
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]
NAME = 'so3_interp'
#: What the node imports at run time (rclpy and the common_interfaces it uses).
EXEC_DEPENDS = {'rclpy', 'geometry_msgs', 'nav_msgs', 'std_msgs', 'diagnostic_msgs',
                'python3-numpy'}
TEST_DEPENDS = {'ament_copyright', 'ament_flake8', 'ament_pep257', 'python3-pytest'}
INSTALLED = (
    f'lib/{NAME}/interpolator',
    f'share/ament_index/resource_index/packages/{NAME}',
    f'share/{NAME}/package.xml',
    f'share/{NAME}/config/{NAME}.yaml',
    f'share/{NAME}/config/profiles.yaml',
)


def _package():
    package = pytest.importorskip('catkin_pkg.package',
                                  reason='catkin_pkg is not installed (pip install catkin_pkg)')
    return package.parse_package(str(ROOT / 'package.xml'))


def test_package_xml_is_valid_format_3_ament_python():
    package = _package()
    package.validate()
    assert package.name == NAME
    assert package.package_format == 3
    assert package.get_build_type() == 'ament_python'


def test_package_xml_declares_the_node_dependencies():
    package = _package()
    assert EXEC_DEPENDS <= {d.name for d in package.exec_depends}
    assert TEST_DEPENDS <= {d.name for d in package.test_depends}


def _copy_sources(destination: Path) -> None:
    """Copy the files git knows (tracked or new, not ignored), else the tree minus outputs."""
    try:
        listed = subprocess.run(
            ['git', 'ls-files', '--cached', '--others', '--exclude-standard', '-z'],
            cwd=ROOT, capture_output=True, check=True).stdout.decode().split('\0')
    except (OSError, subprocess.CalledProcessError):
        shutil.copytree(ROOT, destination, ignore=shutil.ignore_patterns(
            '.git', 'build', 'install', 'log', '__pycache__', '*.egg-info'))
        return
    for name in filter(None, listed):
        source = ROOT / name
        if source.is_file():
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, destination / name)


def test_colcon_build_installs_the_node_marker_manifest_and_config(tmp_path):
    colcon = shutil.which('colcon')
    if colcon is None:
        pytest.skip('colcon is not installed (pip install colcon-common-extensions)')
    source = tmp_path / 'src' / NAME
    _copy_sources(source)
    result = subprocess.run(
        [colcon, '--log-base', str(tmp_path / 'log'), 'build',
         '--base-paths', str(source), '--build-base', str(tmp_path / 'build'),
         '--install-base', str(tmp_path / 'install')],
        cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    prefix = tmp_path / 'install' / NAME
    missing = [path for path in INSTALLED if not (prefix / path).is_file()]
    assert not missing, f'not installed under {prefix}: {missing}'
    entry_points = next(prefix.glob('lib/python*/site-packages/*.egg-info/entry_points.txt'))
    assert 'interpolator = so3_interp.ros.node:main' in entry_points.read_text()


def test_pip_gets_so3_interp_node_and_no_generic_interpolator(tmp_path):
    # A wheel's scripts land on PATH; its entry points come from this metadata.
    result = subprocess.run([sys.executable, 'setup.py', '-q', 'egg_info', '--egg-base',
                             str(tmp_path)], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    scripts = (next(tmp_path.glob('*.egg-info')) / 'entry_points.txt').read_text()
    assert 'so3-interp-node = so3_interp.ros.node:main' in scripts
    assert 'so3-interp = so3_interp.cli.main:main' in scripts
    assert 'interpolator' not in scripts
