"""The segments through waypoints compared together, against compare_rotations one by one."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison import batched
from so3_interp.comparison.batched import compare_segments, snap_waypoints
from so3_interp.comparison.candidates import compare_rotations
from so3_interp.comparison.near_lock import snap_to_lock
from so3_interp.comparison.piecewise import best_piecewise
from so3_interp.paths.geodesic import sample_times

TOLERANCE = 1e-12
#: Every field of a Comparison that holds a value (the samplings are caches).
FIELDS = ('parameterization', 'norm', 'extrinsic', 'start', 'goal', 't', 'rotation_vector',
          'geodesic_angle', 'antipodal', 'start_sets', 'goal_sets', 'starts', 'steps',
          'distances', 'lengths', 'start_offset', 'goal_offset')


def _euler(angles, sequence, extrinsic=False):
    name = sequence.lower() if extrinsic else sequence
    return Rotation.from_euler(name, np.reshape(angles, (-1, 3))).as_matrix()


def _waypoints(sequence, extrinsic=False, count=12, seed=3):
    """Random waypoints, one at a lock, one within the default tolerance of it, a repeat."""
    matrices = Rotation.random(count, random_state=seed).as_matrix()
    lock = 0.0 if sequence[0] == sequence[2] else 0.5 * np.pi
    matrices[3] = _euler([0.4, lock, 0.2], sequence, extrinsic)[0]
    matrices[6] = _euler([1.1, lock + 3e-7, -0.5], sequence, extrinsic)[0]
    matrices[8] = matrices[7]
    return matrices


def _same(value, expected, name):
    if value is None or expected is None:
        assert value is None and expected is None, name
    elif isinstance(expected, (str, bool)):
        assert value == expected, name
    else:
        value, expected = np.asarray(value, dtype=float), np.asarray(expected, dtype=float)
        assert value.shape == expected.shape, name
        error = np.abs(value - expected)
        assert np.all(error <= TOLERANCE * np.maximum(1.0, np.abs(expected))), name


def _check(matrices, parameterization, counts, norm='1', extrinsic=False, **options):
    made = compare_segments(matrices, parameterization, counts, norm, extrinsic, **options)
    assert len(made) == len(counts)
    for k, (comparison, n) in enumerate(zip(made, counts)):
        expected = compare_rotations(matrices[k], matrices[k + 1], parameterization,
                                     sample_times(int(n) + 1), norm, extrinsic, **options)
        for name in FIELDS:
            _same(getattr(comparison, name), getattr(expected, name), (k, name))
        for lock in ('start_lock', 'goal_lock'):
            got, wanted = getattr(comparison, lock), getattr(expected, lock)
            assert (got is None) == (wanted is None), (k, lock)
            if wanted is not None:
                assert type(got.singular) is type(wanted.singular), (k, lock)
                for field, value in zip(wanted._fields, got):
                    _same(value, getattr(wanted, field), (k, lock, field))
        _same(comparison.table, expected.table, (k, 'table'))
        assert comparison.best.label == expected.best.label, k
    return made


@pytest.mark.parametrize('sequence', ['ZYZ', 'XYZ', 'YXY', 'ZXY'])
@pytest.mark.parametrize('extrinsic', [False, True])
def test_each_segment_is_compare_rotations(sequence, extrinsic):
    matrices = _waypoints(sequence, extrinsic)
    counts = np.array([3, 5, 3, 1, 5, 5, 2, 3, 8, 3, 4])
    made = _check(matrices, sequence, counts, extrinsic=extrinsic)
    assert made[2].goal_lock.singular and made[3].start_lock.singular
    assert made[5].goal_offset > 0 and made[5].goal_offset == made[6].start_offset


@pytest.mark.parametrize('norm', ['1', '2', 'fro', 'angle'])
def test_every_norm(norm):
    _check(_waypoints('ZXZ'), 'ZXZ', np.array([4] * 11), norm)


def test_groups_split_at_their_size(monkeypatch):
    # Groups of 2 segments of 5 samples: one count in several calls, and one of its own.
    monkeypatch.setattr(batched, 'GROUP_SAMPLES', 10)
    _check(_waypoints('ZYZ'), 'ZYZ', np.array([4] * 10 + [12]))


@pytest.mark.parametrize('lock_tolerance', [0.0, 1e-6, 1e-2])
def test_lock_tolerance(lock_tolerance):
    _check(_waypoints('YZX'), 'YZX', np.array([2] * 11), lock_tolerance=lock_tolerance)


@pytest.mark.parametrize('parameterization', ['geodesic', 'rotation_vector', 'quaternion'])
def test_other_parameterizations(parameterization):
    _check(_waypoints('ZYZ'), parameterization, np.array([3, 2] * 5 + [1]))


@pytest.mark.parametrize('sequence', ['ZYZ', 'XZY'])
@pytest.mark.parametrize('tolerance', [0.0, 1e-6, 1e-3])
def test_snap_waypoints_is_snap_to_lock(sequence, tolerance):
    matrices = _waypoints(sequence)
    lock = 0.0 if sequence[0] == sequence[2] else 0.5 * np.pi
    # Both sides of each lock of the middle angle, inside and just outside the tolerance.
    middles = [lock + 5e-7, lock - 5e-7, np.pi - 5e-7 if lock == 0 else -lock + 5e-7,
               lock + 2e-6, lock + 9e-4, lock + 1.1e-3]
    extra = np.concatenate([_euler([0.3 * i, m, 0.7], sequence) for i, m in enumerate(middles)])
    matrices = np.concatenate([matrices, extra])
    snapped, offsets = snap_waypoints(matrices, sequence, False, tolerance)
    for matrix, moved, offset in zip(matrices, snapped, offsets):
        expected, distance = snap_to_lock(matrix, sequence, False, tolerance)
        assert np.array_equal(moved, expected) and offset == distance
    assert np.any(offsets > 0) == (tolerance > 0)


@pytest.mark.parametrize('parameterization', ['geodesic', 'quaternion', 'ZYZ'])
def test_piecewise_sample_is_each_segments_path(parameterization):
    counts = np.array([3, 2] * 5 + [1])
    piecewise = best_piecewise(_waypoints('ZYZ'), parameterization, counts)
    parts = [c.path(line)[1] for c, line in zip(piecewise.comparisons, piecewise.segments)]
    expected = np.concatenate([part[:-1] for part in parts] + [parts[-1][-1:]])
    _same(piecewise.sample()[1], expected, 'sample')
