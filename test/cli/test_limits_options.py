"""Issue 23 at the command line: --timing optimal, the jerk and joint limits, the durations."""

from functools import partial
import json
import math
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp import plan, PlanRequest
from so3_interp.cli import main as cli
from so3_interp.cli.formats import RATE_NAMES
from so3_interp.comparison.candidates import compare
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.rotations.euler import euler_to_matrix
from so3_interp.trajectory.rates import candidate_rates
from so3_interp.trajectory.timing import MIN_DURATION, speed_bounds, time_path

ENDS = ('--start', '30', '50', '70', '--goal', '70', '150', '80', '--degrees')
EULER = np.radians([[30, 50, 70], [70, 150, 80]])
QA, QB = Rotation.from_euler('ZYZ', EULER).as_quat()
QUAT_ENDS = ('--start-quat', *map(repr, QA.tolist()), '--goal-quat', *map(repr, QB.tolist()))
VIA = ('--via', '-40', '100', '20')
QV = Rotation.from_euler('ZYZ', [-40, 100, 20], degrees=True).as_quat()
#: The gimbal of doc/timing.md: each angle at most 60 deg/s and 120 deg/s^2.
GIMBAL = ('--timing', 'optimal', '--max-angle-rate', '60', '--max-angle-acceleration', '120')
#: Each flag, its PlanRequest field, and a timing that takes it.
FLAGS = (('--max-angular-jerk', 'max_angular_jerk', 'quintic'),
         ('--max-angle-rate', 'max_angle_rate', 'cubic'),
         ('--max-angle-acceleration', 'max_angle_acceleration', 'trapezoidal'))


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def ok(capsys, *argv) -> str:
    code, out, err = run(capsys, *argv)
    assert code == 0 and err == '', err
    return out


def refused(capsys, *argv) -> str:
    """Return the one error line of a refused run: exit 2, nothing on stdout."""
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == '', (code, err)
    assert err.startswith('so3-interp: error: ') and err.count('\n') == 1, err
    assert 'internal error' not in err and 'Traceback' not in err
    return err


def path_json(capsys, *argv) -> dict:
    return json.loads(ok(capsys, 'path', '--format', 'json', *argv))


def candidate_timings(timing: str, samples: int, **limits) -> np.ndarray:
    """Return the 32 candidates' durations (4, 8) by time_path, the oracle of the table."""
    comparison = compare(euler_to_matrix(EULER[0], 'ZYZ'), euler_to_matrix(EULER[1], 'ZYZ'),
                         'ZYZ', samples)
    durations = []
    for candidate in comparison.candidates:
        bounds = speed_bounds(candidate.step, limits.get('max_angle_rate', 0.0),
                              limits.get('max_angle_acceleration', 0.0))
        durations.append(time_path(
            partial(candidate_rates, comparison, candidate), timing, comparison.t,
            MIN_DURATION, limits.get('max_angular_velocity', 0.0),
            limits.get('max_angular_acceleration', 0.0), limits.get('max_angular_jerk', 0.0),
            *bounds).duration)
    return np.reshape(durations, (4, 8))


def steps(samples: int = 100) -> np.ndarray:
    """Return the largest abs(step) (4, 8) of each candidate of the thesis pair, radians."""
    comparison = compare(euler_to_matrix(EULER[0], 'ZYZ'), euler_to_matrix(EULER[1], 'ZYZ'),
                         'ZYZ', samples)
    return np.reshape([np.max(np.abs(c.step)) for c in comparison.candidates], (4, 8))


def table(document: dict, key: str) -> np.ndarray:
    return np.array([[document[key][t][c] for c in COMBINATIONS] for t in TRANSITIONS])


# --- the flags, in degrees and radians ---------------------------------------------------

