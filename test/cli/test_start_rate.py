"""Issue 24, item 5: path --start-rate and --start-acceleration, a plan from a moving start."""

import csv
import importlib.util
import io
import json
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp import plan, PlanRequest
from so3_interp.cli import main as cli
from so3_interp.cli import plots
from test_limits_options import ok, refused as refused_line

#: A quarter turn about z, leaving the start about y: the start's motion is off the geodesic.
ENDS = ('--sequence', 'ZYZ', '--start', '0', '0', '0', '--goal', '90', '0', '0')
LIMITS = ('--timing', 'optimal', '--max-angular-velocity', '90', '--max-angular-acceleration',
          '180')
GOAL = Rotation.from_euler('ZYZ', [90, 0, 0], degrees=True).as_quat()
VIA = ('--via', '45', '30', '0')
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


def refused(capsys, *argv) -> str:
    """Return the reason of a refused run (one error line, exit 2, nothing on stdout)."""
    return refused_line(capsys, *argv)[len('so3-interp: error: '):].rstrip('\n')


def columns(text: str) -> dict:
    """Return the CSV of path as its columns, each an array of floats."""
    rows = list(csv.reader(io.StringIO(text)))
    values = np.array(rows[1:], dtype=float)
    return {name: values[:, k] for k, name in enumerate(rows[0])}


def omega(table: dict) -> np.ndarray:
    return np.stack([table[f'omega_{axis}'] for axis in 'xyz'], axis=-1)


def at_goal_at_rest(quaternion, rate) -> None:
    """Check that a last sample is the goal (either sign) and does not move."""
    assert abs(abs(float(np.dot(quaternion, GOAL))) - 1.0) < 1e-9, quaternion
    assert np.allclose(rate, 0.0, atol=1e-9), rate


@pytest.mark.parametrize('path', (('--parameterization', 'geodesic'),
                                  ('--parameterization', 'spline', *VIA)))
def test_the_plan_leaves_with_the_start_rate_in_radians(capsys, path):
    given = [0.0, 0.5, 0.0]
    table = columns(ok(capsys, 'path', *path, *ENDS[:-3], '1.5707963267948966', '0', '0',
                       '--timing', 'optimal', '--max-angular-velocity', '1.5',
                       '--max-angular-acceleration', '3', '--start-rate', *map(repr, given),
                       '--samples', '41'))
    rates = omega(table)
    assert np.allclose(rates[0], given, rtol=0.0, atol=1e-9), rates[0]
    at_goal_at_rest([table[k][-1] for k in 'xyzw'], rates[-1])
    assert np.max(np.linalg.norm(rates, axis=-1)) <= 1.5 * (1 + 1e-9)


@pytest.mark.parametrize('path', (('--parameterization', 'geodesic'),
                                  ('--parameterization', 'spline', *VIA)))
def test_with_degrees_the_rate_is_read_and_printed_in_deg_per_s(capsys, path):
    table = columns(ok(capsys, 'path', *path, *ENDS, '--degrees', *LIMITS, '--start-rate', '0',
                       '30', '0', '--samples', '41'))
    rates = omega(table)
    assert np.allclose(rates[0], [0.0, 30.0, 0.0], rtol=0.0, atol=1e-9), rates[0]
    at_goal_at_rest([table[k][-1] for k in 'xyzw'], rates[-1])
    assert np.max(np.linalg.norm(rates, axis=-1)) <= 90.0 * (1 + 1e-9)


def test_with_a_jerk_limit_the_start_acceleration_is_the_first_samples(capsys):
    # Without a jerk limit the acceleration may jump at once (to its limit): only a
    # jerk-limited plan must leave with the start's alpha as well.
    table = columns(ok(capsys, 'path', '--parameterization', 'geodesic', *ENDS, '--degrees',
                       *LIMITS, '--max-angular-jerk', '720', '--start-rate', '0', '30', '0',
                       '--start-acceleration', '0', '0', '60', '--samples', '41'))
    rates = omega(table)
    assert np.allclose(rates[0], [0.0, 30.0, 0.0], rtol=0.0, atol=1e-9), rates[0]
    assert math.isclose(table['angular_acceleration_norm'][0], 60.0, rel_tol=1e-9)
    at_goal_at_rest([table[k][-1] for k in 'xyzw'], rates[-1])


