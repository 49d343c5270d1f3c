"""The whole controller tick (docs/controller.md §2), from the blocks of this package.

    ctrl = ReferenceController({"enable.chest": False})      # parameter overrides
    out = ctrl.tick(inputs)          # inputs: {FMU input name: value}; missing names hold
    table_out = run(table_in, params)

Names are those of modelDescription/variables.csv (the single source: parameter defaults and
input start values are read from it; ``@model:<figure>`` from ``robot_model.load_model()``,
``@minus_omega_c`` = -sqrt(g / z_c) of the default g and z_c). ``{JOINT}`` rows expand over the
42 joints of the model file.

Tick 0 is the first call of ``tick`` (the FMU runs it in fmi2ExitInitializationMode); tick k the
(k+1)-th. A non-finite real input is rejected like the FMU's fmi2SetReal does: the last good
value (initially the start value) is kept and status bit 32 is set by every tick of that
communication step (`end_step()` closes a step; `run()` calls it after each row).
"""
import csv
import math
from pathlib import Path

import numpy as np

from .attitude_estimator import AttitudeEstimator
from .chest_posture import ChestPosture
from .foot_force_difference import FootForceDifference
from .foot_torque_damping import FootDampingGains, FootTorqueDamping
from .ground_frame import DS, NONE, SS_L, SS_R, ground_frame_from_soles, support_phase
from .ground_tilt import GroundTilt, normal_roll_pitch
from .imu_calibration import (ImuCalibration, gravity_in_pelvis, pelvis_attitude_from_soles,
                              soles_from_pelvis)
from .landing_height import LandingGains, LandingHeight
from .lipm_tracking import (LipmGains, bounded_correction, preliminary_zmp, third_pole,
                            tracking_zmp)
from .measurement import ComVelocity, measured_zmp
from .pattern_acceleration import PatternAcceleration, compensate as compensate_acceleration
from .posture_start import posture_start_offsets
from .rotation import R_rpy, Rz, rpy
from .whole_body_ik import BodyFrames, kinematics, whole_body_ik
from .zmp_distributor import SolePolygon, zmp_distribute

VARIABLES_CSV = Path(__file__).resolve().parents[2] / "modelDescription" / "variables.csv"

STATUS_ACC_BIAS_REJECTED = 8
STATUS_ZMP_NOT_MEASURABLE = 16
STATUS_INPUT_REJECTED = 32
STATUS_IMU_CALIBRATING = 64
STATUS_LATE_TOUCHDOWN = 128
STATUS_ZMP_CORRECTION_BOUNDED = 256


# --- the variable table ---------------------------------------------------------------------
def _model_figure(model, path):
    value = model
    for part in path.split("."):
        value = getattr(value, part)
    return float(value)


def _start_value(row, model, defaults):
    start = row["start"].strip()
    if start == "":
        return None
    if start.startswith("@model:"):
        return _model_figure(model, start[len("@model:"):])
    if start == "@minus_omega_c":
        return -math.sqrt(float(defaults["gravity"]) / float(defaults["lipm.z_c"]))
    if row["type"] == "Real":
        return float(start)
    if row["type"] == "Integer":
        return int(start)
    if row["type"] == "Boolean":
        if start.lower() not in ("true", "false"):
            raise ValueError(f"{row['name']}: Boolean start {start!r}")
        return start.lower() == "true"
    raise ValueError(f"{row['name']}: type {row['type']!r}")


def load_variables(path=VARIABLES_CSV):
    """The rows of the variable table, {JOINT} expanded, with 'value' = the parsed start."""
    import robot_model
    model = robot_model.load_model()
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    expanded = []
    for row in rows:
        if "{JOINT}" in row["name"]:
            for name in model.joint_names:
                expanded.append(dict(row, name=row["name"].replace("{JOINT}", name)))
        else:
            expanded.append(dict(row))
    # the plain numeric defaults first (for @minus_omega_c), then every start value
    defaults = {r["name"]: r["start"] for r in expanded}
    for r in expanded:
        r["value"] = _start_value(r, model, defaults)
    return expanded


def default_parameters(path=VARIABLES_CSV):
    return {r["name"]: r["value"] for r in load_variables(path) if r["causality"] == "parameter"}


