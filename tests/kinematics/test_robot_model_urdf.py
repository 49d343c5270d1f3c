"""The parsed model file against PyBullet's parser of the same file, and the derived figures."""
import re

import numpy as np
import pytest

from robot_model.urdf_model import parse_urdf

# Parsed figures are the file's decimal numbers as doubles in both parsers; the derived figures
# add a few roundings of numbers below 1 m.
EXACT = 1e-12


def test_joint_order_is_the_file_order_grouped_as_documented(model, pybullet_kinematics):
    assert model.nj == 42
    assert list(model.joint_names) == [name for name, _ in pybullet_kinematics.revolute]
    # docs/controller.md §1: right leg, left leg, chest, neck, face, right arm, left arm.
    assert model.joint_names[0:6] == ("R_HIP_Y", "R_HIP_R", "R_HIP_P", "R_KNEE_P", "R_ANKLE_P",
                                      "R_ANKLE_R")
    assert model.joint_names[6:12] == tuple("L" + name[1:] for name in model.joint_names[0:6])
    assert model.joint_names[12:15] == ("CHEST_P", "CHEST_R", "CHEST_Y")
    assert model.joint_names[15:18] == ("NECK_Y", "NECK_R", "NECK_P")
    arms = model.joint_names[26:42]
    assert [name[:2] for name in arms] == ["R_"] * 8 + ["L_"] * 8


def test_joint_index_inverts_the_order(model):
    for i, name in enumerate(model.joint_names):
        assert model.joint_index(name) == i
    with pytest.raises(KeyError):
        model.joint_index("R_ANKLE_FT")  # a fixed joint has no place in the joint vector


def test_limits_agree_with_pybullet(model, pybullet_kinematics):
    for name, j in pybullet_kinematics.revolute:
        info = pybullet_kinematics.info[j]
        joint = model.joints[name]
        assert (joint.lower, joint.upper, joint.effort, joint.velocity) == \
            (info[8], info[9], info[10], info[11])
    assert np.all(model.lower < model.upper)


def test_total_mass_agrees_with_pybullet(model, pybullet_kinematics):
    assert len(pybullet_kinematics.masses) == len(model.links)
    assert model.mass == pytest.approx(sum(pybullet_kinematics.masses), rel=EXACT, abs=0)


def test_sole_polygon_agrees_with_pybullet_collision_box(model, pybullet_kinematics):
    import pybullet

    pb = pybullet_kinematics
    for link, mirror in (("L_SOLE_LINK", 1.0), ("R_SOLE_LINK", -1.0)):
        j = pb.link_index[link]
        (shape,) = pybullet.getCollisionShapeData(pb.body, j, physicsClientId=pb.client)
        assert shape[2] == pybullet.GEOM_BOX
        size = np.array(shape[3])
        # The shape pose is given in the link's inertial frame.
        dynamics = pybullet.getDynamicsInfo(pb.body, j, physicsClientId=pb.client)
        inertial_R = pb.rotation(dynamics[4])
        centre = np.array(dynamics[3]) + inertial_R @ np.array(shape[5])
        y_outer = mirror * centre[1] + size[1] / 2  # the right sole's outer edge is at -y
        y_inner = size[1] / 2 - mirror * centre[1]
        got = model.sole
        assert got.x_min == pytest.approx(centre[0] - size[0] / 2, abs=EXACT)
        assert got.x_max == pytest.approx(centre[0] + size[0] / 2, abs=EXACT)
        assert got.y_inner == pytest.approx(y_inner, abs=EXACT)
        assert got.y_outer == pytest.approx(y_outer, abs=EXACT)
    assert model.sole.x_min < 0 < model.sole.x_max  # the sole origin is on the sole
    assert model.sole.y_inner > 0 and model.sole.y_outer > 0


def test_hip_distance_and_pelvis_height_agree_with_pybullet(model, pybullet_kinematics):
    pb = pybullet_kinematics
    pb.pose(np.zeros(3), np.zeros(3), np.zeros(model.nj), model.joint_index)
    hip_r, _ = pb.link_frame("R_HIP_Y_LINK")
    hip_l, _ = pb.link_frame("L_HIP_Y_LINK")
    sole_r, _ = pb.link_frame("R_SOLE_LINK")
    sole_l, _ = pb.link_frame("L_SOLE_LINK")
    assert model.hip_distance == pytest.approx(abs(hip_l[1] - hip_r[1]), abs=EXACT)
    assert model.pelvis_height == pytest.approx(-sole_r[2], abs=EXACT)
    assert model.pelvis_height == pytest.approx(-sole_l[2], abs=EXACT)


def test_parser_refuses_what_it_cannot_represent(tmp_path, model):
    from robot_model import URDF_PATH

    text = URDF_PATH.read_text()
    rotated_inertial = re.sub(r'(<inertial>\s*<origin xyz="[^"]*") rpy="0 0 0"', r'\1 rpy="0.1 0 0"',
                              text, count=1)
    assert rotated_inertial != text
    path = tmp_path / "rotated.urdf"
    path.write_text(rotated_inertial)
    with pytest.raises(ValueError, match="rotated inertial"):
        parse_urdf(path)
    prismatic = text.replace('<joint name="R_HIP_Y" type="revolute">',
                             '<joint name="R_HIP_Y" type="prismatic">', 1)
    path.write_text(prismatic)
    with pytest.raises(ValueError, match="not supported"):
        parse_urdf(path)
