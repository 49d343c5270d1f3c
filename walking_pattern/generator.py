"""The walking pattern generator: footsteps -> ZMP reference -> CoM by preview control ->
swing feet -> pelvis and joints by the FMU's IK. ``generate()`` returns a ``Pattern``.

Pipeline (one sample every dt = 5 ms):

1. footstep plan (``footsteps.make_plan``), lateral separation = the model's hip distance;
2. ZMP reference inside the support polygon (``zmp_reference``);
3. horizontal CoM by preview control of the cart-table model at height z_c
   (``preview_control.PreviewController``, Kajita 2003);
4. sole poses: stance feet on their footsteps, swing feet on ``swing.swing_pose``;
5. posture (``whole_body.WholeBodySolver``): pelvis at a fixed height chosen so that the CoM of
   the initial standing pose is z_c above the ground, pelvis x, y such that the whole-body CoM is
   the planned one (residual stated in ``Pattern.com_residual``), legs by the CasADi IK;
6. second stage of the preview control (``multibody_zmp``, Kajita 2003 IV-B): the ZMP of the
   whole multibody model along the posture is compared with the reference, the error run
   through the preview controller again, its CoM added to the plan and the pelvis placed again
   (``multibody_passes`` times; 0 leaves the cart-table pattern).

Default CoM height z_c = 0.79 m (DEFAULT_COM_HEIGHT). This model's CoM is 0.844 m above the
soles with straight legs; at z_c = 0.79 m the pelvis stands 0.7135 m high, the knees are bent
0.90 rad standing and at least 0.55 rad at the longest reach of the walks (the double support
of the 0.265 m steps), away from the stretched singularity (paper III-E). The margin is what
the stabilizer needs: its foot force difference control raises a hip by up to
force_diff.max_z / 2 = 0.02 m, and at 0.79 m every leg keeps more than that in reserve before
the stretched knee (26 mm on the paper walk; 14 mm at 0.80 m, too little); the ankles keep
more than foot_damping.max_angle = 0.15 rad from their limits for the foot torque damping.
Lower is safer for reach but costs knee torque and looks crouched. The paper's z_c = 0.87 m
is the real HRP-4C's; this model cannot stand that high. Set the FMU's lipm.z_c to the
pattern's z_c (sidecar metadata).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robot_model import load_model

from .footsteps import SIDES, FootstepPlan, make_plan
from .multibody_zmp import multibody_zmp
from .preview_control import GRAVITY, PreviewController
from .swing import DEFAULT_LIFT, DEFAULT_MARGIN, swing_pose
from .whole_body import Soles, WholeBodySolver
from .zmp_reference import polygon_centre_offset, zmp_reference

DEFAULT_COM_HEIGHT = 0.79       # m, see the module docstring
DEFAULT_PREVIEW_TIME = 1.6      # s, Kajita 2003
COM_TOLERANCE = 1e-10           # m, horizontal CoM residual the pelvis placement iterates to
# Second-stage passes: the multibody ZMP error of the outdoor walk is 19.3 mm RMS sagittally
# with none, 2.7 mm after one, 0.4 mm after two, 0.07 mm after three; two leave well under a
# tenth of the distributor's 10 mm polygon margin for twice the cost of the cart-table pattern.
DEFAULT_MULTIBODY_PASSES = 2

# Support phase codes, as the FMU's diag.phase (docs/controller.md §2.3).
PHASE_DS, PHASE_SS_R, PHASE_SS_L, PHASE_NONE = 0, 1, 2, 3


@dataclass
class Pattern:
    """A walking pattern sampled every dt. Arrays have one row per sample (N rows).

    time (N,) s; q (N, 42) rad, model joint order (joint_names); base (N, 6): pelvis x, y, z (m),
    roll, pitch, yaw (rad), R = Rz(yaw) Ry(pitch) Rx(roll); zmp (N, 2) ZMP reference, world, m;
    contact (N, 2) bool, right and left; com (N, 3) the planned CoM (x, y by the two-stage
    preview control, z = z_c); com_vel, com_acc (N, 2) its horizontal velocity and
    acceleration; soles (N, 2, 4) planned sole poses (x, y, z, yaw) of the right and left foot;
    com_residual (N,) m, the horizontal distance of the whole-body CoM of (base, q) from com;
    plan: the footstep plan; metadata: scenario, parameters, z_c, pelvis height, ... (what the
    JSON sidecar holds).
    """
    time: np.ndarray
    q: np.ndarray
    base: np.ndarray
    zmp: np.ndarray
    contact: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    soles: np.ndarray
    com_residual: np.ndarray
    plan: FootstepPlan
    joint_names: tuple
    metadata: dict = field(default_factory=dict)

    @property
    def footsteps(self):
        return self.plan.footsteps

    @property
    def dt(self) -> float:
        return self.plan.dt

    @property
    def z_c(self) -> float:
        return float(self.metadata["z_c"])

    @property
    def phase(self) -> np.ndarray:
        """Support phase per sample as the FMU's diag.phase: 0 double support, 1 right foot only,
        2 left foot only (3 neither: not in a generated pattern)."""
        r, l = self.contact[:, 0], self.contact[:, 1]
        return np.select([r & l, r, l], [PHASE_DS, PHASE_SS_R, PHASE_SS_L], PHASE_NONE)

    def __len__(self):
        return len(self.time)


def sole_trajectories(plan: FootstepPlan, lift: float, margin: float = DEFAULT_MARGIN):
    """(soles (N, 2, 4): poses x, y, z, yaw of the right and left sole; contact (N, 2) bool):
    a foot on the ground stands on its footstep, a swinging one follows swing.swing_pose."""
    n = plan.n_samples
    soles = np.empty((n, 2, 4))
    contact = np.empty((n, 2), dtype=bool)
    steps = plan.footsteps
    for i, phase in enumerate(plan.phases):
        last = i == len(plan.phases) - 1
        k = np.arange(phase.k_start, phase.k_end + (1 if last else 0))
        for column in range(len(SIDES)):
            index = phase.stance[column]
            contact[k, column] = index >= 0
            if index >= 0:
                f = steps[index]
                soles[k, column] = (f.x, f.y, 0.0, f.yaw)
            else:
                s = (k - phase.k_start) / (phase.k_end - phase.k_start)
                soles[k, column] = swing_pose(s, steps[phase.swing_from], steps[phase.swing_to],
                                              lift, margin)
    return soles, contact


def generate(scenario: str = "paper_walk", *, n_steps=None, step_length=None, period=None,
             ds_ratio=None, t_stand_start=None, t_stand_end=None, shift_time=None,
             turn_angle=None, dt=None, z_c: float = DEFAULT_COM_HEIGHT,
             lift: float = DEFAULT_LIFT, zmp_offset=None, zmp_interpolation: str = "smooth",
             preview_time: float = DEFAULT_PREVIEW_TIME, gravity: float = GRAVITY,
             com_tolerance: float = COM_TOLERANCE,
             multibody_passes: int = DEFAULT_MULTIBODY_PASSES, model=None) -> Pattern:
    """The pattern of `scenario` (footsteps.SCENARIOS). Gait arguments left None take the
    scenario's defaults (footsteps.SCENARIO_DEFAULTS). Units: m, s, rad.

    z_c: CoM height of the cart-table model; lift: swing-foot clearance; zmp_offset: (forward,
    outward) of the single-support ZMP in the sole frame (default the sole polygon's centre);
    zmp_interpolation: "smooth" or "linear" in double support; preview_time: preview horizon;
    com_tolerance: horizontal CoM residual of the pelvis placement; multibody_passes: second
    stages of the preview control against the multibody ZMP (0: the cart-table pattern).
    """
    if multibody_passes < 0:
        raise ValueError(f"multibody_passes must be >= 0, got {multibody_passes}")
    model = model or load_model()
    plan = make_plan(scenario, model.hip_distance, n_steps=n_steps, step_length=step_length,
                     period=period, ds_ratio=ds_ratio, t_stand_start=t_stand_start,
                     t_stand_end=t_stand_end, shift_time=shift_time, turn_angle=turn_angle, dt=dt)
    offset = polygon_centre_offset(model.sole) if zmp_offset is None else tuple(zmp_offset)
    zmp = zmp_reference(plan, model.sole, offset, zmp_interpolation)

    controller = PreviewController(z_c, plan.dt, preview_time, gravity=gravity)
    com_plan = controller.track(zmp)

    soles, contact = sole_trajectories(plan, lift)
    sole_set = Soles(soles[:, 0, :3], soles[:, 0, 3], soles[:, 1, :3], soles[:, 1, 3])
    solver = WholeBodySolver(model)
    height = solver.pelvis_height_for_com_height(z_c, sole_set, com_plan.position[:1])
    n = plan.n_samples
    com_xy = com_plan.position.copy()
    com_vel, com_acc = com_plan.velocity.copy(), com_plan.acceleration.copy()
    base = np.zeros((n, 6))
    zmp_errors, posture = [], None
    for stage in range(multibody_passes + 1):
        posture = solver.place_pelvis(com_xy, height, sole_set, tol=com_tolerance,
                                      previous=posture)
        if np.any(posture.ik_status != 0):
            bad = np.flatnonzero(np.any(posture.ik_status != 0, axis=1))
            raise ValueError(f"leg IK unreachable at {bad.size} samples (first t = "
                             f"{bad[0] * plan.dt:.3f} s): shorten the steps or lower z_c")
        if posture.residual.max() > com_tolerance:
            raise ValueError(f"pelvis placement did not reach the CoM tolerance {com_tolerance} m "
                             f"(residual {posture.residual.max():.2e} m after "
                             f"{posture.iterations} iterations)")
        base[:, :3] = posture.base_p
        base[:, 5] = posture.base_yaw
        error = zmp - multibody_zmp(base, posture.q, plan.dt, gravity, model)
        zmp_errors.append(error)
        if stage == multibody_passes:
            break
        # ICRA 2003 IV-B: the preview controller's CoM answer to the ZMP error, from rest
        correction = controller.track(error, initial_state=np.zeros((3, 2)))
        com_xy += correction.position
        com_vel += correction.velocity
        com_acc += correction.acceleration
    com = np.column_stack([com_xy, np.full(n, z_c)])
    metadata = {
        "scenario": scenario,
        "z_c": z_c,
        "pelvis_height": float(height),
        "dt": plan.dt,
        "gravity": gravity,
        "lift": lift,
        "zmp_offset": list(offset),
        "zmp_interpolation": zmp_interpolation,
        "preview_time": preview_time,
        "preview_weights": {"q_e": controller.q_e, "r": controller.r},
        "com_tolerance": com_tolerance,
        "com_residual_max": float(posture.residual.max()),
        "com_iterations": posture.iterations,
        "com_fk_z_range": [float(posture.com[:, 2].min()), float(posture.com[:, 2].max())],
        "zmp_tracking_error_max": float(np.abs(com_plan.zmp - zmp).max()),
        "multibody_passes": multibody_passes,
        # reference minus multibody ZMP, per axis, of the cart-table pattern and of the result
        "multibody_zmp_error_rms": [np.sqrt(np.mean(e ** 2, axis=0)).tolist()
                                    for e in (zmp_errors[0], zmp_errors[-1])],
        "multibody_zmp_error_max": [np.abs(e).max(axis=0).tolist()
                                    for e in (zmp_errors[0], zmp_errors[-1])],
    }
    return Pattern(time=plan.times(), q=posture.q, base=base, zmp=zmp, contact=contact, com=com,
                   com_vel=com_vel, com_acc=com_acc, soles=soles,
                   com_residual=posture.residual, plan=plan, joint_names=model.joint_names,
                   metadata=metadata)
