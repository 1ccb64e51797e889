"""The so3-interp command line, run as a subprocess and, for the error cases, in-process."""

import csv
import io
import json
import os
from pathlib import Path
import pty
import select
import shutil
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp.cli import main as cli
from so3_interp.comparison.candidates import compare
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.rotations.euler import euler_to_matrix
from so3_interp.study import STUDY_PARAMETERIZATIONS

ROOT = Path(__file__).resolve().parents[2]
START, GOAL = ('30', '50', '70'), ('70', '150', '80')
THESIS = ('--sequence', 'ZYZ', '--start', *START, '--goal', *GOAL, '--degrees')
#: R_A and R_B of thesis section 4.1.2, printed there with 4 decimals.
THESIS_RA = ('-0.2795', '-0.6941', '0.6634', '0.9237', '-0.0058', '0.3830', '-0.2620',
             '0.7198', '0.6428')
THESIS_RB = ('-0.9769', '0.1285', '0.1710', '0.1955', '0.8608', '0.4698', '-0.0868',
             '0.4924', '-0.8660')
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'
RATE_NAMES = ('tau', 'omega_x', 'omega_y', 'omega_z', 'angular_acceleration_norm')


def run(*args, env=None, **kwargs) -> subprocess.CompletedProcess:
    """Run ``python -m so3_interp`` from the source tree."""
    environment = {**os.environ, 'PYTHONPATH': str(ROOT), **(env or {})}
    if 'stderr' not in kwargs:
        kwargs['capture_output'] = True
    return subprocess.run([sys.executable, '-m', 'so3_interp', *args], cwd=ROOT, env=environment,
                          text=True, timeout=120, **kwargs)


def ok(*args, **kwargs) -> str:
    result = run(*args, **kwargs)
    assert result.returncode == 0, result.stderr
    return result.stdout


def thesis_d_sss(samples: int = 100) -> float:
    """D of 1A1B SSS for the thesis example, independently: scipy, the short way of each angle."""
    t = np.linspace(0.0, 1.0, samples)[:, None]
    angles = np.array([30.0, 50.0, 70.0]) + t * np.array([40.0, 100.0, 10.0])
    line = Rotation.from_euler('ZYZ', angles, degrees=True).as_matrix()
    ends = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]], degrees=True)
    relative = (ends[0].inv() * ends[1]).as_rotvec()
    geodesic = (ends[0] * Rotation.from_rotvec(t * relative)).as_matrix()
    return float(sum(np.linalg.norm(a - b, 1) for a, b in zip(line, geodesic)))


@pytest.fixture(scope='module')
def thesis_json() -> dict:
    return json.loads(ok('compare', *THESIS, '--json'))


def test_compare_prints_table_5_1(thesis_json):
    lines = ok('compare', *THESIS).splitlines()
    # The solution sets by the thesis's own formulas (4.1.2): (a + 180, 360 - b, c + 180).
    assert lines[1] == 'start: 1A = (30.0000, 50.0000, 70.0000)   2A = (210.0000, 310.0000,' \
                       ' 250.0000)'
    assert lines[2] == 'goal:  1B = (70.0000, 150.0000, 80.0000)   2B = (250.0000, 210.0000,' \
                       ' 260.0000)'
    header = next(i for i, line in enumerate(lines) if line.split() == list(COMBINATIONS))
    rows = [line.split() for line in lines[header + 1:header + 5]]
    assert [row[0] for row in rows] == list(TRANSITIONS)
    cells = [cell for row in rows for cell in row[1:]]
    assert len(cells) == 32 and sum(cell.endswith('*') for cell in cells) == 1
    table = np.array([float(cell.rstrip('*')) for cell in cells]).reshape(4, 8)
    assert rows[0][1].endswith('*')
    # The thesis's observation: 1A1B SSS and 2A2B SSS are the smallest, and equal.
    assert table[0, 0] == table[3, 0] == table.min()
    assert np.sum(table == table.min()) == 2
    assert table[0, 0] == pytest.approx(thesis_d_sss(), abs=5e-5)
    np.testing.assert_allclose(table, np.round(compare(
        euler_to_matrix(np.radians([30, 50, 70]), 'ZYZ'),
        euler_to_matrix(np.radians([70, 150, 80]), 'ZYZ'), 'ZYZ').table, 4), atol=1e-12)
    assert 'best: 1A1B SSS, D = ' in '\n'.join(lines)
    assert '(tied with 2A2B SSS)' in '\n'.join(lines)


