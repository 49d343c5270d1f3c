"""The compliant plant's foot: the bush between each ankle F/T sensor and its sole plate, the
sole's contact spheres, payloads, and the rigid profile without bush."""
import numpy as np
import pybullet as p
import pytest

from plant_helpers import G, leaned, link_frame, links_below
from pybullet_host.plant import Payload, Plant
from pybullet_host.plant_description import plant_description
from robot_model import load_model

MODEL_MASS = load_model().mass


@pytest.fixture(scope="module")
def standing():
    """The default (compliant) plant standing still on flat ground."""
    plant = Plant()
    plant.stand(settle=1.5)
    yield plant
    plant.close()


def _plate_in_sensor_frame(plant, side):
    """The sole plate's URDF frame relative to the F/T sensor frame, from PyBullet's link
    poses: (offset in the sensor frame, relative rotation)."""
    p_ft, R_ft = link_frame(plant, plant._ft_link_idx[side])
    p_pl, R_pl = link_frame(plant, plant._contact_idx[side])
    return R_ft.T @ (p_pl - p_ft), R_ft.T @ R_pl


def _window(plant, duration=0.1):
    """Hold for `duration` (ten periods of the unloaded plate's 100 Hz ringing on its
    armature, plant_description.Bush.armature), sampling every physics step: the means of the
    bush deflections, of the sole loads (normal forces) and of the F/T readings, and the
    deflections at both ends (their change over the window gives the damper's mean force)."""
    n = plant._substeps(duration)
    q0 = np.concatenate([plant.bush_deflection()[s] for s in "RL"])
    qs, loads, fts, vz = [], [], [], []
    v0 = plant.ground_truth().com_vel
    for _ in range(n):
        plant.step(plant.q_ref, duration=plant.physics_dt)
        gt = plant.ground_truth()
        qs.append(np.concatenate([gt.bush[s] for s in "RL"]))
        loads.append([gt.foot_load[s] for s in "RL"])
        r = plant.read_sensors()
        fts.append(np.concatenate([r.ft_R, r.ft_L]))
    dv = plant.ground_truth().com_vel - v0
    return dict(q=np.mean(qs, axis=0), dq=qs[-1] - q0, load=np.mean(loads, axis=0),
                ft=np.mean(fts, axis=0), T=n * plant.physics_dt, dv=dv)


def _check_vertical_bush(plant):
    bush = plant.description.bush
    K, C = bush.vertical_stiffness, bush.vertical_damping
    defl = plant.bush_deflection()
    for side in "RL":
        # The joint coordinate is the plate's geometric displacement along the sensor's z
        # (up: compressed), the roll and pitch hinges at the same origin. Link poses are
        # single precision: 1e-7 m.
        offset, R_rel = _plate_in_sensor_frame(plant, side)
        np.testing.assert_allclose(offset, [0.0, 0.0, defl[side][0]], atol=2e-7)
    w = _window(plant)
    Mg = plant.mass * G
    for i, side in enumerate("RL"):
        z = w["q"][3 * i]
        # The bush carries the ground's load less the weight of what hangs below it (the
        # plate and the hinge links, not the sensor link above the prismatic joint); its
        # damper the mean C dz/dt over the window. The normal forces PyBullet reports are
        # exact (see test_plant_ft_signs); what is left is the plate's vertical inertia,
        # whose mean over the window is m (change of velocity) / T: nil at rest.
        carried = w["load"][i] - links_below_mass(plant, side) * G
        damper = C * w["dq"][3 * i] / w["T"]
        assert K * z + damper == pytest.approx(carried, rel=1e-3)
        # Half the robot's weight per foot: the load split of standing symmetric (the CoM
        # is about 1 mm off the feet's mid-line, 0.175 m apart: 1.3 %) and the 0.42 kg that
        # the bush does not carry (2 %) within 5 %.
        assert z == pytest.approx(Mg / (2 * K), rel=0.05)
    # Together the bushes carry the robot's weight less both plates, whatever the split: to
    # the robot's vertical momentum change over the window.
    hanging = sum(links_below_mass(plant, s) for s in "RL")
    total = K * (w["q"][0] + w["q"][3])
    tol = plant.mass * abs(w["dv"][2]) / w["T"] + 1e-3 * Mg
    assert abs(total - (plant.mass - hanging) * G) < tol


def links_below_mass(plant, side):
    """Mass below the bush's prismatic joint: the F/T sensor link's subtree less itself."""
    ft = plant._ft_link_idx[side]
    return sum(p.getDynamicsInfo(plant.robot, k, physicsClientId=plant.cid)[0]
               for k in links_below(plant, ft) if k != ft)


def test_bush_carries_the_weight_at_its_vertical_stiffness(standing):
    assert standing.description.bush.vertical_stiffness == 5e5
    _check_vertical_bush(standing)


