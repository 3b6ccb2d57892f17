"""The shipped KUKA LWR 4+ model (models/lwr4plus.urdf) and its loader drake_admittance.robot."""

from __future__ import annotations

import logging
import os
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from pydrake.geometry import Role, SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, RevoluteJoint
from pydrake.systems.framework import DiagramBuilder

from drake_admittance import robot

REPO = pathlib.Path(__file__).resolve().parents[1]

# Link masses near the CAD export (kuka-isir rtt_lwr), kg; the handle is ours.
EXPECTED_MASS_KG = {
    "lwr_base_link": 1.21,
    "lwr_link_1": 2.30,
    "lwr_link_2": 2.30,
    "lwr_link_3": 2.30,
    "lwr_link_4": 2.30,
    "lwr_link_5": 1.60,
    "lwr_link_6": 1.49,
    "lwr_link_7": 0.11,
    "lwr_handle": 0.30,
    "handle_E": 0.0,
}
# Joint origins along +z at q = 0: base->A1, A1->A2, ..., A6->A7 (the flange face), m.
JOINT_OFFSETS_M = [0.11, 0.2005, 0.20, 0.20, 0.20, 0.19, 0.078]
JOINT_AXES = [(0, 0, 1), (0, -1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1), (0, -1, 0), (0, 0, 1)]
POS_LIMIT_DEG = [170, 120, 170, 120, 170, 120, 170]
VEL_LIMIT_DEG_S = [110, 110, 128, 128, 204, 184, 184]
EFFORT_LIMIT_NM = [176, 176, 100, 100, 100, 38, 38]
E_BEYOND_FLANGE_M = 0.10


def _plant_with_arm(time_step=0.0):
    plant = MultibodyPlant(time_step)
    instance = robot.AddLwr4Plus(plant)
    plant.Finalize()
    return plant, instance


@pytest.fixture(scope="module")
def arm():
    plant, instance = _plant_with_arm()
    return plant, instance, plant.CreateDefaultContext()


def _arm_bodies(plant, instance):
    return [plant.get_body(i) for i in plant.GetBodyIndices(instance)]


def _joint_origin_in_world(plant, context, i):
    """p_WJi: origin of joint i's child frame (link i), m."""
    return plant.GetFrameByName(f"lwr_link_{i}").CalcPoseInWorld(context).translation()


# ---------------------------------------------------------------- files and package


def test_models_dir_holds_urdf_and_package_xml():
    d = robot.models_dir()
    assert d.is_dir()
    assert (d / "lwr4plus.urdf").is_file()
    assert (d / "package.xml").is_file()
    assert robot.lwr_urdf_path() == d / "lwr4plus.urdf"
    name = ET.parse(d / "package.xml").getroot().findtext("name")
    assert name == robot.MODEL_PACKAGE == "drake_admittance_models"
    assert robot.LWR_URDF_URL == "package://drake_admittance_models/lwr4plus.urdf"


def test_package_url_resolves_with_the_registered_package():
    plant = MultibodyPlant(0.0)  # keep a reference: Parser does not keep its plant alive
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(robot.models_dir() / "package.xml"))
    resolved = pathlib.Path(parser.package_map().ResolveUrl(robot.LWR_URDF_URL))
    assert resolved.resolve() == robot.lwr_urdf_path().resolve()


def test_model_references_no_files_so_nothing_is_fetched():
    # All geometry is primitive: the URDF names no mesh or other package, so loading it
    # never needs Drake's remote packages (the network is not available here).
    text = robot.lwr_urdf_path().read_text()
    for scheme in ("package://", "model://", "file://", "http", "<mesh"):
        assert scheme not in text


# ---------------------------------------------------------------- parsing is clean