@pytest.mark.parametrize('flag, field, timing', FLAGS)
@pytest.mark.parametrize('degrees', (True, False))
def test_each_new_flag_reaches_the_plan_in_radians(capsys, flag, field, timing, degrees):
    value = 40.0 if degrees else 0.7
    radians = math.radians(value) if degrees else value
    ends = ENDS if degrees else QUAT_ENDS
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ends, '--samples', '21', '--timing',
                    timing, flag, repr(value))
    expected = plan(PlanRequest(QA, QB, 'ZYZ', samples=21, timing=timing, **{field: radians}))
    assert expected.ok, expected.message
    assert expected.duration > 1.0  # the limit stretched the plan: it was applied
    assert doc['duration'] == pytest.approx(expected.duration, rel=1e-12)
    scale = math.degrees(1.0) if degrees else 1.0
    np.testing.assert_allclose([row['omega'] for row in doc['rows']],
                               expected.angular_velocity * scale, rtol=1e-12, atol=1e-12)
    assert doc['peak_angular_jerk'] == pytest.approx(expected.peak_angular_jerk * scale,
                                                     rel=1e-12)
    np.testing.assert_allclose(doc['peak_angle_rates'], expected.peak_angle_rates * scale,
                               rtol=1e-12)
    np.testing.assert_allclose(doc['peak_angle_accelerations'],
                               expected.peak_angle_accelerations * scale, rtol=1e-12)
    # The limit holds, in the unit it was typed in.
    peak = {'max_angular_jerk': [doc['peak_angular_jerk']],
            'max_angle_rate': doc['peak_angle_rates'],
            'max_angle_acceleration': doc['peak_angle_accelerations']}[field]
    assert max(peak) <= value * (1 + 1e-9)


def test_optimal_reaches_the_plan_and_is_the_fastest(capsys):
    limits = ('--max-angular-velocity', '90', '--max-angular-acceleration', '180')
    fast = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, '--timing', 'optimal', *limits)
    expected = plan(PlanRequest(QA, QB, 'ZYZ', timing='optimal',
                                max_angular_velocity=math.radians(90),
                                max_angular_acceleration=math.radians(180)))
    assert fast['timing'] == 'optimal'
    assert fast['duration'] == pytest.approx(expected.duration, rel=1e-12)
    assert fast['duration'] == pytest.approx(1.6970, abs=1e-4)  # doc/timing.md's table
    for timing in ('cubic', 'quintic', 'trapezoidal'):
        slower = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, '--timing', timing,
                           *limits)
        assert slower['duration'] > fast['duration']


def test_the_gimbal_of_doc_timing_at_the_command_line(capsys):
    doc = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *GIMBAL)
    assert round(doc['duration'], 4) == 2.1667
    np.testing.assert_allclose(doc['peak_angle_rates'], [24, 60, 6], atol=1e-6)
    assert max(doc['peak_angle_accelerations']) == pytest.approx(120, rel=1e-9)


def test_the_json_of_path_has_the_new_peaks_and_the_csv_its_old_columns(capsys):
    doc = path_json(capsys, '--parameterization', 'geodesic', '--sequence', 'ZYZ', *ENDS,
                    '--samples', '5')
    assert doc['peak_angular_jerk'] == 0.0
    assert doc['peak_angle_rates'] is None and doc['peak_angle_accelerations'] is None
    through = path_json(capsys, '--parameterization', 'ZYZ', *ENDS, *VIA, '--samples', '21',
                        *GIMBAL)
    expected = plan(PlanRequest(QA, QB, 'ZYZ', waypoints=[QV], samples=21, timing='optimal',
                                max_angle_rate=math.radians(60),
                                max_angle_acceleration=math.radians(120)))
    np.testing.assert_allclose(through['peak_angle_rates'],
                               np.degrees(expected.peak_angle_rates), rtol=1e-12)
    np.testing.assert_allclose(through['peak_angle_accelerations'],
                               np.degrees(expected.peak_angle_accelerations), rtol=1e-12)
    assert max(through['peak_angle_rates']) <= 60 * (1 + 1e-9)
    spline = path_json(capsys, '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA,
                       '--samples', '21', '--timing', 'optimal', '--max-angular-acceleration',
                       '180', '--max-angular-jerk', '720')
    assert spline['timing'] == 'optimal' and spline['peak_angle_rates'] is None
    assert 0 < spline['peak_angular_jerk'] <= 720 * (1 + 1e-9)
    header = ok(capsys, 'path', '--parameterization', 'ZYZ', *ENDS, '--samples', '3',
                *GIMBAL).splitlines()[0]
    assert header.split(',') == ['t', 'x', 'y', 'z', 'w', 'alpha', 'beta', 'phi', 'd',
                                 *RATE_NAMES]


