"""The table of the twelve axis sequences, checked against hand-made lists and scipy."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import so3_interp
from so3_interp.rotations.sequences import ABA_SEQUENCES, ABC_SEQUENCES, parse_sequence, SEQUENCES

# Written out by hand from the thesis (Section 2.3) and the issue, not derived from the code.
EXPECTED_ABC = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX')
EXPECTED_ABA = ('XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
# First axis, middle axis and the remaining one as indices into (x, y, z).
EXPECTED_AXES = {
    'XYZ': (0, 1, 2), 'XZY': (0, 2, 1), 'YXZ': (1, 0, 2), 'YZX': (1, 2, 0),
    'ZXY': (2, 0, 1), 'ZYX': (2, 1, 0), 'XYX': (0, 1, 2), 'XZX': (0, 2, 1),
    'YXY': (1, 0, 2), 'YZY': (1, 2, 0), 'ZXZ': (2, 0, 1), 'ZYZ': (2, 1, 0),
}
# The first two axes in cyclic order x -> y -> z -> x.
CYCLIC = {'XYZ', 'YZX', 'ZXY', 'XYX', 'YZY', 'ZXZ'}


def test_sequences_are_the_twelve_upper_case_names():
    assert SEQUENCES == EXPECTED_ABC + EXPECTED_ABA
    assert so3_interp.SEQUENCES == SEQUENCES
    assert ABC_SEQUENCES == EXPECTED_ABC
    assert ABA_SEQUENCES == EXPECTED_ABA
    assert len(set(SEQUENCES)) == 12
    assert all(name.isupper() and len(name) == 3 for name in SEQUENCES)


@pytest.mark.parametrize('name', EXPECTED_ABC + EXPECTED_ABA)
def test_parse_sequence_matches_the_hand_table(name):
    seq = parse_sequence(name)
    assert seq.name == name
    assert seq.proper == (name in EXPECTED_ABA)
    assert seq.axes == EXPECTED_AXES[name]
    assert seq.sign == (1.0 if name in CYCLIC else -1.0)


@pytest.mark.parametrize('name', EXPECTED_ABC + EXPECTED_ABA)
def test_relabelled_frame_identity_holds_in_scipy(name):
    # The module's claim R_ABC(a, b, c) = P R_XYZ(e a, e b, e c) P^T (and XYX for ABA),
    # P sending x, y, z to the axes (A, B, k), e = det P; checked with scipy only.
    seq = parse_sequence(name)
    perm = np.zeros((3, 3))
    for column, axis in enumerate(seq.axes):
        perm[axis, column] = 1.0
    assert np.linalg.det(perm) == pytest.approx(seq.sign)
    canonical = 'XYX' if seq.proper else 'XYZ'
    angles = np.array([[0.3, 1.1, -2.0], [4.0, 2.5, 0.7], [-1.2, 0.2, 5.5]])
    expected = Rotation.from_euler(name, angles).as_matrix()
    relabelled = perm @ Rotation.from_euler(canonical, seq.sign * angles).as_matrix() @ perm.T
    np.testing.assert_allclose(relabelled, expected, atol=1e-14)


@pytest.mark.parametrize('bad', ['xyz', 'zyz', 'Zyz', 'XYZ ', ' XYZ', 'XXY', 'XYY', 'XX', 'XYZX',
                                 '', 'ABC', None, 3, b'XYZ', ('X', 'Y', 'Z')])
def test_parse_sequence_rejects_everything_else(bad):
    with pytest.raises(ValueError) as info:
        parse_sequence(bad)
    message = str(info.value)
    assert 'sequence' in message
    assert repr(bad) in message
