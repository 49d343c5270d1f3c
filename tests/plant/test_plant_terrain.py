"""Terrains are what was asked for: sampled by ray casts on the built collision geometry."""
import math

import numpy as np
import pybullet as p
import pytest

from pybullet_host.plant import Plant, rpy_from_matrix
from pybullet_host.terrain import Board, Flat, Pavement, Slope


@pytest.fixture
def client():
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(cid)


def cast(cid, xs, ys, top=2.0, bottom=-2.0):
    """Surface hits straight down at (xs, ys): (heights, normals, hit body ids)."""
    hits = []
    for i in range(0, len(xs), 10000):  # rayTestBatch takes at most 16384 rays
        hits += p.rayTestBatch([[x, y, top] for x, y in zip(xs[i:i + 10000], ys[i:i + 10000])],
                               [[x, y, bottom] for x, y in zip(xs[i:i + 10000], ys[i:i + 10000])],
                               physicsClientId=cid)
    assert all(h[0] >= 0 for h in hits), "a ray missed the terrain"
    return (np.array([h[3][2] for h in hits]), np.array([h[4] for h in hits]),
            np.array([h[0] for h in hits]))


@pytest.mark.parametrize("angle, direction", [(0.05, 0.0), (0.12, 1.2), (0.25, -2.5)])
def test_slope_angle_and_direction(client, angle, direction):
    terrain = Slope(angle=angle, direction=direction)
    terrain.build(client)
    rng = np.random.default_rng(0)
    xs, ys = rng.uniform(-3, 3, 200), rng.uniform(-3, 3, 200)
    z, normals, _ = cast(client, xs, ys)
    # Least-squares plane z = a x + b y + c through the hits.
    (a, b, c), *_ = np.linalg.lstsq(np.c_[xs, ys, np.ones_like(xs)], z, rcond=None)
    assert math.atan(math.hypot(a, b)) == pytest.approx(angle, abs=1e-9)
    assert math.atan2(b, a) == pytest.approx(direction, abs=1e-9)  # the uphill azimuth
    assert abs(c) < 1e-9  # through the origin
    n = np.array([-a, -b, 1.0]) / math.hypot(1.0, math.hypot(a, b))
    np.testing.assert_allclose(normals, np.broadcast_to(n, normals.shape), atol=1e-9)
    np.testing.assert_allclose(terrain.height(xs, ys), z, atol=1e-9)


def test_pavement_amplitude_wavelength_and_seed(client):
    pave = Pavement(amplitude=0.015, wavelength=0.4, seed=7, size=6.0)
    pave.build(client)
    # Nodes of the height field are exact: the highest |bump| is the amplitude.
    xs, ys, h = pave.grid()
    i, j = np.unravel_index(np.argmax(np.abs(h)), h.shape)
    z, _, _ = cast(client, [xs[i]], [ys[j]])
    assert abs(z[0]) == pytest.approx(0.015, abs=1e-9)
    assert np.abs(h).max() == pytest.approx(0.015, rel=1e-12)

    # Between nodes Bullet interpolates linearly: the error is bounded by the curvature,
    # |h''| <= A k^2 * (number of waves) / (peak of their sum), over half a cell.
    rng = np.random.default_rng(1)
    xq, yq = rng.uniform(-2, 2, 2000), rng.uniform(-2, 2, 2000)
    zq, _, _ = cast(client, xq, yq)
    k = 2 * math.pi / 0.4
    curvature = 0.015 * k * k * pave.n_waves / (np.abs(h).max() / pave._scale)
    assert np.abs(zq - pave.height(xq, yq)).max() < curvature * pave.resolution ** 2 / 4

    # Wavelength: the power spectrum of a 128 x 128 patch of ray heights peaks on the ring
    # |f| = 1 / wavelength (within one frequency bin).
    n, span = 128, 4.0
    g = (np.arange(n) - n / 2) * span / n
    gx, gy = np.meshgrid(g, g, indexing="ij")
    zg, _, _ = cast(client, gx.ravel(), gy.ravel())
    window = np.hanning(n)[:, None] * np.hanning(n)[None, :]
    power = np.abs(np.fft.fft2((zg.reshape(n, n) - zg.mean()) * window)) ** 2
    f = np.fft.fftfreq(n, d=span / n)
    fr = np.hypot(f[:, None], f[None, :])
    bins = np.round(fr * span).astype(int)  # bin width 1 / span
    radial = np.bincount(bins.ravel(), power.ravel()) / np.maximum(np.bincount(bins.ravel()), 1)
    peak = np.argmax(radial[1:]) + 1
    assert abs(peak / span - 1 / 0.4) <= 1 / span

    # Reproducible: the same seed builds the same surface; another seed another one.
    cid2 = p.connect(p.DIRECT)
    cid3 = p.connect(p.DIRECT)
    try:
        Pavement(amplitude=0.015, wavelength=0.4, seed=7, size=6.0).build(cid2)
        Pavement(amplitude=0.015, wavelength=0.4, seed=8, size=6.0).build(cid3)
        z2, _, _ = cast(cid2, xq, yq)
        z3, _, _ = cast(cid3, xq, yq)
    finally:
        p.disconnect(cid2)
        p.disconnect(cid3)
    np.testing.assert_array_equal(z2, zq)
    assert np.abs(z3 - zq).max() > 0.01


