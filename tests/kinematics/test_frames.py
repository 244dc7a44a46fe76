import math

import numpy as np
import pytest

from kinematics.backbone import backbone, midline, quadrature_weights
from kinematics.body import line_density
from kinematics.curvature_law import CurvatureLaw
from kinematics.frames import centre_of_mass, momenta, remove_rigid_motion, to_frame
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError

G1 = CurvatureLaw(GAITS["G1"])
S = np.linspace(0, 1, 65)
T = np.linspace(4.0, 5.0, 17)


@pytest.mark.parametrize("weighted", [False, True])
def test_momentum_free_frame_has_zero_momenta(weighted):
    w = quadrature_weights(S) * line_density(S, 1.0, "ibamr", 2) if weighted else None
    head = backbone(G1, S, T)
    mf = backbone(G1, S, T, frame="momentum-free", weights=w)
    P, H = momenta(mf, w)
    P0, H0 = momenta(head, w)
    scale = np.abs(P0).max()
    assert scale > 1e-2 and np.abs(H0).max() > 1e-3  # the head frame does carry momentum
    assert np.abs(P).max() < 1e-14 * scale * 100
    assert np.abs(H).max() < 1e-13 * max(np.abs(H0).max(), scale)
    pos, _ = centre_of_mass(mf, w)
    assert np.abs(pos).max() < 1e-15 * 100


def test_com_frame():
    com = backbone(G1, S, T, frame="com")
    pos, vel = centre_of_mass(com)
    assert np.abs(pos).max() < 1e-15 * 100 and np.abs(vel).max() < 1e-14 * 100
    head = backbone(G1, S, T)
    np.testing.assert_allclose(com.theta, head.theta)  # translation only


@pytest.mark.parametrize("frame", ["com", "momentum-free"])
def test_frames_are_rigid_motions(frame):
    head = backbone(G1, S, T)
    other = backbone(G1, S, T, frame=frame)
    for k in (0, 7):
        d0 = np.hypot(head.x[k][:, None] - head.x[k], head.y[k][:, None] - head.y[k])
        d1 = np.hypot(other.x[k][:, None] - other.x[k], other.y[k][:, None] - other.y[k])
        np.testing.assert_allclose(d1, d0, atol=1e-13)
    np.testing.assert_allclose(np.diff(other.theta, axis=1), np.diff(head.theta, axis=1), atol=1e-12)


def test_momentum_free_velocities_are_time_derivatives():
    """ψ(t) is integrated consistently: r_t agrees with centred differences, 2nd order."""
    t = 3.3
    errs = []
    for dt in (8e-3, 4e-3):
        b = backbone(G1, S, np.array([t - dt, t, t + dt]), frame="momentum-free")
        # the heading constant is common to the three samples; differences remove it
        e = max(np.abs((b.x[2] - b.x[0]) / (2 * dt) - b.x_t[1]).max(),
                np.abs((b.y[2] - b.y[0]) / (2 * dt) - b.y_t[1]).max(),
                np.abs((b.theta[2] - b.theta[0]) / (2 * dt) - b.theta_t[1]).max())
        errs.append(e)
    assert errs[-1] < 2e-3
    assert 1.7 < math.log2(errs[0] / errs[1]) < 2.3


def test_single_instant_and_heading_convention():
    m = midline(G1, S, 5.2)
    mf = to_frame(m, "momentum-free")
    q = quadrature_weights(S)
    assert abs(q @ mf.theta) < 1e-14  # zero mean tangent angle at that instant
    P, H = momenta(mf)
    assert np.abs(P).max() < 1e-14 and abs(H) < 1e-14


def test_remove_rigid_motion_point_cloud():
    rng = np.random.default_rng(0)
    X, V, m = rng.normal(size=(50, 2)), rng.normal(size=(50, 2)), rng.uniform(1, 2, 50)
    U = remove_rigid_motion(X, V, m)
    assert np.abs((m[:, None] * U).sum(0)).max() < 1e-13
    q = X - (m[:, None] * X).sum(0) / m.sum()
    assert abs((m * (q[:, 0] * U[:, 1] - q[:, 1] * U[:, 0])).sum()) < 1e-13
    # a rigid motion is removed entirely
    Vr = np.array([0.3, -0.2]) + 0.7 * np.stack([-X[:, 1], X[:, 0]], 1)
    assert np.abs(remove_rigid_motion(X, Vr)).max() < 1e-13


def test_frame_errors():
    m = midline(G1, S, 1.0)
    with pytest.raises(ParameterError, match="frame"):
        to_frame(m, "lab")
    with pytest.raises(ParameterError, match="weights"):
        to_frame(m, "com", weights=np.ones(3))