def test_urdf_parses_strictly_with_no_drake_warning(caplog):
    # Strict parsing turns every parser warning (invalid inertia, ignored tags, ...) into an
    # error; the log capture catches anything Drake still only logs.
    plant = MultibodyPlant(0.001)
    parser = Parser(plant)
    parser.SetStrictParsing()
    with caplog.at_level(logging.WARNING, logger="drake"):
        robot.AddLwr4Plus(plant, parser=parser)
        plant.Finalize()
    drake_warnings = [r for r in caplog.records if r.name.startswith("drake")]
    assert drake_warnings == []


def test_warning_capture_would_see_an_invalid_inertia(caplog):
    # The check above is only worth something if a bad inertia does produce a record.
    bad = (
        '<robot name="bad"><link name="b"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>'
        "</inertial></link></robot>"
    )
    lenient_plant, strict_plant = MultibodyPlant(0.0), MultibodyPlant(0.0)
    with caplog.at_level(logging.WARNING, logger="drake"):
        Parser(lenient_plant).AddModels(file_contents=bad, file_type="urdf")
    assert any("triangle inequality" in r.getMessage() for r in caplog.records)
    strict = Parser(strict_plant)
    strict.SetStrictParsing()
    with pytest.raises(RuntimeError, match="triangle inequality"):
        strict.AddModels(file_contents=bad, file_type="urdf")


def test_inertias_are_the_files_numbers_and_physically_valid(arm):
    # Drake replaces an invalid URDF inertia by a made-up valid one (with a warning), so a
    # parsed body being valid proves nothing by itself: compare with the file's numbers too.
    plant, instance, _ = arm
    links = {
        link.get("name"): link.find("inertial")
        for link in ET.parse(robot.lwr_urdf_path()).getroot().iter("link")
    }
    for body in _arm_bodies(plant, instance):
        M_BBo_B = body.default_spatial_inertia()
        assert M_BBo_B.IsPhysicallyValid(), body.name()
        inertial = links[body.name()]
        if inertial is None:
            assert body.name() == robot.EE_FRAME_NAME
            assert body.default_mass() == 0.0
            continue
        mass = float(inertial.find("mass").get("value"))
        p_BoBcm = np.array([float(x) for x in inertial.find("origin").get("xyz").split()])
        inertia = inertial.find("inertia").attrib
        I_file = np.array(
            [
                [float(inertia["ixx"]), float(inertia["ixy"]), float(inertia["ixz"])],
                [float(inertia["ixy"]), float(inertia["iyy"]), float(inertia["iyz"])],
                [float(inertia["ixz"]), float(inertia["iyz"]), float(inertia["izz"])],
            ]
        )
        assert M_BBo_B.get_mass() == pytest.approx(mass, rel=1e-12), body.name()
        np.testing.assert_allclose(M_BBo_B.get_com(), p_BoBcm, atol=1e-12, err_msg=body.name())
        I_BBcm = M_BBo_B.Shift(p_BoBcm).CalcRotationalInertia()
        np.testing.assert_allclose(
            I_BBcm.CopyToFullMatrix3(), I_file, rtol=1e-9, atol=1e-12, err_msg=body.name()
        )
        assert I_BBcm.CouldBePhysicallyValid(), body.name()
        moments = np.sort(I_BBcm.CalcPrincipalMomentsOfInertia())
        assert moments[0] > 0.0, body.name()
        assert moments[0] + moments[1] >= moments[2], body.name()  # triangle inequality
        # Centre of mass on the link axis.
        assert np.allclose(p_BoBcm[:2], 0.0), body.name()


def test_masses_near_cad(arm):
    plant, instance, context = arm
    for name, mass in EXPECTED_MASS_KG.items():
        assert plant.GetBodyByName(name, instance).default_mass() == pytest.approx(
            mass, abs=0.05
        ), name
    assert plant.CalcTotalMass(context, [instance]) == pytest.approx(
        sum(EXPECTED_MASS_KG.values()), abs=0.2
    )


def test_centres_of_mass_of_the_long_links_lie_0p07_to_0p12_m_from_the_joint(arm):
    plant, instance, _ = arm
    for i in range(1, 6):
        com = plant.GetBodyByName(f"lwr_link_{i}", instance).default_com()
        assert 0.07 <= com[2] <= 0.12, i


