"""
The best piecewise line through K waypoints, against a brute force over every choice.

The oracle builds every candidate path itself: the waypoints' solution sets from scipy's
as_euler and the set-2 map written out here, the short and long steps by the thesis's
MATLAB rules (oracles.matlab_short_long), the matrices by scipy's from_euler (upper case:
intrinsic), each segment's geodesic by scipy's Slerp and d by numpy's norm(., 1).  It tries
all 2^K set choices times 8^(K - 1) combinations, with no dynamic programming.
"""

import itertools

import numpy as np
from oracles import matlab_short_long
import pytest
from scipy.spatial.transform import Rotation, Slerp
from so3_interp.comparison.candidates import compare, MAX_SAMPLES
from so3_interp.comparison.piecewise import _choose, best_piecewise
from so3_interp.paths.waypoints import piecewise_geodesic

TWO_PI = 2.0 * np.pi
SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
ABA = {'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ'}
COMBINATIONS = ('SSS', 'SSL', 'SLS', 'SLL', 'LSS', 'LSL', 'LLS', 'LLL')
TRANSITIONS = {(0, 0): '1A1B', (0, 1): '1A2B', (1, 0): '2A1B', (1, 1): '2A2B'}
OTHERS = ('geodesic', 'rotation_vector', 'quaternion')


# --- the oracle -------------------------------------------------------------------------

def scipy_name(sequence, extrinsic):
    return sequence.lower() if extrinsic else sequence


def euler(angles, sequence, extrinsic=False):
    return Rotation.from_euler(scipy_name(sequence, extrinsic),
                               np.reshape(angles, (-1, 3))).as_matrix()


def scipy_sets(matrix, sequence, extrinsic=False):
    """Set 1 from scipy (middle in [0, pi] or [-pi/2, pi/2]), set 2 by the map, in [0, 2 pi)."""
    a, b, c = Rotation.from_matrix(matrix).as_euler(scipy_name(sequence, extrinsic))
    middle = -b if sequence in ABA else np.pi - b
    return np.mod(np.array([[a, b, c], [a + np.pi, middle, c + np.pi]]), TWO_PI)


def oracle_step(start, goal, combination):
    ways = [matlab_short_long(a, b) for a, b in zip(start, goal)]
    return np.array([way[1] if c == 'L' else way[0] for way, c in zip(ways, combination)])


def slerp(a, b, t):
    return Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([a, b])))(t).as_matrix()


def one_norms(path, reference):
    return np.linalg.norm(path - reference, 1, axis=(-2, -1))


def segment_line(start, step, n, sequence, extrinsic=False):
    """Angles (n + 1, 3) and matrices of one segment's line, MATLAB style with mod 2 pi."""
    t = np.arange(n + 1) / n
    angles = np.mod(start + t[:, None] * step, TWO_PI)
    return angles, euler(angles, sequence, extrinsic)


def oracle_tables(matrices, counts, sequence, extrinsic=False):
    """Per segment the totals [set at k, set at k + 1, combination] and every line's d."""
    sets = [scipy_sets(m, sequence, extrinsic) for m in matrices]
    tables, lines = [], []
    for k, n in enumerate(counts):
        reference = slerp(matrices[k], matrices[k + 1], np.arange(n + 1) / n)
        table, found = np.zeros((2, 2, 8)), {}
        for s, g, c in itertools.product(range(2), range(2), range(8)):
            step = oracle_step(sets[k][s], sets[k + 1][g], COMBINATIONS[c])
            _, path = segment_line(sets[k][s], step, n, sequence, extrinsic)
            d = one_norms(path, reference)
            table[s, g, c] = np.sum(d)
            found[s, g, c] = (sets[k][s], step, path, d)
        tables.append(table)
        lines.append(found)
    return tables, lines


def brute_force(tables, allowed=lambda choice: True):
    """
    Every (s_0, (s_1, c_0), ..., (s_K-1, c_K-2)) in table order with its total.

    Return the least total and the first choice within the tie tolerance of it.
    """
    segments = len(tables)
    options = list(itertools.product(range(2), range(8)))
    choices, totals = [], []
    for first, *rest in itertools.product(range(2), *[options] * segments):
        choice = (first,) + tuple(rest)
        if not allowed(choice):
            continue
        sets = [first] + [s for s, _ in rest]
        totals.append(sum(tables[k][sets[k], sets[k + 1], rest[k][1]]
                          for k in range(segments)))
        choices.append(choice)
    totals = np.array(totals)
    least = np.min(totals)
    first_tied = int(np.argmax(totals <= least + 1e-9 * max(1.0, least)))
    return least, choices[first_tied]


