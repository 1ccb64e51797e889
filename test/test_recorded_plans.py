"""
plan() answers 280 varied requests as it did before the small plans were made lean (issue 25).

The requests and answers are in test/data/recorded_plans.json and .npz, recorded by
test/record_plans.py at commit f53f705: two orientations over every parameterization, choice,
norm and timing, locked and near-locked ends, theta near 0 and pi, waypoints, the spline,
moving starts, and refusals.  Every served number must agree within 1e-12 (relative above 1),
every word of the level, the message and the report exactly (a number in a message
within the tolerance too).
"""

import json
from pathlib import Path

import numpy as np
import pytest
from so3_interp.planner import plan, PlanRequest

RECORDED = Path(__file__).resolve().parent / 'data' / 'recorded_plans'
RECORDS = json.loads(RECORDED.with_suffix('.json').read_text())
TOLERANCE = 1e-12
#: Requests whose answers differ between CI's numpy versions, as recorded, by more than
#: TOLERANCE: their own, looser one.  Request 139, a jerk-limited optimal timing, ends its
#: iterations 4.5e-12 apart on numpy 1.26 and 2.x.
ACROSS_NUMPY = {139: 1e-11}


@pytest.fixture(scope='module')
def arrays():
    """Return the recorded arrays, by '<index>.<field>'."""
    with np.load(RECORDED.with_suffix('.npz')) as stored:
        return {name: stored[name] for name in stored.files}


def close(value: float, recorded: float, tolerance: float = TOLERANCE) -> bool:
    """Return whether ``value`` is within ``tolerance`` of ``recorded`` (relative above 1)."""
    return abs(value - recorded) <= tolerance * max(1.0, abs(recorded))


def same_text(value: str, recorded: str, tolerance: float = TOLERANCE) -> bool:
    """Return whether two report values agree: numbers within ``tolerance``, words exactly."""
    words, expected = value.split(' '), recorded.split(' ')
    if len(words) != len(expected):
        return False
    for word, want in zip(words, expected):
        if word == want:  # also the words that read as numbers, such as the norm 'inf'
            continue
        try:
            if not close(float(word.rstrip(',;')), float(want.rstrip(',;')), tolerance):
                return False
        except ValueError:
            if word != want:
                return False
    return True


def test_the_record_holds_the_requests_the_issue_asks_for():
    answers = [record['answer'] for record in RECORDS]
    assert len(RECORDS) >= 250
    assert sum(a['level'] != 'ERROR' for a in answers) >= 250
    kinds = {record['request'].get('parameterization', 'geodesic') for record in RECORDS}
    assert {'geodesic', 'quaternion', 'rotation_vector', 'spline', 'ZYZ', 'XYZ'} <= kinds
    assert any(record['request'].get('waypoints') for record in RECORDS)
    assert any(record['request'].get('start_angular_velocity') for record in RECORDS)


@pytest.mark.parametrize('index', range(len(RECORDS)))
def test_plan_answers_as_recorded(index, arrays):
    record = RECORDS[index]
    result = plan(PlanRequest(**record['request']))
    answer = record['answer']
    tolerance = ACROSS_NUMPY.get(index, TOLERANCE)
    assert result.level == answer['level']
    # The message carries rounded numbers: a total of 1e-15 is rounding, compared as one.
    assert same_text(result.message, answer['message'], tolerance), (
        result.message, answer['message'])
    assert [key for key, _ in result.report] == [key for key, _ in answer['report']]
    for (key, value), (_, recorded) in zip(result.report, answer['report']):
        assert same_text(value, recorded, tolerance), (key, value, recorded)
    for name, recorded in answer['scalars'].items():
        value = float(getattr(result, name))
        assert close(value, recorded, tolerance), (name, value, recorded)
    prefix = f'{index}.'
    names = {key[len(prefix):] for key in arrays if key.startswith(prefix)}
    for name in names:
        value, recorded = getattr(result, name), arrays[prefix + name]
        assert value is not None, name
        value = np.asarray(value, dtype=float)
        assert value.shape == recorded.shape, (name, value.shape, recorded.shape)
        error = np.abs(value - recorded)
        assert np.all(error <= tolerance * np.maximum(1.0, np.abs(recorded))), (
            name, np.max(error))
    for name in ('angles', 'peak_angle_rates', 'peak_angle_accelerations'):
        if name not in names:
            assert getattr(result, name) is None, name