# ---------------------------------------------------------------- joints and actuators


def test_seven_revolute_joints_with_axes_and_limits(arm):
    plant, instance, _ = arm
    assert plant.num_positions() == 7 and plant.num_velocities() == 7
    revolute = [plant.get_joint(j) for j in plant.GetJointIndices(instance)]
    revolute = [j for j in revolute if j.num_positions() == 1]
    assert [j.name() for j in revolute] == list(robot.JOINT_NAMES)
    for k, joint in enumerate(revolute):
        assert isinstance(joint, RevoluteJoint)
        assert joint.position_start() == k and joint.velocity_start() == k
        np.testing.assert_allclose(joint.revolute_axis(), JOINT_AXES[k], atol=1e-15)
        lim = np.deg2rad(POS_LIMIT_DEG[k])
        assert joint.position_lower_limits()[0] == pytest.approx(-lim, abs=1e-9)
        assert joint.position_upper_limits()[0] == pytest.approx(lim, abs=1e-9)
        vlim = np.deg2rad(VEL_LIMIT_DEG_S[k])
        assert joint.velocity_lower_limits()[0] == pytest.approx(-vlim, abs=1e-9)
        assert joint.velocity_upper_limits()[0] == pytest.approx(vlim, abs=1e-9)
        assert joint.default_damping() == pytest.approx(robot.JOINT_DAMPING_NMS_PER_RAD[k])
        assert 0.0 < joint.default_damping() <= 1.0  # explicit, nonzero, small
    np.testing.assert_allclose(robot.Q_LIMIT_RAD, np.deg2rad(POS_LIMIT_DEG))
    np.testing.assert_allclose(robot.QDOT_LIMIT_RAD_S, np.deg2rad(VEL_LIMIT_DEG_S))
    np.testing.assert_allclose(robot.TAU_LIMIT_NM, EFFORT_LIMIT_NM)
    np.testing.assert_allclose(plant.GetPositionUpperLimits(), robot.Q_LIMIT_RAD, atol=1e-9)
    np.testing.assert_allclose(plant.GetVelocityUpperLimits(), robot.QDOT_LIMIT_RAD_S, atol=1e-9)
    np.testing.assert_allclose(plant.GetEffortUpperLimits(), robot.TAU_LIMIT_NM)


def test_seven_actuators_in_joint_order_with_effort_limits(arm):
    plant, instance, _ = arm
    assert plant.num_actuators() == 7
    actuators = [plant.get_joint_actuator(a) for a in plant.GetJointActuatorIndices(instance)]
    assert [a.joint().name() for a in actuators] == list(robot.JOINT_NAMES)
    for k, actuator in enumerate(actuators):
        assert actuator.name() == f"lwr_motor_{k + 1}"
        assert actuator.input_start() == k
        assert actuator.effort_limit() == pytest.approx(EFFORT_LIMIT_NM[k])
        assert actuator.default_gear_ratio() == 1.0
        assert actuator.default_rotor_inertia() == 0.0
    # u = B^T-ordered as v: the actuation matrix is the identity.
    np.testing.assert_array_equal(plant.MakeActuationMatrix(), np.eye(7))


# ---------------------------------------------------------------- kinematics


