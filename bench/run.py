#!/usr/bin/env python3
"""
Benchmarks of the so3_interp core against what a user would pick instead, in one process.

1. ``compare`` on the thesis example (ZYZ, 32 candidates, N = 100, norm "1") against the same
   work built from scipy and against a per-sample loop written as the thesis's MATLAB code.
2. ``euler_to_matrix`` on 10^6 angle triples against scipy, for each of the 12 sequences.
3. ``compare`` for N = 10^2 ... 10^5: time and tracemalloc peak per sample.
4. One planner request as the node makes it (N = 100): median latency, and the cost of its
   rates and timing as a ratio to the plan without them.
5. ``plan`` with gimbal-locked boundaries for the 12 sequences, N = 10^2 ... 10^5: time and
   tracemalloc peak against the same sequence's regular plan.

Every time is the median over interleaved repeats, so a baseline and the core share the
machine's load.  ``--quick`` runs tiny sizes in a few seconds (a smoke test for CI);
``--profile`` adds where the time of item 1 goes:

    python3 bench/run.py [--quick] [--profile]
"""

import argparse
import cProfile
import functools
import io
import math
import pstats
import sys
import tracemalloc

# First: common puts this checkout on sys.path.
from common import (locked_requests, machine, median_times, REGULAR, table,
                    verdict)

import numpy as np  # noqa: I100
from scipy.spatial.transform import Rotation, Slerp
import so3_interp
from so3_interp import compare, euler_to_matrix, plan, PlanRequest, SEQUENCES
from so3_interp.trajectory.rates import candidate_rates  # noqa: E402
from so3_interp.trajectory.timing import time_path  # noqa: E402

THESIS = ('ZYZ', (30.0, 50.0, 70.0), (70.0, 150.0, 80.0))
#: Which solution sets (start, goal) the 4 transitions join, and the S/L way of each angle in
#: the 8 combinations, in so3_interp's table order (TRANSITIONS x COMBINATIONS).
TRANSITION_SETS = ((0, 0), (0, 1), (1, 0), (1, 1))
LONG_WAY = np.array([[(j >> k) & 1 for k in (2, 1, 0)] for j in range(8)], dtype=bool)


def thesis_boundaries():
    """Return the thesis's boundary matrices, from its ZYZ angles in degrees."""
    sequence, start, goal = THESIS
    return [euler_to_matrix(np.radians(angles), sequence) for angles in (start, goal)]


def scipy_compare(start: np.ndarray, goal: np.ndarray, samples: int):
    """
    Compute the 32 ZYZ candidates' totals and lengths with scipy's rotations.

    The solution sets come from Rotation.as_euler, the 32 lines of angles go through one
    Rotation.from_euler call, the geodesic is Slerp and the norm numpy's norm(., 1): the
    work of so3_interp.compare for a regular pair, vectorized over the candidates.
    """
    t = np.linspace(0.0, 1.0, samples)
    ends = Rotation.from_matrix(np.stack([start, goal]))
    geodesic = Slerp([0.0, 1.0], ends)(t).as_matrix()
    first = ends.as_euler('ZYZ')
    second = first * [1.0, -1.0, 1.0] + [np.pi, 0.0, np.pi]
    sets = np.mod(np.stack([first, second], axis=1), 2 * np.pi)
    a = sets[0][[s for s, _ in TRANSITION_SETS]]
    b = sets[1][[g for _, g in TRANSITION_SETS]]
    short = np.pi - np.mod(np.pi - (b - a), 2 * np.pi)
    long = np.where(short > 0, short - 2 * np.pi, short + 2 * np.pi)
    step = np.where(LONG_WAY, long[:, None, :], short[:, None, :])
    angles = np.mod(a[:, None, None, :] + t[:, None] * step[:, :, None, :], 2 * np.pi)
    lines = Rotation.from_euler('ZYZ', angles.reshape(-1, 3))
    matrices = lines.as_matrix().reshape(4, 8, samples, 3, 3)
    totals = np.linalg.norm(matrices - geodesic, ord=1, axis=(-2, -1)).sum(axis=-1)
    index = np.arange(32 * samples).reshape(32, samples)
    steps = lines[index[:, :-1].ravel()].inv() * lines[index[:, 1:].ravel()]
    lengths = steps.magnitude().reshape(4, 8, samples - 1).sum(axis=-1)
    return totals, lengths


def cosd(x: float) -> float:
    return math.cos(math.radians(x))


def sind(x: float) -> float:
    return math.sin(math.radians(x))