def test_the_flags_fill_the_request_in_radians(capsys, monkeypatch):
    requests = []
    real = cli.plan

    def spy(request):
        requests.append(request)
        return real(request)

    monkeypatch.setattr(cli, 'plan', spy)
    ok(capsys, 'path', '--parameterization', 'geodesic', *ENDS, '--degrees', *LIMITS,
       '--start-rate', '0', '30', '-10', '--start-acceleration', '90', '0', '0', '--samples', '5')
    ok(capsys, 'path', '--parameterization', 'geodesic', *ENDS, '--degrees', *LIMITS,
       '--samples', '5')
    moving, still = requests
    assert np.allclose(moving.start_angular_velocity, np.radians([0, 30, -10]), rtol=1e-15)
    assert np.allclose(moving.start_angular_acceleration, np.radians([90, 0, 0]), rtol=1e-15)
    assert tuple(still.start_angular_velocity) == tuple(still.start_angular_acceleration) == \
        (0.0, 0.0, 0.0)


def test_a_start_at_rest_is_the_plan_without_the_flags(capsys):
    # 0 0 0 is no moving start, so any timing and parameterization take it.
    plain = ('path', '--parameterization', 'ZYZ', *ENDS[2:], '--degrees', '--samples', '7')
    assert ok(capsys, *plain, '--start-rate', '0', '0', '0', '--start-acceleration', '-0', '0',
              '0') == ok(capsys, *plain)


@pytest.mark.parametrize('rate, path', (('20 0 0', 'chart curve'), ('0 0 20', 'geodesic')))
def test_the_json_holds_the_start_and_its_rows_leave_with_it(capsys, tmp_path, rate, path):
    # A start turning about the geodesic's own axis (z) stays on it; any other leaves it.
    output = tmp_path / 'path.json'
    given = [float(v) for v in rate.split()]
    ok(capsys, 'path', '--parameterization', 'geodesic', *ENDS, '--degrees', *LIMITS,
       '--start-rate', *rate.split(), '--samples', '21', '--format', 'json', '-o', str(output))
    document = json.loads(output.read_text())
    assert document['timing'] == 'optimal' and document['degrees'] is True
    assert np.allclose(document['start_angular_velocity'], given, rtol=1e-12)
    assert document['start_angular_acceleration'] == [0.0, 0.0, 0.0]
    assert document['path'] == path
    assert (document['max_angle_deviation'] < 1e-9) == (path == 'geodesic')
    assert document['peak_angular_velocity'] <= 90.0 * (1 + 1e-9)
    rows = document['rows']
    assert len(rows) == 21
    assert np.allclose(rows[0]['omega'], given, rtol=0.0, atol=1e-9)
    at_goal_at_rest(rows[-1]['quaternion'], rows[-1]['omega'])


def test_the_json_of_a_spline_through_waypoints_holds_the_start_rate(capsys):
    document = json.loads(ok(capsys, 'path', '--parameterization', 'spline', *VIA, *ENDS,
                             '--degrees', *LIMITS, '--start-rate', '0', '30', '0', '--samples',
                             '21', '--format', 'json'))
    assert document['waypoints'] == 3
    assert np.allclose(document['start_angular_velocity'], [0.0, 30.0, 0.0], rtol=1e-12)
    assert np.allclose(document['rows'][0]['omega'], [0.0, 30.0, 0.0], rtol=0.0, atol=1e-9)
    at_goal_at_rest(document['rows'][-1]['quaternion'], document['rows'][-1]['omega'])
    at_rest = json.loads(ok(capsys, 'path', '--parameterization', 'spline', *VIA, *ENDS,
                            '--degrees', *LIMITS, '--samples', '21', '--format', 'json'))
    assert 'start_angular_velocity' not in at_rest