def default_inputs(path=VARIABLES_CSV):
    return {r["name"]: r["value"] for r in load_variables(path) if r["causality"] == "input"}


def output_names(path=VARIABLES_CSV):
    return [r["name"] for r in load_variables(path) if r["causality"] == "output"]


def calculated_parameter_names(path=VARIABLES_CSV):
    return [r["name"] for r in load_variables(path) if r["causality"] == "calculatedParameter"]


# --- the controller -------------------------------------------------------------------------
class ReferenceController:
    def __init__(self, params=None, variables_csv=VARIABLES_CSV):
        rows = load_variables(variables_csv)
        self.kin = kinematics()
        self.joint_names = list(self.kin.model.joint_names)
        self.params = {r["name"]: r["value"] for r in rows if r["causality"] == "parameter"}
        self._input_types = {r["name"]: r["type"] for r in rows if r["causality"] == "input"}
        self.inputs = {r["name"]: r["value"] for r in rows if r["causality"] == "input"}
        self.outputs = [r["name"] for r in rows if r["causality"] == "output"]
        self.set_parameters(params or {})
        self.reset()

    def set_parameters(self, params):
        for name, value in params.items():
            if name not in self.params:
                raise KeyError(f"{name} is not a parameter of the variable table")
            self.params[name] = value

    def reset(self):
        self.attitude = AttitudeEstimator()
        self.pattern_acc = PatternAcceleration()
        self.com_vel = ComVelocity()
        self.com_vel_ref = ComVelocity()
        self.zmp_ground = np.zeros(2)
        self.gains = LipmGains()
        self.foot = FootTorqueDamping()
        self.force_diff = FootForceDifference()
        self.chest = ChestPosture()
        self.landing = LandingHeight()
        self.ground = GroundTilt()
        self.imu_calibration = ImuCalibration()
        self.zmp_ref_prev = np.zeros(2)
        self.fallen = False
        self.input_rejected = False
        self.k = 0

    # --- calculated parameters ---
    def update_calculated(self):
        P = self.params
        g, z_c = P["gravity"], P["lipm.z_c"]
        p3 = third_pole(P["lipm.pole3_is_minus_omega"], P["lipm.pole3"], z_c, g)
        self.gains.update(z_c, P["lipm.T_p"], P["lipm.pole1"], P["lipm.pole2"], p3, g)
        return {"lipm.K1": float(self.gains.K[0]), "lipm.K2": float(self.gains.K[1]),
                "lipm.K3": float(self.gains.K[2])}

    def set_inputs(self, inputs):
        for name, value in inputs.items():
            if name not in self.inputs:
                continue       # e.g. 'time' or outputs of a recorded table
            if self._input_types[name] == "Real":
                value = float(value)
                if not math.isfinite(value):
                    self.input_rejected = True
                    continue
            elif self._input_types[name] == "Boolean":
                value = bool(value)
            self.inputs[name] = value

    def end_step(self):
        """The end of a communication step (or of the initialisation): a rejected input is
        reported by the ticks of its own step only (docs/controller.md 2.12, bit 32)."""
        self.input_rejected = False

    def _vec(self, prefix):
        return np.array([self.inputs[f"{prefix}.{n}"] for n in self.joint_names], dtype=float)

    # --- one tick ---
    def tick(self, inputs=None):
        if inputs:
            self.set_inputs(inputs)
        P, u = self.params, self.inputs
        calc = self.update_calculated()
        K = self.gains.K
        dt, g = P["dt"], P["gravity"]
        out = {}
        status = 0

        base_p = np.array([u["ref.base.x"], u["ref.base.y"], u["ref.base.z"]])
        base_rpy = np.array([u["ref.base.roll"], u["ref.base.pitch"], u["ref.base.yaw"]])
        ref_q, sensor_q = self._vec("ref.q"), self._vec("sensor.q")
        gyro_raw = np.array([u["sensor.imu.gyro.x"], u["sensor.imu.gyro.y"],
                             u["sensor.imu.gyro.z"]])
        acc_raw = np.array([u["sensor.imu.acc.x"], u["sensor.imu.acc.y"], u["sensor.imu.acc.z"]])
        wrench = [np.array([u[f"sensor.ft.{s}.{c}"] for c in ("fx", "fy", "fz", "mx", "my", "mz")])
                  for s in ("R", "L")]
        tau = np.array([[-w[3], -w[4]] for w in wrench])        # paper convention, sole frame
        fz = np.array([wrench[0][2], wrench[1][2]])
        thr = P["contact.fz_threshold"]
        # 2.3 (first half): measured contact, the force alone
        contact = [bool(fz[0] >= thr), bool(fz[1] >= thr)]
        pattern_contact = [bool(u["ref.contact.R"]), bool(u["ref.contact.L"])]
        phase = support_phase(pattern_contact[0], pattern_contact[1])

        # 2.0 IMU bias calibration, standing at the start, against the kinematic attitude
        n_calib = int(P["calibration.duration"] / dt + 0.5)
        calibrating = bool(P["enable.imu_calibration"]) and not self.imu_calibration.done \
            and n_calib > 0
        kinematic_rp = np.zeros(2)
        if calibrating:
            fl = self.kin.fk(base_p, np.array([0.0, 0.0, base_rpy[2]]), sensor_q)
            # the soles in the frame of the (level, yawed) pelvis R_B = Rz(yaw)
            B = R_rpy(0.0, 0.0, base_rpy[2])
            kinematic_rp = pelvis_attitude_from_soles([B.T @ fl.sole_R_R, B.T @ fl.sole_L_R])
            soles = soles_from_pelvis(kinematic_rp, [B.T @ (fl.sole_R_p - base_p),
                                                     B.T @ (fl.sole_L_p - base_p)])
            standing = phase == DS and contact[0] and contact[1]
            self.imu_calibration.add(gyro_raw, acc_raw, gravity_in_pelvis(kinematic_rp, g),
                                     kinematic_rp, soles, dt, standing, n_calib,
                                     P["calibration.max_gyro_bias"],
                                     P["calibration.max_acc_bias"])
            status |= STATUS_IMU_CALIBRATING

        # 2.1 attitude estimator, on the sensors less their biases; 2.1a the accelerometer less
        # the pattern's pelvis acceleration
        gyro, acc = self.imu_calibration.apply(gyro_raw, acc_raw)
        a_pattern = self.pattern_acc.update(base_p, dt, g)
        if P["estimator.acc_compensation"] and self.attitude.initialized:
            acc = compensate_acceleration(acc, a_pattern, self.attitude.angle[0],
                                          self.attitude.angle[1], base_rpy[2])
        phi, theta = self.attitude.update(gyro, acc, dt, P["estimator.q_angle"],
                                          P["estimator.q_bias"], P["estimator.r_acc"])
        if calibrating and self.imu_calibration.done and not self.imu_calibration.acc_rejected:
            self.attitude.set(kinematic_rp[0], kinematic_rp[1])
            phi, theta = kinematic_rp

        # 2.2 measurement: pattern and measured frames
        fd = self.kin.fk(base_p, base_rpy, ref_q)
        fm = self.kin.fk(base_p, np.array([phi, theta, base_rpy[2]]), sensor_q)
        sole_p_d = np.array([fd.sole_R_p, fd.sole_L_p])
        sole_R_d = np.array([fd.sole_R_R, fd.sole_L_R])
        sole_p = np.array([fm.sole_R_p, fm.sole_L_p])
        sole_R = np.array([fm.sole_R_R, fm.sole_L_R])
        chest_rp_d = rpy(fd.chest_R)[0:2]
        chest_rp = rpy(fm.chest_R)[0:2]

        # 2.4 ground frames
        Gd = ground_frame_from_soles(phase, sole_p_d, sole_R_d)
        G = ground_frame_from_soles(phase, sole_p, sole_R)

        # 2.5 CoM / ZMP in the ground frames
        x_G = G.to_local(fm.com)
        x_Gd = Gd.to_local(fd.com)
        T_v = P["estimator.com_vel_T"]
        v = self.com_vel.update(phase, G, fm.com, sole_p, dt, T_v)
        v_d = self.com_vel_ref.update(phase, Gd, fd.com, sole_p_d, dt, T_v)
        h = G.o[2]
        zmp_w = measured_zmp(sole_p, sole_R, wrench, h, thr)
        if zmp_w is None:
            status |= STATUS_ZMP_NOT_MEASURABLE
        else:
            self.zmp_ground = G.to_local([zmp_w[0], zmp_w[1], h])[0:2]
        zmp_G = self.zmp_ground.copy()
        p_Gd = Gd.to_local([u["ref.zmp.x"], u["ref.zmp.y"], Gd.o[2]])[0:2]

        # 2.6 LIPM tracking: a bounded correction of the pattern ZMP; the ZMP-delay
        # feed-forward T_ff dp^d/dt (the pattern ZMP's world rate in the axes of G^d)
        zmp_ref_w = np.array([u["ref.zmp.x"], u["ref.zmp.y"]])
        rate = np.zeros(2)
        if self.k > 0:
            d = (zmp_ref_w - self.zmp_ref_prev) / dt
            rate = (Rz(Gd.psi).T @ np.array([d[0], d[1], 0.0]))[0:2]
        self.zmp_ref_prev = zmp_ref_w.copy()
        p_star = np.array(p_Gd, dtype=float)
        max_corr = [P["lipm.max_correction.x"], P["lipm.max_correction.y"]]
        if P["enable.lipm"] and phase != NONE:
            for a in range(2):
                x = [x_G[a], v[a], zmp_G[a]]
                x_ref = [x_Gd[a], v_d[a], p_Gd[a]]
                if P["lipm.mode"] == 0:
                    u_a = tracking_zmp(K, x, x_ref) + P["lipm.T_ff"] * rate[a]
                else:
                    u_a = preliminary_zmp(P["lipm.k_p"], P["lipm.k_d"],
                                          P[f"lipm.p_aux.{'xy'[a]}"], x, x_ref)
                corr, bounded = bounded_correction(u_a - p_Gd[a], max_corr[a])
                if bounded:
                    status |= STATUS_ZMP_CORRECTION_BOUNDED
                p_star[a] = p_Gd[a] + corr
        p_star_W = Gd.to_world([p_star[0], p_star[1], 0.0])

        # 2.7 ZMP distributor
        poly = SolePolygon(P["robot.sole.x_min"], P["robot.sole.x_max"],
                           P["robot.sole.y_inner"], P["robot.sole.y_outer"])
        dist = zmp_distribute(p_star_W[0:2], phase, sole_p_d, sole_R_d, poly, P["robot.mass"], g,
                              margin=P["zmp.polygon_margin"],
                              limit_ds=bool(P["zmp.limit_double_support"]))

        # 2.8b bumpless start: tick 0 starts the modifications from the measured posture
        if self.k == 0 and P["enable.posture_start"]:
            delta0, dz0 = posture_start_offsets(fd.pelvis_R, sole_R_d, sole_p_d, fm.pelvis_R,
                                                sole_R, sole_p, base_p)
            if P["enable.foot_damping"]:
                self.foot.delta = np.clip(delta0, -P["foot_damping.max_angle"],
                                          P["foot_damping.max_angle"])
            if P["enable.landing"]:
                self.landing.dz = np.clip(dz0, -P["landing.max_offset"], P["landing.max_offset"])

        # 2.8a ground tilt under the loaded single-support foot of the pattern
        support = 0 if (phase == SS_R and contact[0]) else 1 if (phase == SS_L and contact[1]) \
            else -1
        if support >= 0:
            self.ground.update(sole_R[support], dt, P["foot_damping.T_ground"])
        neutral = np.zeros((2, 2))
        if P["foot_damping.follow_ground"] and self.ground.valid:
            neutral = np.array([self.ground.neutral(sole_R_d[i], fd.pelvis_R, fm.pelvis_R)
                                for i in range(2)])

        # 2.8 foot torque damping
        if P["enable.foot_damping"]:
            gains = FootDampingGains(P["foot_damping.D_roll"], P["foot_damping.D_pitch"],
                                     P["foot_damping.D_touchdown"], P["foot_damping.T_support"],
                                     P["foot_damping.T_swing"], P["foot_damping.max_angle"],
                                     P["foot_damping.T_landing"])
            self.foot.update(dist.tau_sole, tau, pattern_contact, contact, neutral, gains, dt)
        else:
            self.foot.reset()
        sole_R_mod = np.array([self.foot.apply(i, sole_R_d[i]) for i in range(2)])

        # 2.9 foot force difference: the pattern's double support, and the measured one
        if P["enable.force_diff"]:
            active = phase == DS or (bool(P["force_diff.in_measured_ds"]) and contact[0]
                                     and contact[1])
            self.force_diff.update(dist.f_z, fz, active, P["force_diff.D"],
                                   P["force_diff.T"], dt, P["force_diff.max_z"])
        else:
            self.force_diff.reset()

        # 2.9a landing height
        if P["enable.landing"]:
            lg = LandingGains(P["landing.touch_force"], P["landing.extend_speed"],
                              P["landing.release_T"], P["landing.max_offset"])
            if self.landing.update(pattern_contact, contact, fz, sole_p_d[:, 2], lg, dt):
                status |= STATUS_LATE_TOUCHDOWN
        else:
            self.landing.reset()

        if P["force_diff.mode"] == 0:
            pelvis_roll, pelvis_R_mod = self.force_diff.pelvis(P["robot.hip_distance"],
                                                               fd.pelvis_R)
            sole_p_mod = sole_p_d.copy()
        else:
            pelvis_roll, pelvis_R_mod = 0.0, fd.pelvis_R.copy()
            sole_p_mod = self.force_diff.soles(sole_p_d)
        for i in range(2):
            if self.landing.dz[i] != 0.0:
                sole_p_mod[i, 2] += self.landing.dz[i]

        # 2.10 chest posture
        if P["enable.chest"]:
            self.chest.update(chest_rp_d, chest_rp, P["chest.k_C"], P["chest.T_C"], dt,
                              P["chest.max_angle"])
        else:
            self.chest.reset()
        chest_R_mod = self.chest.apply(fd.chest_R)

        # 2.11 inverse kinematics and the command
        pattern = BodyFrames(base_p, fd.pelvis_R, sole_p_d, sole_R_d, fd.chest_R)
        modified = BodyFrames(base_p, pelvis_R_mod, sole_p_mod, sole_R_mod, chest_R_mod)
        ik_status, cmd_q = whole_body_ik(ref_q, pattern, modified, self.kin)
        status |= ik_status

        # 2.12 diagnostics
        if abs(phi) > P["fall.tilt_limit"] or abs(theta) > P["fall.tilt_limit"]:
            self.fallen = True
        if self.imu_calibration.acc_rejected:
            status |= STATUS_ACC_BIAS_REJECTED
        if self.input_rejected:       # every tick of the communication step
            status |= STATUS_INPUT_REJECTED
        est_com = Gd.to_world(x_G)
        est_zmp = Gd.to_world([zmp_G[0], zmp_G[1], 0.0])
        ground_rp = normal_roll_pitch(self.ground.normal)

        for j, name in enumerate(self.joint_names):
            out[f"cmd.q.{name}"] = float(cmd_q[j])
        out.update({
            "est.com.x": est_com[0], "est.com.y": est_com[1], "est.com.z": est_com[2],
            "est.com_vel.x": v[0], "est.com_vel.y": v[1],
            "est.zmp.x": est_zmp[0], "est.zmp.y": est_zmp[1],
            "est.pelvis.roll": phi, "est.pelvis.pitch": theta,
            "est.chest.roll": chest_rp[0], "est.chest.pitch": chest_rp[1],
            "est.tau.R.x": tau[0, 0], "est.tau.R.y": tau[0, 1],
            "est.tau.L.x": tau[1, 0], "est.tau.L.y": tau[1, 1],
            "pattern.com.x": fd.com[0], "pattern.com.y": fd.com[1], "pattern.com.z": fd.com[2],
            "pattern.com_vel.x": v_d[0], "pattern.com_vel.y": v_d[1],
            "ctrl.zmp.x": p_star_W[0], "ctrl.zmp.y": p_star_W[1],
            "ctrl.alpha": dist.alpha,
            "ctrl.tau.R.x": dist.tau_sole[0, 0], "ctrl.tau.R.y": dist.tau_sole[0, 1],
            "ctrl.tau.L.x": dist.tau_sole[1, 0], "ctrl.tau.L.y": dist.tau_sole[1, 1],
            "ctrl.foot.R.roll": self.foot.delta[0, 0], "ctrl.foot.R.pitch": self.foot.delta[0, 1],
            "ctrl.foot.L.roll": self.foot.delta[1, 0], "ctrl.foot.L.pitch": self.foot.delta[1, 1],
            "ctrl.z_ctrl": self.force_diff.z_ctrl, "ctrl.pelvis_roll": pelvis_roll,
            "ctrl.chest.roll": self.chest.dphi, "ctrl.chest.pitch": self.chest.dtheta,
            "ctrl.landing.R.z": self.landing.dz[0], "ctrl.landing.L.z": self.landing.dz[1],
            "ctrl.foot.ground.roll": ground_rp[0], "ctrl.foot.ground.pitch": ground_rp[1],
            "est.gyro_bias.x": self.imu_calibration.gyro_bias[0],
            "est.gyro_bias.y": self.imu_calibration.gyro_bias[1],
            "est.gyro_bias.z": self.imu_calibration.gyro_bias[2],
            "est.acc_bias.x": self.imu_calibration.acc_bias[0],
            "est.acc_bias.y": self.imu_calibration.acc_bias[1],
            "est.acc_bias.z": self.imu_calibration.acc_bias[2],
            "diag.phase": int(phase), "diag.status": int(status), "diag.tick": int(self.k),
            "diag.contact.R": bool(contact[0]), "diag.contact.L": bool(contact[1]),
            "diag.fallen": bool(self.fallen),
        })
        out = {name: (float(val) if isinstance(val, (np.floating, float)) else val)
               for name, val in out.items()}
        missing = set(self.outputs) - set(out)
        assert not missing, f"outputs not computed: {sorted(missing)}"
        self.last_calculated = calc
        # internals of interest to the tests (not FMU variables)
        self.last = dict(dist=dist, phase=phase, contact=contact, zmp_measurable=zmp_w is not None,
                         ik_status=ik_status, p_star_G=p_star, neutral=neutral,
                         landing_mode=list(self.landing.mode), support=support,
                         calibrating=calibrating)
        self.k += 1
        return out


