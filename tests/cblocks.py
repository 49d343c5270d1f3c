"""ctypes bindings to the C controller blocks in build/libhrp4c_controller.so (`make
controller-lib`), for the block unit tests.

The structs mirror fmu_src/*.h field by field (ctypes lays them out with the C alignment rules,
so the padding after a trailing `int` is the compiler's). Matrices cross as 9 doubles in
column-major order (R[i + 3*j] = row i, column j); the wrappers of `CBlocks` take and return
ordinary 3x3 NumPy matrices and convert.

    lib = CBlocks(controller_lib_path)
    R = lib.rot_rpy(0.1, 0.2, 0.3)
"""
import ctypes as C

import numpy as np

NJ = 42   # HRP4C_NJ (build/generated/hrp4c_model.h); the tests check it against the model

D = C.c_double
D2 = D * 2
D3 = D * 3
D6 = D * 6
D9 = D * 9
D2x2 = D2 * 2
D2x3 = D3 * 2
D2x9 = D9 * 2
D2x4 = (D * 4) * 2
DNJ = D * NJ
I2 = C.c_int * 2
PD = C.POINTER(D)


# --- structs of the headers --------------------------------------------------------------
class AttitudeEstimator(C.Structure):          # attitude_estimator.h
    _fields_ = [("angle", D2), ("bias", D2), ("P", D2x4), ("initialized", C.c_int)]


class PatternAcceleration(C.Structure):        # pattern_acceleration.h
    _fields_ = [("p", D3 * 2), ("n", C.c_int)]


class GroundFrame(C.Structure):                # ground_frame.h
    _fields_ = [("o", D3), ("yaw", D)]


class ComVelocity(C.Structure):                # measurement.h
    _fields_ = [("prev_com", D3), ("prev_sole_p", D2x3), ("vel", D2), ("initialized", C.c_int)]


class LipmGains(C.Structure):                  # lipm_tracking.h
    _fields_ = [("z_c", D), ("T_p", D), ("p1", D), ("p2", D), ("p3", D), ("g", D), ("K", D3),
                ("valid", C.c_int)]


class SolePolygon(C.Structure):                # zmp_distributor.h
    _fields_ = [("x_min", D), ("x_max", D), ("y_inner", D), ("y_outer", D)]


class ZmpDistribution(C.Structure):            # zmp_distributor.h
    _fields_ = [("p", D2), ("alpha", D), ("f_z", D2), ("tau_sole", D2x2),
                ("case_neither", C.c_int)]


class FootTorqueDamping(C.Structure):          # foot_torque_damping.h
    _fields_ = [("delta", D2x2), ("since_touch", D2), ("was_contact", I2)]


class FootDampingGains(C.Structure):           # foot_torque_damping.h
    _fields_ = [("D_roll", D), ("D_pitch", D), ("D_touchdown", D), ("T_landing", D),
                ("T_support", D), ("T_swing", D), ("limit", D)]


class LandingHeight(C.Structure):              # landing_height.h
    _fields_ = [("dz", D2), ("z_ref_prev", D2), ("mode", I2), ("initialized", C.c_int)]


class LandingGains(C.Structure):               # landing_height.h
    _fields_ = [("touch_force", D), ("extend_speed", D), ("release_T", D), ("max_offset", D)]


class GroundTilt(C.Structure):                 # ground_tilt.h
    _fields_ = [("normal", D3), ("valid", C.c_int)]


IMU_CALIBRATION_SPAN = 8                      # imu_calibration.h


class ImuCalibration(C.Structure):             # imu_calibration.h
    _fields_ = [("gyro_sum", D3), ("acc_sum", D3), ("gravity_sum", D3), ("samples", C.c_int),
                ("done", C.c_int), ("acc_rejected", C.c_int), ("gyro_bias", D3),
                ("acc_bias", D3), ("rp_first", D2), ("rp_last", D2),
                ("soles_first", D3 * (IMU_CALIBRATION_SPAN + 1)),
                ("soles_ring", D3 * (IMU_CALIBRATION_SPAN + 1))]