def test_bush_scale_scales_the_deflection():
    """A bush half as stiff (`plant_description(profile, bush_scale)`) deflects twice as far:
    the plant applies the scaled stiffness."""
    d = plant_description("compliant", bush_scale=0.5)
    assert d.bush.vertical_stiffness == 2.5e5 and d.bush.roll_stiffness == 5e3
    assert d.bush.vertical_damping == plant_description().bush.vertical_damping
    with Plant(description=d) as plant:
        plant.stand(settle=1.0)
        _check_vertical_bush(plant)


def _explicit_plate(bush, m, dt, steps):
    """|x| after `steps` semi-implicit Euler steps (v += dt (-K x - C v) / m; x += dt v) of the
    plate on the vertical spring, from x = 1 um at rest: the update of the explicit bush."""
    K, C = bush.vertical_stiffness, bush.vertical_damping
    x, v = 1e-6, 0.0
    for _ in range(steps):
        v += dt * (-K * x - C * v) / m
        x += dt * v
    return abs(x)


@pytest.mark.parametrize("scale", [1.0, 2.0, 3.0, 5.0])
def test_explicit_decay_is_the_growth_rate_of_the_plate(scale):
    """Bush.explicit_decay is the factor by which the explicit update shrinks (below 1) or
    grows (above 1) the unloaded plate's motion per step: over 200 steps the iterated update
    changes |x| by decay^200 up to the eigenvectors' mixing (a factor of order 1, so the
    per-step rate agrees to 2 % after the 200th root). Stiffer than about 2.2x the default, a
    1 ms step diverges; stable_dt halves it there."""
    bush = plant_description("compliant", bush_scale=scale).bush
    m, dt, n = 0.42, 1e-3, 200
    rate = (_explicit_plate(bush, m, dt, n) / 1e-6) ** (1 / n)
    decay = bush.explicit_decay(dt, m)
    assert rate == pytest.approx(decay, rel=0.02)
    assert (decay < 1) == (scale <= 2.0)
    safe = bush.stable_dt(m, dt)
    assert safe == (dt if scale <= 2.0 else dt / 2)
    assert bush.explicit_decay(safe, m) <= 0.9


def test_a_bush_too_stiff_for_the_physics_step_is_refused_and_a_shorter_step_holds_it():
    """Five times the default stiffness: at 1 ms the plant refuses (the foot flew apart when it
    lifted: the first step of the sensitivity table's x5 runs), naming the step that works; at
    that 0.5 ms step the robot stands on the stiffer bush, which compresses a fifth as far."""
    d = plant_description("compliant", bush_scale=5.0)
    with pytest.raises(ValueError, match=r"physics step of at most 0.0005 s"):
        Plant(description=d)
    with Plant(description=d, physics_dt=5e-4) as plant:
        plant.stand(settle=1.0)
        _check_vertical_bush(plant)


def test_each_sole_touches_at_the_grid_of_spheres(standing):
    """On flat ground each sole plate touches at every sphere of its grid (at least 4
    points), spanning the sole polygon: corners included."""
    sole = standing.description.sole
    assert sole.shape == "spheres" and sole.points >= 4
    gt = standing.ground_truth()
    xyz, size = standing._sole_box["R"]
    for side in "RL":
        assert 4 <= gt.foot_points[side] == sole.points
        pts = [cp for cp in p.getContactPoints(bodyA=standing.robot,
                                               linkIndexA=standing._contact_idx[side],
                                               physicsClientId=standing.cid) if cp[9] > 0]
        assert len(pts) == sole.points
        # Contact points in the plate's frame: the bottoms of the spheres, on the sole
        # polygon's rectangle, its corners among them (the penetration, 3e-5 m, aside).
        p_pl, R_pl = link_frame(standing, standing._contact_idx[side])
        local = np.array([R_pl.T @ (np.array(cp[5]) - p_pl) for cp in pts])
        xyz, size = standing._sole_box[side]
        lo, hi = xyz[:2] - size[:2] / 2, xyz[:2] + size[:2] / 2
        np.testing.assert_allclose(local[:, :2].min(axis=0), lo, atol=1e-4)
        np.testing.assert_allclose(local[:, :2].max(axis=0), hi, atol=1e-4)
        assert np.abs(local[:, 2] - (xyz[2] - size[2] / 2)).max() < 1e-4
        # Every point carries load: none is a mere touch.
        fn = np.array([cp[9] for cp in pts])
        assert fn.min() > 0.1 * fn.mean()