def test_a_waypoints_file_leaves_its_first_row_with_the_rate(capsys, tmp_path):
    waypoints = tmp_path / 'w.csv'
    waypoints.write_text('a,b,c\n0,0,0\n45,30,0\n90,0,0\n')
    table = columns(ok(capsys, 'path', '--parameterization', 'spline', '--sequence', 'ZYZ',
                       '--waypoints', str(waypoints), '--degrees', *LIMITS, '--start-rate',
                       '0', '0', '45', '--samples', '31'))
    rates = omega(table)
    assert np.allclose(rates[0], [0.0, 0.0, 45.0], rtol=0.0, atol=1e-9), rates[0]
    at_goal_at_rest([table[k][-1] for k in 'xyzw'], rates[-1])


@pytest.mark.parametrize('path', (('--parameterization', 'geodesic'),
                                  ('--parameterization', 'spline', *VIA)))
def test_the_plot_of_a_moving_start_is_written(capsys, tmp_path, path):
    pytest.importorskip('matplotlib')
    plot, output = tmp_path / 'moving.png', tmp_path / 'moving.csv'
    ok(capsys, 'path', *path, *ENDS, '--degrees', *LIMITS, '--start-rate', '0', '30', '0',
       '--samples', '21', '--plot', str(plot), '-o', str(output))
    assert plot.read_bytes().startswith(PNG_SIGNATURE)
    assert np.allclose(omega(columns(output.read_text()))[0], [0.0, 30.0, 0.0], rtol=0.0,
                       atol=1e-9)


def test_the_figure_draws_the_plan_from_its_start_state_to_the_goal():
    pytest.importorskip('matplotlib')
    goal = Rotation.from_quat(GOAL).as_matrix()
    result = plan(PlanRequest(start=(0.0, 0.0, 0.0, 1.0), goal=GOAL, timing='optimal',
                              max_angular_velocity=1.5, max_angular_acceleration=3.0,
                              start_angular_velocity=(0.0, 0.5, 0.0), samples=21))
    assert result.ok, result.message
    remaining, velocity, _ = plots.moving_start_figure(result, goal, degrees=True).axes
    angle = remaining.lines[0].get_ydata()
    assert math.isclose(angle[0], 90.0, rel_tol=1e-9) and abs(angle[-1]) < 1e-6
    speed = velocity.lines[-1].get_ydata()  # |omega|, after its three components
    assert math.isclose(speed[0], math.degrees(0.5), rel_tol=1e-9) and abs(speed[-1]) < 1e-9