def thesis_loop(start: np.ndarray, goal: np.ndarray, samples: int) -> np.ndarray:
    """
    Compute the 32 ZYZ totals the way the thesis's MATLAB code does (Chapter 4).

    Degrees, one sample at a time: the short and long angle of each of alpha, beta, phi by
    the branches of 4.2.1, the ZYZ matrix of each combination entry by entry (4.2.2), the
    geodesic by the axis-angle formula (4.3) and norm(R - Rgeo, 1) (4.3.1).  Ties follow
    so3_interp (a difference of 180 goes up, equal angles take the long way up).
    """
    n = samples
    r2 = start.T @ goal
    theta = math.degrees(math.acos((np.trace(r2) - 1) / 2))
    v_x = (r2[2, 1] - r2[1, 2]) / (2 * sind(theta))
    v_y = (r2[0, 2] - r2[2, 0]) / (2 * sind(theta))
    v_z = (r2[1, 0] - r2[0, 1]) / (2 * sind(theta))
    rgeo = np.zeros((n, 3, 3))
    for i in range(n):
        t = (1 / (n - 1)) * i
        th = t * theta
        u_t = 1 - cosd(th)
        rgeo[i] = start @ np.array([
            [u_t * v_x ** 2 + cosd(th), u_t * v_x * v_y - v_z * sind(th),
             u_t * v_x * v_z + v_y * sind(th)],
            [u_t * v_x * v_y + v_z * sind(th), u_t * v_y ** 2 + cosd(th),
             u_t * v_y * v_z - v_x * sind(th)],
            [u_t * v_x * v_z - v_y * sind(th), u_t * v_y * v_z + v_x * sind(th),
             u_t * v_z ** 2 + cosd(th)]])
    sets = [np.degrees(so3_interp.matrix_to_euler(m, 'ZYZ')) for m in (start, goal)]
    totals = np.zeros((4, 8))
    for k, (set_a, set_b) in enumerate(TRANSITION_SETS):
        ways = np.zeros((3, 2, n))  # angle, short/long, sample
        for i in range(n):
            t = (1 / (n - 1)) * i
            for m in range(3):
                a, b = sets[0][set_a][m], sets[1][set_b][m]
                diff = abs(b - a)
                if b > a:
                    if diff <= 180:
                        s = (a + t * diff) % 360
                        l_ = (a - t * (360 - diff)) % 360
                    else:
                        l_ = (a + t * diff) % 360
                        s = (a - t * (360 - diff)) % 360
                elif diff < 180:
                    s = (a - t * diff) % 360
                    l_ = (a + t * (360 - diff)) % 360
                else:
                    l_ = (a - t * diff) % 360
                    s = (a + t * (360 - diff)) % 360
                ways[m, 0, i], ways[m, 1, i] = s, l_
        for j, long_way in enumerate(LONG_WAY):
            s_a, s_b, s_p = (ways[m, int(long_way[m])] for m in range(3))
            rti = np.zeros((n, 3, 3))
            for i in range(n):
                a, b, p = s_a[i], s_b[i], s_p[i]
                rti[i] = np.array([
                    [cosd(a) * cosd(b) * cosd(p) - sind(a) * sind(p),
                     -cosd(p) * sind(a) - cosd(a) * cosd(b) * sind(p), cosd(a) * sind(b)],
                    [cosd(a) * sind(p) + cosd(b) * cosd(p) * sind(a),
                     cosd(a) * cosd(p) - cosd(b) * sind(a) * sind(p), sind(a) * sind(b)],
                    [-cosd(p) * sind(b), sind(b) * sind(p), cosd(b)]])
            dist = np.zeros(n)
            for i in range(n):
                dist[i] = np.linalg.norm(rti[i] - rgeo[i], 1)
            totals[k, j] = np.sum(dist)
    return totals