def test_compare_json_schema(thesis_json):
    doc = thesis_json
    assert doc['sequence'] == 'ZYZ' and doc['norm'] == '1' and doc['samples'] == 100
    assert list(doc['table']) == list(TRANSITIONS)
    assert all(list(row) == list(COMBINATIONS) for row in doc['table'].values())
    table = np.array([[doc['table'][t][c] for c in COMBINATIONS] for t in TRANSITIONS])
    # 1A1B SSS and 2A2B SSS are one path, equal up to rounding; the tie goes to 1A1B.
    assert doc['best'] == {'transition': '1A1B', 'combination': 'SSS', 'total': table[0, 0]}
    assert table[0, 0] == pytest.approx(table[3, 0], rel=1e-12)
    assert table[0, 0] == pytest.approx(table.min(), rel=1e-12)
    assert np.sum(table < 2 * table.min()) == 2
    assert doc['best']['total'] == pytest.approx(thesis_d_sss(), rel=1e-12)
    assert doc['tied_best'] == ['1A1B SSS', '2A2B SSS']
    assert doc['antipodal'] is False
    for end, sets in (('start', {'1A': [30, 50, 70], '2A': [210, 310, 250]}),
                      ('goal', {'1B': [70, 150, 80], '2B': [250, 210, 260]})):
        info = doc[end]
        assert info['input'] == 'euler' and info['singular'] is False
        assert info['gimbal_lock'] is None
        assert list(info['sets']) == list(sets)
        for name, angles in sets.items():
            np.testing.assert_allclose(info['sets'][name], angles, atol=1e-9)
        expected = Rotation.from_euler('ZYZ', sets[list(sets)[0]], degrees=True)
        np.testing.assert_allclose(info['matrix'], expected.as_matrix(), atol=1e-12)
        q = np.array(info['quaternion'])
        assert abs(np.dot(q, expected.as_quat())) == pytest.approx(1.0)
    # The geodesic angle, independently.
    ends = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]], degrees=True)
    assert doc['geodesic_angle'] == pytest.approx(np.degrees((ends[0].inv() * ends[1])
                                                             .magnitude()))
    assert set(doc['alternatives']) == {'rotation_vector', 'quaternion'}


def test_compare_thesis_matrices_with_4_decimals(thesis_json):
    doc = json.loads(ok('compare', '--sequence', 'ZYZ', '--start-matrix', *THESIS_RA,
                        '--goal-matrix', *THESIS_RB, '--json'))
    assert doc['start']['input'] == 'matrix' and doc['degrees'] is False
    np.testing.assert_allclose(np.degrees(doc['start']['sets']['1A']), [30, 50, 70], atol=0.01)
    for t in TRANSITIONS:
        for c in COMBINATIONS:
            assert doc['table'][t][c] == pytest.approx(thesis_json['table'][t][c], abs=2e-3)
    assert doc['best']['transition'] == '1A1B' and doc['best']['combination'] == 'SSS'


