"""
Figures of a comparison, of a timed path and of a study, with matplotlib (an optional extra).

Figures are built with the object API on the Agg canvas: no pyplot state, no display.
"""

import io
import os

import numpy as np

from ..comparison.candidates import Candidate, Comparison, tied_best
from ..paths.geodesic import geodesic_path, relative_rotation_vector
from ..paths.lines import COMBINATIONS, TRANSITIONS
from ..paths.metrics import distance
from ..planner import Plan
from ..rotations.axis_angle import exp
from ..rotations.matrices import relative_angle
from ..rotations.quaternions import matrix_from_quaternion
from ..study import Study, STUDY_PARAMETERIZATIONS
from ..trajectory.rates import candidate_path
from ..trajectory.timing import profile

#: The formats --plot writes, named by the file's suffix.
FORMATS = ('png', 'pdf', 'svg')
INSTALL_HINT = ('--plot needs matplotlib, which is not installed; install it with'
                " pip install 'so3_interp[plot]' (or pip install matplotlib)")


def require_matplotlib() -> None:
    """Raise a ValueError saying how to install matplotlib if it cannot be imported."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise ValueError(INSTALL_HINT) from None


def _figure(width: float, height: float):
    """Return a new Figure on the Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=(width, height), layout='constrained')
    FigureCanvasAgg(figure)
    return figure