def bench_compare(quick: bool) -> str:
    start, goal = thesis_boundaries()
    samples = 100
    ours = compare(start, goal, 'ZYZ', samples, '1')
    totals, lengths = scipy_compare(start, goal, samples)
    loop = thesis_loop(start, goal, samples)
    lengths_ours = np.array([c.length for c in ours.candidates]).reshape(4, 8)
    agree = max(np.max(np.abs(totals - ours.table)), np.max(np.abs(loop - ours.table)),
                np.max(np.abs(lengths - lengths_ours)))
    mine, built, looped = median_times(
        [lambda: compare(start, goal, 'ZYZ', samples, '1'),
         lambda: scipy_compare(start, goal, samples),
         lambda: thesis_loop(start, goal, samples)],
        repeats=3 if quick else 9, budget=0.02 if quick else 0.2)
    rows = [['so3_interp.compare', f'{mine * 1e3:.3f}', '1', '', ''],
            ['scipy-built (from_euler, Slerp)', f'{built * 1e3:.3f}', f'{built / mine:.1f}',
             '>= 4', verdict(built / mine >= 4)],
            ['per-sample loop (thesis ch. 4)', f'{looped * 1e3:.1f}', f'{looped / mine:.0f}',
             '>= 100', verdict(looped / mine >= 100)]]
    note = f'All three agree: max |difference| of totals and lengths {agree:.1e}.'
    if not quick:
        # The loop's cost is all per sample, compare's largely per call: the ratio at 10 N.
        mine, looped = median_times([lambda: compare(start, goal, 'ZYZ', 10 * samples, '1'),
                                     lambda: thesis_loop(start, goal, 10 * samples)],
                                    repeats=3, budget=0.2)
        note += (f' At N = {10 * samples}: compare {mine * 1e3:.2f} ms, loop'
                 f' {looped * 1e3:.0f} ms, ratio {looped / mine:.0f}.')
    return (f'### 1. compare, thesis example (ZYZ, 32 candidates, N = {samples}, norm "1")\n\n'
            + table(['implementation', 'ms per call', 'ratio (it / ours)', 'target', ''],
                    rows)
            + '\n\n' + note)


def bench_euler(quick: bool) -> str:
    size = 10 ** 4 if quick else 10 ** 6
    angles = np.random.default_rng(0).uniform(-np.pi, 2 * np.pi, (size, 3))
    rows = []
    for sequence in SEQUENCES:
        error = np.max(np.abs(euler_to_matrix(angles, sequence)
                              - Rotation.from_euler(sequence, angles).as_matrix()))
        mine, theirs = median_times(
            [lambda: euler_to_matrix(angles, sequence),
             lambda: Rotation.from_euler(sequence, angles).as_matrix()],
            repeats=3 if quick else 5, budget=0.01 if quick else 0.3)
        rows.append([sequence, f'{mine * 1e3:.1f}', f'{theirs * 1e3:.1f}',
                     f'{theirs / mine:.2f}', verdict(theirs / mine >= 1.5), f'{error:.0e}'])
    return (f'### 2. euler_to_matrix, {size:.0e} angle triples, against '
            'Rotation.from_euler(seq, a).as_matrix()\n\n'
            + table(['sequence', 'ours ms', 'scipy ms', 'ratio', 'target >= 1.5',
                     'max abs difference'], rows))


def peak_bytes(fn) -> int:
    """Peak traced memory while ``fn`` runs, above what was allocated before."""
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        result = fn()
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    del result
    return peak


def bench_scaling(quick: bool) -> str:
    start, goal = thesis_boundaries()
    rows = []
    previous = None
    for samples in ((100, 1000) if quick else (100, 1000, 10_000, 100_000)):
        run = functools.partial(compare, start, goal, 'ZYZ', samples, '1')
        seconds, = median_times([run], repeats=3 if quick else 5,
                                budget=0.02 if quick else 0.3)
        result = run()
        returned = sum(c.distances.nbytes for c in result.candidates) + result.t.nbytes
        peak = peak_bytes(run)
        per_sample = seconds / samples
        linear = previous is None or per_sample <= 1.2 * previous
        previous = per_sample
        rows.append([f'{samples:,}', f'{seconds * 1e3:.2f}', f'{per_sample * 1e6:.2f}',
                     verdict(linear), f'{peak / samples:,.0f}', f'{returned / samples:,.0f}',
                     f'{peak / returned:.2f}', verdict(peak <= 2 * returned)])
    return ('### 3. compare scaling (thesis example)\n\n'
            + table(['N', 'ms per call', 'us per sample', 'linear', 'peak B / sample',
                     'returned B / sample', 'peak / returned', 'target <= 2'], rows)
            + '\n\n"linear": time per sample at most 1.2 x that at the previous N. Peak:'
            " tracemalloc's during the call; returned: the 32 distance arrays and t.")


