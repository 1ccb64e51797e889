"""
The command line under random and hostile arguments: exit 0 or 2, one error line, no debris.

Command lines are built from the real flags with sensible, extreme (tiny, huge, NaN, inf,
negative) and odd values and wrong counts (a moving start's --start-rate and
--start-acceleration among them), together with random --waypoints files, CSV and JSON, good
and malformed, written to a fresh directory.  Each runs in process.  Whatever
it is, the run ends with exit 0 or 2, never a traceback or a warning; on 2 stderr is one
``so3-interp: error:`` line and no file has been created or changed; on 0 stderr holds only
warning lines.  The examples are the project's derandomized hypothesis profile, bounded
here (small --samples, few pairs) so that this file runs in about a minute.
"""

import contextlib
import io
import json
import math
import os
from pathlib import Path
import tempfile
from typing import Optional
import warnings

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from scipy.spatial.transform import Rotation

from so3_interp.cli import main as cli
from so3_interp.comparison.candidates import PARAMETERIZATIONS
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.paths.metrics import NORMS
from so3_interp.rotations.sequences import SEQUENCES
from so3_interp.trajectory.timing import PROFILES

#: A placeholder for the example's own directory in generated arguments.
DIR = '{dir}'
SIGNATURES = {'.png': b'\x89PNG\r\n\x1a\n', '.pdf': b'%PDF-', '.svg': b'<?xml'}

extreme = st.sampled_from(['0', '-0', '1', '-1', '2', '30', '-90', '180', '360', '0.5',
                           '1e-300', '1e-320', '5e-324', '1e-9', '1e-6', '1e-3', '1e6',
                           '86400', '86401', '1e300', '1e308', '1.8e308', '1e400', '-1e300',
                           '-1e-3', 'nan', '-nan', 'inf', '-inf', 'Infinity', '0.999',
                           '1.0001'])
odd = st.sampled_from(['', 'x', '1,5', '0x10', '1e', '-', '1 2', ' 2', '+1', '1_0', 'NaN',
                       '\u0661', '--x', '3.', '.5', '-.5e-3'])
number = st.one_of(extreme, st.floats(-400.0, 400.0).map(repr),
                   st.floats(allow_nan=True, allow_infinity=True).map(repr),
                   st.integers(-10**6, 10**6).map(str),
                   st.from_regex(r'\A-?(\d{1,3}(\.\d{0,3})?|\.\d{1,3})([eE][-+]?\d{1,3})?\Z'))


def mostly(good, bad, odds: int = 10):
    """Draw from ``good``, and from ``bad`` about once in ``odds`` draws."""
    # Not 0 nor the top: hypothesis draws the ends of an integer range far more often.
    return st.integers(0, odds - 1).flatmap(lambda k: bad if k == odds // 2 else good)


def values(count: int, low: float = -400.0, high: float = 400.0):
    """Draw ``count`` numbers, mostly sensible; now and then extreme, odd or a wrong count."""
    good = st.lists(st.floats(low, high).map(repr), min_size=count, max_size=count)
    wild = st.lists(st.one_of(number, odd), min_size=0, max_size=count + 2)
    return mostly(good, st.one_of(wild, st.lists(number, min_size=count, max_size=count)), 8)


def rotation(draw) -> list:
    """Draw a random rotation matrix (3, 3), as a nested list."""
    q = draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
        lambda q: math.hypot(*q) > 1e-3))
    return Rotation.from_quat(q).as_matrix().tolist()


@st.composite
def boundary(draw, end: str) -> list:
    """Draw one end in one of the three forms, or now and then two forms or none."""
    form = draw(st.sampled_from(['', '-quat', '-matrix']))
    if form == '-matrix':
        good = st.just([repr(v) for row in rotation(draw) for v in row])
        numbers = draw(mostly(good, values(9), 6))
    else:
        numbers = draw(values(3, -400.0, 400.0) if form == '' else values(4, -1.0, 1.0))
    argv = [f'--{end}{form}', *numbers]
    return draw(mostly(st.just(argv), st.sampled_from([[], argv + [f'--{end}-quat', '0', '0',
                                                                   '0', '1']]), 15))