def regular_waypoints(sequence, count, seed, extrinsic=False, margin=0.2):
    """Waypoints away from lock whose set differences are away from 0 and pi."""
    rng = np.random.default_rng(seed)
    while True:
        angles = rng.uniform(0.0, TWO_PI, (count, 3))
        low, high = (margin, np.pi - margin) if sequence in ABA else \
            (-np.pi / 2 + margin, np.pi / 2 - margin)
        angles[:, 1] = rng.uniform(low, high, count)
        matrices = euler(angles, sequence, extrinsic)
        sets = [scipy_sets(m, sequence, extrinsic) for m in matrices]
        gaps = [np.mod(b[None] - a[:, None], TWO_PI) for a, b in zip(sets[:-1], sets[1:])]
        if all(np.min(np.minimum(g, TWO_PI - g)) > 1e-3 and np.min(np.abs(g - np.pi)) > 1e-3
               for g in gaps):
            return matrices


def knots(counts):
    return np.concatenate([[0], np.cumsum(counts)])


# --- K = 2 is compare -------------------------------------------------------------------

@pytest.mark.parametrize('parameterization, extrinsic', [
    ('ZYZ', False), ('XYZ', False), ('YXY', False), ('ZXY', True), ('XZX', True),
    ('geodesic', False), ('rotation_vector', False), ('quaternion', False),
])
def test_two_waypoints_are_compare(parameterization, extrinsic):
    a, b = Rotation.random(2, random_state=21).as_matrix()
    c = compare(a, b, parameterization, samples=17, extrinsic=extrinsic)
    p = best_piecewise(np.stack([a, b]), parameterization, [16], extrinsic=extrinsic)
    assert p.total == pytest.approx(c.best.total, rel=1e-12, abs=1e-12)
    assert p.samples == 17 and len(p.segments) == 1
    angles, matrices = p.sample()
    expected_angles, expected = c.path(c.best)
    np.testing.assert_allclose(matrices, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p.distances(), c.best.distances, rtol=0, atol=1e-12)
    if expected_angles is None:
        assert angles is None and p.sets is None and p.jumps is None
        return
    assert p.segments[0].label == c.best.label
    assert p.sets == (int(c.best.transition[0]), int(c.best.transition[2]))
    # Equal mod 2 pi: the sample's angles are not wrapped.
    np.testing.assert_allclose(np.exp(1j * angles), np.exp(1j * expected_angles), atol=1e-12)


def test_two_waypoints_thesis_pair():
    start = Rotation.from_euler('ZYZ', [30, 50, 70], degrees=True).as_matrix()
    goal = Rotation.from_euler('ZYZ', [70, 150, 80], degrees=True).as_matrix()
    p = best_piecewise(np.stack([start, goal]), 'ZYZ', [99])
    assert round(p.total, 4) == 17.4897
    assert p.segments[0].label == '1A1B SSS' and p.sets == (1, 1)


@pytest.mark.parametrize('transition, combination', [
    ('2A1B', 'LSL'), ('1A2B', 'best'), ('best', 'SLL'), ('2A2B', 'SSS'),
])
def test_two_waypoints_with_a_fixed_choice_are_compare_select(transition, combination):
    a, b = Rotation.random(2, random_state=22).as_matrix()
    c = compare(a, b, 'YZX', samples=9)
    chosen = c.select(transition, combination)
    p = best_piecewise(np.stack([a, b]), 'YZX', [8], transition=transition,
                       combination=combination)
    assert p.segments[0].label == chosen.label
    assert p.total == pytest.approx(chosen.total, rel=1e-12)


# --- the dynamic programme against the brute force --------------------------------------

