"""Frames, stamps and the realtime stream schedule of the node, without ROS."""

import numpy as np
import pytest

from so3_interp.ros.schedule import (MIN_TICK, NS_PER_S, pose_times, refusal, resolve_frame,
                                     resolve_goal_frame, resolve_path_frame, Schedule,
                                     split_stamps, stamp_text, stamp_times, stamps, start_time)


@pytest.mark.parametrize('start, goal, frame', [
    ('', '', 'map'), ('odom', '', 'odom'), ('', 'odom', 'odom'), ('odom', 'odom', 'odom'),
])
def test_frame_is_the_request_frame_else_the_default(start, goal, frame):
    assert resolve_frame(start, goal, 'map') == (frame, None)


def test_different_start_and_goal_frames_are_refused():
    frame, reason = resolve_frame('odom', 'map', 'base')
    assert frame == '' and "'odom'" in reason and "'map'" in reason


def test_refusal_is_an_error_plan_without_samples():
    result = refusal('no')
    assert not result.ok and result.level == 'ERROR' and result.message == 'no'
    assert result.report == (('error', 'no'),)
    assert result.quaternions.shape == (0, 4) and result.distances.shape == (0,)


def test_start_time_is_the_request_stamp_unless_zero():
    assert start_time(0, 0, 123) == 123
    assert start_time(5, 7, 123) == 5 * NS_PER_S + 7
    assert start_time(0, 1, 123) == 1