def times(count: int):
    """Draw ``count`` knot times, mostly increasing; sometimes tiny steps, odd or miscounted."""
    increasing = st.lists(st.floats(0.0, 100.0), min_size=count, max_size=count,
                          unique=True).map(sorted)
    tiny = st.lists(st.floats(0.0, 1e-7), min_size=count, max_size=count,
                    unique=True).map(sorted)
    wild = st.lists(st.one_of(number, odd), min_size=0, max_size=count + 2)
    return mostly(increasing.map(lambda ts: [repr(t) for t in ts]),
                  st.one_of(tiny.map(lambda ts: [repr(t) for t in ts]), wild), 4)


json_number = st.sampled_from(['1e400', '-1e400', '1' + '0' * 400, '9' * 5000, 'NaN',
                               'Infinity', '-Infinity', 'true', 'null', '"1"', '[1]', '{}',
                               '1e-320', '0', '-0', '1E2'])


@st.composite
def json_file(draw, rows: int, clean: bool) -> str:
    """Draw the text of a JSON waypoints file of ``rows`` rows as lists or objects."""
    keys = draw(mostly(st.sampled_from(['abc', 'xyzw']),
                       st.sampled_from(['ab', 'abcd', 'xyz', 'aa', 'abcw'])))
    timed = draw(st.booleans())
    cell = st.floats(-1.0, 1.0).map(repr) if clean else \
        mostly(st.floats(-1.0, 1.0).map(repr), st.one_of(json_number, number), 4)
    texts = []
    for i in range(rows):
        cells = [draw(cell) for _ in keys]
        if draw(st.booleans()) and not timed:
            texts.append('[' + ', '.join(cells) + ']')
            continue
        pairs = [f'"{k}": {c}' for k, c in zip(keys, cells)]
        if timed:
            pairs.append(f'"time": {draw(mostly(st.just(repr(2.0 * i)), cell, 6))}')
        texts.append('{' + ', '.join(pairs) + '}')
    text = '[' + ', '.join(texts) + ']'
    if clean:
        return text
    broken = st.one_of(st.integers(0, len(text)).map(lambda n: text[:n]),
                       st.integers(1, 3000).map(lambda n: '[' * n + ']' * n),
                       st.sampled_from(['[', '{}', '"rows"', '[1, 2]', '[[1, 2, 3], 1e400]']))
    return draw(mostly(st.just(text), broken, 4))


@st.composite
def csv_file(draw, rows: int, clean: bool) -> str:
    """Draw the text of a CSV waypoints file: a header and ``rows`` rows."""
    columns = list(draw(mostly(st.sampled_from(['abc', 'xyzw', 'cab', 'wxyz']),
                               st.sampled_from(['ab', 'aab', 'xyzz', 'abcx', '']))))
    if draw(st.booleans()):
        columns.insert(draw(st.integers(0, len(columns))), 'time')
    cell = st.floats(-1.0, 1.0).map(repr) if clean else \
        mostly(st.floats(-1.0, 1.0).map(repr), st.one_of(number, odd), 4)
    lines = [','.join(columns)]
    for i in range(rows):
        cells = [draw(cell) if name != 'time' else repr(2.0 * i) for name in columns]
        if not clean:
            cells += draw(mostly(st.just([]), st.sampled_from([['1'], ['1' * 131073]]), 4))
        lines.append(','.join(cells))
        if draw(st.integers(0, 9)) == 5:
            lines.append('')
    return '\n'.join(lines) + draw(st.sampled_from(['\n', '', '\r\n']))


@st.composite
def waypoint_file(draw):
    """Draw a waypoints file, CSV or JSON, now and then with a byte-order mark: name, bytes, K."""
    kind = draw(st.sampled_from(['csv', 'json']))
    rows = draw(mostly(st.integers(2, 5), st.integers(0, 1), 8))
    clean = draw(mostly(st.just(True), st.just(False), 3))
    text = draw(csv_file(rows, clean) if kind == 'csv' else json_file(rows, clean))
    bom = draw(mostly(st.just(b''), st.just(b'\xef\xbb\xbf'), 5))
    return f'w.{kind}', bom + text.encode(), rows