def test_compare_quaternion_input_and_options(thesis_json):
    qa, qb = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80]], degrees=True).as_quat()
    result = run('compare', '--sequence', 'ZYZ', '--start-quat', *map(str, 2 * qa),
                 '--goal-quat', *map(str, qb), '--json')
    assert result.returncode == 0
    assert result.stderr.startswith('so3-interp: warning: --start-quat')  # norm 2, normalized
    doc = json.loads(result.stdout)
    assert doc['start']['input'] == 'quaternion'
    for t in TRANSITIONS:
        for c in COMBINATIONS:
            assert doc['table'][t][c] == pytest.approx(thesis_json['table'][t][c], rel=1e-9)
    # Radians by default: the sets come out in radians.
    np.testing.assert_allclose(doc['start']['sets']['1A'], np.radians([30, 50, 70]))
    small = json.loads(ok('compare', *THESIS, '--json', '--norm', 'angle', '--samples', '7'))
    assert small['norm'] == 'angle' and small['samples'] == 7
    assert small['best']['total'] == pytest.approx(compare(
        euler_to_matrix(np.radians([30, 50, 70]), 'ZYZ'),
        euler_to_matrix(np.radians([70, 150, 80]), 'ZYZ'), 'ZYZ', 7, 'angle').best.total)


def test_compare_flags_gimbal_lock_and_antipodal():
    locked = json.loads(ok('compare', '--sequence', 'ZYZ', '--start', '0', '0', '0',
                           '--goal', '10', '90', '20', '--degrees', '--json'))
    assert locked['start']['singular'] is True
    assert locked['start']['gimbal_lock'] == {'middle': 0.0, 'fixed': 'alpha + phi',
                                              'value': 0.0}
    assert locked['goal']['singular'] is False
    text = ok('compare', '--sequence', 'XYZ', '--start', '0', '0', '0', '--goal', '180', '0',
              '0', '--degrees')
    assert 'ANTIPODAL' in text and 'gimbal lock' not in text


def test_lock_tolerance_moves_a_rounded_locked_start_onto_the_lock():
    # The identity's quaternion, off by 1e-7 in x: within the default tolerance it is locked
    # and moved back by the 2e-7 rad that the rounding turned it; with 0 it is regular.
    argv = ('compare', '--sequence', 'ZYZ', '--start-quat', '1e-7', '0', '0', '1', '--goal',
            *GOAL, '--degrees', '--json')
    near = json.loads(ok(*argv))
    assert near['start']['singular'] is True
    assert near['start']['lock_offset'] == pytest.approx(np.degrees(2e-7), rel=1e-6)
    exact = json.loads(ok(*argv, '--lock-tolerance', '0'))
    assert exact['start']['singular'] is False and exact['start']['lock_offset'] == 0.0
    assert 'moved' in ok(*argv[:-1])


def test_path_csv():
    out = ok('path', '--parameterization', 'ZYZ', '--start', *START, '--goal', *GOAL,
             '--degrees', '--samples', '5')
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ['t', 'x', 'y', 'z', 'w', 'alpha', 'beta', 'phi', 'd', *RATE_NAMES]
    values = np.array(rows[1:], dtype=float)
    assert values.shape == (5, 14)
    np.testing.assert_allclose(values[:, 0], [0, 0.25, 0.5, 0.75, 1])
    # 1A1B SSS: every angle goes the short way, linearly in t.
    np.testing.assert_allclose(values[:, 5:8], np.array([30, 50, 70]) + values[:, :1]
                               * np.array([40, 100, 10]), atol=1e-9)
    expected = Rotation.from_euler('ZYZ', values[:, 5:8], degrees=True).as_quat()
    np.testing.assert_allclose(np.abs(np.sum(values[:, 1:5] * expected, axis=1)), 1.0)
    assert values[0, 8] < 1e-12 and values[-1, 8] < 1e-12
    assert np.sum(values[:, 8]) == pytest.approx(thesis_d_sss(5), rel=1e-9)