def test_stamps_are_t0_plus_tau():
    t0 = 1_700_000_000 * NS_PER_S + 999_999_999
    secs, nanosecs = stamps(t0, np.linspace(0.0, 2.0, 5))
    assert all(isinstance(x, int) for x in secs + nanosecs)
    total = [s * NS_PER_S + n for s, n in zip(secs, nanosecs)]
    assert total == [t0 + k * NS_PER_S // 2 for k in range(5)]
    assert all(0 <= n < NS_PER_S for n in nanosecs)
    assert secs[0] == 1_700_000_000 and nanosecs[0] == 999_999_999


def test_stamps_of_a_long_stream_stay_exact():
    secs, nanosecs = stamps(0, np.linspace(0.0, 86400.0, 100_000))
    assert (secs[-1], nanosecs[-1]) == (86400, 0)


def test_schedule_hands_out_each_sample_once_on_time():
    schedule = Schedule(np.linspace(0.0, 1.0, 11))
    assert list(schedule.due(0.0)) == [0]
    assert schedule.until_next(0.0) == pytest.approx(0.1)
    assert list(schedule.due(0.05)) == []
    assert schedule.until_next(0.05) == pytest.approx(0.05)
    assert list(schedule.due(0.1)) == [1]
    assert list(schedule.due(0.35)) == [2, 3]
    assert schedule.until_next(0.35) == pytest.approx(0.05)
    assert schedule.until_next(0.5) == MIN_TICK  # late: wake up soon, not at once
    assert not schedule.done
    assert list(schedule.due(0.2)) == []  # time going back hands out nothing twice
    assert list(schedule.due(5.0)) == list(range(4, 11))
    assert schedule.done
    assert list(schedule.due(6.0)) == []


def test_schedule_waits_are_never_shorter_than_min_tick():
    schedule = Schedule(np.linspace(0.0, 1.0, 100_000))
    assert list(schedule.due(0.0)) == [0]
    assert schedule.until_next(0.0) == MIN_TICK  # the next sample is 1e-5 s away
    assert len(schedule.due(0.5)) == 49_999  # one wake-up catches up with every due sample
    slow = Schedule(np.linspace(0.0, 3.0, 2))
    assert list(slow.due(0.0)) == [0] and slow.until_next(0.0) == 3.0
    assert list(slow.due(3.0)) == [1] and slow.done and slow.until_next(3.0) == MIN_TICK


def test_stamps_and_schedule_follow_a_plans_own_times():
    # Plan.tau of segments timed one by one: not uniform, so not t_i * T.
    tau = np.array([0.0, 0.25, 0.5, 1.5, 2.0])
    secs, nanosecs = stamps(10 * NS_PER_S, tau)
    assert [s * NS_PER_S + n for s, n in zip(secs, nanosecs)] == \
        [10 * NS_PER_S + round(x * NS_PER_S) for x in tau]
    schedule = Schedule(tau)
    assert list(schedule.due(0.6)) == [0, 1, 2]
    assert schedule.until_next(0.6) == pytest.approx(0.9)
    assert list(schedule.due(1.5)) == [3] and not schedule.done
    assert list(schedule.due(2.0)) == [4] and schedule.done


def test_stamp_times_are_the_stamps_in_nanoseconds():
    tau = np.array([0.0, 0.25, 1e-9 / 3, 2.0])
    times = stamp_times(10 * NS_PER_S + 7, tau)
    assert times.dtype == np.int64
    assert times.tolist() == [10 * NS_PER_S + 7 + round(x * NS_PER_S) for x in tau]
    assert split_stamps(times) == stamps(10 * NS_PER_S + 7, tau)


def test_a_held_schedule_hands_out_nothing_from_the_hold_on_and_waits():
    schedule = Schedule(np.linspace(0.0, 1.0, 11))
    assert list(schedule.due(0.15)) == [0, 1]
    schedule.hold(4)
    assert not schedule.held
    assert list(schedule.due(0.9)) == [2, 3]  # due up to 9, held before 4
    assert schedule.held and not schedule.done
    assert list(schedule.due(1.0)) == []
    assert schedule.until_next(1.0) == MIN_TICK


def test_a_resumed_schedule_goes_on_as_if_never_held():
    schedule = Schedule(np.linspace(0.0, 1.0, 11))
    schedule.hold(2)
    assert list(schedule.due(0.5)) == [0, 1] and schedule.held
    schedule.resume()
    assert not schedule.held
    assert list(schedule.due(0.5)) == [2, 3, 4, 5]  # none lost: those due meanwhile come now
    assert schedule.until_next(0.5) == pytest.approx(0.1)
    assert list(schedule.due(1.0)) == list(range(6, 11)) and schedule.done


def test_an_ended_schedule_is_done_before_the_hold():
    schedule = Schedule(np.linspace(0.0, 1.0, 11))
    schedule.hold(3)
    assert list(schedule.due(0.1)) == [0, 1] and not schedule.done
    schedule.end()
    assert not schedule.held and not schedule.done
    assert list(schedule.due(1.0)) == [2] and schedule.done and not schedule.held
    # Final: a later hold further on, undone, does not bring back the rest.
    schedule.hold(8)
    schedule.resume()
    assert list(schedule.due(1.0)) == [] and schedule.done
    # A hold at or before the samples handed out: held at once; ended, done at once.
    early = Schedule(np.linspace(0.0, 1.0, 11))
    assert list(early.due(0.5)) == list(range(6))
    early.hold(0)
    assert early.held and list(early.due(1.0)) == []
    early.end()
    assert early.done
    schedule = Schedule(np.linspace(0.0, 1.0, 3))
    schedule.end()  # nothing held: nothing changes
    assert list(schedule.due(1.0)) == [0, 1, 2]


def test_a_goal_is_in_the_frame_of_the_current_motion():
    assert resolve_goal_frame('', 'odom') == ('odom', None)
    assert resolve_goal_frame('odom', 'odom') == ('odom', None)
    assert resolve_goal_frame('map', 'odom') == \
        ('', "goal frame 'map' and the current motion's frame 'odom' differ")


@pytest.mark.parametrize('path, poses, frame', [
    ('', ['', ''], 'map'), ('odom', ['', 'odom', ''], 'odom'), ('', ['', 'odom', 'odom'], 'odom'),
])
def test_path_frame_is_the_headers_else_the_poses_else_the_default(path, poses, frame):
    assert resolve_path_frame(path, poses, 'map') == (frame, None)


@pytest.mark.parametrize('path, poses, reason', [
    ('odom', ['', 'map'], "pose 1 frame 'map' and Path frame 'odom' differ"),
    ('', ['odom', '', 'map'], "pose 2 frame 'map' and pose 0 frame 'odom' differ"),
])
def test_pose_frames_that_differ_are_refused(path, poses, reason):
    assert resolve_path_frame(path, poses, 'map') == ('', reason)


def test_pose_stamps_are_knot_times_only_when_all_are_set_and_increasing():
    assert pose_times([]) == ((), None)
    assert pose_times([0, 0, 0]) == ((), None)
    assert pose_times([5 * NS_PER_S, 0, 7 * NS_PER_S]) == ((), None)  # not all set
    assert pose_times([10 * NS_PER_S, 10 * NS_PER_S + NS_PER_S // 2, 13 * NS_PER_S]) == \
        ((0.0, 0.5, 3.0), None)
    times, reason = pose_times([3 * NS_PER_S, 5 * NS_PER_S, 5 * NS_PER_S])
    assert times == () and reason == ('pose stamps must be strictly increasing when all are'
                                      ' set; pose 2 at 5.000000000 is not after pose 1 at'
                                      ' 5.000000000')


def test_stamp_text_is_seconds_dot_nine_digits():
    assert stamp_text(100, 5) == '100.000000005'
    assert stamp_text(0, 0) == '0.000000000'
