"""
Every candidate path of a parameterization measured against the geodesic, and the best one.

For an Euler sequence that is the 4 x 8 table of thesis Table 5.1.  Where a boundary is at
gimbal lock, its solution sets are a one-parameter family; each candidate then uses the
family member that minimizes its own total distance (:mod:`so3_interp.comparison.lock_search`), and
the four transitions share those lines.  The other parameterizations
(geodesic, rotation_vector, quaternion) have a single candidate.
"""

from dataclasses import dataclass, field
from functools import cached_property
import math
from typing import Optional, Tuple

import numpy as np

from .lock_search import locked_candidates
from .near_lock import check_lock_tolerance, LOCK_TOLERANCE, snap_ends
from ..paths.geodesic import (geodesic_entries, geodesic_path, is_antipodal, MAX_SAMPLES,
                              relative_rotation_vector, sample_times)
from ..paths.lines import (candidate_lines, COMBINATIONS, euler_line, measure_euler_lines,
                           quaternion_line, rotation_vector_line, TRANSITIONS)
from ..paths.metrics import distance, NORMS, path_length
from ..rotations.euler import GimbalLock, solve_euler
from ..rotations.matrices import check_rotation, from_entries
from ..rotations.sequences import SEQUENCES
from ..rotations.validation import choice, integer

PARAMETERIZATIONS = SEQUENCES + ('geodesic', 'rotation_vector', 'quaternion')
#: Totals this close (relative) are a tie, as 1A1B and 2A2B of a sequence often are: the
#: same path, written with the other solution sets, equal up to rounding.
TIE_TOL = 1e-9
LABELS = tuple((tr, co) for tr in TRANSITIONS for co in COMBINATIONS)
#: The candidates' indices in table order that select(transition, combination) picks from.
POOLS = {(tr, co): np.array([k for k, label in enumerate(LABELS)
                             if tr in ('best', label[0]) and co in ('best', label[1])])
         for tr in TRANSITIONS + ('best',) for co in COMBINATIONS + ('best',)}


def tied_best(totals) -> np.ndarray:
    """
    Mark the totals (..., K) tied with the smallest along the last axis (TIE_TOL).

    The first marked one, ``np.argmax`` of the mask, is the best: ties go to table order.
    """
    totals = np.asarray(totals, dtype=np.float64)
    lowest = np.minimum.reduce(totals, axis=-1, keepdims=True)
    return totals <= lowest + TIE_TOL * np.maximum(1.0, lowest)


@dataclass(frozen=True)
class Candidate:
    """One candidate path and its distance summary; angles are None outside Euler sequences."""

    transition: Optional[str]
    combination: Optional[str]
    start: Optional[np.ndarray]  # boundary angles (3,) at t = 0
    step: Optional[np.ndarray]  # angle increments (3,) from t = 0 to t = 1
    distances: np.ndarray  # d(t_i), shape (N,)
    length: float  # length of the sampled path along SO(3), radians

    @cached_property  # read for every candidate by select(), the report and the table
    def total(self) -> float:
        """D = sum of d(t_i) (thesis 3.47)."""
        return float(np.sum(self.distances))

    @property
    def max(self) -> float:  # noqa: A003 - the report's own word, as total and mean
        """Return the largest d(t_i)."""
        return float(self.distances.max())

    @property
    def mean(self) -> float:
        """Return the mean of d(t_i)."""
        # np.mean's own sum and division, without its wrapper's cost: the same bits.
        return self.total / self.distances.size

    @property
    def label(self) -> str:
        """``"1A1B SSS"`` for Euler candidates, the parameterization otherwise."""
        return f'{self.transition} {self.combination}' if self.transition else ''