def _rows(table):
    """Rows of a recorded input table: a NumPy structured array, a dict of columns, or a
    sequence of dicts."""
    if isinstance(table, np.ndarray) and table.dtype.names:
        names = table.dtype.names
        return len(table), (lambda i: {n: table[n][i] for n in names})
    if isinstance(table, dict):
        names = list(table)
        n = len(np.asarray(table[names[0]])) if names else 0
        return n, (lambda i: {k: table[k][i] for k in names})
    table = list(table)
    return len(table), (lambda i: table[i])


def run(inputs_table, params=None, controller=None, ticks_per_row=1):
    """Run the reference over a whole input table. Row 0 is tick 0 (initialisation); every
    further row is one communication step of `ticks_per_row` ticks on the inputs of that row
    (h = ticks_per_row * dt), and the outputs recorded are those of its last tick (as an FMU
    master records them after fmi2DoStep). Columns that are not inputs (time, outputs) are
    ignored; missing inputs hold their last value (initially the start value). Returns the
    outputs in the same kind of table: a structured array (with the 'time' column of the input
    if it has one) for a structured array, else a dict of columns."""
    ctrl = controller or ReferenceController(params)
    n, row = _rows(inputs_table)
    outs = []
    for i in range(n):
        out = ctrl.tick(row(i))
        for _ in range(ticks_per_row - 1 if i > 0 else 0):
            out = ctrl.tick()
        ctrl.end_step()
        outs.append(out)
    names = ctrl.outputs
    if isinstance(inputs_table, np.ndarray) and inputs_table.dtype.names:
        fields = []
        if "time" in inputs_table.dtype.names:
            fields.append(("time", float))
        for name in names:
            val = outs[0][name] if outs else 0.0
            fields.append((name, bool if isinstance(val, bool) else
                           np.int64 if isinstance(val, int) else float))
        result = np.zeros(n, dtype=fields)
        if "time" in inputs_table.dtype.names:
            result["time"] = inputs_table["time"]
        for name in names:
            result[name] = [o[name] for o in outs]
        return result
    return {name: np.array([o[name] for o in outs]) for name in names}