def test_path_json_named_candidate_and_other_parameterizations(thesis_json):
    doc = json.loads(ok('path', '--parameterization', 'ZYZ', '--transition', '1A2B',
                        '--combination', 'SLL', '--start', *START, '--goal', *GOAL,
                        '--degrees', '--format', 'json'))
    assert (doc['transition'], doc['combination']) == ('1A2B', 'SLL')
    assert doc['total'] == pytest.approx(thesis_json['table']['1A2B']['SLL'], rel=1e-9)
    assert len(doc['rows']) == 100
    assert set(doc['rows'][0]) == {'t', 'quaternion', 'angles', 'd', 'tau', 'omega',
                                   'angular_acceleration_norm'}
    np.testing.assert_allclose(doc['rows'][0]['angles'], [30, 50, 70], atol=1e-9)
    np.testing.assert_allclose(doc['rows'][-1]['angles'], [250, 210, 260], atol=1e-9)  # 2B
    geodesic = json.loads(ok('path', '--parameterization', 'geodesic', '--sequence', 'ZYZ',
                             '--start', *START, '--goal', *GOAL, '--degrees', '--format',
                             'json', '--samples', '9'))
    assert geodesic['transition'] is None and len(geodesic['rows']) == 9
    assert all(row['angles'] is None and row['d'] < 1e-12 for row in geodesic['rows'])
    out = ok('path', '--parameterization', 'quaternion', '--start-quat', '0', '0', '0', '1',
             '--goal-quat', '0', '0', '1', '0', '--samples', '3')
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ['t', 'x', 'y', 'z', 'w', 'd', *RATE_NAMES] and len(rows) == 4
    np.testing.assert_allclose(np.array(rows[2][1:5], dtype=float),
                               [0, 0, np.sqrt(0.5), np.sqrt(0.5)])


def test_study_json_and_reproducible():
    args = ('study', '--pairs', '12', '--samples', '10', '--seed', '5')
    first, second = run(*args, '--json'), run(*args, '--json')
    assert first.returncode == 0 and first.stderr == ''
    assert first.stdout == second.stdout
    doc = json.loads(first.stdout)
    assert (doc['pairs'], doc['seed'], doc['samples'], doc['norm']) == (12, 5, 10, '1')
    assert list(doc['parameterizations']) == list(STUDY_PARAMETERIZATIONS)
    rows = doc['parameterizations']
    assert sum(row['wins'] for row in rows.values()) == 12
    for name, row in rows.items():
        assert 0 <= row['median'] <= row['p95'] <= row['max']
        if name in ('rotation_vector', 'quaternion'):
            assert row['not_1a1b_sss'] is None and row['best_counts'] is None
        else:
            assert 0 <= row['not_1a1b_sss'] <= 12
            assert sum(row['best_counts'].values()) == 12
            assert row['best_counts'].get('1A1B SSS', 0) == 12 - row['not_1a1b_sss']
            assert row['sss_mean'] >= row['mean']
    text = ok(*args)
    assert text == ok(*args)
    assert text != ok('study', '--pairs', '12', '--samples', '10', '--seed', '6')
    table = [line.split() for line in text.splitlines() if line.split()[:1] == ['ZYZ']]
    assert float(table[0][1]) == pytest.approx(rows['ZYZ']['mean'], abs=1e-4)


def test_study_progress_on_a_terminal_but_not_with_json(monkeypatch, capsys):
    # In-process, so the delay can be 0 whatever the machine's speed; stderr is a real pty.
    monkeypatch.setattr(cli.Progress, 'DELAY', 0.0)
    leader, follower = pty.openpty()
    try:
        shown = []
        for extra in ((), ('--json',)):
            with open(follower, 'w', closefd=False) as terminal:
                monkeypatch.setattr(sys, 'stderr', terminal)
                assert cli.main(['study', '--pairs', '25', '--samples', '100', *extra]) == 0
            ready, _, _ = select.select([leader], [], [], 0.5)
            shown.append(os.read(leader, 65536).decode() if ready else '')
    finally:
        os.close(leader)
        os.close(follower)
    assert '\rso3-interp study: 10/25 pairs' in shown[0] and '25/25 pairs' in shown[0]
    assert shown[1] == ''
    assert 'so3-interp study' not in capsys.readouterr().out


