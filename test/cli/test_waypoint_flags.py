"""so3-interp path and compare through waypoints: --via, --via-quat, --waypoints, --times."""

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp.cli import main as cli
from so3_interp.planner import plan, PlanRequest

ENDS = ('--start', '30', '50', '70', '--goal', '70', '150', '80', '--degrees')
VIA = ('--via', '-40', '100', '20', '--via', '10', '60', '-90', '--via', '120', '30', '45')
#: The thesis pair and three viewpoints between them, ZYZ degrees.
EULER = [[30, 50, 70], [-40, 100, 20], [10, 60, -90], [120, 30, 45], [70, 150, 80]]
QUATS = Rotation.from_euler('ZYZ', EULER, degrees=True).as_quat()
ROWS = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ',
        'geodesic', 'rotation_vector', 'quaternion', 'spline')
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


def main(capsys, *argv):
    code = cli.main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def ok(capsys, *argv) -> str:
    code, out, err = main(capsys, *argv)
    assert code == 0, err
    return out


def path_json(capsys, *argv) -> dict:
    return json.loads(ok(capsys, 'path', *argv, '--format', 'json'))


def csv_values(text: str) -> np.ndarray:
    rows = list(csv.reader(io.StringIO(text)))
    return np.array(rows[1:], dtype=float)


def same_rotation(q, r, atol=1e-9) -> bool:
    q, r = np.asarray(q), np.asarray(r)
    return min(np.abs(q - r).max(), np.abs(q + r).max()) <= atol


def passes(doc: dict, quats) -> bool:
    """Whether the path's rows pass through ``quats`` at its knot times, in that order."""
    taus = [row['tau'] for row in doc['rows']]
    at = [taus.index(knot) for knot in doc['knots']]
    return len(at) == len(quats) and all(
        same_rotation(doc['rows'][i]['quaternion'], q) for i, q in zip(at, quats))


def test_via_passes_every_waypoint_in_order(capsys):
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *VIA, '--samples', '41')
    assert doc['waypoints'] == 5 and len(doc['knots']) == 5 and passes(doc, QUATS)
    assert len(doc['sets']) == 5 and len(doc['segments']) == 4
    assert doc['total'] == pytest.approx(sum(s['total'] for s in doc['segments']), rel=1e-12)
    # Another order is another path: the order of the flags is that of the waypoints.
    swapped = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *VIA[4:8], *VIA[:4],
                        *VIA[8:], '--samples', '41')
    assert passes(swapped, QUATS[[0, 2, 1, 3, 4]])


def test_via_and_via_quat_keep_their_command_line_order(capsys):
    quat = [str(v) for v in QUATS[2]]
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *VIA[:4], '--via-quat', *quat,
                    *VIA[8:], '--samples', '41')
    assert passes(doc, QUATS)
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, '--via-quat', *quat,
                    *VIA[:4], '--samples', '41')
    assert passes(doc, QUATS[[0, 2, 1, 4]])


def test_via_quat_is_normalized_with_a_warning(capsys):
    code, out, err = main(capsys, 'path', '--parameterization', 'geodesic', *ENDS[:8],
                          '--sequence', 'ZYZ', '--degrees', '--via-quat', '0', '0', '0', '2',
                          '--samples', '11', '--format', 'json')
    assert code == 0
    assert err == 'so3-interp: warning: --via-quat 0 0 0 2 has norm 2 and was normalized\n'
    assert passes(json.loads(out), [QUATS[0], [0, 0, 0, 1], QUATS[-1]])


def test_via_angles_are_radians_without_degrees(capsys):
    radians = [str(v) for v in np.radians(EULER[1])]
    doc = path_json(capsys, '--parameterization', 'XYZ', '--start-quat', *map(str, QUATS[0]),
                    '--goal-quat', *map(str, QUATS[-1]), '--via', *radians, '--sequence',
                    'XYZ', '--samples', '21')
    expected = Rotation.from_euler('XYZ', np.radians(EULER[1])).as_quat()
    assert passes(doc, [QUATS[0], expected, QUATS[-1]])


def test_times_are_the_knots(capsys):
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *VIA, '--samples', '41',
                    '--times', '1', '2', '4', '4.5', '7')
    assert doc['knots'] == [0.0, 1.0, 3.0, 3.5, 6.0] and doc['duration'] == 6.0
    assert passes(doc, QUATS)