GEODESIC = ('--parameterization', 'geodesic')
#: Refused moving starts: the arguments after the ends and the start of the one error line,
#: which names the flag and the value as typed (deg/s with --degrees).
REFUSALS = {
    'timing linear': ((*GEODESIC, '--timing', 'linear', '--start-rate', '0', '30', '0'),
                      '--start-rate 0 30 0 needs --timing optimal: --timing linear'),
    'timing quintic': ((*GEODESIC, '--timing', 'quintic', '--max-angular-acceleration', '180',
                        '--start-rate', '0', '30', '0'),
                       '--start-rate 0 30 0 needs --timing optimal: --timing quintic'),
    'parameterization ZYZ': (('--parameterization', 'ZYZ', *LIMITS, '--start-rate', '0', '30',
                              '0'),
                             '--start-rate 0 30 0 needs --parameterization geodesic or'
                             ' spline'),
    'norm above the limit': ((*GEODESIC, *LIMITS, '--start-rate', '0', '60', '-80'),
                             '--start-rate 0 60 -80 has norm 100, more than'
                             ' --max-angular-velocity 90'),
    'norm above any rate': ((*GEODESIC, '--timing', 'optimal', '--max-angular-acceleration',
                             '180', '--start-rate', '1e9', '0', '0'),
                            f'--start-rate 1e+09 0 0 has norm 1e+09, more than'
                            f' {math.degrees(1e6):g}'),
    'acceleration above the limit': ((*GEODESIC, *LIMITS, '--start-acceleration', '0', '300',
                                      '400'),
                                     '--start-acceleration 0 300 400 has norm 500, more than'
                                     ' --max-angular-acceleration 180'),
    'acceleration with timing linear': ((*GEODESIC, '--start-acceleration', '5', '0', '0'),
                                        '--start-acceleration 5 0 0 needs --timing optimal'),
    'spline through waypoints, timing linear': (('--parameterization', 'spline', *VIA,
                                                 '--start-rate', '0', '30', '0'),
                                                '--start-rate 0 30 0 needs --timing optimal'),
    'geodesic through waypoints': ((*GEODESIC, *VIA, *LIMITS, '--start-rate', '0', '30', '0'),
                                   '--start-rate 0 30 0 through waypoints needs'
                                   ' --parameterization spline'),
    'spline with a jerk limit': (('--parameterization', 'spline', *VIA, *LIMITS,
                                  '--max-angular-jerk', '720', '--start-rate', '0', '30', '0'),
                                 '--max-angular-jerk with a moving start is planned on the'
                                 ' geodesic only: the spline leaving along --start-rate 0 30 0'),
    'two numbers': ((*GEODESIC, *LIMITS, '--start-rate', '0', '30'),
                    '--start-rate needs 3 numbers (angular velocity x y z, deg/s), got 2:'
                    ' 0 30'),
    'four numbers': ((*GEODESIC, *LIMITS, '--start-acceleration', '1', '2', '3', '4'),
                     '--start-acceleration needs 3 numbers (angular acceleration x y z,'
                     ' deg/s^2), got 4: 1 2 3 4'),
    'NaN': ((*GEODESIC, *LIMITS, '--start-rate', 'nan', '0', '0'),
            '--start-rate must be finite numbers, got nan 0 0'),
    'infinite': ((*GEODESIC, *LIMITS, '--start-acceleration', '0', '-inf', '0'),
                 '--start-acceleration must be finite numbers, got 0 -inf 0'),
}


@pytest.mark.parametrize('case', sorted(REFUSALS))
def test_refusals_name_the_flag_and_its_value_as_typed(capsys, tmp_path, case):
    extra, words = REFUSALS[case]
    # Neither output may appear: the refusal comes before any file is written.
    outputs = ['-o', str(tmp_path / 'refused.csv')]
    if importlib.util.find_spec('matplotlib') is not None:
        outputs += ['--plot', str(tmp_path / 'refused.png')]
    line = refused(capsys, 'path', *ENDS, '--degrees', '--samples', '9', *extra, *outputs)
    assert line.startswith(words), line
    assert list(tmp_path.iterdir()) == []


def test_refusals_in_radians_name_the_rate_in_rad_per_s(capsys):
    line = refused(capsys, 'path', '--parameterization', 'geodesic', *ENDS[:-3], '1.5', '0',
                   '0', '--timing', 'optimal', '--max-angular-velocity', '0.5',
                   '--max-angular-acceleration', '3', '--start-rate', '0.3', '0.4', '0.5')
    assert line.startswith('--start-rate 0.3 0.4 0.5 has norm 0.707107, more than'
                           ' --max-angular-velocity 0.5'), line
    line = refused(capsys, 'path', '--parameterization', 'geodesic', *ENDS[:-3], '1.5', '0',
                   '0', '--timing', 'optimal', '--max-angular-acceleration', '3',
                   '--start-rate', '2e6', '0', '0')
    assert line.startswith('--start-rate 2e+06 0 0 has norm 2e+06, more than 1e+06'), line