@st.composite
def outputs(draw) -> list:
    """Draw -o and --plot, mostly none, sometimes odd: a missing directory, one file twice."""
    argv = []
    output = draw(mostly(st.just(None), st.sampled_from(
        [f'{DIR}/out.txt', f'{DIR}/missing/out.txt', DIR, '/proc/so3-interp-fuzz.txt',
         f'{DIR}/w.csv']), 4))
    if output is not None:
        argv += ['-o', output]
    plot = draw(mostly(st.just(None), st.sampled_from(
        [f'{DIR}/plot.png', f'{DIR}/plot.pdf', f'{DIR}/plot.svg', f'{DIR}/plot.jpg',
         f'{DIR}/./out.txt', f'{DIR}/missing/plot.png']), 12))
    if plot is not None:
        argv += ['--plot', plot]
    return argv


def option(flag: str, value, odds: int = 3):
    """Draw ``[flag, value...]`` about once in ``odds`` draws, else nothing."""
    return mostly(st.just([]), value.map(lambda v: [flag, *(v if isinstance(v, list) else [v])]),
                  odds)


# At least 6: most requests have fewer orientations, so fewer samples would be refused.
samples = mostly(st.integers(6, 50).map(str), st.sampled_from(['0', '1', '2', '-5', '1e3', 'x',
                                                               '100001', '1' + '0' * 30]))


@st.composite
def through_options(draw, file) -> list:
    """Draw the orientations of compare and path (ends and waypoints, or a file) and timing."""
    groups = []
    if draw(st.integers(0, 3)) == 0:
        groups.append(['--waypoints', f'{DIR}/{file[0]}'])
        groups.append(draw(mostly(st.just([]), boundary('start'), 8)))
        count = file[2]
    else:
        groups += [draw(boundary('start')), draw(boundary('goal'))]
        count = 2
    for _ in range(draw(st.sampled_from([0, 0, 1, 2, 3]))):
        flag = draw(st.sampled_from(['--via', '--via-quat']))
        groups.append([flag, *draw(values(3) if flag == '--via' else values(4, -1.0, 1.0))])
        count += 1
    groups.append(draw(option('--times', times(count), 6)))
    timing = draw(option('--timing', mostly(st.sampled_from(PROFILES), odd), 3))
    groups.append(timing)
    # The accelerations need a timing at rest at both ends (optimal needs one): drawn more
    # often with such a timing, so that its runs reach the work.
    rest = 2 if timing and timing[1] in PROFILES[1:] else 8
    groups.append(draw(option('--duration', mostly(st.floats(1e-3, 10.0).map(repr), number,
                                                   3), 6)))
    groups.append(draw(option('--max-angular-velocity',
                              mostly(st.floats(0.0, 500.0).map(repr), number, 3), 5)))
    groups.append(draw(option('--max-angular-acceleration',
                              mostly(st.floats(0.0, 500.0).map(repr), number, 3), rest)))
    groups.append(draw(option('--max-angular-jerk',
                              mostly(st.floats(0.0, 5000.0).map(repr), number, 3), 8)))
    groups.append(draw(option('--max-angle-rate',
                              mostly(st.floats(0.0, 500.0).map(repr), number, 3), 6)))
    groups.append(draw(option('--max-angle-acceleration',
                              mostly(st.floats(0.0, 500.0).map(repr), number, 3), rest)))
    groups.append(draw(option('--lock-tolerance', mostly(st.sampled_from(['0', '1e-3']),
                                                         number, 3), 6)))
    groups.append(draw(mostly(st.just(['--degrees']), st.just([]), 2)))
    groups.append(draw(option('--norm', mostly(st.sampled_from(NORMS), odd))))
    groups.append(['--samples', draw(samples)])
    return groups