# --- the refusals ------------------------------------------------------------------------

PATH = ('path', '--parameterization', 'ZYZ', *ENDS, '--samples', '9')
GEODESIC = ('path', '--parameterization', 'geodesic', '--sequence', 'ZYZ', *ENDS)
TWO = ('compare', '--sequence', 'ZYZ', *ENDS, '--samples', '9')
REFUSALS = [
    ((*PATH, '--max-angular-jerk', '720'),
     '--max-angular-jerk 720 needs --timing quintic or optimal: the jerk of linear is'
     ' unbounded'),
    ((*PATH, '--timing', 'cubic', '--max-angular-jerk', '720'),
     '--max-angular-jerk 720 needs --timing quintic or optimal: the jerk of cubic'),
    ((*PATH, '--timing', 'trapezoidal', '--max-angular-jerk', '720'),
     '--max-angular-jerk 720 needs --timing quintic or optimal: the jerk of trapezoidal'),
    ((*GEODESIC, '--timing', 'cubic', '--max-angle-rate', '60'),
     '--max-angle-rate 60 is for the angles of an Euler sequence: --parameterization geodesic'
     ' has none'),
    ((*GEODESIC, '--timing', 'cubic', '--max-angle-acceleration', '60'),
     '--max-angle-acceleration 60 is for the angles of an Euler sequence'),
    (('path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA,
      '--max-angle-rate', '60'), '--max-angle-rate 60 is for the angles of an Euler sequence:'
                                 ' --parameterization spline has none'),
    ((*PATH, '--timing', 'optimal'), '--timing optimal needs --max-angular-acceleration > 0'
                                     ' (or, on an Euler path, --max-angle-acceleration)'),
    ((*PATH, '--timing', 'optimal', '--max-angle-rate', '60'),
     '--timing optimal needs --max-angular-acceleration > 0'),
    ((*PATH, '--max-angle-acceleration', '60'),
     '--max-angle-acceleration 60 needs a timing that starts and stops at rest'),
    ((*PATH, '--timing', 'cubic', '--max-angle-rate', '1e-4'),
     '--max-angle-rate 0.0001 needs a duration of'),
    ((*PATH, '--timing', 'quintic', '--max-angular-jerk', '-1'),
     '--max-angular-jerk must be a finite number >= 0 (0: no limit), got -1'),
    ((*PATH, '--timing', 'cubic', '--max-angle-rate', 'nan'),
     '--max-angle-rate must be a finite number >= 0 (0: no limit), got nan'),
    ((*PATH, '--timing', 'cubic', '--max-angle-acceleration', '1e9'),
     '--max-angle-acceleration must be deg/s^2 in [5.72958e-05, 5.72958e+07], or 0: no limit'),
    (('path', '--parameterization', 'spline', '--sequence', 'ZYZ', *ENDS, *VIA, '--timing',
      'quintic'), '--timing quintic is not for --parameterization spline'),
    ((*TWO, '--timing', 'optimal'), '--timing optimal between two orientations needs a limit'),
    ((*TWO, '--max-angle-rate', '60'),
     '--max-angle-rate 60 needs --timing between two orientations'),
    ((*TWO, *GIMBAL, '--duration', '2'),
     '--duration 2 is not for the table between two orientations'),
    ((*TWO, '--timing', 'cubic', '--max-angular-jerk', '720'),
     '--max-angular-jerk 720 needs --timing quintic or optimal: the jerk of cubic'),
    ((*TWO, '--timing', 'linear', '--max-angle-acceleration', '60'),
     '--max-angle-acceleration 60 needs a timing that starts and stops at rest'),
    ((*TWO, '--timing', 'cubic', '--max-angular-velocity', '0.004'),
     '--max-angular-velocity 0.004 needs a duration of 140360 s for candidate 1A1B SSL, more'
     ' than 86400 s'),
    ((*TWO, *VIA, '--timing', 'optimal', '--max-angle-acceleration', '60'),
     '--timing optimal with --max-angle-acceleration 60 alone is not for compare through'
     ' waypoints'),
]


