"""Issue 22, the command line's half: each defect found by fuzzing, as a regression test."""

import errno
import json
import os
from pathlib import Path
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp.cli import args as cli_args
from so3_interp.cli import main as cli

ENDS = ('--start', '30', '50', '70', '--goal', '70', '150', '80', '--degrees')
THESIS_PATH = ('path', '--parameterization', 'ZYZ', *ENDS, '--samples', '9')
THESIS_COMPARE = ('compare', '--sequence', 'ZYZ', *ENDS, '--samples', '9')
VIA = ('--via', '-40', '100', '20')
#: The thesis pair, ZYZ degrees, and its quaternions (x, y, z, w) by scipy.
EULER = [[30, 50, 70], [70, 150, 80]]
QUATS = Rotation.from_euler('ZYZ', EULER, degrees=True).as_quat()
QUAT_ENDS = ('--start-quat', *map(repr, QUATS[0].tolist()), '--goal-quat',
             *map(repr, QUATS[1].tolist()))
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


def run(capsys, *argv):
    """Run the command line in process; return its code, stdout, stderr and warnings."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        code = cli.main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err, [str(w.message) for w in caught]


def ok(capsys, *argv) -> str:
    code, out, err, caught = run(capsys, *argv)
    assert code == 0 and err == '' and caught == [], (err, caught)
    return out


def refused(capsys, *argv) -> str:
    """Run a bad command line; return its one error line, checked: exit 2, nothing else."""
    code, out, err, caught = run(capsys, *argv)
    assert code == 2 and out == '' and caught == [], (code, err, caught)
    assert err.startswith('so3-interp: error: ') and err.count('\n') == 1, err
    assert 'Traceback' not in err and 'RuntimeWarning' not in err
    return err


def finite_csv(text: str) -> np.ndarray:
    values = np.array([line.split(',') for line in text.splitlines()[1:]], dtype=float)
    assert values.size and np.all(np.isfinite(values))
    return values


def write(path: Path, text: str, encoding: str = 'utf-8') -> str:
    path.write_text(text, encoding=encoding)
    return str(path)


# --- 1. a waypoints file of two rows is the two-orientation request ---------------------

TWO_ROWS = {
    'euler.csv': ('a,b,c\n30,50,70\n70,150,80\n', ENDS),
    'timed.csv': ('a,b,c,time\n30,50,70,0\n70,150,80,2\n', ENDS),
    'euler.json': ('[[30, 50, 70], [70, 150, 80]]', ENDS),
    'timed.json': ('[{"a": 30, "b": 50, "c": 70, "time": 1}, {"a": 70, "b": 150, "c": 80,'
                   ' "time": 4.5}]', ENDS),
    'quats.csv': ('x,y,z,w\n' + '\n'.join(','.join(map(repr, q.tolist())) for q in QUATS)
                  + '\n', QUAT_ENDS),
    'quats.json': (json.dumps(QUATS.tolist()), QUAT_ENDS),
}


@pytest.mark.parametrize('name', sorted(TWO_ROWS))
@pytest.mark.parametrize('extra', ((), ('--json',), ('--norm', 'angle', '--json')))
def test_compare_with_a_two_row_file_is_the_table_of_its_ends(capsys, tmp_path, name, extra):
    text, ends = TWO_ROWS[name]
    file = write(tmp_path / name, text)
    degrees = ('--degrees',) if ends is ENDS else ()
    expected = ok(capsys, 'compare', '--sequence', 'ZYZ', *ends, '--samples', '9', *extra)
    assert ok(capsys, 'compare', '--sequence', 'ZYZ', '--waypoints', file, *degrees,
              '--samples', '9', *extra) == expected
    if '--json' in extra:
        assert len(json.loads(expected)['table']) == 4  # the 4 x 8 table, not the rows


def test_compare_with_two_times_is_the_table_of_its_ends(capsys):
    expected = ok(capsys, *THESIS_COMPARE)
    assert 'SSS' in expected and '1A1B' in expected
    assert ok(capsys, *THESIS_COMPARE, '--times', '3', '5.5') == expected
    # The times are still checked.
    err = refused(capsys, *THESIS_COMPARE, '--times', '0', '1e-300')
    assert '--times must be at least 1e-09 s apart' in err and '1e-300' in err


@pytest.mark.parametrize('flags, reason', (
    (('--timing', 'cubic'), '--timing cubic between two orientations needs a limit'),
    (('--duration', '2'), '--duration 2 is not for the table between two orientations'),
    (('--timing', 'cubic', '--max-angular-velocity', '30', '--duration', '2'),
     '--duration 2 is not for the table between two orientations'),
    (('--max-angular-velocity', '30'),
     '--max-angular-velocity 30 needs --timing between two orientations'),
    (('--max-angular-acceleration', '30'),
     '--max-angular-acceleration 30 needs --timing between two orientations')))
@pytest.mark.parametrize('name', ('euler.csv', 'timed.csv', 'euler.json'))
def test_compare_between_two_orientations_refuses_time_without_a_limit(capsys, tmp_path, flags,
                                                                       reason, name):
    # The table between two orientations has no time of its own: --timing adds each
    # candidate's least duration under a limit, so a timing without a limit, a limit without
    # a timing, and --duration (which the least duration replaces) are refused.
    file = write(tmp_path / name, TWO_ROWS[name][0])
    for argv in (('--waypoints', file, '--degrees'), ENDS, (*ENDS, '--times', '0', '2')):
        err = refused(capsys, 'compare', '--sequence', 'ZYZ', *argv, *flags)
        assert reason in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


@pytest.mark.parametrize('name', ('euler.csv', 'timed.csv', 'euler.json'))
def test_compare_between_two_orientations_times_the_candidates_with_a_limit(capsys, tmp_path,
                                                                            name):
    # However the two orientations are given, --timing with a limit is the same table with
    # each candidate's duration T beside it; the knot times change nothing.
    file = write(tmp_path / name, TWO_ROWS[name][0])
    flags = ('--samples', '9', '--timing', 'cubic', '--max-angular-velocity', '30')
    outputs = [ok(capsys, 'compare', '--sequence', 'ZYZ', *argv, *flags)
               for argv in (('--waypoints', file, '--degrees'), ENDS,
                            (*ENDS, '--times', '0', '2'))]
    assert outputs[0] == outputs[1] == outputs[2]
    assert 'Duration T (s) under cubic with --max-angular-velocity 30 deg/s' in outputs[0]
    assert outputs[0].startswith(ok(capsys, *THESIS_COMPARE))


def test_compare_through_three_orientations_still_takes_the_timing_options(capsys):
    doc = json.loads(ok(capsys, *THESIS_COMPARE, *VIA, '--timing', 'cubic', '--duration', '2',
                        '--json'))
    assert doc['waypoints'] == 3 and doc['timing'] == 'cubic'
    assert doc['parameterizations']['ZYZ']['duration'] == 2.0


@pytest.mark.parametrize('name', sorted(TWO_ROWS))
def test_path_with_a_two_row_file_is_the_plan_of_its_ends(capsys, tmp_path, name):
    text, ends = TWO_ROWS[name]
    file = write(tmp_path / name, text)
    degrees = ('--degrees',) if ends is ENDS else ()
    timed = 'time' in text
    times = ('--times', '1', '4.5') if name == 'timed.json' else \
        ('--times', '0', '2') if timed else ()
    common = ('path', '--parameterization', 'XYZ', '--sequence', 'XYZ', '--samples', '9')
    expected = finite_csv(ok(capsys, *common, *ends, *times))
    through = finite_csv(ok(capsys, *common, '--waypoints', file, *degrees))
    np.testing.assert_allclose(through, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(through[-1, 9], 3.5 if name == 'timed.json' else
                               2.0 if timed else 1.0)


# --- 2. tiny and huge numbers -----------------------------------------------------------

TIMED = ('--timing', 'cubic')
NUMBERS = [
    ((*THESIS_PATH, '--max-angular-velocity', '1e-300'),
     '--max-angular-velocity must be deg/s in [5.72958e-05, 5.72958e+07], or 0: no limit, got'
     ' 1e-300'),
    ((*THESIS_PATH[:-3], '--sequence', 'ZYZ', '--samples', '9', '--max-angular-velocity',
      '1e-320'), 'got 1e-320'),
    (('path', '--parameterization', 'geodesic', *QUAT_ENDS, '--max-angular-velocity',
      '1e-320'), '--max-angular-velocity must be rad/s in [1e-06, 1e+06], or 0: no limit,'
     ' got 1e-320'),
    ((*THESIS_PATH, *TIMED, '--max-angular-acceleration', '1e-300'),
     '--max-angular-acceleration must be deg/s^2 in [5.72958e-05, 5.72958e+07]'),
    ((*THESIS_PATH, '--max-angular-velocity', '1e300'), '--max-angular-velocity must be'),
    ((*THESIS_PATH, '--duration', '1e-300'),
     '--duration must be seconds in [1e-06, 86400], got 1e-300'),
    ((*THESIS_PATH, '--duration', '1e-320'), '--duration must be seconds in [1e-06, 86400]'),
    ((*THESIS_PATH, '--duration', '86401'), '--duration must be seconds in [1e-06, 86400]'),
    ((*THESIS_PATH, '--times', '0', '1e-300'),
     '--times must be at least 1e-09 s apart, got 0.0 then 1e-300 (times 1 and 2)'),
    ((*THESIS_PATH, '--times', '5', '5.0000000000001'), '--times must be at least 1e-09 s'),
    ((*THESIS_PATH, '--times', '-1e308', '1e308'), '--times must span at most 86400 s'),
    ((*THESIS_PATH, *VIA, '--times', '0', '1', '1.0000000001'),
     '--times must be at least 1e-09 s apart, got 1.0 then 1.0000000001 (times 2 and 3)'),
    # In range, but the path would need more than a day: the flag and its value, as typed.
    ((*THESIS_PATH, '--max-angular-velocity', '1e-3'),
     '--max-angular-velocity 0.001 needs a duration of'),
    (('path', '--parameterization', 'geodesic', *QUAT_ENDS, '--max-angular-velocity', '1e-5'),
     '--max-angular-velocity 1e-05 needs a duration of'),
    ((*THESIS_COMPARE, *VIA, '--max-angular-velocity', '1e-300'),
     '--max-angular-velocity must be deg/s in'),
    ((*THESIS_COMPARE, *VIA, '--duration', '1e-300'), '--duration must be seconds in'),
    ((*THESIS_COMPARE, *VIA, '--times', '0', '1e-300', '1'), '--times must be at least'),
    ((*THESIS_COMPARE, '--lock-tolerance', 'inf'), '--lock-tolerance'),
    ((*THESIS_COMPARE, '--lock-tolerance', '1e300'), '--lock-tolerance'),
    ((*THESIS_COMPARE, '--samples', '1' + '0' * 400), '--samples'),
    (('study', '--pairs', '1' + '0' * 400), '--pairs'),
    (('study', '--pairs', '1', '--seed', '1' + '0' * 30), '--seed'),
    (('study', '--pairs', '1', '--seed', '1e3'), '--seed'),
]


@pytest.mark.parametrize('argv, message', NUMBERS, ids=[' '.join(a)[-50:] for a, _ in NUMBERS])
def test_tiny_and_huge_numbers_are_refused_by_name(capsys, argv, message):
    err = refused(capsys, *argv)
    assert message in err, err
    if '86400 s for this path' in err:
        assert 'raise the limit' in err


@pytest.mark.parametrize('argv', [
    (*THESIS_PATH, '--duration', '1e-6', *TIMED),
    (*THESIS_PATH, '--duration', '86400', '--timing', 'quintic'),
    (*THESIS_PATH, '--times', '0', '1e-9'),
    (*THESIS_PATH, '--max-angular-velocity', '5.7e7'),  # deg/s: just below 1e6 rad/s
    (*THESIS_PATH, '--lock-tolerance', '1e-320'),
    (*THESIS_PATH, '--lock-tolerance', '-0'),
    ('path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA, '--times', '0',
     '1e-9', '2e-9', '--samples', '9'),
])
def test_numbers_at_the_bounds_give_finite_samples(capsys, argv):
    values = finite_csv(ok(capsys, *argv))
    assert values.shape[0] == 9


# --- 3. odd files -----------------------------------------------------------------------

ODD_FILES = [
    ('long.csv', 'a,b,c\n30,50,70\n' + '1' * 131073 + ',2,3\n',
     "long.csv' row 2 is not CSV: field larger than field limit (131072)"),
    ('longhead.csv', 'a' * 131073 + ',b,c\n30,50,70\n',
     "longhead.csv' header is not CSV: field larger than field limit"),
    ('big.json', '[[30, 50, 70], [70, 1e400, 80]]',
     "big.json' row 2 must be finite numbers (a number beyond 1.79769e+308 reads as inf), got"
     ' b = inf'),
    ('bigint.json', '[{"x": 0, "y": 0, "z": 0, "w": 1}, {"x": 1%s, "y": 0, "z": 0, "w": 1}]'
     % ('0' * 400), "bigint.json' row 2 must be finite numbers"),
    ('digits.json', '[[30, 50, 70], [70, 150, %s]]' % ('9' * 5000),
     "digits.json' row 2 must be finite numbers"),
    ('deep.json', '[' * 100000 + ']' * 100000, "deep.json' is not a list of rows: it is nested"
     ' too deeply'),
    ('deeprow.json', '[[30, 50, 70], ' + '[' * 100000 + ']' * 100000 + ']',
     "deeprow.json' is not a list of rows: it is nested too deeply"),
    ('repeated.csv', 'a,b,a\n30,50,70\n70,150,80\n',
     "repeated.csv' header names the column 'a' more than once"),
    ('repeated.json', '[{"a": 30, "b": 50, "c": 70, "a": 1}, [70, 150, 80]]',
     "repeated.json' row 1 has the key 'a' more than once"),
    ('nan.csv', 'a,b,c\n30,50,70\n70,nan,80\n', "nan.csv' row 2 must be finite numbers"),
    ('inf.csv', 'a,b,c\n30,50,-inf\n70,150,80\n', "inf.csv' row 1 must be finite numbers"),
    ('huge.csv', 'x,y,z,w\n0,0,0,1\n1e400,0,0,1\n', "huge.csv' row 2 must be finite numbers"),
    ('nantime.csv', 'a,b,c,time\n30,50,70,0\n70,150,80,nan\n',
     "nantime.csv' row 2 must be finite numbers (a number beyond 1.79769e+308 reads as inf),"
     ' got time = nan'),
    ('nan.json', '[[30, 50, 70], {"a": 70, "b": 150, "c": NaN}]',
     "nan.json' row 2 must be finite numbers"),
    ('infinity.json', '[[30, 50, 70], [Infinity, 150, 80]]',
     "infinity.json' row 2 must be finite numbers"),
    ('bool.json', '[[30, 50, 70], [true, 150, 80]]', "bool.json' row 2 must be an object of"
     ' numbers'),
]


@pytest.mark.parametrize('name, text, message', ODD_FILES, ids=[f[0] for f in ODD_FILES])
@pytest.mark.parametrize('command', ('compare', 'path'))
def test_odd_waypoint_files_are_refused_by_file_and_row(capsys, tmp_path, name, text,
                                                        message, command):
    file = write(tmp_path / name, text)
    head = ('compare', '--sequence', 'ZYZ') if command == 'compare' else \
        ('path', '--parameterization', 'ZYZ')
    err = refused(capsys, *head, '--waypoints', file, '--degrees', '--samples', '9')
    assert message in err, err
    assert len(err) < 1000  # a long cell is not quoted whole
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


@pytest.mark.parametrize('name', ('euler.json', 'timed.csv', 'quats.json'))
def test_a_byte_order_mark_is_skipped(capsys, tmp_path, name):
    text, _ = TWO_ROWS[name]
    plain = write(tmp_path / name, text)
    marked = write(tmp_path / f'bom-{name}', text, encoding='utf-8-sig')
    assert (tmp_path / f'bom-{name}').read_bytes().startswith(b'\xef\xbb\xbf')
    for command in (('compare', '--sequence', 'ZYZ'), ('path', '--parameterization', 'ZYZ')):
        expected = ok(capsys, *command, '--waypoints', plain, '--degrees', '--samples', '9')
        assert ok(capsys, *command, '--waypoints', marked, '--degrees', '--samples',
                  '9') == expected


# --- 4. huge numbers in the command line's own checks -----------------------------------

def test_a_huge_quaternion_is_normalized_with_its_true_norm(capsys):
    code, out, err, caught = run(capsys, 'compare', '--sequence', 'ZYZ', '--start-quat',
                                 '1e300', '1e300', '0', '0', '--goal', '70', '150', '80',
                                 '--degrees', '--samples', '9', '--json')
    assert code == 0 and caught == []
    assert err == ('so3-interp: warning: --start-quat 1e+300 1e+300 0 0 has norm 1.41421e+300'
                   ' and was normalized\n')
    q = np.array(json.loads(out)['start']['quaternion'])
    assert min(abs(q - [0.5**0.5, 0.5**0.5, 0, 0]).max(),
               abs(q + [0.5**0.5, 0.5**0.5, 0, 0]).max()) < 1e-12


@pytest.mark.parametrize('entries', (('1e300', '0', '0', '0', '1', '0', '0', '0', '1'),
                                     ('1', '0', '0', '0', '1', '0', '0', '0', '-1e308'),
                                     ('1.01', '0', '0', '0', '1', '0', '0', '0', '1')))
def test_a_matrix_far_from_a_rotation_is_one_error_line(capsys, entries):
    err = refused(capsys, 'compare', '--sequence', 'ZYZ', '--start-matrix', *entries,
                  '--goal', '70', '150', '80', '--degrees')
    assert '--start-matrix is not a rotation: its entries must be in [-1.001, 1.001]' in err


def test_a_warning_before_an_error_is_not_printed(capsys):
    # The warning belongs to a run that succeeds; a refused run prints its one line only.
    err = refused(capsys, *THESIS_PATH[:3], '--start-quat', '0', '0', '0', '2', '--goal',
                  '70', '150', '80', '--degrees', '--duration', '1e-300')
    assert '--duration' in err


# --- 5. outputs: after all work, all or nothing -----------------------------------------

def test_a_failing_output_leaves_no_plot(capsys, tmp_path):
    pytest.importorskip('matplotlib')
    plot = tmp_path / 'left.png'
    refused(capsys, *THESIS_COMPARE, '--plot', str(plot), '-o', '/proc/x.txt')
    assert list(tmp_path.iterdir()) == []


def test_a_full_disk_leaves_neither_file(capsys, tmp_path, monkeypatch):
    pytest.importorskip('matplotlib')
    (tmp_path / 'out.txt').write_text('before\n')
    real = cli_args.tempfile.mkstemp
    made = []

    def full_after_one(*args, **kwargs):
        if made:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        made.append(real(*args, **kwargs))
        return made[-1]

    monkeypatch.setattr(cli_args.tempfile, 'mkstemp', full_after_one)
    err = refused(capsys, *THESIS_COMPARE, '--plot', str(tmp_path / 'plot.svg'), '-o',
                  str(tmp_path / 'out.txt'))
    assert '--output' in err and 'No space left on device' in err
    assert len(made) == 1 and not os.path.exists(made[0][1])
    assert [p.name for p in tmp_path.iterdir()] == ['out.txt']
    assert (tmp_path / 'out.txt').read_text() == 'before\n'


def test_a_failing_rename_leaves_no_temporary(capsys, tmp_path, monkeypatch):
    def refuse(source, target):
        raise OSError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(cli_args.os, 'replace', refuse)
    err = refused(capsys, *THESIS_PATH, '-o', str(tmp_path / 'out.csv'))
    assert "--output '" in err and 'Permission denied' in err
    assert list(tmp_path.iterdir()) == []


def test_plot_and_output_on_one_file_are_refused(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / 'sub').mkdir()
    (tmp_path / 'kept.txt').write_text('kept\n')
    os.symlink('kept.txt', tmp_path / 'link.txt')
    os.link(tmp_path / 'kept.txt', tmp_path / 'hard.txt')
    for plot, output in (('f.png', 'f.png'), ('f.png', './f.png'),
                         ('sub/../f.png', str(tmp_path / 'f.png')),
                         ('link.txt', 'kept.txt'), ('hard.txt', 'kept.txt')):
        err = refused(capsys, *THESIS_COMPARE, '--plot', plot, '-o', output)
        assert f'--plot {plot!r} and --output {output!r} are the same file' in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ['hard.txt', 'kept.txt', 'link.txt',
                                                          'sub']
    assert (tmp_path / 'kept.txt').read_text() == 'kept\n'


@pytest.mark.parametrize('flag', ('-o', '--plot'))
def test_an_output_over_the_waypoints_file_is_refused(capsys, tmp_path, monkeypatch, flag):
    monkeypatch.chdir(tmp_path)
    text = 'x,y,z,w\n0,0,0,1\n0,0,1,1\n0,1,0,1\n'
    (tmp_path / 'w.csv').write_text(text)
    err = refused(capsys, 'path', '--parameterization', 'geodesic', '--waypoints', 'w.csv',
                  flag, './w.csv')
    assert "--waypoints 'w.csv' and" in err and 'are the same file' in err
    assert (tmp_path / 'w.csv').read_text() == text


@pytest.mark.parametrize('suffix, signature', (('.png', PNG_SIGNATURE), ('.PNG', PNG_SIGNATURE),
                                               ('.pdf', b'%PDF-'), ('.svg', b'<?xml')))
def test_plot_is_written_in_the_format_its_suffix_names(capsys, tmp_path, suffix, signature):
    pytest.importorskip('matplotlib')
    target = tmp_path / f'plot{suffix}'
    ok(capsys, *THESIS_COMPARE, '--plot', str(target))
    data = target.read_bytes()
    assert data.startswith(signature)
    if suffix == '.svg':
        assert b'<svg' in data[:2000]


@pytest.mark.parametrize('name', ('plot.jpg', 'plot.eps', 'plot', 'plot.png.txt'))
def test_plot_refuses_a_suffix_it_cannot_write(capsys, tmp_path, name):
    err = refused(capsys, *THESIS_COMPARE, '--plot', str(tmp_path / name))
    assert f"--plot '{tmp_path / name}' must end in .png, .pdf or .svg" in err
    assert list(tmp_path.iterdir()) == []


def test_plot_help_names_the_formats(capsys):
    with pytest.raises(SystemExit):
        cli.main(['compare', '--help'])
    text = ' '.join(capsys.readouterr().out.split())
    assert '--plot FILE' in text and '.png, .pdf or .svg' in text and 'FILE.png' not in text