class FootForceDifference(C.Structure):        # foot_force_difference.h
    _fields_ = [("z_ctrl", D)]


class ChestPosture(C.Structure):               # chest_posture.h
    _fields_ = [("dphi", D), ("dtheta", D)]


class BodyFrames(C.Structure):                 # whole_body_ik.h
    _fields_ = [("pelvis_p", D3), ("pelvis_R", D9), ("sole_p", D2x3), ("sole_R", D2x9),
                ("chest_R", D9)]


class RobotFrames(C.Structure):                # robot_kinematics.h
    _fields_ = [("pelvis_R", D9), ("chest_R", D9), ("sole_p", D2x3), ("sole_R", D2x9),
                ("com", D3)]


class ControllerState(C.Structure):            # controller.h
    _fields_ = [("attitude", AttitudeEstimator), ("pattern_acc", PatternAcceleration),
                ("com_vel", ComVelocity),
                ("com_vel_ref", ComVelocity), ("zmp_ground", D2), ("gains", LipmGains),
                ("foot", FootTorqueDamping), ("force_diff", FootForceDifference),
                ("chest", ChestPosture), ("landing", LandingHeight), ("ground", GroundTilt),
                ("imu_calibration", ImuCalibration), ("zmp_ref_prev", D2), ("fallen", C.c_int),
                ("input_rejected", C.c_int), ("tick", C.c_int)]


# --- conversions -------------------------------------------------------------------------
def m9(R):
    """3x3 -> 9 doubles, column-major."""
    return D9(*np.asarray(R, dtype=float).reshape(3, 3).flatten(order="F"))


def from9(a):
    return np.array(a[:], dtype=float).reshape(3, 3, order="F")


def v(n, x):
    x = np.asarray(x, dtype=float).reshape(-1)
    assert x.size == n
    return (D * n)(*x)


def arr(a):
    """A (nested) ctypes array -> np.ndarray."""
    return np.ctypeslib.as_array(a).copy()


def soles_p(sole_p):
    out = D2x3()
    for i in range(2):
        out[i] = D3(*np.asarray(sole_p[i], dtype=float))
    return out


def soles_R(sole_R):
    out = D2x9()
    for i in range(2):
        out[i] = m9(sole_R[i])
    return out


def body_frames(pelvis_p, pelvis_R, sole_p, sole_R, chest_R):
    b = BodyFrames()
    b.pelvis_p = D3(*np.asarray(pelvis_p, dtype=float))
    b.pelvis_R = m9(pelvis_R)
    b.sole_p = soles_p(sole_p)
    b.sole_R = soles_R(sole_R)
    b.chest_R = m9(chest_R)
    return b


def robot_frames(pelvis_R, chest_R, sole_p, sole_R, com):
    f = RobotFrames()
    f.pelvis_R = m9(pelvis_R)
    f.chest_R = m9(chest_R)
    f.sole_p = soles_p(sole_p)
    f.sole_R = soles_R(sole_R)
    f.com = D3(*np.asarray(com, dtype=float))
    return f