@st.composite
def command_lines(draw, file) -> list:
    """Draw a whole command line, its option groups in a random order (each group whole)."""
    command = draw(st.sampled_from(['compare', 'compare', 'path', 'path', 'study']))
    if command == 'study':
        groups = [['--pairs', draw(mostly(st.integers(1, 3).map(str), st.sampled_from(
                      ['0', '-1', 'x', '1e3', '1' + '0' * 400])))],
                  draw(option('--seed', mostly(st.integers(0, 2**64).map(str), odd))),
                  ['--samples', draw(mostly(st.integers(2, 20).map(str), samples))],
                  draw(option('--json', st.just([]))),
                  draw(option('--norm', mostly(st.sampled_from(NORMS), odd)))]
    elif command == 'compare':
        groups = [['--sequence', draw(mostly(st.sampled_from(SEQUENCES), odd, 20))],
                  *draw(through_options(file)), draw(option('--json', st.just([])))]
    else:
        parameterization = draw(mostly(st.sampled_from(PARAMETERIZATIONS + ('spline',)), odd,
                                       20))
        sequence = parameterization if parameterization in SEQUENCES else \
            draw(st.sampled_from(SEQUENCES))
        groups = [['--parameterization', parameterization], *draw(through_options(file)),
                  draw(mostly(st.just(['--sequence', sequence]), st.sampled_from(
                      [[], ['--sequence', 'XYZ']]), 6)),
                  draw(option('--transition', st.sampled_from(TRANSITIONS + ('best',)), 5)),
                  draw(option('--combination', st.sampled_from(COMBINATIONS + ('best',)), 5)),
                  draw(option('--format', mostly(st.sampled_from(['csv', 'json']),
                                                 st.just('xml'), 20))),
                  draw(option('--start-rate', values(3, -100.0, 100.0), 25)),
                  draw(option('--start-acceleration', values(3, -100.0, 100.0), 30))]
    groups.append(draw(outputs()))
    return [command] + [arg for group in draw(st.permutations(groups)) for arg in group]


def snapshot(directory: Path) -> dict:
    """Return every file under ``directory`` and its bytes."""
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob('*')) if p.is_file()}


def check(argv: list, file, printed: Optional[list] = None) -> str:
    """
    Run ``argv`` in a fresh directory holding ``file``; check the promises.

    Return '' for a run that succeeded, else the flag (or first word) its error names; the
    text on stdout joins ``printed``, if given.
    """
    with tempfile.TemporaryDirectory() as name:
        directory = Path(name)
        (directory / file[0]).write_bytes(file[1])
        argv = [arg.replace(DIR, name) for arg in argv]
        before = snapshot(directory)
        out, err = io.StringIO(), io.StringIO()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                code = cli.main(argv)
        out, err = out.getvalue(), err.getvalue()
        if printed is not None:
            printed.append(out)
        after = snapshot(directory)
        assert code in (0, 2), (code, err)
        assert [str(w.message) for w in caught] == [], argv
        assert 'Traceback' not in err and 'Warning' not in err, err
        assert not any(p.startswith('.so3-interp-') for p in after)
        lines = err.splitlines()
        if code == 2:
            assert len(lines) == 1 and err.endswith('\n'), err
            assert lines[0].startswith('so3-interp: error: '), err
            assert 'internal error' not in err, err
            assert out == '' and after == before, err
            return lines[0].split()[2]
        assert all(line.startswith('so3-interp: warning: ') for line in lines), err
        written = {}
        for flag in ('-o', '--plot'):
            if flag in argv:
                written[flag] = os.path.relpath(
                    os.path.realpath(argv[argv.index(flag) + 1]), os.path.realpath(name))
                assert written[flag] in after, (flag, argv)
        if '-o' in written:
            assert out == '' and after[written['-o']].decode().strip()
        else:
            assert out.strip()
        if '--plot' in written:
            assert after[written['--plot']].startswith(
                SIGNATURES[os.path.splitext(written['--plot'])[1]])
        # Every other file is as it was; a file an output names (the waypoints file too) is
        # the output's.
        assert {k: v for k, v in after.items() if k not in written.values()} == \
            {k: v for k, v in before.items() if k not in written.values()}
        return ''