@dataclass(frozen=True)
class Comparison:
    """All candidates of one parameterization between two boundary rotations."""

    parameterization: str
    norm: str
    extrinsic: bool
    start: np.ndarray  # boundary matrices (3, 3)
    goal: np.ndarray
    t: np.ndarray
    rotation_vector: np.ndarray  # theta v (3,) of start^T goal: the geodesic's motion
    geodesic_angle: float
    antipodal: bool
    start_sets: Optional[np.ndarray]  # (2, 3) solution sets, Euler sequences only
    goal_sets: Optional[np.ndarray]
    start_lock: Optional[GimbalLock]
    goal_lock: Optional[GimbalLock]
    # The candidates' fields in table order, from which ``candidates`` builds its objects.
    starts: Optional[np.ndarray]  # (K, 3), Euler sequences only
    steps: Optional[np.ndarray]
    distances: np.ndarray  # (K, N)
    lengths: Tuple[float, ...]
    # Rotation angle (rad) from the requested boundary to ``start`` / ``goal``: nonzero where
    # a boundary within the lock tolerance was replaced by the nearest locked matrix.
    start_offset: float = 0.0
    goal_offset: float = 0.0
    # Samplings that compare_rotations made anyway (geodesic, rotation_vector, quaternion),
    # kept so that reference() and path() need not make them again.
    sampled_reference: Optional[np.ndarray] = field(default=None, repr=False, compare=False)
    sampled_line: Optional[np.ndarray] = field(default=None, repr=False, compare=False)
    # The candidates built so far, by table index (a field, not a cached_property: a plan
    # reads it once or twice, and cached_property's lock costs more than the lookup).
    _built: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @cached_property
    def candidates(self) -> Tuple[Candidate, ...]:
        """Every candidate in table order (TRANSITIONS x COMBINATIONS), built on first use."""
        if self.starts is None:
            return (self._candidate(0),)
        # The report reads all 32: built in one pass over the rows, keeping select()'s.
        made = [_with_total(Candidate(tr, co, a, step, d, length), total)
                for (tr, co), a, step, d, length, total
                in zip(LABELS, self.starts, self.steps, self.distances, self.lengths, self.totals)]
        for k, chosen in self._built.items():
            made[k] = chosen
        self._built.update(enumerate(made))
        return tuple(made)

    @cached_property
    def totals(self) -> Tuple[float, ...]:
        """Each candidate's total D in table order, as its ``total`` has it."""
        return tuple(self._totals.tolist())

    @cached_property
    def _totals(self) -> np.ndarray:
        # One reduction for all: each row sums as np.sum of that row alone, to the bit.
        return np.sum(self.distances, axis=-1)

    def _candidate(self, k: int) -> Candidate:
        """Return candidate ``k`` in table order, built once: select() needs only the one."""
        built = self._built.get(k)
        if built is None:
            if self.starts is None:  # the one line: its own sum, as the row's to the bit
                built = Candidate(None, None, None, None, self.distances[0], self.lengths[0])
                total = float(self.distances[0].sum())
            else:
                built = Candidate(*LABELS[k], self.starts[k], self.steps[k], self.distances[k],
                                  self.lengths[k])
                total = self.totals[k]
            self._built[k] = built = _with_total(built, total)
        return built

    @property
    def samples(self) -> int:
        """N, the number of samples t_i."""
        return len(self.t)

    @property
    def table(self) -> Optional[np.ndarray]:
        """Totals D as a (4, 8) array, rows TRANSITIONS, columns COMBINATIONS (Euler only)."""
        if self.start_sets is None:
            return None
        return np.array(self._totals).reshape(4, 8)

    @property
    def best(self) -> Candidate:
        """Return the candidate with the smallest total; on a tie the first in table order."""
        return self.select()

    def select(self, transition: str = 'best', combination: str = 'best') -> Candidate:
        """Return the named candidate, or the best of those matching where a name is ``"best"``."""
        if self.start_sets is None:
            return self._candidate(0)
        choice(transition, 'transition', TRANSITIONS + ('best',))
        choice(combination, 'combination', COMBINATIONS + ('best',))
        pool = POOLS[transition, combination]
        return self._candidate(int(pool[tied_best(self._totals[pool]).argmax()]))

    def reference(self) -> np.ndarray:
        """Sample the geodesic (N, 3, 3), against which every candidate is measured."""
        return self._reference

    @cached_property
    def _reference(self) -> np.ndarray:
        if self.sampled_reference is not None:
            return self.sampled_reference
        return geodesic_path(self.start, self.rotation_vector, self.t)

    @cached_property
    def _line_path(self) -> np.ndarray:
        if self.sampled_line is not None:
            return self.sampled_line
        return straight_line(self.parameterization, self.start, self.goal, self.t)

    def path(self, candidate: Candidate):
        """Angles (N, 3) or None, and matrices (N, 3, 3), of ``candidate``'s sampled path."""
        if candidate.start is not None:
            return euler_line(candidate.start, candidate.step, self.t,
                              self.parameterization, self.extrinsic)
        if self.parameterization == 'geodesic':
            return None, self.reference()
        return None, self._line_path