@pytest.mark.parametrize('argv, reason', REFUSALS, ids=[r[:50] for _, r in REFUSALS])
def test_refusals_name_the_flag_in_one_line(capsys, argv, reason):
    err = refused(capsys, *argv)
    assert reason in err, err
    assert 'max_angle' not in err and 'max_angular' not in err  # the planner's own names


# --- the durations of compare between two orientations ----------------------------------

CASES = [
    (('--timing', 'optimal', '--max-angular-velocity', '90', '--max-angular-acceleration',
      '180'), 'optimal', {'max_angular_velocity': 90, 'max_angular_acceleration': 180}),
    (('--timing', 'quintic', '--max-angular-velocity', '90', '--max-angular-jerk', '720'),
     'quintic', {'max_angular_velocity': 90, 'max_angular_jerk': 720}),
    (('--timing', 'trapezoidal', '--max-angular-velocity', '90', '--max-angular-acceleration',
      '180'), 'trapezoidal', {'max_angular_velocity': 90, 'max_angular_acceleration': 180}),
    (('--timing', 'linear', '--max-angle-rate', '60'), 'linear', {'max_angle_rate': 60}),
    (GIMBAL, 'optimal', {'max_angle_rate': 60, 'max_angle_acceleration': 120}),
    (('--timing', 'cubic', '--max-angular-velocity', '90', '--max-angle-acceleration', '120'),
     'cubic', {'max_angular_velocity': 90, 'max_angle_acceleration': 120}),
]
#: A few candidates whose durations are checked against the planner's, one plan each.
SOME = (('1A1B', 'SSS'), ('1A2B', 'LSL'), ('2A1B', 'LLL'), ('2A2B', 'SLS'))


@pytest.mark.parametrize('flags, timing, limits', CASES, ids=[c[1] + ' ' + ' '.join(c[2])
                                                              for c in CASES])
def test_compare_durations_are_time_path_and_the_plans(capsys, flags, timing, limits):
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, '--samples', '40',
                        '--json', *flags))
    radians = {key: math.radians(value) for key, value in limits.items()}
    durations = table(doc, 'durations')
    np.testing.assert_allclose(durations, candidate_timings(timing, 40, **radians), rtol=1e-12)
    for transition, combination in SOME:
        expected = plan(PlanRequest(QA, QB, 'ZYZ', combination, transition, samples=40,
                                    timing=timing, duration=MIN_DURATION, **radians))
        assert expected.ok, expected.message
        assert doc['durations'][transition][combination] == pytest.approx(expected.duration,
                                                                          rel=1e-9)
    assert doc['timing'] == timing
    assert {k: v for k, v in doc['limits'].items() if v} == limits
    # The fastest: the least T, the first in table order of those tied with it.
    least = np.min(durations)
    fastest = (doc['fastest']['transition'], doc['fastest']['combination'])
    assert doc['fastest']['duration'] == doc['durations'][fastest[0]][fastest[1]]
    assert least <= doc['fastest']['duration'] <= least * (1 + 1e-9)
    tied = [f'{t} {c}' for i, t in enumerate(TRANSITIONS) for j, c in enumerate(COMBINATIONS)
            if durations[i, j] <= least * (1 + 1e-9)]
    assert doc['tied_fastest'] == tied and tied[0] == ' '.join(fastest)
    # The table of D is the same as without the timing.
    plain = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, '--samples', '40',
                          '--json'))
    assert plain['table'] == doc['table'] and 'durations' not in plain