@pytest.mark.parametrize('parameterization', ('ZYZ', 'XYZ', 'geodesic', 'quaternion'))
@pytest.mark.parametrize('timing', ('linear', 'quintic'))
def test_two_times_are_the_path_of_today(capsys, parameterization, timing):
    common = ('path', '--parameterization', parameterization, *ENDS, '--sequence', 'ZYZ'
              if parameterization not in ('ZYZ', 'XYZ') else parameterization, '--samples',
              '17', '--timing', timing, '--max-angular-velocity', '200')
    today = ok(capsys, *common, '--duration', '2.5')
    through = ok(capsys, *common, '--times', '3', '5.5')
    assert today.splitlines()[0] == through.splitlines()[0]
    np.testing.assert_allclose(csv_values(through), csv_values(today), rtol=0, atol=1e-12)


def test_path_csv_keeps_the_angle_columns_of_sequences(capsys):
    header = ok(capsys, 'path', '--parameterization', 'ZXZ', *ENDS, *VIA[:4], '--sequence',
                'ZXZ', '--samples', '9').splitlines()[0]
    assert header.split(',')[5:8] == ['alpha', 'beta', 'phi']
    out = ok(capsys, 'path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA,
             '--samples', '9')
    assert out.splitlines()[0].split(',') == ['t', 'x', 'y', 'z', 'w', 'd', 'tau', 'omega_x',
                                              'omega_y', 'omega_z',
                                              'angular_acceleration_norm']
    assert len(out.splitlines()) == 10


def test_path_json_matches_the_planner(capsys):
    doc = path_json(capsys, '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA,
                    '--samples', '33')
    result = plan(PlanRequest(QUATS[0], QUATS[-1], 'spline', waypoints=QUATS[1:-1],
                              samples=33))
    report = dict(result.report)
    assert doc['total'] == pytest.approx(float(report['total']), rel=1e-12)
    assert doc['largest_angular_velocity_jump'] == 0.0 and doc['sets'] is None
    assert doc['peak_angular_velocity'] == pytest.approx(
        np.degrees(float(report['peak_angular_velocity'])), rel=1e-12)
    np.testing.assert_allclose(doc['knots'], result.knots, rtol=1e-12)


def write(path: Path, text: str) -> str:
    path.write_text(text)
    return str(path)


def test_waypoints_csv_holds_every_orientation(capsys, tmp_path):
    via = ok(capsys, 'path', '--parameterization', 'ZYZ', *ENDS, *VIA, '--samples', '21')
    lines = ['a,b,c'] + [','.join(map(str, angles)) for angles in EULER]
    file = write(tmp_path / 'w.csv', '\n'.join(lines) + '\n')
    assert ok(capsys, 'path', '--parameterization', 'ZYZ', '--waypoints', file, '--degrees',
              '--samples', '21') == via
    # Quaternion columns in any order, and a time column.
    lines = ['time, w,x,y,z'] + [f'{t},' + ','.join(repr(float(q[k])) for k in (3, 0, 1, 2))
                                 for t, q in enumerate(QUATS)]
    file = write(tmp_path / 'q.csv', '\n'.join(lines) + '\n')
    doc = path_json(capsys, '--parameterization', 'ZYZ', '--waypoints', file, '--samples',
                    '21')
    assert doc['knots'] == [0.0, 1.0, 2.0, 3.0, 4.0] and passes(doc, QUATS)


def test_waypoints_json_rows_objects_and_lists(capsys, tmp_path):
    rows = [{'a': a, 'b': b, 'c': c, 'time': 2.0 * i} for i, (a, b, c) in enumerate(EULER)]
    rows[2] = {**dict(zip('xyzw', QUATS[2].tolist())), 'time': 4.0}
    file = write(tmp_path / 'w.json', json.dumps(rows))
    doc = path_json(capsys, '--parameterization', 'ZYZ', '--waypoints', file, '--degrees',
                    '--samples', '21')
    assert doc['knots'] == [0.0, 2.0, 4.0, 6.0, 8.0] and passes(doc, QUATS)
    file = write(tmp_path / 'l.json', json.dumps(QUATS.tolist()))
    doc = path_json(capsys, '--parameterization', 'geodesic', '--waypoints', file,
                    '--samples', '21', '--times', '0', '1', '2', '3', '4')
    assert doc['knots'] == [0.0, 1.0, 2.0, 3.0, 4.0] and passes(doc, QUATS)