@pytest.mark.parametrize('count, counts', [(3, (6, 5)), (4, (6, 4, 7))])
@pytest.mark.parametrize('sequence', SEQUENCES)
def test_the_best_path_is_the_brute_force_best(sequence, count, counts):
    seed = 100 * SEQUENCES.index(sequence) + count
    matrices = regular_waypoints(sequence, count, seed)
    tables, lines = oracle_tables(matrices, counts, sequence)
    least, choice = brute_force(tables)
    p = best_piecewise(matrices, sequence, counts)
    assert p.total == pytest.approx(least, rel=1e-9, abs=1e-9)
    # The first tied choice in table order, segment by segment.
    sets = [choice[0]] + [s for s, _ in choice[1:]]
    assert p.sets == tuple(s + 1 for s in sets)
    assert [line.label for line in p.segments] == [
        f'{TRANSITIONS[sets[k], sets[k + 1]]} {COMBINATIONS[c]}'
        for k, (_, c) in enumerate(choice[1:])]
    # The chosen path sample by sample, as the oracle builds it.
    chosen = [lines[k][sets[k], sets[k + 1], c] for k, (_, c) in enumerate(choice[1:])]
    paths = [line[2] for line in chosen]
    distances = [line[3] for line in chosen]
    angles, path = p.sample()
    expected = np.concatenate([m[:-1] for m in paths] + [paths[-1][-1:]])
    np.testing.assert_allclose(path, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(euler(angles, sequence), path, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p.distances(), np.concatenate(
        [d[:-1] for d in distances] + [distances[-1][-1:]]), rtol=0, atol=1e-12)
    # The angles run on through each regular waypoint: no jump, no wrap.
    for k in range(1, len(counts)):
        before, after = p.segments[k - 1], p.segments[k]
        np.testing.assert_array_equal(after.start, before.start + before.step)
        np.testing.assert_allclose(np.exp(1j * after.start), np.exp(1j * chosen[k][0]),
                                   atol=1e-12)
    np.testing.assert_array_equal(p.jumps, 0.0)
    assert p.locked == ()
    if count == 3:
        # A fixed combination or transition for every segment: the brute force's best of those.
        fixed, _ = brute_force(tables, lambda c: all(co == 2 for _, co in c[1:]))
        assert best_piecewise(matrices, sequence, counts, combination='SLS').total == \
            pytest.approx(fixed, rel=1e-9, abs=1e-9)
        fixed, _ = brute_force(tables, lambda c: c[0] == 1 and all(s == 1 for s, _ in c[1:]))
        steady = best_piecewise(matrices, sequence, counts, transition='2A2B')
        assert steady.total == pytest.approx(fixed, rel=1e-9, abs=1e-9)
        assert steady.sets == (2, 2, 2)


@pytest.mark.parametrize('seed', range(24))
def test_the_programme_couples_the_sets_as_the_brute_force(seed):
    # Real tables pair their rows (1A1B with 2A2B, 1A2B with 2A1B: the set-2 map sends a
    # line to one through the same matrices), so the coupling of segments never binds on
    # them.  Tables of small integers, without that symmetry and full of ties, and with
    # forbidden choices (inf), make it bind.
    rng = np.random.default_rng(seed)
    segments = 1 + seed % 3
    tables = rng.integers(0, 4, (segments, 2, 2, 8)).astype(float)
    tables[rng.random(tables.shape) < 0.2] = np.inf
    tables[:, 0, 0, 7] = 5.0  # always a way through
    least, choice = brute_force(list(tables))
    picks = _choose(tables.reshape(segments, 4, 8))
    sets = [choice[0]] + [s for s, _ in choice[1:]]
    assert picks == [(2 * sets[k] + sets[k + 1], c) for k, (_, c) in enumerate(choice[1:])]
    assert sum(tables[k].reshape(4, 8)[pick] for k, pick in enumerate(picks)) == least


@pytest.mark.parametrize('sequence', ['ZXZ', 'YXZ'])
def test_extrinsic_paths_are_the_brute_force_best(sequence):
    matrices = regular_waypoints(sequence, 3, 7, extrinsic=True)
    tables, _ = oracle_tables(matrices, (5, 6), sequence, extrinsic=True)
    least, _ = brute_force(tables)
    p = best_piecewise(matrices, sequence, (5, 6), extrinsic=True)
    assert p.total == pytest.approx(least, rel=1e-9, abs=1e-9)
    angles, path = p.sample()
    np.testing.assert_allclose(euler(angles, sequence, True), path, rtol=0, atol=1e-12)


# --- every line through the waypoints ---------------------------------------------------

def test_every_piecewise_line_passes_through_the_waypoints():
    matrices = Rotation.random(4, random_state=23).as_matrix()
    counts = (3, 5, 2)
    at = knots(counts)
    geodesic = piecewise_geodesic(matrices, counts)
    np.testing.assert_allclose(geodesic[at], matrices, rtol=0, atol=1e-12)
    for parameterization in OTHERS:
        _, path = best_piecewise(matrices, parameterization, counts).sample()
        np.testing.assert_allclose(path[at], matrices, rtol=0, atol=1e-12)
        if parameterization == 'geodesic':
            np.testing.assert_allclose(path, geodesic, rtol=0, atol=1e-12)
    for sequence in SEQUENCES:
        for combination in COMBINATIONS:
            p = best_piecewise(matrices, sequence, counts, combination=combination)
            _, path = p.sample()
            np.testing.assert_allclose(path[at], matrices, rtol=0, atol=1e-12,
                                       err_msg=f'{sequence} {combination}')
            assert all(line.combination == combination for line in p.segments)


# --- a locked interior waypoint ---------------------------------------------------------

def family_totals(regular, n, leaving, free):
    """
    Oracle totals of ZYZ lines between a regular waypoint and the identity's family.

    The identity is locked in ZYZ (middle angle 0): its members are (theta, 0, -theta).
    For every start set of the regular end, member on the grid ``free`` and combination.
    """
    sets = scipy_sets(regular, 'ZYZ')
    ends = (np.eye(3), regular) if leaving else (regular, np.eye(3))
    reference = slerp(*ends, np.arange(n + 1) / n)
    best = np.inf
    for theta in free:
        member = np.mod([theta, 0.0, -theta], TWO_PI)
        for s, combination in itertools.product(range(2), COMBINATIONS):
            start, goal = (member, sets[s]) if leaving else (sets[s], member)
            _, path = segment_line(start, oracle_step(start, goal, combination), n, 'ZYZ')
            best = min(best, np.sum(one_norms(path, reference)))
    return best


def test_a_locked_interior_waypoint():
    before = euler([0.3, 1.0, 2.0], 'ZYZ')[0]
    after = euler([2.5, 2.0, 0.7], 'ZYZ')[0]
    matrices = np.stack([before, np.eye(3), after])
    counts = (6, 6)
    p = best_piecewise(matrices, 'ZYZ', counts)
    assert p.locked == (1,)
    assert p.sets[1] == 'locked' and p.sets[0] in (1, 2) and p.sets[2] in (1, 2)
    first, second = p.segments
    # The rotation is continuous: both segments' lines meet at the waypoint.
    arriving = euler(first.start + first.step, 'ZYZ')[0]
    leaving = euler(second.start, 'ZYZ')[0]
    np.testing.assert_allclose(arriving, np.eye(3), rtol=0, atol=1e-12)
    np.testing.assert_allclose(leaving, np.eye(3), rtol=0, atol=1e-12)
    _, path = p.sample()
    np.testing.assert_allclose(path[knots(counts)], matrices, rtol=0, atol=1e-12)
    # The angles may jump there, within the family; the jump is the least one mod 2 pi.
    jump = second.start - (first.start + first.step)
    np.testing.assert_allclose(p.jumps[1], jump, rtol=0, atol=1e-12)
    assert np.all(np.abs(p.jumps[1]) <= np.pi + 1e-12)
    np.testing.assert_array_equal(p.jumps[[0, 2]], 0.0)
    # Each segment's reported total is that of its own line, measured by the oracle.
    for line, ends in zip(p.segments, ((before, np.eye(3)), (np.eye(3), after))):
        _, line_path = segment_line(line.start, line.step, 6, 'ZYZ')
        oracle = np.sum(one_norms(line_path, slerp(*ends, np.arange(7) / 6)))
        assert line.total == pytest.approx(oracle, rel=1e-9, abs=1e-12)
    # No worse than a brute force over the family on a 1-degree grid: at the lock the
    # segments do not share a member, so the path's best is the sum of theirs.
    free = np.radians(np.arange(360.0))
    grid = family_totals(before, 6, False, free) + family_totals(after, 6, True, free)
    assert p.total <= grid + 1e-6 * max(1.0, grid)


def test_a_waypoint_near_lock_is_moved_onto_it():
    near = euler([0.4, 3e-7, 0.2], 'ZYZ')[0]
    matrices = np.stack([euler([0.3, 1.0, 2.0], 'ZYZ')[0], near,
                         euler([2.5, 2.0, 0.7], 'ZYZ')[0]])
    p = best_piecewise(matrices, 'ZYZ', (5, 5))
    assert p.locked == (1,)
    moved = p.waypoints[1]
    offset = (Rotation.from_matrix(moved).inv() * Rotation.from_matrix(near)).magnitude()
    assert p.offsets[1] == pytest.approx(offset, abs=1e-12)
    assert 2e-7 < p.offsets[1] < 4e-7 and p.offsets[0] == p.offsets[2] == 0.0
    _, path = p.sample()
    np.testing.assert_allclose(path[5], moved, rtol=0, atol=1e-12)
    assert best_piecewise(matrices, 'ZYZ', (5, 5), lock_tolerance=0.0).locked == ()


def test_a_locked_end_waypoint_is_compare():
    goal = Rotation.random(random_state=26).as_matrix()
    c = compare(np.eye(3), goal, 'ZYZ', samples=9)
    p = best_piecewise(np.stack([np.eye(3), goal]), 'ZYZ', [8])
    assert p.sets[0] == 'locked' and p.locked == ()
    assert p.total == pytest.approx(c.best.total, rel=1e-12)
    np.testing.assert_allclose(p.sample()[1], c.path(c.best)[1], rtol=0, atol=1e-12)


def test_a_repeated_waypoint_stays_put():
    a, b = regular_waypoints('XZX', 2, 27)
    p = best_piecewise(np.stack([a, a, b]), 'XZX', (4, 4))
    assert p.segments[0].total == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_array_equal(p.segments[0].step, 0.0)
    _, path = p.sample()
    np.testing.assert_allclose(path[:5], np.broadcast_to(a, (5, 3, 3)), rtol=0, atol=1e-12)


def test_a_fixed_transition_is_not_used_outside_euler_sequences():
    matrices = Rotation.random(3, random_state=25).as_matrix()
    p = best_piecewise(matrices, 'quaternion', (3, 3), transition='1A2B', combination='LLL')
    assert p.total == pytest.approx(best_piecewise(matrices, 'quaternion', (3, 3)).total,
                                    rel=1e-15)


# --- bad input --------------------------------------------------------------------------

GOOD = Rotation.random(3, random_state=24).as_matrix()


@pytest.mark.parametrize('arguments, words', [
    ({'matrices': GOOD[:1], 'counts': []}, ['matrices', 'K >= 2']),
    ({'matrices': GOOD[0]}, ['matrices', 'shape']),
    ({'matrices': np.where(np.eye(3), np.nan, GOOD)}, ['matrices', 'finite']),
    ({'matrices': GOOD * 1.1}, ['matrices', 'orthonormal']),
    ({'counts': [4]}, ['counts', '2 integers']),
    ({'counts': [4, 0]}, ['counts']),
    ({'counts': [4.0, 5.0]}, ['counts']),
    ({'counts': [MAX_SAMPLES - 1, 1]}, ['counts', f'{MAX_SAMPLES - 1}']),
    ({'parameterization': 'zyz'}, ['parameterization']),
    ({'norm': 'max'}, ['norm']),
    ({'combination': 'SSX'}, ['combination']),
    ({'transition': '1A3B'}, ['transition']),
    ({'transition': '1A2B'}, ['transition 1A2B', 'interior waypoint']),
    ({'transition': '2A1B'}, ['transition 2A1B']),
    ({'lock_tolerance': 1.0}, ['lock_tolerance']),
])
def test_bad_input_is_refused(arguments, words):
    call = {'matrices': GOOD, 'parameterization': 'ZYZ', 'counts': [4, 5], **arguments}
    with pytest.raises(ValueError) as info:
        best_piecewise(**call)
    for word in words:
        assert word in str(info.value)