def test_compare_durations_text_is_the_json_rounded_and_marks_the_fastest(capsys):
    argv = ('compare', '--sequence', 'ZYZ', '--start', '-30', '40', '-80', '--goal', '-140',
            '30', '40', '--degrees', *GIMBAL)
    text = ok(capsys, *argv)
    doc = json.loads(ok(capsys, *argv, '--json'))
    assert text.startswith(ok(capsys, *argv[:-len(GIMBAL)]))  # the table of D, unchanged
    lines = text.splitlines()
    head = lines.index('Duration T (s) under optimal with --max-angle-rate 60 deg/s,'
                       ' --max-angle-acceleration 120 deg/s^2; * marks the fastest')
    assert lines[head + 1].split() == list(COMBINATIONS)
    marks = []
    for i, transition in enumerate(TRANSITIONS):
        cells = lines[head + 2 + i].split()
        assert cells[0] == transition
        for combination, cell in zip(COMBINATIONS, cells[1:]):
            assert float(cell.rstrip('*')) == round(doc['durations'][transition][combination],
                                                    4)
            if cell.endswith('*'):
                marks.append(f'{transition} {combination}')
    # Here the fastest is not the best by D: 1A2B SSS arrives in 1.6667 s, 1A1B SSS in 2.5.
    assert marks == ['1A2B SSS'] == doc['tied_fastest'][:1]
    assert doc['best']['transition'] + doc['best']['combination'] == '1A1BSSS'
    assert lines[head + 7] == ('fastest: 1A2B SSS, T = 1.6667 s (tied with 2A1B SSS); the best'
                               ' by D, 1A1B SSS, T = 2.5000 s')
    # The same candidate through path, fixed: the planner's duration.
    single = path_json(capsys, '--parameterization', 'ZYZ', *argv[3:12], '--transition',
                       '1A2B', '--combination', 'SSS', *GIMBAL)
    assert single['duration'] == pytest.approx(doc['fastest']['duration'], rel=1e-9)


def test_the_thesis_table_on_a_gimbal(capsys):
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, '--json', *GIMBAL))
    durations = table(doc, 'durations')
    assert np.all(durations > 0) and np.all(np.isfinite(durations))
    # Under joint limits alone, each candidate moves its largest angle step d bang-coast-bang:
    # T = d / R + R / A, or 2 sqrt(d / A) for a step too short to reach R.
    largest = steps()
    rate, acceleration = math.radians(60), math.radians(120)
    closed = np.where(largest >= rate**2 / acceleration,
                      largest / rate + rate / acceleration, 2 * np.sqrt(largest / acceleration))
    np.testing.assert_allclose(durations, closed, rtol=1e-6)
    # So a candidate whose largest step is larger takes longer.
    order = np.argsort(largest.ravel())
    ranked_steps, ranked = largest.ravel()[order], durations.ravel()[order]
    longer = np.diff(ranked_steps) > 1e-9
    assert np.all(np.diff(ranked)[longer] > 0)
    assert doc['fastest'] == {'transition': '1A1B', 'combination': 'SSS',
                              'duration': durations[0, 0]}
    assert round(durations[0, 0], 4) == 2.1667  # doc/timing.md's gimbal
    # The rate limit alone under linear timing: T = d / R exactly.
    linear = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, '--json', '--timing',
                           'linear', '--max-angle-rate', '60'))
    np.testing.assert_allclose(table(linear, 'durations'), largest / rate, rtol=1e-9)


def test_compare_durations_do_not_depend_on_degrees(capsys):
    radians = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *QUAT_ENDS, '--samples',
                            '20', '--json', '--timing', 'optimal', '--max-angle-rate',
                            repr(math.radians(60)), '--max-angle-acceleration',
                            repr(math.radians(120))))
    degrees = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, '--samples', '20',
                            '--json', *GIMBAL))
    np.testing.assert_allclose(table(radians, 'durations'), table(degrees, 'durations'),
                               rtol=1e-9)
    assert degrees['limits']['max_angle_rate'] == 60.0