def is_png(path: Path) -> bool:
    import matplotlib.image
    data = path.read_bytes()
    return data.startswith(PNG_SIGNATURE) and matplotlib.image.imread(path).shape[0] > 100


def test_plots_are_written_whole(tmp_path):
    pytest.importorskip('matplotlib')
    ok('compare', *THESIS, '--samples', '20', '--plot', str(tmp_path / 'compare.png'))
    ok('study', '--pairs', '5', '--samples', '10', '--plot', str(tmp_path / 'study.png'),
       '--json')
    assert is_png(tmp_path / 'compare.png') and is_png(tmp_path / 'study.png')
    assert sorted(p.name for p in tmp_path.iterdir()) == ['compare.png', 'study.png']


def test_plot_without_matplotlib(tmp_path):
    fake = tmp_path / 'no_matplotlib' / 'matplotlib'
    fake.mkdir(parents=True)
    (fake / '__init__.py').write_text("raise ImportError('No module named matplotlib')\n")
    result = run('compare', *THESIS, '--plot', str(tmp_path / 'x.png'),
                 env={'PYTHONPATH': os.pathsep.join([str(fake.parent), str(ROOT)])})
    assert result.returncode == 2 and result.stdout == ''
    assert result.stderr.count('\n') == 1 and 'pip install' in result.stderr
    assert not (tmp_path / 'x.png').exists()


def test_output_file_is_whole_or_untouched(tmp_path):
    target = tmp_path / 'path.csv'
    ok('path', '--parameterization', 'XYZ', '--start', *START, '--goal', *GOAL, '--samples',
       '4', '-o', str(target))
    assert target.read_text() == ok('path', '--parameterization', 'XYZ', '--start', *START,
                                    '--goal', *GOAL, '--samples', '4')
    before = target.read_bytes()
    result = run('path', '--parameterization', 'XYZ', '--start', *START, '--goal', '1', '2',
                 '--samples', '4', '-o', str(target))
    assert result.returncode == 2 and target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ['path.csv']


BAD = [
    (['compare', '--sequence', 'ZZZ', '--start', *START, '--goal', *GOAL], "'ZZZ'"),
    (['compare', *THESIS, '--lock-tolerance', '0.5'], '--lock-tolerance'),
    (['path', '--parameterization', 'ZYZ', '--start', *START, '--goal', *GOAL,
      '--lock-tolerance', '-1e-3'], '--lock-tolerance'),
    (['compare', *THESIS, '--lock-tolerance', 'nan'], 'nan'),
    (['path', '--parameterization', 'ZYZ', '--combination', 'SSX', '--start', *START,
      '--goal', *GOAL], "'SSX'"),
    (['path', '--parameterization', 'ZYZ', '--transition', '1A3B', '--start', *START,
      '--goal', *GOAL], "'1A3B'"),
    (['compare', *THESIS, '--samples', '1'], '--samples'),
    (['compare', *THESIS, '--samples', '10000000'], '10000000'),
    (['compare', *THESIS, '--norm', 'max'], "'max'"),
    (['compare', '--sequence', 'ZYZ', '--start', '30', 'nan', '70', '--goal', *GOAL],
     '--start must be finite numbers, got 30 nan 70'),
    (['compare', '--sequence', 'ZYZ', '--start', *START, '--goal', '1', 'inf', '2'],
     '--goal must be finite numbers, got 1 inf 2'),
    (['compare', '--sequence', 'ZYZ', '--start', '30', '50', '--goal', *GOAL],
     '--start needs 3 numbers (Euler angles), got 2: 30 50'),
    (['compare', '--sequence', 'ZYZ', '--start-quat', '0', '0', '1', '--goal', *GOAL],
     '--start-quat needs 4 numbers'),
    (['compare', '--sequence', 'ZYZ', '--start-quat', '0', '0', '0', '0', '--goal', *GOAL],
     '--start-quat has zero length'),
    (['compare', '--sequence', 'ZYZ', '--start', *START, '--goal-matrix', *THESIS_RA[:8]],
     '--goal-matrix needs 9 numbers'),
    (['compare', '--sequence', 'ZYZ', '--start', *START, '--goal-matrix', '1', '0', '0', '0',
      '1', '0', '0', '0', '-1'], '--goal-matrix is not a rotation: det R = -1'),
    (['compare', '--sequence', 'ZYZ', '--start', *START, '--goal-matrix', '1', '0', '0', '0',
      '1', '0', '0', '0.01', '1'], '--goal-matrix is not orthonormal'),
    (['path', '--parameterization', 'rotation_vector', '--start', *START, '--goal', *GOAL],
     '--sequence'),
    (['path', '--parameterization', 'ZYZ', '--sequence', 'XYZ', '--start', *START, '--goal',
      *GOAL], '--sequence XYZ'),
    (['path', '--parameterization', 'quaternion', '--combination', 'SLS', '--start-quat', '0',
      '0', '0', '1', '--goal-quat', '0', '0', '1', '0'], '--combination SLS'),
    (['study', '--pairs', '0'], '--pairs must be an integer in [1, 1000000], got 0'),
    (['study', '--pairs', 'many'], "'many'"),
    (['study', '--seed', '-3', '--pairs', '1'], '--seed'),
    (['compare', *THESIS, '--plot', '/nonexistent/dir/x.png'], '/nonexistent/dir/x.png'),
    (['compare', *THESIS, '--start-quat', '0', '0', '0', '1'], '--start-quat'),
    (['compare', '--sequence', 'ZYZ', '--goal', *GOAL], '--start'),
    (['frobnicate'], "'frobnicate'"),
]


