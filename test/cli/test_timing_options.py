"""The command line's timing options, rate columns and the path plot."""

import csv
import io
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp import plan, PlanRequest
from so3_interp.cli import main as cli

THESIS_PATH = ('path', '--parameterization', 'ZYZ', '--start', '30', '50', '70', '--goal',
               '70', '150', '80', '--degrees')
THESIS_QA, THESIS_QB = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]],
                                           degrees=True).as_quat()


def main(capsys, *args):
    code = cli.main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_timed_csv_has_time_and_rates_in_degrees(capsys):
    code, out, err = main(capsys, *THESIS_PATH, '--timing', 'quintic', '--duration', '2',
                          '--max-angular-velocity', '30', '--samples', '21')
    assert code == 0, err
    rows = list(csv.reader(io.StringIO(out)))
    values = np.array(rows[1:], dtype=float)
    expected = plan(PlanRequest(start=THESIS_QA, goal=THESIS_QB, parameterization='ZYZ',
                                samples=21, timing='quintic', duration=2.0,
                                max_angular_velocity=np.radians(30)))
    np.testing.assert_allclose(values[:, 9], expected.tau, rtol=1e-12)
    np.testing.assert_allclose(values[:, 10:13], np.degrees(expected.angular_velocity),
                               rtol=1e-12)
    np.testing.assert_allclose(values[:, 13], np.degrees(np.linalg.norm(
        expected.angular_acceleration, axis=-1)), rtol=1e-12)
    assert expected.duration > 2.0
    assert np.max(np.linalg.norm(values[:, 10:13], axis=-1)) <= 30 * (1 + 1e-12)
    # d stays the thesis's, on the grid t_i.
    np.testing.assert_allclose(values[:, 8], expected.distances, rtol=0, atol=1e-12)


def test_timed_json_reports_duration_and_peaks(capsys):
    code, out, err = main(capsys, *THESIS_PATH, '--timing', 'trapezoidal', '--format', 'json',
                          '--max-angular-velocity', '0.5', '--max-angular-acceleration',
                          '0.25', '--samples', '11')
    doc = json.loads(out)
    assert code == 0, err
    assert doc['timing'] == 'trapezoidal' and doc['duration'] > 1.0
    assert doc['peak_angular_velocity'] <= 0.5 * (1 + 1e-12)
    assert doc['peak_angular_acceleration'] <= 0.25 * (1 + 1e-12)
    assert max(doc['peak_angular_velocity'] / 0.5,
               doc['peak_angular_acceleration'] / 0.25) == pytest.approx(1.0, rel=1e-12)
    assert doc['rows'][-1]['tau'] == pytest.approx(doc['duration'], rel=1e-15)
    assert doc['rows'][0]['omega'] == [0.0, 0.0, 0.0]


@pytest.mark.parametrize('args, message', [
    (('--timing', 'smooth'), "--timing: invalid choice: 'smooth'"),
    (('--duration', '0'), '--duration must be a finite number of seconds > 0, got 0'),
    (('--duration', 'nan'), '--duration must be a finite number of seconds > 0, got nan'),
    (('--max-angular-velocity', '-1'), '--max-angular-velocity must be a finite number >= 0'),
    (('--max-angular-acceleration', 'inf', '--timing', 'cubic'),
     '--max-angular-acceleration must be a finite number >= 0'),
    (('--max-angular-acceleration', '1'), '--max-angular-acceleration 1 needs --timing cubic,'
                                          ' quintic, trapezoidal or optimal'),
])
def test_bad_timing_arguments_exit_2_with_one_line(capsys, args, message):
    code, out, err = main(capsys, *THESIS_PATH, *args)
    assert code == 2 and out == ''
    assert err.count('\n') == 1 and message in err, err


def test_path_plot_is_a_png(capsys, tmp_path):
    pytest.importorskip('matplotlib')
    target = tmp_path / 'path.png'
    code, _, err = main(capsys, *THESIS_PATH, '--combination', 'LLL', '--timing', 'quintic',
                        '--samples', '30', '--plot', str(target))
    assert code == 0, err
    import matplotlib.image
    assert matplotlib.image.imread(target).shape[0] > 100
    code, _, err = main(capsys, 'path', '--parameterization', 'quaternion', '--start-quat',
                        '0', '0', '0', '1', '--goal-quat', '0', '0', '1', '0', '--plot',
                        str(tmp_path / 'q.png'))
    assert code == 0, err


def test_path_help_names_the_timing_options_and_rate_units(capsys):
    with pytest.raises(SystemExit):
        cli.main(['path', '--help'])
    text = ' '.join(capsys.readouterr().out.split())
    for option in ('--timing', '--duration', '--max-angular-velocity',
                   '--max-angular-acceleration'):
        assert option in text
    assert 'deg/s and deg/s^2' in text and '33 percent' in text