@pytest.fixture(scope='module')
def compared():
    """Return the worked example's compare, as JSON and as text, on 41 samples."""
    argv = ['compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '41']
    outputs = []
    for extra in (['--json'], []):
        buffer = io.StringIO()
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr('sys.stdout', buffer)
            assert cli.main(argv + extra) == 0
        outputs.append(buffer.getvalue())
    return json.loads(outputs[0]), outputs[1]


def test_compare_rows_are_the_planners_totals(compared):
    doc, text = compared
    assert list(doc['parameterizations']) == list(ROWS)
    table = {line.split()[0]: line.split()[1:] for line in text.splitlines()
             if line.split() and line.split()[0] in ROWS}
    assert list(table) == list(ROWS)
    for name in ROWS:
        result = plan(PlanRequest(QUATS[0], QUATS[-1], name, waypoints=QUATS[1:-1],
                                  samples=41))
        report = dict(result.report)
        row = doc['parameterizations'][name]
        assert row['total'] == pytest.approx(float(report['total']), rel=1e-12, abs=1e-15)
        assert row['max_angle_deviation'] == pytest.approx(
            np.degrees(float(report['max_angle_deviation'])), rel=1e-12, abs=1e-12)
        assert row['largest_angular_velocity_jump'] == pytest.approx(
            np.degrees(float(report['largest_angular_velocity_jump'])), rel=1e-12)
        assert float(table[name][0]) == pytest.approx(row['total'], abs=5e-5)
        assert len(table[name]) == 7
    assert doc['parameterizations']['geodesic']['total'] == 0.0
    assert float(table['geodesic'][0]) == 0.0
    assert doc['parameterizations']['spline']['largest_angular_velocity_jump'] == 0.0


def test_compare_prints_the_sequences_segments(compared):
    doc, text = compared
    best = doc['parameterizations']['ZYZ']
    assert len(best['sets']) == 5 and len(best['segments']) == 4
    assert 'ZYZ, its best piecewise path: solution sets ' + ' '.join(
        map(str, best['sets'])) in text
    for k, segment in enumerate(best['segments']):
        assert f'{k} -> {k + 1}' in text and segment['transition'] in text
    assert best['total'] == pytest.approx(sum(s['total'] for s in best['segments']),
                                          rel=1e-12)


def test_compare_timing_options_through_waypoints(capsys):
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'XYZ', *ENDS, *VIA[:4], '--samples',
                        '21', '--timing', 'quintic', '--duration', '3',
                        '--max-angular-velocity', '150', '--json'))
    rows = doc['parameterizations']
    assert doc['timing'] == 'quintic' and rows['XYZ']['timing'] == 'quintic'
    assert rows['spline']['timing'] == 'linear'
    assert all(row['duration'] >= 3.0 for row in rows.values())
    assert all(row['peak_angular_velocity'] <= 150 * (1 + 1e-9) for row in rows.values())
    assert rows['XYZ']['largest_angular_velocity_jump'] == 0.0


def test_compare_plot_is_a_png(capsys, tmp_path):
    pytest.importorskip('matplotlib')
    import matplotlib.image
    target = tmp_path / 'through.png'
    ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '30', '--plot',
       str(target))
    assert target.read_bytes().startswith(PNG_SIGNATURE)
    assert matplotlib.image.imread(target).shape[0] > 100
    ok(capsys, 'path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA,
       '--samples', '30', '--plot', str(tmp_path / 'path.png'))
    assert (tmp_path / 'path.png').read_bytes().startswith(PNG_SIGNATURE)
    assert sorted(p.name for p in tmp_path.iterdir()) == ['path.png', 'through.png']


def test_the_plots_deviation_is_the_reports(capsys):
    from so3_interp.cli.plots import through_deviation
    from so3_interp.rotations.quaternions import matrix_from_quaternion
    for name, timing in (('ZYZ', 'linear'), ('ZYZ', 'quintic'), ('spline', 'linear')):
        result = plan(PlanRequest(QUATS[0], QUATS[-1], name, waypoints=QUATS[1:-1],
                                  samples=41, timing=timing))
        deviation = through_deviation(result, matrix_from_quaternion(QUATS))
        assert deviation.max() == pytest.approx(
            float(dict(result.report)['max_angle_deviation']), rel=1e-6)