def _with_total(candidate: Candidate, total: float) -> Candidate:
    """Return ``candidate`` with its total, from the one reduction of all, already cached."""
    # Where cached_property keeps Candidate.total; it is the value the property computes.
    candidate.__dict__['total'] = total
    return candidate


def straight_line(parameterization: str, start: np.ndarray, goal: np.ndarray,
                  t: np.ndarray) -> np.ndarray:
    """Return the matrices along the straight line of ``rotation_vector`` or ``quaternion``."""
    if parameterization == 'rotation_vector':
        return rotation_vector_line(start, goal, t)
    return quaternion_line(start, goal, t)


def euler_candidates(start, goal, sequence: str, t, norm: str = '1', extrinsic: bool = False):
    """
    Boundary angles, steps (..., 4, 8, 3) and distances (..., 4, 8, N) of all candidates.

    Vectorized over validated boundary matrices (..., 3, 3); pairs with a gimbal-locked end
    are optimized one by one (see the module docstring).
    """
    _, _, a, step, d, _ = _candidates(start, goal, sequence, t, norm, extrinsic)
    return a, step, d


def _candidates(start, goal, sequence, t, norm, extrinsic, rotation_vector=None,
                lengths=False):
    """Return sets, locks, then euler_candidates' results, then lengths (..., 4, 8) or None."""
    # One solve for both ends; indexing as below gives the types a solve of one end gives.
    both = (np.array((start, goal)) if np.shape(start) == np.shape(goal)
            else np.stack(np.broadcast_arrays(start, goal)))
    if rotation_vector is None:
        rotation_vector = relative_rotation_vector(start, goal)
    return _solved_candidates(start, solve_euler(both, sequence, extrinsic), sequence, t, norm,
                              extrinsic, rotation_vector, lengths)


def _solved_candidates(start, solved, sequence, t, norm, extrinsic, rotation_vector, lengths,
                       reference=None):
    """Do :func:`_candidates` from ``solve_euler`` of the ends stacked (2, ..., 3, 3)."""
    both, lock = solved
    sets = [both[0], both[1]]
    locks = [GimbalLock(lock.singular[e], *(part[e, ...] for part in lock[1:])) for e in (0, 1)]
    lead = rotation_vector.shape[:-1]
    origin = start if np.shape(start) == lead + (3, 3) else np.broadcast_to(start, lead + (3, 3))
    a, step, line_start, line_step, shapes = candidate_lines(sets[0], sets[1])
    singular = locks[0].singular | locks[1].singular
    locked = np.count_nonzero(singular)
    if locked == np.size(singular):  # the lock search measures its own lines; these go unused
        d, length = np.empty(lead + (4, 8, t.size)), np.empty(lead + (4, 8))
    else:
        d, length = measure_euler_lines(line_start, line_step, t, sequence, extrinsic,
                                        (origin, rotation_vector), norm, lengths, shapes,
                                        reference)
        d = d.reshape(lead + (4, 8, t.size))
        if lengths:
            length = length.reshape(lead + (4, 8))
    if not locked:
        return sets, locks, a, step, d, length
    for index in filter(np.broadcast_to(singular, lead).__getitem__, np.ndindex(*lead)):
        pair_locks = [GimbalLock(*(np.broadcast_to(f, lead)[index] for f in lock))
                      for lock in locks]
        pair_sets = [np.broadcast_to(s, lead + (2, 3))[index] for s in sets]
        a[index], step[index], d[index], pair_length = locked_candidates(
            pair_sets, pair_locks, sequence, extrinsic, t,
            (origin[index], rotation_vector[index]), norm, lengths)
        if lengths:
            length[index] = pair_length
    return sets, locks, a, step, d, length


