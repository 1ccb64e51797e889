"""The random-pair study: Haar sampling, agreement with compare(), reproducibility."""

import io

import numpy as np
import pytest

from so3_interp import study
from so3_interp.cli import main as cli
from so3_interp.comparison.candidates import compare, tied_best
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.rotations.matrices import check_rotation, relative_angle
from so3_interp.rotations.sequences import SEQUENCES

LABELS = [f'{t} {c}' for t in TRANSITIONS for c in COMBINATIONS]


def test_random_rotations_are_haar_uniform():
    pairs = study.random_rotations(np.random.default_rng(1), 10000)
    assert pairs.shape == (10000, 2, 3, 3)
    check_rotation(pairs)
    rotations = pairs.reshape(-1, 3, 3)
    # Haar measure: E[R] = 0, and the angle has density (1 - cos a) / pi on [0, pi],
    # whose mean is pi / 2 + 2 / pi.
    assert np.max(np.abs(np.mean(rotations, axis=0))) < 0.02
    angles = relative_angle(np.eye(3), rotations)
    assert np.mean(angles) == pytest.approx(np.pi / 2 + 2 / np.pi, abs=0.02)
    assert np.mean(angles < np.pi / 2) == pytest.approx(0.5 - 1 / np.pi, abs=0.015)


def test_tied_best_takes_the_first_of_ties():
    totals = np.array([[2.0, 1.0, 1.0 + 1e-12, 3.0],
                       [5.0, 5.0 * (1 + 1e-10), 4.0, 4.0],
                       [0.5, 0.5 + 1e-10, 0.5 + 1e-6, 0.1]])
    mask = tied_best(totals)
    assert mask.tolist() == [[False, True, True, False], [False, False, True, True],
                             [False, False, False, True]]
    assert np.argmax(mask, axis=-1).tolist() == [1, 2, 3]


@pytest.fixture(scope='module')
def small():
    return study.run(pairs=6, seed=3, samples=12, norm='1')


def test_study_agrees_with_compare(small):
    boundaries = study.random_rotations(np.random.default_rng(3), 6)
    for k in range(6):
        start, goal = boundaries[k]
        for name in SEQUENCES + ('rotation_vector', 'quaternion'):
            best = compare(start, goal, name, 12, '1').best
            assert small.best[name][k] == pytest.approx(best.total, rel=1e-12, abs=1e-12)
            if name in SEQUENCES:
                assert LABELS[small.best_index[name][k]] == best.label
                sss = compare(start, goal, name, 12, '1').select('1A1B', 'SSS')
                assert small.sss[name][k] == pytest.approx(sss.total, rel=1e-12)


def test_structural_facts(small):
    for name in SEQUENCES:
        # 2A2B SSS is the same path as 1A1B SSS, so the tie goes to 1A1B SSS (index 0).
        assert not np.any(small.best_index[name] == 24)
        assert np.all(small.best[name] <= small.sss[name])
    # XZX(a, b, c) = XYX(a + pi/2, b, c - pi/2): the same straight lines, the same D.
    for first, second in (('XYX', 'XZX'), ('YXY', 'YZY'), ('ZXZ', 'ZYZ')):
        np.testing.assert_allclose(small.best[first], small.best[second], rtol=1e-9)
    summary = small.summary()
    assert sum(row['wins'] for row in summary.values()) == 6
    assert summary['quaternion']['not_1a1b_sss'] is None
    for row in summary.values():
        assert 0.0 <= row['median'] <= row['p95'] <= row['max']
        assert row['mean'] <= row['max']


def test_same_seed_same_result_whatever_the_chunks(monkeypatch, small):
    monkeypatch.setattr(study, 'CHUNK_SIZE', 12 * 4)  # 4 pairs a chunk instead of 83
    again = study.run(pairs=6, seed=3, samples=12, norm='1')
    for name in small.best:
        np.testing.assert_array_equal(again.best[name], small.best[name])
    other = study.run(pairs=6, seed=4, samples=12, norm='1')
    assert not np.array_equal(other.best['ZYZ'], small.best['ZYZ'])


def test_progress_is_reported_after_each_chunk():
    seen = []
    study.run(pairs=5, seed=0, samples=50, progress=seen.append)  # 20 pairs a chunk
    assert seen == [5]
    seen.clear()
    study.run(pairs=45, seed=0, samples=50, progress=seen.append)
    assert seen == [20, 40, 45]


@pytest.mark.parametrize('kwargs, word', [({'pairs': 0}, 'pairs'), ({'seed': -1}, 'seed'),
                                          ({'samples': 1}, 'samples'),
                                          ({'norm': 'max'}, 'norm')])
def test_bad_arguments(kwargs, word):
    with pytest.raises(ValueError, match=word):
        study.run(**{'pairs': 2, **kwargs})


class Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_progress_line_only_on_a_terminal_and_after_the_delay():
    now = [0.0]
    stream = Terminal()
    progress = cli.Progress(100, stream, clock=lambda: now[0])
    progress(10)
    assert stream.getvalue() == ''  # not yet long-running
    now[0] = 2.0
    progress(50)
    assert stream.getvalue() == '\rso3-interp study: 50/100 pairs, 2 s'
    progress.close()
    assert stream.getvalue().endswith('\r' + ' ' * 35 + '\r')
    plain = io.StringIO()
    quiet = cli.Progress(100, plain, clock=lambda: now[0] + 5)
    quiet(50)
    quiet.close()
    assert plain.getvalue() == ''