def test_random_command_lines_exit_0_or_2_with_one_line():
    outcomes = []

    @settings(max_examples=300)
    @given(case=waypoint_file().flatmap(lambda file: st.tuples(command_lines(file),
                                                               st.just(file))))
    def run(case):
        argv, file = case
        outcomes.append((argv[0], '--via' in argv or '--waypoints' in argv, check(argv, file)))

    run()
    # The examples must reach the work, not all stop at argparse: every command both
    # succeeds and fails, some through waypoints, and the failures name many flags.
    for command in ('compare', 'path', 'study'):
        reasons = [reason for name, _, reason in outcomes if name == command]
        assert reasons.count('') >= 5 and len(reasons) - reasons.count('') >= 5, command
    assert sum(through and not reason for _, through, reason in outcomes) >= 20
    assert len({reason for _, _, reason in outcomes}) >= 12


COMMANDS = [['compare', '--sequence', 'ZYZ'], ['compare', '--sequence', 'XYZ', '--json'],
            ['path', '--parameterization', 'ZYZ'],
            ['path', '--parameterization', 'spline', '--sequence', 'ZXZ', '--format', 'json']]
EXTRA = [['--degrees'], ['--timing', 'quintic'], ['--duration', '2'], ['--times', '0', '1'],
         ['--max-angular-velocity', '1e-300'], ['--max-angular-velocity', '50'],
         ['--timing', 'optimal', '--max-angular-acceleration', '90'],
         ['--max-angular-jerk', '700'], ['--max-angle-rate', '30'],
         ['--max-angle-acceleration', '60']]


def test_random_waypoint_files_exit_0_or_2_with_one_line():
    outcomes = []

    @settings(max_examples=150)
    @given(file=waypoint_file(), command=st.sampled_from(COMMANDS),
           extra=st.lists(st.sampled_from(EXTRA), max_size=2))
    def run(file, command, extra):
        argv = [*command, '--waypoints', f'{DIR}/{file[0]}', '--samples', '12',
                *[arg for group in extra for arg in group]]
        outcomes.append(check(argv, file))

    run()
    assert outcomes.count('') >= 20 and len(outcomes) - outcomes.count('') >= 20


#: The limits, and the keys of the JSON of path that must hold them, in the same units.
LIMIT_PEAKS = (('--max-angular-velocity', 'peak_angular_velocity'),
               ('--max-angular-acceleration', 'peak_angular_acceleration'),
               ('--max-angular-jerk', 'peak_angular_jerk'),
               ('--max-angle-rate', 'peak_angle_rates'),
               ('--max-angle-acceleration', 'peak_angle_accelerations'))
#: The words of the timing (issue 23) whose runs must both succeed and fail.
TIMING_WORDS = ('optimal', '--max-angular-jerk', '--max-angle-rate', '--max-angle-acceleration')
limit = mostly(st.one_of(st.sampled_from(['0', '30', '90', '180', '720']),
                         st.floats(0.05, 2000.0).map(repr)), number, 10)


@st.composite
def timed_command_lines(draw) -> list:
    """Draw a path or compare with real ends, a --timing and limits, mostly sensible."""
    kind = draw(st.sampled_from(['path', 'path', 'compare', 'compare through', 'moving start']))
    sequence = draw(st.sampled_from(SEQUENCES))
    angles = st.lists(st.floats(-180.0, 180.0).map(repr), min_size=3, max_size=3)
    argv = ['--start', *draw(angles), '--goal', *draw(angles), '--degrees']
    waypoints = draw(st.integers(1, 2)) if kind == 'compare through' else \
        draw(st.sampled_from([0, 0, 1]))
    for _ in range(waypoints):
        argv += ['--via', *draw(angles)]
    if kind == 'moving start':
        return moving_start(draw, sequence, argv)
    argv += ['--samples', '12', '--timing', draw(st.sampled_from(PROFILES + ('optimal',) * 3))]
    for flag, _ in LIMIT_PEAKS:
        argv += draw(option(flag, limit, 2))
    if kind == 'path':
        name = draw(st.sampled_from((sequence,) * 4 + PARAMETERIZATIONS[len(SEQUENCES):]
                                    + ('spline',)))
        return ['path', '--parameterization', name, '--sequence', sequence, '--format',
                'json', *argv]
    return ['compare', '--sequence', sequence, '--json', *argv]