def bench_planner(quick: bool) -> str:
    start, goal = REGULAR
    timed = {'timing': 'quintic', 'max_angular_velocity': 1.0}
    requests = [
        ('node default (geodesic)', PlanRequest(start, goal)),
        ('ZYZ, best of 32 candidates', PlanRequest(start, goal, 'ZYZ')),
        ('ZYZ, gimbal-locked start (identity)', PlanRequest((0.0, 0.0, 0.0, 1.0), goal, 'ZYZ')),
        ('geodesic, quintic, velocity limit', PlanRequest(start, goal, **timed)),
        ('ZYZ best, quintic, velocity limit', PlanRequest(start, goal, 'ZYZ', **timed)),
    ]
    rows = []
    for name, request in requests:
        result = plan(request)
        assert result.level == 'OK', result.message
        # The rates and timing step alone, on the plan's own comparison and candidate.
        candidate = result.comparison.select(request.transition, request.combination)
        step = functools.partial(time_path, functools.partial(
            candidate_rates, result.comparison, candidate), request.timing, result.t,
            request.duration, request.max_angular_velocity, request.max_angular_acceleration)
        seconds, rates = median_times([lambda: plan(request), step],
                                      repeats=5 if quick else 21,
                                      budget=0.005 if quick else 0.05)
        ratio = seconds / (seconds - rates)
        rows.append([name, f'{seconds * 1e3:.2f}', f'{rates * 1e3:.3f}', f'{ratio:.2f}',
                     verdict(ratio <= 1.3)])
    return ('### 4. planner.plan, one request as the node makes it (N = 100), no ROS\n\n'
            + table(['request', 'median ms', 'rates and timing ms',
                     'ratio to the plan without them', 'target <= 1.3'], rows)
            + '\n\nRates and timing: so3_interp.trajectory.timing.time_path with'
            ' so3_interp.trajectory.rates.candidate_rates, timed alone; the ratio is'
            ' plan / (plan - it).')


def bench_locked(quick: bool) -> str:
    sequences = ('ZYZ', 'XZX', 'ZYX') if quick else SEQUENCES
    rows = []
    worst = [0.0] * 4  # time and memory ratios, one end locked and both
    for samples in ((100, 1000) if quick else (100, 1000, 10_000, 100_000)):
        for sequence in sequences:
            requests = locked_requests(sequence, samples)
            runs = [functools.partial(plan, request) for request in requests]
            repeats = 3 if quick or samples < 100_000 else 1
            seconds = median_times(runs, repeats=repeats, budget=0.02 if quick else 0.2)
            peaks = [peak_bytes(run) for run in runs]
            ratios = [seconds[1] / seconds[0], seconds[2] / seconds[0],
                      peaks[1] / peaks[0], peaks[2] / peaks[0]]
            worst = [max(w, r) for w, r in zip(worst, ratios)]
            met = ratios[0] <= 2 and ratios[2] <= 2 and ratios[1] <= 3 and ratios[3] <= 3
            rows.append([sequence, f'{samples:,}'] + [f'{s * 1e3:.2f}' for s in seconds]
                        + [f'{r:.2f}' for r in ratios[:2]]
                        + [f'{p / 2 ** 20:.2f}' for p in peaks]
                        + [f'{r:.2f}' for r in ratios[2:]] + [verdict(met)])
    summary = (f'Worst ratios: time {worst[0]:.2f} (one end locked, target <= 2) and'
               f' {worst[1]:.2f} (both, <= 3); memory {worst[2]:.2f} (<= 2) and'
               f' {worst[3]:.2f} (<= 3): {verdict(worst[0] <= 2 and worst[2] <= 2)} /'
               f' {verdict(worst[1] <= 3 and worst[3] <= 3)}.')
    return ('### 5. gimbal-locked boundaries, planner.plan against the regular plan\n\n'
            + table(['sequence', 'N', 'regular ms', 'start locked ms', 'both locked ms',
                     'time start / regular', 'time both / regular', 'regular MB',
                     'start locked MB', 'both locked MB', 'memory start / regular',
                     'memory both / regular', 'targets <= 2, <= 3'], rows)
            + '\n\n' + summary + ' Locked: ABA the identity start (both: to 70 degrees'
            " about the first axis), ABC middle angles of +-90 degrees; regular: item 4's"
            " pair (REGULAR). Peak: tracemalloc's during one call.")


def profile_compare() -> str:
    """Profile item 1's compare: the functions with the most time of their own."""
    start, goal = thesis_boundaries()
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(200):
        compare(start, goal, 'ZYZ', 100, '1')
    profiler.disable()
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats('tottime').print_stats(20)
    return ('### Profile of item 1 (200 calls of compare, N = 100; cProfile adds its own'
            ' overhead)\n\n```\n' + text.getvalue().strip() + '\n```')


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--quick', action='store_true', help='tiny sizes, a smoke run')
    parser.add_argument('--profile', action='store_true', help="profile item 1's compare")
    args = parser.parse_args(argv)
    print('## so3_interp benchmarks' + (' (--quick: tiny sizes, not for quoting)'
                                        if args.quick else ''))
    print()
    print(machine())
    for bench in (bench_compare, bench_euler, bench_scaling, bench_planner, bench_locked):
        print()
        print(bench(args.quick), flush=True)
    if args.profile:
        print()
        print(profile_compare())
    return 0


if __name__ == '__main__':
    sys.exit(main())