def comparison_figure(comparison: Comparison):
    """Plot d(t) of all 32 candidates, the best highlighted, and a bar chart of the totals."""
    from matplotlib.patches import Patch
    figure = _figure(13.0, 5.0)
    curves, bars = figure.subplots(1, 2, gridspec_kw={'width_ratios': (1.0, 1.6)})
    best = comparison.best
    for candidate in comparison.candidates:
        if candidate is not best:
            curves.plot(comparison.t, candidate.distances, color='0.7', linewidth=0.8)
    curves.plot(comparison.t, best.distances, color='tab:red', linewidth=2.2,
                label=f'best: {best.label}, D = {best.total:.4f}')
    curves.set(xlabel='t', ylabel=f'd(t), norm {comparison.norm}',
               title=f'{comparison.parameterization}: d(t) of the 32 candidates')
    curves.legend(loc='upper left')
    totals = comparison.table.ravel()
    colours = ['tab:blue', 'tab:orange', 'tab:green', 'tab:purple']
    ties = tied_best(totals)
    x = np.arange(totals.size)
    bars.bar(x, totals, color=[colours[i // 8] for i in x],
             edgecolor=['tab:red' if tie else 'none' for tie in ties], linewidth=2.0)
    bars.set_xticks(x, [COMBINATIONS[i % 8] for i in x], rotation=90, fontsize=8)
    bars.set(ylabel=f'D = sum of d(t_i), norm {comparison.norm}',
             title=f'Totals D, N = {comparison.samples} (red outline: best)')
    bars.set_ylim(0.0, 1.2 * max(float(np.max(totals)), 1e-12))  # room for the legend
    bars.legend(handles=[Patch(color=colour, label=transition)
                         for colour, transition in zip(colours, TRANSITIONS)],
                title='transition', ncol=4, loc='upper left')
    return figure


def path_figure(result: Plan, candidate: Candidate, degrees: bool = False):
    """
    Plot the angles (or quaternion), d and |omega| of a plan's candidate over its time tau.

    d is taken at the plan's own samples s(tau_i), and the geodesic's |omega| under the same
    timing and duration is drawn for reference: a long-way Euler line turns faster.
    """
    comparison = result.comparison
    scale, unit = (180.0 / np.pi, 'deg') if degrees else (1.0, 'rad')
    timing = dict(result.report)['timing']
    figure = _figure(8.0, 9.0)
    angles, distances, speeds = figure.subplots(3, 1, sharex=True)
    if candidate.start is not None:
        # The line itself, unwrapped, so the long way round shows as a long way.
        line = candidate.start + result.s[:, None] * candidate.step
        for k, name in enumerate(('alpha', 'beta', 'phi')):
            angles.plot(result.tau, scale * line[:, k], label=name)
        angles.set(ylabel=f'Euler angles ({unit}, unwrapped)')
    else:
        for k, name in enumerate('xyzw'):
            angles.plot(result.tau, result.quaternions[:, k], label=name)
        angles.set(ylabel='quaternion')
    angles.legend(loc='best')
    label = f' {candidate.label}' if candidate.label else ''
    angles.set_title(f'{comparison.parameterization}{label}, timing {timing},'
                     f' T = {result.duration:.4g} s')
    _, matrices = candidate_path(comparison, candidate, result.s)
    reference = geodesic_path(comparison.start, comparison.rotation_vector, result.s)
    distances.plot(result.tau, distance(matrices, reference, comparison.norm),
                   color='tab:red')
    distances.set(ylabel=f'd, norm {comparison.norm}')
    speed = profile(timing, result.t)[1] / result.duration
    peak = scale * result.peak_angular_velocity
    speeds.plot(result.tau, scale * np.linalg.norm(result.angular_velocity, axis=-1),
                color='tab:red', label=f'this path, peak {peak:.4g}')
    speeds.plot(result.tau, scale * comparison.geodesic_angle * speed, color='0.4',
                linestyle='--', label='the geodesic, same timing and T')
    speeds.set(xlabel='tau (s)', ylabel=f'|omega| ({unit}/s)')
    speeds.legend(loc='best')
    return figure


def through_deviation(result: Plan, waypoints: np.ndarray) -> np.ndarray:
    """
    Return the angle (N,) (rad) of each sample of a plan through ``waypoints`` (K, 3, 3).

    It is measured from the piecewise geodesic at the sample's own segment and parameter s;
    a sample within rounding of a knot takes the nearer of the two segments meeting there.
    """
    knots, tau = result.knots, result.tau
    matrices = matrix_from_quaternion(result.quaternions)
    motion = relative_rotation_vector(waypoints[:-1], waypoints[1:])
    eps = 1e-9 * max(float(knots[-1]), 1.0)
    angles = []
    for shift in (-eps, eps):
        segment = np.clip(np.searchsorted(knots, tau + shift, side='right') - 1, 0,
                          knots.size - 2)
        reference = waypoints[segment] @ exp(motion[segment] * result.s[:, None])
        angles.append(relative_angle(matrices, reference))
    return np.minimum(*angles)


def through_figure(results, waypoints: np.ndarray, degrees: bool = False):
    """
    Plot the deviation from the piecewise geodesic and |omega| of plans through waypoints.

    ``results`` maps a label to its Plan; vertical lines mark the knot times of the first.
    """
    scale, unit = (180.0 / np.pi, 'deg') if degrees else (1.0, 'rad')
    figure = _figure(9.0, 6.5)
    deviations, speeds = figure.subplots(2, 1, sharex=True)
    for label, result in results.items():
        deviations.plot(result.tau, scale * through_deviation(result, waypoints), label=label)
        speeds.plot(result.tau, scale * np.linalg.norm(result.angular_velocity, axis=-1),
                    label=label)
    first = next(iter(results.values()))
    for axes in (deviations, speeds):
        for knot in first.knots:
            axes.axvline(knot, color='0.6', linewidth=0.8, linestyle=':')
    deviations.set(ylabel=f'angle from the piecewise geodesic ({unit})',
                   title=f'Through {first.knots.size} orientations (dotted: their knot times),'
                   f' timing {dict(first.report)["timing"]}, N = {first.t.size}')
    deviations.legend(loc='best')
    speeds.set(xlabel='tau (s)', ylabel=f'|omega| ({unit}/s)')
    speeds.legend(loc='best')
    return figure


def moving_start_figure(result: Plan, goal: np.ndarray, degrees: bool = False):
    """
    Plot a plan from a moving start over its time tau: the angle to the goal, omega, |alpha|.

    ``goal`` is the rotation matrix (3, 3) it ends at; dotted lines mark the knot times of
    any waypoints between.  The plan's first sample is the start's motion and its last is at
    rest at the goal, which the panels show at their ends.
    """
    scale, unit = (180.0 / np.pi, 'deg') if degrees else (1.0, 'rad')
    figure = _figure(8.0, 9.0)
    remaining, velocity, acceleration = figure.subplots(3, 1, sharex=True)
    tau = result.tau
    matrices = matrix_from_quaternion(result.quaternions)
    remaining.plot(tau, scale * relative_angle(matrices, goal), color='tab:red')
    remaining.set(ylabel=f'angle to the goal ({unit})',
                  title=f'{dict(result.report)["parameterization"]} from a moving start,'
                  f' timing {dict(result.report)["timing"]}, T = {result.duration:.4g} s')
    for k, name in enumerate('xyz'):
        velocity.plot(tau, scale * result.angular_velocity[:, k], label=f'omega_{name}')
    velocity.plot(tau, scale * np.linalg.norm(result.angular_velocity, axis=-1), color='k',
                  label='|omega|')
    velocity.set(ylabel=f'omega, fixed frame ({unit}/s)')
    velocity.legend(loc='best')
    acceleration.plot(tau, scale * np.linalg.norm(result.angular_acceleration, axis=-1),
                      color='tab:purple')
    acceleration.set(xlabel='tau (s)', ylabel=f'|alpha| ({unit}/s^2)')
    for axes in (remaining, velocity, acceleration):
        for knot in result.knots[1:-1]:
            axes.axvline(knot, color='0.6', linewidth=0.8, linestyle=':')
    return figure


def study_figure(study: Study):
    """Plot one box of the best candidate's D per parameterization."""
    figure = _figure(11.0, 5.0)
    axes = figure.subplots()
    axes.boxplot([study.best[name] for name in STUDY_PARAMETERIZATIONS], whis=(5, 95),
                 sym='.')
    axes.set_xticks(np.arange(1, len(STUDY_PARAMETERIZATIONS) + 1), STUDY_PARAMETERIZATIONS,
                    rotation=45)
    axes.set(ylabel=f'D of the best candidate, norm {study.norm}',
             title=f'{study.pairs} Haar-uniform pairs, seed {study.seed}, N = {study.samples}'
             ' (whiskers: 5th and 95th percentile)')
    return figure


def plot_format(path: str) -> str:
    """Return the format (one of FORMATS) that the suffix of --plot ``path`` names."""
    suffix = os.path.splitext(path)[1]
    if suffix[1:].lower() not in FORMATS:
        raise ValueError(f'--plot {path!r} must end in .png, .pdf or .svg, the format it is'
                         f" written in; got {repr(suffix) if suffix else 'no suffix'}")
    return suffix[1:].lower()


def render(figure, form: str, dpi: int = 100) -> bytes:
    """Return ``figure`` drawn in format ``form`` (one of FORMATS), in memory."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format=form, dpi=dpi)
    return buffer.getvalue()