def _sig(lib, name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


class CBlocks:
    """The C blocks with NumPy-friendly wrappers; `raw` is the ctypes library."""

    def __init__(self, path):
        from pathlib import Path
        header = Path(path).resolve().parent / "generated" / "hrp4c_model.h"
        if header.exists():
            import re
            m = re.search(r"#define\s+HRP4C_NJ\s+(\d+)", header.read_text())
            assert m and int(m.group(1)) == NJ, f"HRP4C_NJ of {header} is not {NJ}"
        self.raw = lib = C.CDLL(str(path))
        P = C.POINTER
        vd = None
        # rotation.h
        _sig(lib, "rot_rpy", vd, D, D, D, PD)
        _sig(lib, "rot_to_rpy", vd, PD, PD)
        _sig(lib, "rot_yaw", D, PD)
        for n in ("rot_mul", "rot_mul_tn", "rot_apply", "rot_apply_t", "vec_cross"):
            _sig(lib, n, vd, PD, PD, PD)
        _sig(lib, "rot_copy", vd, PD, PD)
        _sig(lib, "rot_modify_rp", vd, PD, D, D, PD)
        _sig(lib, "clampd", D, D, D, D)
        _sig(lib, "wrap_angle", D, D)
        # attitude_estimator.h
        _sig(lib, "attitude_estimator_reset", vd, P(AttitudeEstimator))
        _sig(lib, "attitude_estimator_update", vd, P(AttitudeEstimator), PD, PD, D, D, D, D)
        # pattern_acceleration.h
        _sig(lib, "pattern_acceleration_reset", vd, P(PatternAcceleration))
        _sig(lib, "pattern_acceleration_update", vd, P(PatternAcceleration), PD, D, D, PD)
        _sig(lib, "pattern_acceleration_compensate", vd, PD, PD, D, D, D, PD)
        # ground_frame.h
        _sig(lib, "support_phase", C.c_int, C.c_int, C.c_int)
        _sig(lib, "ground_frame_from_soles", vd, C.c_int, P(D3), P(D9), P(GroundFrame))
        _sig(lib, "ground_origin", vd, C.c_int, P(D3), PD)
        _sig(lib, "ground_to_local", vd, P(GroundFrame), PD, PD)
        _sig(lib, "ground_to_world", vd, P(GroundFrame), PD, PD)
        # measurement.h
        _sig(lib, "measured_zmp", C.c_int, P(D3), P(D9), P(D6), D, D, PD)
        _sig(lib, "com_velocity_reset", vd, P(ComVelocity))
        _sig(lib, "com_velocity_update", vd, P(ComVelocity), C.c_int, P(GroundFrame), PD,
             P(D3), D, D)
        # lipm_tracking.h
        _sig(lib, "lipm_tracking_zmp", D, PD, PD, PD)
        _sig(lib, "lipm_preliminary_zmp", D, D, D, D, PD, PD)
        _sig(lib, "lipm_gains_reset", vd, P(LipmGains))
        _sig(lib, "lipm_gains_update", C.c_int, P(LipmGains), D, D, D, D, D, D)
        # zmp_distributor.h
        _sig(lib, "sole_polygon_contains", C.c_int, C.c_int, P(SolePolygon), PD, D, PD)
        _sig(lib, "sole_polygon_closest", vd, C.c_int, P(SolePolygon), PD, D, PD, PD)
        _sig(lib, "zmp_distribute", vd, PD, C.c_int, P(D3), P(D9), P(SolePolygon), D, C.c_int,
             D, D, P(ZmpDistribution))
        # damping_control.h
        _sig(lib, "damping_step", D, D, D, D, D, D, D, D, C.c_int)
        _sig(lib, "damping_step_to", D, D, D, D, D, D, D, D, D, C.c_int)
        # foot_torque_damping.h
        _sig(lib, "foot_torque_damping_reset", vd, P(FootTorqueDamping))
        _sig(lib, "foot_torque_damping_update", vd, P(FootTorqueDamping), P(D2), P(D2),
             P(C.c_int), P(C.c_int), P(D2), P(FootDampingGains), D)
        # landing_height.h
        _sig(lib, "landing_height_reset", vd, P(LandingHeight))
        _sig(lib, "landing_height_update", C.c_int, P(LandingHeight), P(C.c_int), P(C.c_int),
             PD, PD, P(LandingGains), D)
        # ground_tilt.h
        _sig(lib, "ground_tilt_reset", vd, P(GroundTilt))
        _sig(lib, "ground_tilt_update", vd, P(GroundTilt), PD, D, D)
        _sig(lib, "ground_tilt_neutral", vd, P(GroundTilt), PD, PD, PD, PD)
        # imu_calibration.h
        _sig(lib, "imu_calibration_reset", vd, P(ImuCalibration))
        _sig(lib, "imu_calibration_add", vd, P(ImuCalibration), PD, PD, PD, PD, PD, D,
             C.c_int, C.c_int, D, D)
        _sig(lib, "imu_calibration_apply", vd, P(ImuCalibration), PD, PD, PD, PD)
        _sig(lib, "pelvis_attitude_from_soles", vd, P(D9), PD)
        # posture_start.h
        _sig(lib, "posture_start_offsets", vd, P(RobotFrames), P(RobotFrames), PD, P(D2), PD)
        # attitude_estimator.h (set)
        _sig(lib, "attitude_estimator_set", vd, P(AttitudeEstimator), D, D)
        # controller.h
        _sig(lib, "controller_reset", vd, P(ControllerState))
        _sig(lib, "foot_torque_damping_apply", vd, P(FootTorqueDamping), C.c_int, PD, PD)
        # foot_force_difference.h
        _sig(lib, "foot_force_difference_reset", vd, P(FootForceDifference))
        _sig(lib, "foot_force_difference_update", vd, P(FootForceDifference), PD, PD, C.c_int,
             D, D, D, D)
        _sig(lib, "foot_force_difference_pelvis", D, P(FootForceDifference), D, PD, PD)
        _sig(lib, "foot_force_difference_soles", vd, P(FootForceDifference), P(D3), P(D3))
        # chest_posture.h
        _sig(lib, "chest_posture_reset", vd, P(ChestPosture))
        _sig(lib, "chest_posture_update", vd, P(ChestPosture), PD, PD, D, D, D, D)
        _sig(lib, "chest_posture_apply", vd, P(ChestPosture), PD, PD)
        # whole_body_ik.h
        _sig(lib, "whole_body_ik", C.c_int, PD, P(BodyFrames), P(BodyFrames), PD)
        # robot_kinematics.h
        _sig(lib, "robot_fk", vd, PD, PD, PD, P(RobotFrames))
        _sig(lib, "robot_fk_tick", vd, PD, PD, PD, PD, PD, P(RobotFrames), P(RobotFrames))
        _sig(lib, "robot_leg_ik", C.c_int, C.c_int, PD, PD, PD)
        _sig(lib, "robot_chest_ik", vd, PD, PD)
        _sig(lib, "robot_lipm_gains", vd, D, D, D, D, D, D, PD)
        _sig(lib, "robot_kinematics_check_workspace", C.c_int)

    # --- rotation.h ---
    def rot_rpy(self, phi, theta, psi):
        R = D9()
        self.raw.rot_rpy(phi, theta, psi, R)
        return from9(R)

    def rot_to_rpy(self, R):
        out = D3()
        self.raw.rot_to_rpy(m9(R), out)
        return arr(out)

    def rot_yaw(self, R):
        return self.raw.rot_yaw(m9(R))

    def _binary(self, name, a, b, na, nb, nout):
        out = (D * nout)()
        ca = m9(a) if na == 9 else v(na, a)
        cb = m9(b) if nb == 9 else v(nb, b)
        getattr(self.raw, name)(ca, cb, out)
        return from9(out) if nout == 9 else arr(out)

    def rot_mul(self, A, B):
        return self._binary("rot_mul", A, B, 9, 9, 9)

    def rot_mul_tn(self, A, B):
        return self._binary("rot_mul_tn", A, B, 9, 9, 9)

    def rot_apply(self, R, x):
        return self._binary("rot_apply", R, x, 9, 3, 3)

    def rot_apply_t(self, R, x):
        return self._binary("rot_apply_t", R, x, 9, 3, 3)

    def vec_cross(self, a, b):
        return self._binary("vec_cross", a, b, 3, 3, 3)

    def rot_copy(self, A):
        out = D9()
        self.raw.rot_copy(m9(A), out)
        return from9(out)

    def rot_modify_rp(self, R, dphi, dtheta):
        out = D9()
        self.raw.rot_modify_rp(m9(R), dphi, dtheta, out)
        return from9(out)

    def clampd(self, x, lo, hi):
        return self.raw.clampd(x, lo, hi)

    def wrap_angle(self, a):
        return self.raw.wrap_angle(a)

    # --- attitude_estimator.h ---
    def attitude_estimator(self):
        s = AttitudeEstimator()
        self.raw.attitude_estimator_reset(C.byref(s))
        return s

    def attitude_estimator_update(self, s, gyro, acc, dt, q_angle, q_bias, r_acc):
        self.raw.attitude_estimator_update(C.byref(s), v(3, gyro), v(3, acc), dt, q_angle,
                                           q_bias, r_acc)

    # --- pattern_acceleration.h ---
    def pattern_acceleration(self):
        s = PatternAcceleration()
        self.raw.pattern_acceleration_reset(C.byref(s))
        return s

    def pattern_acceleration_update(self, s, base_p, dt, a_max):
        out = D3()
        self.raw.pattern_acceleration_update(C.byref(s), v(3, base_p), dt, a_max, out)
        return arr(out)

    def pattern_acceleration_compensate(self, acc, a_world, roll, pitch, yaw):
        out = D3()
        self.raw.pattern_acceleration_compensate(v(3, acc), v(3, a_world), roll, pitch, yaw, out)
        return arr(out)

    # --- ground_frame.h ---
    def support_phase(self, cR, cL):
        return self.raw.support_phase(int(cR), int(cL))

    def ground_frame_from_soles(self, phase, sole_p, sole_R):
        g = GroundFrame()
        self.raw.ground_frame_from_soles(phase, soles_p(sole_p), soles_R(sole_R), C.byref(g))
        return g

    def ground_origin(self, phase, sole_p):
        o = D3()
        self.raw.ground_origin(phase, soles_p(sole_p), o)
        return arr(o)

    @staticmethod
    def ground_frame(o, yaw):
        g = GroundFrame()
        g.o = D3(*np.asarray(o, dtype=float))
        g.yaw = yaw
        return g

    def ground_to_local(self, g, p):
        out = D3()
        self.raw.ground_to_local(C.byref(g), v(3, p), out)
        return arr(out)

    def ground_to_world(self, g, p):
        out = D3()
        self.raw.ground_to_world(C.byref(g), v(3, p), out)
        return arr(out)

    # --- measurement.h ---
    def measured_zmp(self, sole_p, sole_R, wrench, h, fz_min, zmp_init=(np.nan, np.nan)):
        """(ok, zmp): zmp is the output array after the call (its initial content zmp_init,
        so that 'left untouched' can be checked)."""
        w = (D6 * 2)()
        for i in range(2):
            w[i] = D6(*np.asarray(wrench[i], dtype=float))
        zmp = D2(*zmp_init)
        ok = self.raw.measured_zmp(soles_p(sole_p), soles_R(sole_R), w, h, fz_min, zmp)
        return ok, arr(zmp)

    def com_velocity(self):
        s = ComVelocity()
        self.raw.com_velocity_reset(C.byref(s))
        return s

    def com_velocity_update(self, s, phase, g, com, sole_p, dt, T):
        self.raw.com_velocity_update(C.byref(s), phase, C.byref(g), v(3, com), soles_p(sole_p),
                                     dt, T)

    # --- lipm_tracking.h ---
    def lipm_tracking_zmp(self, K, x, x_ref):
        return self.raw.lipm_tracking_zmp(v(3, K), v(3, x), v(3, x_ref))

    def lipm_preliminary_zmp(self, k_p, k_d, p_aux, x, x_ref):
        return self.raw.lipm_preliminary_zmp(k_p, k_d, p_aux, v(3, x), v(3, x_ref))

    def lipm_gains(self):
        s = LipmGains()
        self.raw.lipm_gains_reset(C.byref(s))
        return s

    def lipm_gains_update(self, s, z_c, T_p, p1, p2, p3, g):
        return self.raw.lipm_gains_update(C.byref(s), z_c, T_p, p1, p2, p3, g)

    # --- zmp_distributor.h ---
    @staticmethod
    def sole_polygon(x_min, x_max, y_inner, y_outer):
        return SolePolygon(x_min, x_max, y_inner, y_outer)

    def sole_polygon_contains(self, side, poly, sole_p, yaw, p):
        return self.raw.sole_polygon_contains(side, C.byref(poly), v(3, sole_p), yaw, v(2, p))

    def sole_polygon_closest(self, side, poly, sole_p, yaw, p):
        out = D2()
        self.raw.sole_polygon_closest(side, C.byref(poly), v(3, sole_p), yaw, v(2, p), out)
        return arr(out)

    def zmp_distribute(self, p_ref, phase, sole_p, sole_R, poly, mass, g, margin=0.0,
                       limit_ds=False):
        out = ZmpDistribution()
        self.raw.zmp_distribute(v(2, p_ref), phase, soles_p(sole_p), soles_R(sole_R),
                                C.byref(poly), margin, int(limit_ds), mass, g, C.byref(out))
        return out

    # --- damping_control.h ---
    def damping_step(self, delta, ref, measured, D_, T, dt, limit, active):
        return self.raw.damping_step(delta, ref, measured, D_, T, dt, limit, int(active))

    def damping_step_to(self, delta, neutral, ref, measured, D_, T, dt, limit, active):
        return self.raw.damping_step_to(delta, neutral, ref, measured, D_, T, dt, limit,
                                        int(active))

    # --- foot_torque_damping.h ---
    def foot_torque_damping(self):
        s = FootTorqueDamping()
        self.raw.foot_torque_damping_reset(C.byref(s))
        return s

    def foot_torque_damping_update(self, s, tau_ref, tau, pattern_contact, contact, neutral,
                                   gains, dt):
        """gains: (D_roll, D_pitch, D_touchdown, T_support, T_swing, limit[, T_landing]) or an
        object with those attributes; neutral: [side][roll, pitch] or None (zeros)."""
        tr, tm, nt = D2x2(), D2x2(), D2x2()
        neutral = np.zeros((2, 2)) if neutral is None else neutral
        for i in range(2):
            tr[i] = D2(*np.asarray(tau_ref[i], dtype=float))
            tm[i] = D2(*np.asarray(tau[i], dtype=float))
            nt[i] = D2(*np.asarray(neutral[i], dtype=float))
        names = ("D_roll", "D_pitch", "D_touchdown", "T_support", "T_swing", "limit",
                 "T_landing")
        vals = ([getattr(gains, n) for n in names] if hasattr(gains, "D_roll")
                else list(gains) + [0.0] * (len(names) - len(gains)))
        g = FootDampingGains(**dict(zip(names, vals)))
        self.raw.foot_torque_damping_update(C.byref(s), tr, tm,
                                            I2(*[int(c) for c in pattern_contact]),
                                            I2(*[int(c) for c in contact]), nt, C.byref(g), dt)

    def foot_torque_damping_apply(self, s, side, R):
        out = D9()
        self.raw.foot_torque_damping_apply(C.byref(s), side, m9(R), out)
        return from9(out)

    # --- landing_height.h ---
    def landing_height(self):
        s = LandingHeight()
        self.raw.landing_height_reset(C.byref(s))
        return s

    def landing_height_update(self, s, pattern_contact, contact, fz, z_ref, gains, dt):
        """gains: (touch_force, extend_speed, release_T, max_offset) or an object with those."""
        names = ("touch_force", "extend_speed", "release_T", "max_offset")
        vals = [getattr(gains, n) for n in names] if hasattr(gains, "touch_force") \
            else list(gains)
        g = LandingGains(*vals)
        return self.raw.landing_height_update(C.byref(s), I2(*[int(c) for c in pattern_contact]),
                                              I2(*[int(c) for c in contact]), v(2, fz),
                                              v(2, z_ref), C.byref(g), dt)

    # --- ground_tilt.h ---
    def ground_tilt(self):
        s = GroundTilt()
        self.raw.ground_tilt_reset(C.byref(s))
        return s

    def ground_tilt_update(self, s, sole_R, dt, T):
        self.raw.ground_tilt_update(C.byref(s), m9(sole_R), dt, T)

    def ground_tilt_neutral(self, s, R_pat, R_B_pat, R_B_est):
        out = D2()
        self.raw.ground_tilt_neutral(C.byref(s), m9(R_pat), m9(R_B_pat), m9(R_B_est), out)
        return arr(out)

    # --- imu_calibration.h ---
    def imu_calibration(self):
        s = ImuCalibration()
        self.raw.imu_calibration_reset(C.byref(s))
        return s

    def imu_calibration_add(self, s, gyro, acc, gravity_body, rp, soles, dt, standing,
                            n_samples, max_gyro, max_acc):
        self.raw.imu_calibration_add(C.byref(s), v(3, gyro), v(3, acc), v(3, gravity_body),
                                     v(2, rp), v(3, soles), dt, int(standing), int(n_samples),
                                     max_gyro, max_acc)

    def imu_calibration_apply(self, s, gyro, acc):
        go, ao = D3(), D3()
        self.raw.imu_calibration_apply(C.byref(s), v(3, gyro), v(3, acc), go, ao)
        return arr(go), arr(ao)

    def pelvis_attitude_from_soles(self, sole_R_B):
        out = D2()
        self.raw.pelvis_attitude_from_soles(soles_R(sole_R_B), out)
        return arr(out)

    # --- posture_start.h ---
    def posture_start_offsets(self, pat, meas, p_B):
        """pat, meas: RobotFrames. Returns (delta [2][2], dz [2])."""
        delta, dz = D2x2(), D2()
        self.raw.posture_start_offsets(C.byref(pat), C.byref(meas), v(3, p_B), delta, dz)
        return arr(delta), arr(dz)

    # --- attitude_estimator.h ---
    def attitude_estimator_set(self, s, roll, pitch):
        self.raw.attitude_estimator_set(C.byref(s), roll, pitch)

    # --- controller.h ---
    def controller_state(self):
        s = ControllerState()
        self.raw.controller_reset(C.byref(s))
        return s

    # --- foot_force_difference.h ---
    def foot_force_difference(self):
        s = FootForceDifference()
        self.raw.foot_force_difference_reset(C.byref(s))
        return s

    def foot_force_difference_update(self, s, fz_ref, fz, active, D_, T, dt, limit):
        self.raw.foot_force_difference_update(C.byref(s), v(2, fz_ref), v(2, fz), int(active),
                                              D_, T, dt, limit)

    def foot_force_difference_pelvis(self, s, hip_distance, R_B):
        out = D9()
        phi = self.raw.foot_force_difference_pelvis(C.byref(s), hip_distance, m9(R_B), out)
        return phi, from9(out)

    def foot_force_difference_soles(self, s, sole_p):
        out = D2x3()
        self.raw.foot_force_difference_soles(C.byref(s), soles_p(sole_p), out)
        return arr(out)

    # --- chest_posture.h ---
    def chest_posture(self):
        s = ChestPosture()
        self.raw.chest_posture_reset(C.byref(s))
        return s

    def chest_posture_update(self, s, rp_ref, rp, k_C, T_C, dt, limit):
        self.raw.chest_posture_update(C.byref(s), v(2, rp_ref), v(2, rp), k_C, T_C, dt, limit)

    def chest_posture_apply(self, s, R):
        out = D9()
        self.raw.chest_posture_apply(C.byref(s), m9(R), out)
        return from9(out)

    # --- whole_body_ik.h ---
    def whole_body_ik(self, ref_q, pattern, modified):
        """pattern, modified: BodyFrames (see body_frames()). Returns (status, cmd_q)."""
        out = DNJ()
        status = self.raw.whole_body_ik(v(NJ, ref_q), C.byref(pattern), C.byref(modified), out)
        return status, arr(out)

    # --- robot_kinematics.h ---
    def robot_fk(self, base_p, base_rpy, q):
        out = RobotFrames()
        self.raw.robot_fk(v(3, base_p), v(3, base_rpy), v(NJ, q), C.byref(out))
        return out

    def robot_fk_tick(self, base_p, base_rpy, q_pat, meas_rp, q_meas):
        pat, meas = RobotFrames(), RobotFrames()
        self.raw.robot_fk_tick(v(3, base_p), v(3, base_rpy), v(NJ, q_pat), v(2, meas_rp),
                               v(NJ, q_meas), C.byref(pat), C.byref(meas))
        return pat, meas

    def robot_leg_ik(self, side, rel_p, rel_R):
        out = D6()
        st = self.raw.robot_leg_ik(side, v(3, rel_p), m9(rel_R), out)
        return st, arr(out)

    def robot_chest_ik(self, rel_R):
        out = D3()
        self.raw.robot_chest_ik(m9(rel_R), out)
        return arr(out)

    def robot_lipm_gains(self, z_c, T_p, p1, p2, p3, g):
        out = D3()
        self.raw.robot_lipm_gains(z_c, T_p, p1, p2, p3, g, out)
        return arr(out)


# --- comparison helpers of the unit tests ---------------------------------------------------
# Scaled tolerance of C vs reference. The two compute the same law with other operation orders
# (NumPy products and sums vs the C loops), each elementary result within a few ulps
# (eps = 2.2e-16) of the other. A block step is at most ~100 flops, and the recursions of the
# state blocks contract (|1 - dt/T| < 1, the low passes average) or hold, so N steps add at
# most ~N * 100 * eps: 2000 steps -> 4.4e-11. The whole tick adds the kinematics (FK, the
# analytic IK; near the stretched knee an error is amplified by 1/sin(q_knee/2), < 1e2 where
# the IK still solves exactly) and is compared over ~1000 ticks: < 1e-9 with margin. A law
# that differs (a sign, a gain, a branch) shows as a deviation of the order of the values.
TOL = 1e-9
MAX_DEV = {}   # block name -> largest scaled deviation seen (printed by the tests' fixtures)


def deviation(actual, expected):
    """max |a - e| / max(1, |e|): absolute for values of order 1, relative for large values."""
    a = np.asarray(actual, dtype=float)
    e = np.asarray(expected, dtype=float)
    assert a.shape == e.shape, f"shape {a.shape} != {e.shape}"
    if a.size == 0:
        return 0.0
    return float(np.max(np.abs(a - e) / np.maximum(1.0, np.abs(e))))


def assert_close(actual, expected, what, block=None, tol=TOL):
    dev = deviation(actual, expected)
    if block is not None:
        MAX_DEV[block] = max(MAX_DEV.get(block, 0.0), dev)
    assert dev <= tol, f"{what}: C {np.asarray(actual)!r} vs reference {np.asarray(expected)!r} " \
                       f"(scaled deviation {dev:.3e} > {tol:g})"


def report_max_dev(block):
    print(f"\n[max scaled deviation C vs reference] {block}: {MAX_DEV.get(block, 0.0):.3e}")


def random_rotation(rng, scale=np.pi):
    """R_rpy of random angles in [-scale, scale] (pitch in [-scale/2, scale/2])."""
    from reference.rotation import R_rpy
    a = rng.uniform(-scale, scale, 3)
    return R_rpy(a[0], a[1] / 2.0, a[2])
