"""Distances between a path and the geodesic (thesis 3.46-3.47), against numpy and scipy."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp
import so3_interp
from so3_interp.paths.metrics import distance, NORMS, path_length

component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
rotations = st.tuples(component, component, component, component).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(Rotation.from_quat)
NUMPY_ORD = {'1': 1, '2': 2, 'inf': np.inf, 'fro': 'fro'}


def rz(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_norm_names():
    assert NORMS == ('1', '2', 'inf', 'fro', 'angle')
    assert so3_interp.NORMS == NORMS


@pytest.mark.parametrize('norm', ['1', '2', 'inf', 'fro'])
@given(first=rotations, second=rotations)
def test_matrix_norms_match_numpy(norm, first, second):
    r, g = first.as_matrix(), second.as_matrix()
    got = distance(r, g, norm)
    assert np.ndim(got) == 0
    assert float(got) == pytest.approx(np.linalg.norm(r - g, NUMPY_ORD[norm]), abs=1e-12)


@given(first=rotations, second=rotations)
def test_angle_norm_matches_scipy(first, second):
    got = distance(first.as_matrix(), second.as_matrix(), 'angle')
    assert float(got) == pytest.approx((first.inv() * second).magnitude(), abs=1e-12)


def test_default_norm_is_the_thesis_one_norm():
    r, g = rz(0.3), rz(-1.0)
    assert float(distance(r, g)) == pytest.approx(np.linalg.norm(r - g, 1), abs=1e-15)


@pytest.mark.parametrize('theta', [0.0, 1e-8, 0.3, 1.0, 2.0, 3.0, np.pi])
def test_norms_by_hand_for_a_turn_about_z(theta):
    # I - R_z = [[1 - c, s, 0], [-s, 1 - c, 0], [0, 0, 0]].
    c, s = np.cos(theta), np.sin(theta)
    eye, r = np.eye(3), rz(theta)
    assert float(distance(eye, r, '1')) == pytest.approx(1 - c + abs(s), abs=1e-15)
    assert float(distance(eye, r, 'inf')) == pytest.approx(1 - c + abs(s), abs=1e-15)
    assert float(distance(eye, r, 'fro')) == pytest.approx(2 * np.sqrt(2) * np.sin(theta / 2),
                                                           abs=1e-15)
    assert float(distance(eye, r, '2')) == pytest.approx(2 * np.sin(theta / 2), abs=1e-15)
    assert float(distance(eye, r, 'angle')) == pytest.approx(theta, abs=1e-15)


def test_one_and_inf_norms_differ_as_column_and_row_sums():
    # Not symmetric: column sums (norm 1) and row sums (inf) of |R - G| differ.
    r = Rotation.from_euler('XYZ', [0.3, 0.9, -0.4]).as_matrix()
    g = np.eye(3)
    diff = np.abs(r - g)
    assert float(distance(r, g, '1')) == pytest.approx(diff.sum(axis=0).max(), abs=1e-15)
    assert float(distance(r, g, 'inf')) == pytest.approx(diff.sum(axis=1).max(), abs=1e-15)
    assert diff.sum(axis=0).max() != pytest.approx(diff.sum(axis=1).max(), abs=1e-6)


@pytest.mark.parametrize('norm', NORMS)
def test_distance_broadcasts(norm):
    # Flat for scipy: before 1.16 a Rotation holds one axis of rotations at most.
    flat = Rotation.from_rotvec(np.linspace(-2, 2, 4 * 5 * 3).reshape(-1, 3)).as_matrix()
    path = flat.reshape(4, 5, 3, 3)
    reference = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()
    got = distance(path, reference, norm)
    assert got.shape == (4, 5)
    for index in np.ndindex(4, 5):
        if norm == 'angle':
            expected = (Rotation.from_matrix(path[index]).inv()
                        * Rotation.from_matrix(reference)).magnitude()
        else:
            expected = np.linalg.norm(path[index] - reference, NUMPY_ORD[norm])
        assert got[index] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize('norm', ['', 'one', 'max', 'nuc', 'Fro', 1, None, np.inf])
def test_unknown_norms_are_rejected(norm):
    with pytest.raises(ValueError) as info:
        distance(np.eye(3), np.eye(3), norm)
    assert 'norm' in str(info.value)
    assert repr(norm) in str(info.value)


# --- path length ------------------------------------------------------------------------

@given(start=rotations, goal=rotations)
def test_path_length_of_a_geodesic_is_its_angle(start, goal):
    t = np.arange(11) / 10.0
    path = Slerp([0, 1], Rotation.concatenate([start, goal]))(t).as_matrix()
    theta = (start.inv() * goal).magnitude()
    assert float(path_length(path)) == pytest.approx(theta, abs=1e-9)


def test_path_length_by_hand():
    # Out 1 rad and back about z: length 2, however the samples fall.
    path = np.stack([rz(a) for a in [0.0, 0.25, 1.0, 0.5, 0.0]])
    assert float(path_length(path)) == pytest.approx(2.0, abs=1e-14)
    assert float(path_length(np.stack([np.eye(3)] * 4))) == 0.0
    # Two samples: the angle between them.
    assert float(path_length(np.stack([np.eye(3), rz(2.5)]))) == pytest.approx(2.5, abs=1e-14)


def test_path_length_is_vectorized():
    paths = np.stack([np.stack([rz(a) for a in [0.0, 0.5, 1.0]]),
                      np.stack([rz(a) for a in [0.0, -0.2, -0.3]])])
    np.testing.assert_allclose(path_length(paths), [1.0, 0.3], atol=1e-14)