def test_bush_roll_and_pitch_deflect_by_the_ankle_torque_over_K():
    """Leaning forward and sideways, each bush turns by the moment it transmits over its
    stiffness. The hinges are at the F/T origin, so that moment is the F/T reading's (the
    hinge links weigh nothing about it; what the plate weighs is in both)."""
    with Plant() as plant:
        names = plant.joint_names
        q = plant.stand(settle=1.0)
        q1 = leaned(q, names)
        n = 200
        for k in range(1, n + 1):  # a 1 s minimum-jerk ramp
            s = k / n
            plant.step(q + (q1 - q) * s ** 3 * (10 - 15 * s + 6 * s * s))
        plant.hold(0.5)
        w = _window(plant)
    bush = plant.description.bush
    K = np.array([bush.roll_stiffness, bush.pitch_stiffness])
    C = np.array([bush.roll_damping, bush.pitch_damping])
    for i, side in enumerate("RL"):
        angles = w["q"][3 * i + 1:3 * i + 3]
        moment = w["ft"][6 * i + 3:6 * i + 5]            # (mx, my), sensor frame
        damper = C * w["dq"][3 * i + 1:3 * i + 3] / w["T"]
        assert np.abs(moment).max() > 5.0 and np.abs(moment).min() > 0.5  # N.m: a real lean
        # tau = K q + C dq/dt (a positive ground moment turns the plate positively), to 1 %
        # of the larger moment: the pitch hinge turns with the roll one (1e-3 rad) and the
        # plate's armature rings.
        tol = 1e-2 * np.abs(moment).max()
        np.testing.assert_allclose(K * angles + damper, moment, atol=tol)
        # (assert_allclose takes a scalar atol only: per axis, tol over that axis's K.)
        assert np.all(np.abs(angles - moment / K) <= 2 * tol / K), (angles, moment / K)


def test_payload_adds_its_weight_to_the_measured_vertical_force():
    payload = Payload("CHEST_Y_LINK", 5.0, offset=(0.02, 0.0, 0.1))
    with Plant(payloads=[payload]) as plant:
        assert plant.mass == pytest.approx(MODEL_MASS + 5.0, rel=1e-12)
        assert len(plant.plant_model.payload_links) == 1
        link = plant.link_index[plant.plant_model.payload_links[0]]
        assert p.getDynamicsInfo(plant.robot, link, physicsClientId=plant.cid)[0] == 5.0
        # Fixed to the chest at its offset from the chest's centre of mass.
        chest = plant.link_index["CHEST_Y_LINK"]
        c_chest = np.array(p.getLinkState(plant.robot, chest, physicsClientId=plant.cid)[0])
        _, R_chest = link_frame(plant, chest)
        c_pay = np.array(p.getLinkState(plant.robot, link, physicsClientId=plant.cid)[0])
        np.testing.assert_allclose(R_chest.T @ (c_pay - c_chest), payload.offset, atol=1e-6)
        plant.stand(settle=1.5)
        assert not plant.fallen()
        w = _window(plant)
        # Both sensors' vertical force (world) plus the weight below them is the whole
        # weight, payload included, to the robot's vertical momentum change over the window.
        vertical = 0.0
        for side, ft in (("R", w["ft"][:6]), ("L", w["ft"][6:])):
            _, R = link_frame(plant, plant._ft_link_idx[side])
            vertical += (R @ ft[:3])[2]
        measured = vertical + sum(plant.mass_below_ft.values()) * G
        tol = plant.mass * abs(w["dv"][2]) / w["T"] + 0.05
        assert abs(measured - plant.mass * G) < tol
        assert measured - MODEL_MASS * G == pytest.approx(5.0 * G, abs=tol)


def test_rigid_profile_has_no_bush():
    d = plant_description("rigid")
    assert d.bush is None and d.sole.shape == "box"
    with pytest.raises(ValueError):
        plant_description("rigid", bush_scale=2.0)
    with pytest.raises(ValueError):
        plant_description("soft")
    with Plant(description="rigid") as plant:
        assert plant.bush is None
        assert plant.plant_model.bush_joints == {}
        joints = [p.getJointInfo(plant.robot, j, physicsClientId=plant.cid)[1].decode()
                  for j in range(p.getNumJoints(plant.robot, physicsClientId=plant.cid))]
        assert not [j for j in joints if "BUSH" in j]
        # The sole link touches the ground itself: the F/T sensor is right above it, and
        # only the sole link hangs below the sensor.
        assert plant._contact_idx == plant._ft_link_idx
        for side in "RL":
            link = plant._ft_link_idx[side]
            assert links_below(plant, link) == [link]
            assert plant.mass_below_ft[side] == p.getDynamicsInfo(
                plant.robot, link, physicsClientId=plant.cid)[0]
        assert plant.mass == pytest.approx(MODEL_MASS, rel=1e-12)
        plant.stand(settle=1.0)
        gt = plant.ground_truth()
        for side in "RL":
            assert np.all(np.isnan(plant.bush_deflection()[side]))
            assert np.all(np.isnan(gt.bush[side]))
            assert gt.foot_points[side] == 4
            # No deflection: the sensor frame is the sole, sunk only by the contact springs
            # (load over four corners, plus at most the 1e-5 m contact slop); the rigid sole
            # pitches by about 1.6 mrad (placement.stand), which over the sole origin's offset
            # from the box centre moves the origin's sink by up to a few 1e-5 m.
            sink = gt.foot_load[side] / (4 * plant.contact_stiffness)
            pos, _ = link_frame(plant, plant._ft_link_idx[side])
            assert -1.5 * sink - 1e-5 < pos[2] < -0.5 * sink