def moving_start(draw, sequence: str, argv: list) -> list:
    """Draw a path from a moving start after the ends ``argv``: mostly one it can take."""
    # The only timing and parameterizations that start moving, and the acceleration limit
    # optimal needs, so that most runs reach the plan; the motion is in deg/s and deg/s^2.
    motion = st.lists(st.floats(-20.0, 20.0).map(repr), min_size=3, max_size=3)
    argv = [*argv, '--samples', '12', '--timing', 'optimal', '--max-angular-acceleration',
            draw(mostly(st.floats(30.0, 720.0).map(repr), limit, 4)),
            *draw(option('--max-angular-velocity', limit, 2)),
            *draw(option('--max-angular-jerk', limit, 4)),
            '--start-rate', *draw(mostly(motion, values(3), 3)),
            *draw(option('--start-acceleration', mostly(motion, values(3), 4), 2))]
    return ['path', '--parameterization', draw(st.sampled_from(['geodesic', 'spline'])),
            '--sequence', sequence, '--format', 'json', *argv]


def _value(argv: list, flag: str) -> float:
    """Return the value of ``flag`` in ``argv``, 0 if it is not there."""
    return float(argv[argv.index(flag) + 1]) if flag in argv else 0.0


def _within(summary: dict, argv: list, euler: bool) -> None:
    """Check that each peak of a path's JSON holds its limit of ``argv`` (1e-9 relative)."""
    for flag, key in LIMIT_PEAKS:
        bound = _value(argv, flag)
        if bound > 0 and (euler or 'angle_' not in key):
            assert max(np.atleast_1d(summary[key])) <= bound * (1 + 1e-9), (key, argv)


def test_random_timings_and_limits_hold_the_limits():
    # The timing flags of issue 23, with real ends: exit 0 or 2 as every run, and a served
    # path within every limit given, a table of durations finite with its fastest marked.
    outcomes = []

    @settings(max_examples=100)
    @given(argv=timed_command_lines())
    def run(argv):
        printed = []
        reason = check(argv, ('unused.txt', b'', 0), printed)
        outcomes.append((argv, reason))
        if reason:
            return
        document = json.loads(printed[0])
        if argv[0] == 'path':
            _within(document, argv, argv[2] in SEQUENCES)
            if '--start-rate' in argv:  # served: the path leaves with it
                at = argv.index('--start-rate') + 1
                given = [float(v) for v in argv[at:at + 3]]
                assert np.allclose(document['rows'][0]['omega'], given, rtol=1e-9,
                                   atol=1e-9), argv
        elif 'parameterizations' in document:
            for name, row in document['parameterizations'].items():
                if name != 'spline' or document['timing'] == 'optimal':
                    _within(row, argv, name in SEQUENCES)
        else:
            durations = np.array([list(row.values()) for row in document['durations'].values()])
            assert np.all(np.isfinite(durations)) and np.all(durations >= 0)
            # The fastest is the first in table order of those tied with the least.
            least = np.min(durations)
            assert least <= document['fastest']['duration'] <= least + 1e-9 * max(1.0, least)
            fastest = f"{document['fastest']['transition']} {document['fastest']['combination']}"
            assert document['tied_fastest'][0] == fastest

    run()
    # A moving start (issue 24) must both be served and be refused as well.
    for word in TIMING_WORDS + ('--start-rate',):
        reasons = [reason for argv, reason in outcomes if word in argv]
        assert reasons.count('') >= 5 and len(reasons) - reasons.count('') >= 5, word