@pytest.mark.parametrize('argv, named', BAD, ids=[' '.join(a)[:60] for a, _ in BAD])
def test_bad_input_is_one_line_and_exit_2(argv, named, capsys):
    assert cli.main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ''
    assert captured.err.startswith('so3-interp: error: ') and captured.err.count('\n') == 1
    assert named in captured.err


def test_bad_input_in_a_subprocess_has_no_traceback():
    result = run('compare', '--sequence', 'ZYZ', '--start-quat', '0', '0', '0', '0',
                 '--goal', *GOAL)
    assert result.returncode == 2 and result.stdout == ''
    assert result.stderr.startswith('so3-interp: error: --start-quat') and \
        'Traceback' not in result.stderr


def test_negative_numbers_with_exponents_are_values():
    doc = json.loads(ok('compare', '--sequence', 'XYZ', '--start', '-1e-3', '-2.5E+1', '-.5',
                        '--goal', '1', '2', '3', '--samples', '3', '--json'))
    np.testing.assert_allclose(doc['start']['matrix'], euler_to_matrix([-1e-3, -25, -0.5],
                                                                       'XYZ'), atol=1e-12)


def test_no_ros_on_this_path():
    code = ('import sys; from so3_interp.cli import main as cli; '
            "code = cli.main(['compare', '--sequence', 'ZYZ', '--start', '1', '2', '3',"
            " '--goal', '3', '2', '1', '--samples', '3']); "
            "assert 'rclpy' not in sys.modules and 'so3_interp.ros.node' not in sys.modules; "
            'sys.exit(code)')
    result = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                            text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert result.returncode == 0, result.stderr


def test_help_documents_matrix_tolerance():
    text = ok('compare', '--help')
    assert '--start-matrix' in text and '4 decimals' in text and '--degrees' in text


@pytest.mark.skipif(shutil.which('so3-interp') is None, reason='the package is not installed')
def test_console_script():
    result = subprocess.run(['so3-interp', 'compare', '--sequence', 'ZYZ', '--start', *START,
                             '--goal', *GOAL, '--degrees', '--samples', '5'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and '1A1B' in result.stdout