def test_straight_up_at_zero_with_the_public_offsets(arm):
    plant, _, context = arm
    plant.SetPositions(context, np.zeros(7))
    z = 0.0
    for i in range(1, 8):
        z += JOINT_OFFSETS_M[i - 1]
        np.testing.assert_allclose(_joint_origin_in_world(plant, context, i), [0, 0, z], atol=1e-12)
    flange = plant.GetFrameByName(robot.FLANGE_FRAME_NAME).CalcPoseInWorld(context)
    assert flange.translation()[2] == pytest.approx(1.1785, abs=1e-12)
    X_WE = plant.GetFrameByName(robot.EE_FRAME_NAME).CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WE.translation(), [0, 0, 1.1785 + E_BEYOND_FLANGE_M], atol=1e-12)
    np.testing.assert_allclose(X_WE.rotation().matrix(), np.eye(3), atol=1e-15)
    X_WB = plant.GetFrameByName(robot.BASE_FRAME_NAME).CalcPoseInWorld(context)
    assert X_WB.IsExactlyIdentity()


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_dh_distances_hold_in_any_configuration(arm, seed):
    # Standard DH with all a = 0: d1 = 0.3105 (base plate -> shoulder A2), d3 = 0.40
    # (shoulder -> elbow A4), d5 = 0.39 (elbow -> wrist A6), d7 = 0.078 (wrist -> flange).
    plant, _, context = arm
    q = np.random.default_rng(seed).uniform(-robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD)
    plant.SetPositions(context, q)
    base = np.zeros(3)
    shoulder, elbow, wrist, flange = (
        _joint_origin_in_world(plant, context, i) for i in (2, 4, 6, 7)
    )
    assert np.linalg.norm(shoulder - base) == pytest.approx(0.3105, abs=1e-12)
    assert np.linalg.norm(elbow - shoulder) == pytest.approx(0.40, abs=1e-12)
    assert np.linalg.norm(wrist - elbow) == pytest.approx(0.39, abs=1e-12)
    assert np.linalg.norm(flange - wrist) == pytest.approx(0.078, abs=1e-12)
    E = plant.GetFrameByName(robot.EE_FRAME_NAME).CalcPoseInWorld(context).translation()
    assert np.linalg.norm(E - flange) == pytest.approx(E_BEYOND_FLANGE_M, abs=1e-12)


def test_handle_is_welded_at_the_flange(arm):
    plant, instance, _ = arm
    joint = plant.GetJointByName("lwr_handle_joint", instance)
    assert joint.type_name() == "weld"
    assert joint.parent_body().name() == robot.FLANGE_FRAME_NAME
    assert joint.child_body().name() == robot.HANDLE_BODY_NAME
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    assert E.body().name() == robot.EE_FRAME_NAME


# ---------------------------------------------------------------- home configuration

# Smallest singular value that Q_HOME's 6x7 Jacobian must exceed. With sigma_min(J) >= s,
# every end-effector twist of norm 0.25 (m/s, rad/s; ISO 10218-1's reduced speed for
# collaboration) needs a joint velocity of 2-norm <= 0.25 / s; s = 0.25 / 1.92 (the slowest
# joint's limit, 110 deg/s) keeps that within every joint's velocity limit.
SIGMA_MIN_REQUIRED = 0.25 / np.deg2rad(110.0)  # = 0.130


def test_home_is_inside_the_joint_limits_with_margin():
    assert robot.Q_HOME.shape == (7,)
    margin = robot.Q_LIMIT_RAD - np.abs(robot.Q_HOME)
    assert margin.min() > np.deg2rad(30.0)


def test_home_pose_is_in_front_with_the_handle_pointing_down(arm):
    plant, _, context = arm
    plant.SetPositions(context, robot.Q_HOME)
    X_WE = plant.GetFrameByName(robot.EE_FRAME_NAME).CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WE.translation(), [0.5464, 0.0, 0.3212], atol=1e-4)
    np.testing.assert_allclose(X_WE.rotation().matrix(), np.diag([-1.0, 1.0, -1.0]), atol=1e-12)


def test_home_jacobian_is_well_conditioned(arm):
    plant, _, context = arm
    plant.SetPositions(context, robot.Q_HOME)
    W = plant.world_frame()
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    J_WE = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, E, np.zeros(3), W, W)
    assert J_WE.shape == (6, 7)
    sigma = np.linalg.svd(J_WE, compute_uv=False)
    assert sigma[-1] > SIGMA_MIN_REQUIRED
    assert sigma[-1] == pytest.approx(0.212, abs=2e-3)  # the documented value
    assert np.linalg.svd(J_WE[3:], compute_uv=False)[-1] > 0.3  # m/rad, translation
    # Far from the straight-up singularity, where sigma_min is 0.
    plant.SetPositions(context, np.zeros(7))
    J0 = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, E, np.zeros(3), W, W)
    assert np.linalg.svd(J0, compute_uv=False)[-1] < 1e-9