BAD = [
    (['path', '--parameterization', 'ZYZ', *ENDS, '--via', '1', '2'],
     '--via needs 3 numbers (Euler angles), got 2: 1 2'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--via', '1', 'nan', '2'],
     '--via must be finite numbers, got 1 nan 2'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--via-quat', '0', '0', '1'],
     '--via-quat needs 4 numbers'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--via-quat', '0', '0', '0', '0'],
     '--via-quat has zero length'),
    (['path', '--parameterization', 'geodesic', *ENDS[:8], '--start-quat', '0', '0', '0', '1',
      '--via', '1', '2', '3'], '--start-quat'),
    (['path', '--parameterization', 'geodesic', '--start-quat', '0', '0', '0', '1',
      '--goal-quat', '0', '0', '1', '0', '--via', '1', '2', '3'], '--via 1 2 3 gives Euler'),
    (['path', '--parameterization', 'ZYZ', *ENDS, *VIA, '--times', '0', '1', '2'],
     '--times needs 5 numbers (the times of start, waypoints and goal), got 3: 0 1 2'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--times', '0', '0'],
     '--times must be strictly increasing, got 0 0'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--times', '0', 'inf'],
     '--times must be finite numbers, got 0 inf'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--times', '0', '1e6'],
     '--times must span at most 86400 s, got 0 1e+06'),
    (['path', '--parameterization', 'ZYZ', *ENDS, '--times', '0', '2', '--duration', '2'],
     '--duration 2 is not for knot times'),
    (['path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, '--timing',
      'cubic'], '--timing cubic is not for --parameterization spline'),
    (['path', '--parameterization', 'ZYZ', *ENDS, *VIA, '--samples', '4'],
     '--samples must be at least 5 through 5 orientations'),
    (['path', '--parameterization', 'ZYZ', '--waypoints', 'missing.csv'],
     "--waypoints 'missing.csv' cannot be read: No such file or directory"),
    (['path', '--parameterization', 'ZYZ', '--degrees', '--waypoints', '{dir}/one.csv'],
     'needs at least 2 rows (start and goal), got 1'),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/bad.csv'],
     "bad.csv' row 2 must be numbers, got 1,x,3"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/columns.csv'],
     "columns.csv' row 1 must hold x y z w (a quaternion) or a b c (Euler angles)"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/some.csv'],
     "some.csv' has a time on row 1 but not on row 2"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/late.csv'],
     "late.csv' time must be strictly increasing, got 1 0"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/late.csv', '--times', '0',
      '1'], '--times 0 1 is not for'),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/bad.json'],
     "bad.json' is not JSON"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/row.json'],
     "row.json' row 2 must be an object of numbers"),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/zero.json'],
     "zero.json' row 1 has zero length"),
    (['path', '--parameterization', 'geodesic', '--waypoints', '{dir}/one.csv', '--sequence',
      'ZYZ', '--via', '1', '2', '3'], '--via 1 2 3 is not for --waypoints'),
    (['path', '--parameterization', 'ZYZ', '--waypoints', '{dir}/late.csv', *ENDS[:4]],
     '--start is not for --waypoints'),
    (['path', '--parameterization', 'ZYZ', '--via', '1', '2', '3', '--goal', '1', '2', '3'],
     'one of the arguments --start --start-quat --start-matrix is required'),
    (['compare', '--sequence', 'ZYZ', *ENDS, '--duration', '2'],
     '--duration 2 is not for the table between two orientations'),
    (['compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--duration', '0'],
     '--duration must be a finite number of seconds > 0, got 0'),
    (['compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--max-angular-acceleration', '10'],
     '--max-angular-acceleration 10 needs --timing cubic'),
    (['compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--times', '0', '1', '2', '3'],
     '--times needs 5 numbers'),
    (['compare', '--sequence', 'ZYZ', *ENDS, '--via', '1', '2'], '--via needs 3 numbers'),
    (['compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--plot', '/nonexistent/x.png'],
     '/nonexistent/x.png'),
]
FILES = {'one.csv': 'a,b,c\n1,2,3\n', 'bad.csv': 'a,b,c\n1,2,3\n1,x,3\n',
         'columns.csv': 'a,b,w\n1,2,3\n1,2,3\n', 'some.csv': 'a,b,c,time\n1,2,3,0\n1,2,3,\n',
         'late.csv': 'time,a,b,c\n1,1,2,3\n0,1,2,3\n', 'bad.json': '[{"a": 1,]',
         'row.json': '[[1, 2, 3], [1, 2]]', 'zero.json': '[[0, 0, 0, 0], [0, 0, 0, 1]]'}


@pytest.mark.parametrize('argv, named', BAD, ids=[' '.join(a)[-60:] for a, _ in BAD])
def test_bad_input_is_one_line_and_exit_2(argv, named, capsys, tmp_path, monkeypatch):
    for name, text in FILES.items():
        (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    argv = [arg.replace('{dir}', str(tmp_path)) for arg in argv]
    code, out, err = main(capsys, *argv)
    assert code == 2 and out == ''
    assert err.startswith('so3-interp: error: ') and err.count('\n') == 1, err
    assert named in err, err
    assert list(tmp_path.iterdir()) and not list(tmp_path.glob('.so3-interp-*'))


def test_help_documents_the_waypoint_flags(capsys):
    for command in ('path', 'compare'):
        with pytest.raises(SystemExit):
            cli.main([command, '--help'])
        text = ' '.join(capsys.readouterr().out.split())
        for flag in ('--via', '--via-quat', '--waypoints', '--times'):
            assert flag in text
        assert 'the start first and the goal last' in text
