"""
What the benchmark scripts share: this checkout on sys.path, timing, tables, the machine.

Importing it puts the repository first on ``sys.path``, so every script measures this tree's
package, installed or not.  Also here: the interleaved median timer, Markdown tables and
verdicts, and the plan requests with gimbal-locked ends that ``run.py`` (item 5) and
``lock_floor.py`` both time.  Not a script: ``python3 bench/run.py`` and the others import it.
"""

import math
import os
from pathlib import Path
import platform
import statistics
import subprocess
import sys
import time
from typing import List

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's package, installed or not

import numpy as np  # noqa: E402

import so3_interp  # noqa: E402, I100
from so3_interp import euler_to_matrix, plan, PlanRequest, quaternion_from_matrix  # noqa: E402

#: Unit quaternions (x, y, z, w), as a ROS pose carries them: regular for every sequence.
REGULAR = tuple(tuple(q / np.linalg.norm(q)) for q in (np.array([0.1, 0.2, 0.3, 0.9]),
                                                       np.array([0.3, -0.2, 0.4, 0.8])))


def machine() -> str:
    """Describe the CPU, the cores and the library versions."""
    cpu = platform.processor() or platform.machine()
    try:
        with open('/proc/cpuinfo') as info:
            cpu = next(line.split(':', 1)[1].strip() for line in info
                       if line.startswith('model name'))
    except (OSError, StopIteration):
        pass
    try:
        from scipy import __version__ as scipy
    except ImportError:
        scipy = 'not installed'
    blas = ', '.join(f'{k}={v}' for k, v in os.environ.items() if k.startswith('OPENBLAS_'))
    try:
        commit = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=ROOT, text=True,
                                capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = 'unknown'
    return '\n'.join([
        f'- CPU: {cpu}, {os.cpu_count()} cores ({platform.system()} {platform.release()})',
        f'- Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy}'
        + (f'; {blas}' if blas else ''),
        f'- so3_interp from {Path(so3_interp.__file__).parent} (commit {commit})',
    ])


def median_times(functions, repeats: int, budget: float):
    """Return the median seconds per call of each function, repeats interleaved."""
    return [statistics.median(samples) for samples in
            interleaved_times(functions, repeats, budget)]


def least_times(functions, repeats: int, budget: float):
    """Return the least seconds per call of each function, repeats interleaved."""
    return [min(samples) for samples in interleaved_times(functions, repeats, budget)]


def interleaved_times(functions, repeats: int, budget: float):
    """Return each function's seconds per call in each repeat, about ``budget`` s a repeat."""
    numbers = []
    for fn in functions:
        fn()  # warm-up
        start = time.perf_counter()
        fn()
        numbers.append(max(1, int(budget / max(time.perf_counter() - start, 1e-9))))
    times = [[] for _ in functions]
    for _ in range(repeats):
        for fn, number, samples in zip(functions, numbers, times):
            start = time.perf_counter()
            for _ in range(number):
                fn()
            samples.append((time.perf_counter() - start) / number)
    return times


def table(header, rows) -> str:
    """Format a Markdown table."""
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(str(cell) for cell in row) + ' |' for row in rows]
    return '\n'.join(lines)


def verdict(met: bool) -> str:
    return 'met' if met else '**not met**'


def percentile(values: List[float], q: float) -> float:
    return float(np.percentile(values, q))


def locked_requests(sequence: str, samples: int):
    """
    Return the regular, start-locked and both-locked plan requests for one sequence.

    ABA: the identity start, and for both ends a goal turned 70 degrees about the first
    axis; ABC: boundaries with the middle angle at +90 and -90 degrees.
    """
    if sequence[0] == sequence[2]:
        half = math.radians(35.0)
        axis = np.eye(3)['XYZ'.index(sequence[0])]
        locked = [(0.0, 0.0, 0.0, 1.0), tuple(np.append(math.sin(half) * axis, math.cos(half)))]
    else:
        locked = [tuple(quaternion_from_matrix(euler_to_matrix(angles, sequence)))
                  for angles in ([0.3, 0.5 * np.pi, 0.5], [1.2, -0.5 * np.pi, -0.4])]
    pairs = [REGULAR, (locked[0], REGULAR[1]), tuple(locked)]
    requests = [PlanRequest(start, goal, sequence, samples=samples) for start, goal in pairs]
    for request, singular in zip(requests, (('false', 'false'), ('true', 'false'),
                                            ('true', 'true'))):
        report = dict(plan(request).report)
        assert (report['start_singular'], report['goal_singular']) == singular, \
            (sequence, request, report)
    return requests