def test_a_candidate_that_does_not_move_takes_no_time(capsys):
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', '--start', '30', '50', '70',
                        '--goal', '30', '50', '70', '--degrees', '--samples', '9', '--json',
                        *GIMBAL))
    assert doc['fastest']['duration'] == 0.0 and doc['durations']['1A1B']['SSS'] == 0.0
    assert min(doc['durations']['1A1B'][c] for c in COMBINATIONS[1:]) > 0


# --- compare through waypoints ---------------------------------------------------------

def test_compare_through_waypoints_times_the_spline_optimal_too(capsys):
    limits = ('--max-angular-velocity', '90', '--max-angular-acceleration', '180')
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '21',
                        '--json', '--timing', 'optimal', *limits))
    rows = doc['parameterizations']
    assert {row['timing'] for row in rows.values()} == {'optimal'}
    for name in ('spline', 'ZYZ', 'geodesic'):
        expected = plan(PlanRequest(QA, QB, name, waypoints=[QV], samples=21, timing='optimal',
                                    max_angular_velocity=math.radians(90),
                                    max_angular_acceleration=math.radians(180)))
        assert rows[name]['duration'] == pytest.approx(expected.duration, rel=1e-12), name
    text = ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '21',
              '--timing', 'optimal', *limits)
    assert 'timing optimal; angles in degrees' in text.splitlines()[0]
    # Any other timing keeps the spline linear (stretched as a whole by a limit).
    doc = json.loads(ok(capsys, 'compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '21',
                        '--json', '--timing', 'quintic', *limits))
    assert doc['parameterizations']['spline']['timing'] == 'linear'
    assert doc['parameterizations']['ZYZ']['timing'] == 'quintic'


def test_compare_through_waypoints_puts_the_joint_limits_on_the_euler_rows(capsys):
    argv = ('compare', '--sequence', 'ZYZ', *ENDS, *VIA, '--samples', '21', '--timing',
            'quintic', '--max-angular-velocity', '90', '--max-angular-jerk', '720',
            '--max-angle-rate', '30')
    doc = json.loads(ok(capsys, *argv, '--json'))
    rows = doc['parameterizations']
    radians = {'max_angular_velocity': math.radians(90), 'max_angular_jerk': math.radians(720)}
    for name, extra, timing in (('ZYZ', {'max_angle_rate': math.radians(30)}, 'quintic'),
                                ('geodesic', {}, 'quintic'),
                                ('spline', {'max_angular_jerk': 0.0}, 'linear')):
        expected = plan(PlanRequest(QA, QB, name, waypoints=[QV], samples=21, timing=timing,
                                    **{**radians, **extra}))
        assert expected.ok, expected.message
        assert rows[name]['duration'] == pytest.approx(expected.duration, rel=1e-12), name
    assert max(rows['ZYZ']['peak_angle_rates']) <= 30 * (1 + 1e-9)
    assert rows['geodesic']['peak_angle_rates'] is None
    assert doc['limits']['max_angle_rate'] == 30.0
    assert ('timing quintic (the spline: linear, without the jerk limit; --max-angle-rate on'
            ' the Euler rows only)') in ok(capsys, *argv).splitlines()[0]


# --- help --------------------------------------------------------------------------------

@pytest.mark.parametrize('command', ('path', 'compare'))
def test_help_names_the_new_flags_and_their_units(capsys, command):
    with pytest.raises(SystemExit):
        cli.main([command, '--help'])
    text = ' '.join(capsys.readouterr().out.split())
    for flag, _, _ in FLAGS:
        assert flag in text
    assert re.search(r'optimal \(as fast as the limits allow', text)
    assert 'phases taken from both' in text
    for unit in ('deg/s^3 with --degrees', 'deg/s with --degrees', 'deg/s^2 with --degrees'):
        assert unit in text
