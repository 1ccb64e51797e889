"""
What the command line prints: aligned tables with fixed decimals, CSV and JSON.

Angles are converted to degrees here and only here (``degrees=True``); distances d and
totals D stay in the norm's own units (radians for ``--norm angle``).  JSON and CSV carry
full-precision floats.
"""

from collections import Counter
import csv
import io
import json
from typing import Dict, List, Optional

import numpy as np

from ..comparison.candidates import Candidate, Comparison, tied_best
from ..paths.lines import COMBINATIONS, TRANSITIONS
from ..planner import Plan
from ..rotations.quaternions import quaternion_from_matrix
from ..study import Study, STUDY_PARAMETERIZATIONS

LABELS = tuple(f'{t} {c}' for t in TRANSITIONS for c in COMBINATIONS)
ANGLE_NAMES = ('alpha', 'beta', 'phi')


def to_json(document: dict) -> str:
    """Serialize on one line with full-precision floats; NaN or Inf would be a bug: raise."""
    return json.dumps(document, allow_nan=False) + '\n'


def _angles(values, degrees: bool) -> np.ndarray:
    return np.degrees(values) if degrees else np.asarray(values, dtype=np.float64)


def _unit(degrees: bool) -> str:
    return 'deg' if degrees else 'rad'


def _lock(lock, degrees: bool) -> Optional[dict]:
    """Describe the gimbal-lock family of one end; None where the end is regular."""
    if not lock.singular:
        return None
    return {'middle': float(_angles(lock.middle, degrees)),
            'fixed': 'alpha + phi' if lock.sign > 0 else 'alpha - phi',
            'value': float(_angles(lock.invariant, degrees))}


def _end(comparison: Comparison, end: str, kind: str, degrees: bool) -> dict:
    matrix = getattr(comparison, end)
    sets = _angles(getattr(comparison, f'{end}_sets'), degrees)
    letter = 'A' if end == 'start' else 'B'
    return {'input': kind, 'matrix': matrix.tolist(),
            'quaternion': quaternion_from_matrix(matrix).tolist(),
            'sets': {f'{i + 1}{letter}': sets[i].tolist() for i in range(2)},
            'singular': bool(getattr(comparison, f'{end}_lock').singular),
            'gimbal_lock': _lock(getattr(comparison, f'{end}_lock'), degrees),
            'lock_offset': float(_angles(getattr(comparison, f'{end}_offset'), degrees))}


def comparison_document(comparison: Comparison, kinds, alternatives: Dict[str, float],
                        degrees: bool) -> dict:
    """Return the JSON object of ``compare``."""
    table = comparison.table
    best = comparison.best
    ties = tied_best(table.ravel())
    return {
        'sequence': comparison.parameterization, 'norm': comparison.norm,
        'samples': comparison.samples, 'degrees': degrees,
        'start': _end(comparison, 'start', kinds[0], degrees),
        'goal': _end(comparison, 'goal', kinds[1], degrees),
        'geodesic_angle': float(_angles(comparison.geodesic_angle, degrees)),
        'antipodal': comparison.antipodal,
        'table': {t: {c: float(table[i, j]) for j, c in enumerate(COMBINATIONS)}
                  for i, t in enumerate(TRANSITIONS)},
        'best': {'transition': best.transition, 'combination': best.combination,
                 'total': best.total},
        'tied_best': [label for label, tie in zip(LABELS, ties) if tie],
        'alternatives': alternatives,
    }