def compare(start, goal, parameterization: str, samples: int = 100, norm: str = '1',
            extrinsic: bool = False, lock_tolerance: float = LOCK_TOLERANCE) -> Comparison:
    """
    Measure every candidate path of ``parameterization`` between two rotations (3, 3).

    ``parameterization`` is one of the 12 sequences (32 candidates, see :attr:`Comparison.table`)
    or ``"geodesic"``, ``"rotation_vector"``, ``"quaternion"`` (one candidate each).  For a
    sequence, a boundary within ``lock_tolerance`` (rad) of gimbal lock is handled as locked
    (:mod:`so3_interp.comparison.near_lock`; ``start_offset`` and ``goal_offset`` say how far
    it moved).
    """
    start, goal = _checked_ends(start, goal)
    if start.shape != (3, 3) or goal.shape != (3, 3):
        raise ValueError(f'start and goal must be single (3, 3) matrices, got shapes'
                         f' {start.shape} and {goal.shape}')
    choice(parameterization, 'parameterization', PARAMETERIZATIONS)
    samples = integer(samples, 'samples', 2, MAX_SAMPLES)
    choice(norm, 'norm', NORMS)
    return compare_rotations(start, goal, parameterization, sample_times(samples), norm,
                             extrinsic, check_lock_tolerance(lock_tolerance))


def _checked_ends(start, goal):
    """Return ``check_rotation`` of the start and of the goal, each named in its errors."""
    if all(type(end) is np.ndarray and end.dtype == np.float64 and end.shape == (3, 3)
           for end in (start, goal)):
        # Checking two matrices costs about what checking one does: one check of both,
        # and only when that fails, one each to say which is wrong.
        try:
            return check_rotation(np.array((start, goal)), 'start and goal')
        except ValueError:
            pass
    return check_rotation(start, 'start'), check_rotation(goal, 'goal')


def compare_rotations(start: np.ndarray, goal: np.ndarray, parameterization: str,
                      t: np.ndarray, norm: str, extrinsic: bool = False,
                      lock_tolerance: float = LOCK_TOLERANCE) -> Comparison:
    """Do :func:`compare` for checked rotations (3, 3) and valid options, at the times ``t``."""
    offsets = {}
    if parameterization in SEQUENCES:
        (start, goal), (offsets['start_offset'], offsets['goal_offset']), solved = snap_ends(
            start, goal, parameterization, extrinsic, lock_tolerance)
    rotation_vector = relative_rotation_vector(start, goal)
    common = {'parameterization': parameterization, 'norm': norm, 'extrinsic': extrinsic,
              'start': start, 'goal': goal, 't': t, 'rotation_vector': rotation_vector,
              # np.linalg.norm's value for one vector, without its cost in a small plan.
              'geodesic_angle': math.sqrt(float(rotation_vector.dot(rotation_vector))),
              'antipodal': bool(is_antipodal(rotation_vector))}
    if parameterization not in SEQUENCES:
        if parameterization == 'geodesic':
            # d = ||R - R_geo|| of an array against itself is 0 in every norm, exactly, and
            # the sampled geodesic is as long as its angle: its matrices are left until asked.
            return Comparison(start_sets=None, goal_sets=None, start_lock=None,
                              goal_lock=None, starts=None, steps=None,
                              distances=np.zeros((1, t.size)),
                              lengths=(common['geodesic_angle'],), **common)
        reference = geodesic_path(start, rotation_vector, t)
        matrices = straight_line(parameterization, start, goal, t)
        return Comparison(start_sets=None, goal_sets=None, start_lock=None, goal_lock=None,
                          starts=None, steps=None, distances=distance(matrices, reference,
                                                                      norm)[None],
                          lengths=(float(path_length(matrices)),), sampled_reference=reference,
                          sampled_line=matrices, **common)
    # The geodesic the candidates are measured against is the reference plan() reads too.
    reference = geodesic_entries(start, rotation_vector, t)
    sets, locks, a, step, d, lengths = _solved_candidates(start, solved, parameterization, t,
                                                          norm, extrinsic, rotation_vector, True,
                                                          reference)
    return Comparison(start_sets=sets[0], goal_sets=sets[1], start_lock=locks[0],
                      goal_lock=locks[1], starts=a.reshape(32, 3), steps=step.reshape(32, 3),
                      distances=d.reshape(32, -1), lengths=tuple(lengths.ravel().tolist()),
                      sampled_reference=from_entries(reference), **common, **offsets)