def test_board_height_and_footprint(client):
    board = Board(thickness=0.03, size=(0.4, 0.2), center=(0.3, -0.1), yaw=0.5)
    ids = board.build(client)
    c, s = math.cos(0.5), math.sin(0.5)
    inside = [(0.3 + c * u - s * v, -0.1 + s * u + c * v) for u, v in ((0, 0), (0.19, 0.09), (-0.19, -0.09))]
    outside = [(0.3 + c * u - s * v, -0.1 + s * u + c * v) for u, v in ((0.21, 0), (0, 0.11), (0.5, 0.5))]
    z, _, hit = cast(client, *zip(*inside))
    np.testing.assert_allclose(z, 0.03, atol=1e-9)
    assert set(hit) == {ids[-1]}
    z, _, _ = cast(client, *zip(*outside))
    np.testing.assert_allclose(z, 0.0, atol=1e-9)
    np.testing.assert_allclose(board.height(*np.array(inside).T), 0.03)
    np.testing.assert_allclose(board.height(*np.array(outside).T), 0.0)


def test_flat_ground_at_zero(client):
    Flat().build(client)
    z, n, _ = cast(client, [0.0, 5.0, -7.0], [0.0, -3.0, 9.0])
    np.testing.assert_allclose(z, 0.0, atol=1e-9)
    np.testing.assert_allclose(n, [[0, 0, 1]] * 3, atol=1e-9)


def test_robot_set_down_on_a_slope_and_on_a_board():
    """stand(conform='legs'): body upright, soles on the surface, standing still."""
    with Plant(Slope(angle=0.1, direction=0.8)) as plant:
        plant.stand(xy=(0.2, -0.1), yaw=0.4, settle=1.0)
        gt0 = plant.ground_truth()
        plant.hold(0.5)
        gt = plant.ground_truth()
        n = plant.terrain.surface_normal
        for s in "RL":
            assert gt.sole_R[s][:, 2] @ n > math.cos(0.005)  # sole parallel to the slope
            assert gt.foot_load[s] > 0.3 * plant.mass * 9.81
        assert gt.pelvis_tilt < 0.01
        assert abs(gt.body_rpy[2] - 0.4) < 0.005
        assert np.linalg.norm(gt.body_pos - gt0.body_pos) < 1e-3  # it stands, it does not slide
    with Plant(Board(thickness=0.02, size=(0.3, 0.2), center=(0.0, -0.09))) as plant:
        plant.stand(settle=1.0)
        gt = plant.ground_truth()
        # Right sole on the board, left on the floor, both loaded; each sole sinks by its
        # load over its four corner springs.
        for s, top in (("R", 0.02), ("L", 0.0)):
            sink = gt.foot_load[s] / (4 * plant.contact_stiffness)
            assert abs(gt.sole_pos[s][2] - (top - sink)) < 0.3e-3
            assert gt.foot_load[s] > 0.3 * plant.mass * 9.81
        assert np.abs(rpy_from_matrix(gt.body_R)[:2]).max() < 0.01