def durations_document(durations: np.ndarray, timing: str, limits: Dict[str, float]) -> dict:
    """
    Return the keys ``compare`` adds for the candidates' durations T (4, 8), in seconds.

    ``limits`` are the limit flags and their values as typed (0: none).
    """
    ties = tied_best(durations.ravel())
    fastest = int(np.argmax(ties))
    return {
        'timing': timing,
        'limits': {flag[2:].replace('-', '_'): value for flag, value in limits.items()},
        'durations': {t: {c: float(durations[i, j]) for j, c in enumerate(COMBINATIONS)}
                      for i, t in enumerate(TRANSITIONS)},
        'fastest': {'transition': TRANSITIONS[fastest // len(COMBINATIONS)],
                    'combination': COMBINATIONS[fastest % len(COMBINATIONS)],
                    'duration': float(durations.ravel()[fastest])},
        'tied_fastest': [label for label, tie in zip(LABELS, ties) if tie],
    }


#: The units of the limits of ``compare``'s durations, in radians, by key.
LIMIT_UNITS = {'max_angular_velocity': '/s', 'max_angular_acceleration': '/s^2',
               'max_angular_jerk': '/s^3', 'max_angle_rate': '/s',
               'max_angle_acceleration': '/s^2'}


def limits_text(limits: Dict[str, float], degrees: bool) -> str:
    """Return the limits set as flags, values and units: ``--max-angle-rate 60 deg/s``."""
    unit = _unit(degrees)
    return ', '.join(f"--{key.replace('_', '-')} {value:g} {unit}{LIMIT_UNITS[key]}"
                     for key, value in limits.items() if value > 0)


def _aligned(rows: List[List[str]]) -> str:
    """Left-align the first column, right-align the others."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ['  '.join([row[0].ljust(widths[0])]
                       + [cell.rjust(width) for cell, width in zip(row[1:], widths[1:])])
             for row in rows]
    return '\n'.join(line.rstrip() for line in lines) + '\n'


def _triple(values) -> str:
    return '(' + ', '.join(f'{v:.4f}' for v in values) + ')'


def _table(values: Dict[str, Dict[str, float]], marked: str) -> str:
    """Return a 4 x 8 table of ``values`` (by transition, then combination), ``marked`` with *."""
    rows = [[''] + [f'{c} ' for c in COMBINATIONS]]
    for transition, row in values.items():
        rows.append([transition] + [f'{v:.4f}' + ('*' if f'{transition} {c}' == marked else ' ')
                                    for c, v in row.items()])
    return _aligned(rows).rstrip('\n')


def comparison_text(document: dict) -> str:
    """Return the human report of ``compare``: ends, flags, the 4 x 8 table and any durations."""
    unit = _unit(document['degrees'])
    out = [f"{document['sequence']} Euler angles (intrinsic), norm {document['norm']},"
           f" N = {document['samples']} samples; angles in"
           f" {'degrees' if document['degrees'] else 'radians'}"]
    for end in ('start', 'goal'):
        info = document[end]
        sets = '   '.join(f'{name} = {_triple(v)}' for name, v in info['sets'].items())
        out.append(f'{end + ":":6} {sets}')
        lock = info['gimbal_lock']
        if lock:
            out.append(f"{'':6} gimbal lock: middle angle {lock['middle']:.4f}, only"
                       f" {lock['fixed']} = {lock['value']:.4f} is fixed; each candidate"
                       ' uses its best member of the family')
            if info['lock_offset'] > 0:
                out.append(f"{'':6} within the lock tolerance: moved"
                           f" {info['lock_offset']:.3g} {unit} onto the lock")
    out.append(f"geodesic angle {document['geodesic_angle']:.4f} {unit}"
               + ('; ANTIPODAL: two geodesics are equally short, log picks one'
                  if document['antipodal'] else ''))
    best = f"{document['best']['transition']} {document['best']['combination']}"
    out.append('')
    out.append('Total distance D = sum of d(t_i), as thesis Table 5.1; * marks the best')
    out.append(_table(document['table'], best))
    others = [label for label in document['tied_best'] if label != best]
    out.append('')
    out.append(f"best: {best}, D = {document['best']['total']:.4f}"
               + (f" (tied with {', '.join(others)})" if others else ''))
    out.append('other parameterizations: ' + ', '.join(
        f'{name} D = {total:.4f}' for name, total in document['alternatives'].items()))
    if 'durations' in document:
        fastest = f"{document['fastest']['transition']} {document['fastest']['combination']}"
        out.append('')
        out.append(f"Duration T (s) under {document['timing']} with"
                   f" {limits_text(document['limits'], document['degrees'])};"
                   ' * marks the fastest')
        out.append(_table(document['durations'], fastest))
        others = [label for label in document['tied_fastest'] if label != fastest]
        out.append('')
        mark = document['best']
        out.append(f"fastest: {fastest}, T = {document['fastest']['duration']:.4f} s"
                   + (f" (tied with {', '.join(others)})" if others else '')
                   + f'; the best by D, {best}, T ='
                   f" {document['durations'][mark['transition']][mark['combination']]:.4f} s")
    return '\n'.join(out) + '\n'


#: The rate columns of ``path`` after d: time tau (s), omega (rad/s or deg/s), |alpha|.
RATE_NAMES = ('tau', 'omega_x', 'omega_y', 'omega_z', 'angular_acceleration_norm')


def path_rows(result: Plan, degrees: bool) -> List[dict]:
    """
    Return one dict per sample: t, quaternion (x, y, z, w), angles or None, d and the rates.

    The rates are tau, omega and |alpha|, in the fixed frame, per second in the angles' unit.
    """
    angles = None if result.angles is None else _angles(result.angles, degrees)
    omega = _angles(result.angular_velocity, degrees)
    alpha = _angles(np.linalg.norm(result.angular_acceleration, axis=-1), degrees)
    return [{'t': float(t), 'quaternion': q.tolist(),
             'angles': None if angles is None else angles[i].tolist(), 'd': float(d),
             'tau': float(tau), 'omega': omega[i].tolist(),
             'angular_acceleration_norm': float(alpha[i])}
            for i, (t, q, d, tau) in enumerate(zip(result.t, result.quaternions,
                                                   result.distances, result.tau))]


def _peaks(result: Plan, degrees: bool) -> dict:
    """Return the peak jerk and each Euler angle's peak rate and acceleration (else None)."""
    def angles(values) -> Optional[list]:
        return None if values is None else _angles(values, degrees).tolist()

    return {'peak_angular_jerk': float(_angles(result.peak_angular_jerk, degrees)),
            'peak_angle_rates': angles(result.peak_angle_rates),
            'peak_angle_accelerations': angles(result.peak_angle_accelerations)}


def path_document(result: Plan, candidate: Candidate, degrees: bool) -> dict:
    """Return the JSON object of ``path``; ``candidate`` is the one ``result`` samples."""
    comparison = result.comparison
    return {'parameterization': comparison.parameterization,
            'transition': candidate.transition, 'combination': candidate.combination,
            'norm': comparison.norm, 'samples': comparison.samples, 'degrees': degrees,
            'total': candidate.total, 'max': candidate.max,
            'geodesic_angle': float(_angles(comparison.geodesic_angle, degrees)),
            'timing': dict(result.report)['timing'], 'duration': result.duration,
            'peak_angular_velocity': float(_angles(result.peak_angular_velocity, degrees)),
            'peak_angular_acceleration': float(_angles(result.peak_angular_acceleration,
                                                       degrees)),
            **_peaks(result, degrees), 'rows': path_rows(result, degrees)}


def path_csv(result: Plan, degrees: bool) -> str:
    """Return the path as CSV: t, x, y, z, w, the angles where there are any, d, the rates."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator='\n')
    euler = result.angles is not None
    writer.writerow(['t', 'x', 'y', 'z', 'w'] + (list(ANGLE_NAMES) if euler else []) + ['d']
                    + list(RATE_NAMES))
    for row in path_rows(result, degrees):
        writer.writerow([repr(v) for v in [row['t'], *row['quaternion'],
                                           *(row['angles'] or []), row['d'], row['tau'],
                                           *row['omega'], row['angular_acceleration_norm']]])
    return buffer.getvalue()


def study_document(study: Study) -> dict:
    """Return the JSON object of ``study``."""
    summary = study.summary()
    for name, row in summary.items():
        index = study.best_index.get(name)
        row['not_1a1b_sss_fraction'] = None if index is None \
            else row['not_1a1b_sss'] / study.pairs
        row['best_counts'] = None if index is None else {
            LABELS[i]: int(n) for i, n in sorted(Counter(index.tolist()).items())}
    return {'pairs': study.pairs, 'seed': study.seed, 'samples': study.samples,
            'norm': study.norm, 'parameterizations': summary}


def study_text(document: dict) -> str:
    """Return the human table of ``study``."""
    rows = [['parameterization', 'mean', 'median', 'p95', 'max', 'not 1A1B SSS',
             'most often instead', '1A1B SSS mean', 'wins']]
    for name in STUDY_PARAMETERIZATIONS:
        row = document['parameterizations'][name]
        counts = dict(row['best_counts'] or {})
        counts.pop(LABELS[0], None)
        instead = max(counts.items(), key=lambda item: item[1]) if counts else None
        rows.append([name] + [f'{row[k]:.4f}' for k in ('mean', 'median', 'p95', 'max')] + [
            'n/a' if row['not_1a1b_sss'] is None else
            f"{row['not_1a1b_sss']} ({100.0 * row['not_1a1b_sss_fraction']:.1f}%)",
            f'{instead[0]} ({instead[1]})' if instead else 'n/a',
            'n/a' if row['sss_mean'] is None else f"{row['sss_mean']:.4f}", str(row['wins'])])
    head = (f"{document['pairs']} Haar-uniform random pairs, seed {document['seed']},"
            f" N = {document['samples']} samples, norm {document['norm']}\n"
            'mean ... max: D of the best candidate; not 1A1B SSS: pairs where another candidate'
            ' is better\n1A1B SSS mean: the mean D if one always takes 1A1B SSS\n'
            'wins: pairs where this parameterization has the lowest D of all'
            f' {len(STUDY_PARAMETERIZATIONS)}\n\n')
    return head + _aligned(rows)


def _report_float(report: dict, key: str, degrees: bool = False) -> float:
    return float(_angles(float(report[key]), degrees))


def _choice(report: dict, key: str) -> Optional[str]:
    return None if report[key] == 'n/a' else report[key]


def _through_summary(result: Plan, degrees: bool) -> dict:
    """Return the numbers of a plan through waypoints; angles and rates in deg with ``degrees``."""
    report = dict(result.report)
    piecewise = result.piecewise
    euler = piecewise is not None and piecewise.sets is not None
    return {
        'parameterization': report['parameterization'],
        'transition': _choice(report, 'transition'),
        'combination': _choice(report, 'combination'),
        'total': float(report['total']), 'max': float(report['max']),
        'geodesic_angle': _report_float(report, 'geodesic_angle', degrees),
        'path_length': _report_float(report, 'path_length', degrees),
        'max_angle_deviation': _report_float(report, 'max_angle_deviation', degrees),
        'timing': report['timing'], 'duration': result.duration,
        'peak_angular_velocity': _report_float(report, 'peak_angular_velocity', degrees),
        'peak_angular_acceleration': _report_float(report, 'peak_angular_acceleration',
                                                   degrees),
        **_peaks(result, degrees),
        'largest_angular_velocity_jump': _report_float(report,
                                                       'largest_angular_velocity_jump',
                                                       degrees),
        'knots': result.knots.tolist(),
        'sets': list(piecewise.sets) if euler else None,
        'locked_waypoints': list(piecewise.locked) if euler else None,
        'segments': [{'transition': line.transition, 'combination': line.combination,
                      'total': line.total} for line in piecewise.segments] if euler else None,
    }


def through_document(result: Plan, degrees: bool) -> dict:
    """
    Return the JSON object of ``path`` through waypoints (or the spline).

    The keys of :func:`path_document` first (``transition`` and ``combination`` may be
    ``"mixed"``), then the knots, the waypoint report, the start's motion where it moves
    and the rows.
    """
    summary = _through_summary(result, degrees)
    report = dict(result.report)
    head = {key: summary[key] for key in ('parameterization', 'transition', 'combination')}
    return {**head, 'norm': report['norm'], 'samples': int(report['samples']),
            'degrees': degrees,
            **{key: value for key, value in summary.items() if key not in head},
            'waypoints': int(report['waypoints']), **_start_motion(report, degrees),
            'rows': path_rows(result, degrees)}


def _start_motion(report: dict, degrees: bool) -> dict:
    """Return the start's omega and alpha that a plan's ``report`` holds (a moving start)."""
    return {key: _angles([float(v) for v in report[key].split()], degrees).tolist()
            for key in ('start_angular_velocity', 'start_angular_acceleration') if key in report}


def moving_document(result: Plan, degrees: bool) -> dict:
    """
    Return the JSON object of ``path`` from a moving start between two orientations.

    The keys of :func:`path_document` (``transition`` and ``combination`` null), then the
    path's length and largest angle from the geodesic, the start's motion (rad/s and rad/s^2,
    or deg with ``degrees``), ``path`` (``"geodesic"``, or ``"chart curve"`` where the start
    leaves it) and the rows.
    """
    report = dict(result.report)
    return {'parameterization': report['parameterization'], 'transition': None,
            'combination': None, 'norm': report['norm'], 'samples': int(report['samples']),
            'degrees': degrees, 'total': float(report['total']), 'max': float(report['max']),
            'geodesic_angle': _report_float(report, 'geodesic_angle', degrees),
            'timing': report['timing'], 'duration': result.duration,
            'peak_angular_velocity': float(_angles(result.peak_angular_velocity, degrees)),
            'peak_angular_acceleration': float(_angles(result.peak_angular_acceleration,
                                                       degrees)),
            **_peaks(result, degrees),
            'path_length': _report_float(report, 'path_length', degrees),
            'max_angle_deviation': _report_float(report, 'max_angle_deviation', degrees),
            **_start_motion(report, degrees), 'path': report['path'],
            'rows': path_rows(result, degrees)}


def through_comparison_document(results: Dict[str, Plan], sequence: str, norm: str,
                                samples: int, timing: str, degrees: bool,
                                limits: Optional[Dict[str, float]] = None) -> dict:
    """
    Return the JSON object of ``compare`` through waypoints: one entry per plan.

    ``limits`` are the limit flags and their values as typed (0: none).
    """
    summaries = {name: _through_summary(result, degrees) for name, result in results.items()}
    limits = {flag[2:].replace('-', '_'): value for flag, value in (limits or {}).items()}
    return {'sequence': sequence, 'norm': norm, 'samples': samples, 'degrees': degrees,
            'timing': timing, 'limits': limits,
            'waypoints': int(dict(results[sequence].report)['waypoints']),
            'knots': results['geodesic'].knots.tolist(),
            'parameterizations': summaries}


#: The columns of ``compare`` through waypoints: heading and key.
THROUGH_COLUMNS = (('D', 'total'), ('max dev', 'max_angle_deviation'),
                   ('length', 'path_length'), ('T (s)', 'duration'),
                   ('peak |omega|', 'peak_angular_velocity'),
                   ('peak |alpha|', 'peak_angular_acceleration'),
                   ('omega jump', 'largest_angular_velocity_jump'))


def _spline_note(document: dict) -> str:
    """Say where the rows are timed otherwise than the header says: the spline, no angles."""
    limits = document['limits']
    notes = []
    if document['parameterizations']['spline']['timing'] != document['timing']:
        notes.append('the spline: linear'
                     + (', without the jerk limit' if limits.get('max_angular_jerk') else ''))
    joints = [f"--{key.replace('_', '-')}" for key in ('max_angle_rate', 'max_angle_acceleration')
              if limits.get(key)]
    if joints:
        notes.append(f"{' and '.join(joints)} on the Euler rows only")
    return f" ({'; '.join(notes)})" if notes else ''


def through_comparison_text(document: dict) -> str:
    """Return the human report of ``compare`` through waypoints."""
    unit = _unit(document['degrees'])
    rows = document['parameterizations']
    best = rows[document['sequence']]
    count = document['waypoints']
    out = [f'Through {count} orientations (start, {count - 2} waypoints, goal): each'
           f" parameterization's best path, norm {document['norm']},"
           f" N = {document['samples']} samples, timing {document['timing']}"
           + _spline_note(document)
           + f"; angles in {'degrees' if document['degrees'] else 'radians'}",
           "the geodesic's knot times (s): " + ' '.join(f'{t:.4g}' for t in document['knots']),
           f'D = sum of d(t_i) from the piecewise geodesic; max dev, length in {unit};'
           f' rates in {unit}/s, {unit}/s^2; omega jump: the largest at a waypoint', '']
    table = [['parameterization'] + [heading for heading, _ in THROUGH_COLUMNS]]
    for name, row in rows.items():
        table.append([name] + [f'{row[key]:.4f}' for _, key in THROUGH_COLUMNS])
    out.append(_aligned(table).rstrip('\n'))
    out.append('')
    locked = best['locked_waypoints']
    out.append(f"{document['sequence']}, its best piecewise path: solution sets"
               f" {' '.join(str(s) for s in best['sets'])} at the waypoints"
               + (f" (locked: {' '.join(map(str, locked))})" if locked else '')
               + f", D = {best['total']:.4f}")
    segments = [['segment', 'transition', 'combination', 'D']]
    for k, line in enumerate(best['segments']):
        segments.append([f'{k} -> {k + 1}', line['transition'], line['combination'],
                         f"{line['total']:.4f}"])
    out.append(_aligned(segments).rstrip('\n'))
    return '\n'.join(out) + '\n'