# ---------------------------------------------------------------- loader API


def test_add_with_scene_graph_registers_visuals_only():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.001)
    assert isinstance(scene_graph, SceneGraph)
    instance = robot.AddLwr4Plus(plant)
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    visuals = inspector.GetAllGeometryIds(Role.kIllustration)
    assert len(visuals) >= 9
    assert inspector.GetAllGeometryIds(Role.kProximity) == []
    assert plant.num_actuated_dofs(instance) == 7
    builder.Build()


def test_add_reuses_a_parser_that_already_knows_the_package():
    plant = MultibodyPlant(0.0)
    parser = Parser(plant, "left")
    parser.package_map().Add(robot.MODEL_PACKAGE, str(robot.models_dir()))
    instance = robot.AddLwr4Plus(plant, parser=parser)
    assert plant.GetModelInstanceName(instance) == "left::lwr4plus"


def test_add_without_weld_leaves_a_floating_base():
    plant = MultibodyPlant(0.0)
    robot.AddLwr4Plus(plant, weld_base=False)
    plant.Finalize()
    assert plant.num_positions() == 7 + 7  # quaternion + position of the free base


def test_make_plant_is_finalized_and_discrete():
    plant = robot.MakeLwr4PlusPlant(1e-3)
    assert plant.is_finalized()
    assert plant.time_step() == 1e-3
    assert plant.num_positions() == 7 and plant.num_actuators() == 7
    assert robot.MakeLwr4PlusPlant(0.0).time_step() == 0.0
    with pytest.raises(ValueError, match="time_step"):
        robot.MakeLwr4PlusPlant(-1.0)


def test_gravity_torque_at_home_is_within_the_effort_limits(arm):
    plant, _, context = arm
    plant.SetPositions(context, robot.Q_HOME)
    tau_g = plant.CalcGravityGeneralizedForces(context)
    assert np.all(np.abs(tau_g) < 0.5 * robot.TAU_LIMIT_NM)


# ---------------------------------------------------------------- non-editable install


def _copy_source_tree(dst):
    ignore = shutil.ignore_patterns(
        ".git",
        ".venv",
        "build",
        "dist",
        "*.egg-info",
        "__pycache__",
        ".pytest_cache",
        ".ruff_cache",
        ".hypothesis",
        ".benchmarks",
        "runs",
        "notebooks",
        "benchmarks",
    )
    shutil.copytree(REPO, dst, ignore=ignore)


@pytest.mark.slow
def test_wheel_ships_the_model_and_a_wheel_install_finds_it(tmp_path):
    src = tmp_path / "src_copy"  # build from a copy: leave the work tree's build/ alone
    _copy_source_tree(src)
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", ".", "--no-deps", "-w", str(wheels)],
        cwd=src,
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    (wheel,) = wheels.glob("drake_admittance-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "drake_admittance/models/lwr4plus.urdf" in names
    assert "drake_admittance/models/package.xml" in names
    assert "drake_admittance/robot.py" in names

    # A pure wheel unpacked on sys.path is a regular (non-editable) install.
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = (
        "import pathlib, drake_admittance.robot as r\n"
        "p = r.MakeLwr4PlusPlant(1e-3)\n"
        "print(pathlib.Path(r.__file__).resolve().parent)\n"
        "print(r.models_dir().resolve())\n"
        "print(p.num_actuators())\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    ).stdout.split()
    package_dir, models, n_actuators = pathlib.Path(out[0]), pathlib.Path(out[1]), out[2]
    assert package_dir == (site / "drake_admittance").resolve()
    assert models == (site / "drake_admittance" / "models").resolve()
    assert n_actuators == "7"
