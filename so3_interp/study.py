"""
The random-pair study: how far the best straight line of each parameterization strays.

For Haar-uniform random boundary pairs it records, per parameterization (the 12 Euler
sequences, rotation vectors and quaternions), the total D of the best candidate, and for
the sequences which candidate that was, so one sees how often the thesis's natural choice,
transition 1A1B with all angles the short way (SSS), is not the best.  Pairs are processed
in chunks with the vectorized core; the result depends on the seed only.
"""

from dataclasses import dataclass
from typing import Callable, Dict, Optional

import numpy as np

from .comparison.candidates import euler_candidates, MAX_SAMPLES, tied_best
from .paths.geodesic import geodesic_path, relative_rotation_vector, sample_times
from .paths.lines import quaternion_line, rotation_vector_line
from .paths.metrics import distance, NORMS
from .rotations.quaternions import matrix_from_quaternion
from .rotations.sequences import SEQUENCES
from .rotations.validation import choice, integer

STUDY_PARAMETERIZATIONS = SEQUENCES + ('rotation_vector', 'quaternion')
MAX_PAIRS = 1_000_000
MAX_SEED = 2 ** 63 - 1
#: Pairs x samples per chunk.  Small chunks keep the (pairs, 4, 8, N, 3, 3) arrays in cache;
#: measured fastest around 10 pairs of 100 samples.
CHUNK_SIZE = 1000


def random_rotations(rng: np.random.Generator, count: int) -> np.ndarray:
    """
    Draw ``count`` Haar-uniform rotation matrices (count, 2, 3, 3) as pairs.

    A normalized 4-D Gaussian is uniform on the unit sphere of quaternions, and so its
    rotation is uniform (Haar) on SO(3).
    """
    return matrix_from_quaternion(rng.standard_normal((count, 2, 4)))


@dataclass(frozen=True)
class Study:
    """Per-pair results of a study; every array has one entry per pair."""

    pairs: int
    seed: int
    samples: int
    norm: str
    best: Dict[str, np.ndarray]  # D of the best candidate, per parameterization
    best_index: Dict[str, np.ndarray]  # its index in table order (0 = 1A1B SSS), sequences
    sss: Dict[str, np.ndarray]  # D of 1A1B SSS, sequences

    def not_sss(self, parameterization: str) -> Optional[int]:
        """Count the pairs whose best candidate is not 1A1B SSS (None outside sequences)."""
        index = self.best_index.get(parameterization)
        return None if index is None else int(np.count_nonzero(index != 0))

    def wins(self) -> Dict[str, int]:
        """Count, per parameterization, the pairs where its best D is the lowest of all."""
        totals = np.stack([self.best[p] for p in STUDY_PARAMETERIZATIONS], axis=-1)
        winner = np.argmax(tied_best(totals), axis=-1)
        return {p: int(np.count_nonzero(winner == i))
                for i, p in enumerate(STUDY_PARAMETERIZATIONS)}

    def summary(self) -> Dict[str, dict]:
        """
        Summarize each parameterization (see the keys); None where a key does not apply.

        mean, median, p95, max: of the best D; not_1a1b_sss: count of pairs where 1A1B SSS
        is not the best; sss_mean: mean D of 1A1B SSS; sss_ratio_median: median of
        D(1A1B SSS) / best D where 1A1B SSS is not the best; wins: see :meth:`wins`.
        """
        wins = self.wins()
        rows = {}
        for name in STUDY_PARAMETERIZATIONS:
            values = self.best[name]
            median, p95 = np.percentile(values, [50.0, 95.0])
            row = {'mean': float(np.mean(values)), 'median': float(median),
                   'p95': float(p95), 'max': float(np.max(values)),
                   'not_1a1b_sss': self.not_sss(name), 'sss_mean': None,
                   'sss_ratio_median': None, 'wins': wins[name]}
            if name in self.sss:
                row['sss_mean'] = float(np.mean(self.sss[name]))
                other = self.best_index[name] != 0
                if np.any(other):
                    row['sss_ratio_median'] = float(np.median(self.sss[name][other]
                                                              / values[other]))
            rows[name] = row
        return rows


def run(pairs: int = 1000, seed: int = 0, samples: int = 100, norm: str = '1',
        progress: Optional[Callable[[int], None]] = None) -> Study:
    """
    Run the study on ``pairs`` random pairs drawn with ``np.random.default_rng(seed)``.

    ``progress``, if given, is called with the number of pairs done after every chunk.
    """
    pairs = integer(pairs, 'pairs', 1, MAX_PAIRS)
    seed = integer(seed, 'seed', 0, MAX_SEED)
    samples = integer(samples, 'samples', 2, MAX_SAMPLES)
    choice(norm, 'norm', NORMS)
    # All pairs are drawn up front, so the result does not depend on the chunk size.
    boundaries = random_rotations(np.random.default_rng(seed), pairs)
    t = sample_times(samples)
    best = {name: np.empty(pairs) for name in STUDY_PARAMETERIZATIONS}
    best_index = {name: np.empty(pairs, dtype=np.int64) for name in SEQUENCES}
    sss = {name: np.empty(pairs) for name in SEQUENCES}
    chunk = max(1, CHUNK_SIZE // samples)
    for first in range(0, pairs, chunk):
        part = slice(first, min(first + chunk, pairs))
        start, goal = boundaries[part, 0], boundaries[part, 1]
        for sequence in SEQUENCES:
            _, _, d = euler_candidates(start, goal, sequence, t, norm)
            totals = np.sum(d, axis=-1).reshape(-1, 32)
            index = np.argmax(tied_best(totals), axis=-1)
            best_index[sequence][part] = index
            sss[sequence][part] = totals[:, 0]
            best[sequence][part] = np.take_along_axis(totals, index[:, None], axis=-1)[:, 0]
        reference = geodesic_path(start, relative_rotation_vector(start, goal), t)
        for name, line in (('rotation_vector', rotation_vector_line),
                           ('quaternion', quaternion_line)):
            best[name][part] = np.sum(distance(line(start, goal, t), reference, norm), axis=-1)
        if progress is not None:
            progress(part.stop)
    return Study(pairs, seed, samples, norm, best, best_index, sss)
