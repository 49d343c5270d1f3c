"""The plant description: every figure of the simulated HRP-4C that is not in the model file
(`robot_model/hrp4c.urdf`: joints, masses, inertias, limits, sole polygon), with its source.

The plant is a model of the real robot, not a partner of the controller: each figure below says
where it comes from, and `make validate` shows how the results move when the uncertain ones
(the foot bush above all) are changed. A profile is one complete description:

- `compliant` (default): the foot as humanoid feet are built, and as hrpsys-base's bushed
  simulation models build it: an ankle 6-axis F/T sensor, below it a passive rubber compliance
  (the "bush") in roll, pitch and vertical, below that the sole plate with a rubber pad touching
  the ground at six points of the sole polygon.
- `rigid`: the plant of the first releases (no bush; the sole box touches the ground at its four
  corners through a soft, heavily damped contact), kept to show what the bush changes.

No measured figure of HRP-4C's foot compliance is public. Where a figure is chosen rather than
known, the reason is given, and `make validate`'s plant-sensitivity section scales it.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Bush:
    """Passive compliance between the ankle F/T sensor and the sole plate, one spring-damper per
    axis (a Kelvin-Voigt rubber bush), hinged at the sole origin (the F/T frame), so the sensor
    above it measures the wrench the bush transmits, as on the real foot.

    Stiffness. hrpsys-base's bushed sample robot uses 1e3 N.m/rad in roll and pitch and 5e5 N/m
    vertically (MEASURED_FACTS of this project). For this 42.8 kg model standing at z_c = 0.79 m,
    1e3 N.m/rad is only 3x the gravity stiffness m g z_c = 332 N.m/rad of the robot leaning on
    its feet: a 0.8 Hz lean mode that fell after 2 steps with and without the stabilizer. The
    roll and pitch stiffness is therefore 1e4 N.m/rad, 30x m g z_c (a 3 Hz lean mode, the
    figure at which a prototype walked); the vertical 5e5 N/m is hrpsys-base's.

    Damping. hrpsys-base's 25 N.m.s/rad (a time constant C/K of 2.5 ms at its stiffness) is kept
    in roll and pitch: a rubber loss factor of about 0.05 at the 3 Hz lean mode. The vertical
    300 N.s/m gives the 0.4 kg plate a damping ratio of 0.34 on its 5e5 N/m spring (hrpsys-base's
    1e3 N.s/m would need a plate of 1 kg or more to integrate stably at 1 kHz, see armature).

    plate_mass: what hangs below the bush, the sole plate and its rubber pad: an aluminium plate
    of the sole polygon's size (0.16 m x 0.076 m x 10 mm, 0.33 kg) and a 5 mm rubber pad
    (0.07 kg). It is taken from the ankle-roll link's 1.47 kg, so the robot's mass is the model
    file's.

    travel: the bush's stops (rad, m), far beyond any load's deflection (0.1 rad is 1000 N.m).
    """

    roll_stiffness: float = 1e4       # N.m/rad
    pitch_stiffness: float = 1e4      # N.m/rad
    vertical_stiffness: float = 5e5   # N/m
    roll_damping: float = 25.0        # N.m.s/rad
    pitch_damping: float = 25.0       # N.m.s/rad
    vertical_damping: float = 300.0   # N.s/m
    plate_mass: float = 0.4           # kg
    angle_travel: float = 0.1         # rad
    vertical_travel: float = 0.01     # m

    def armature(self, dt: float) -> tuple[float, float]:
        """Rotational inertia (kg m^2) added to the plate about the roll and pitch hinges, as
        MuJoCo's joint armature adds rotor inertia: the bush's torques are explicit (PyBullet's
        joint motors are velocity constraints, not springs), and an explicit spring-damper on
        the plate's own ~1e-3 kg m^2 diverges at a 1 ms step (it needs sqrt(K/I) dt < 2 and
        C dt / I < 2). With I = max(K dt^2, C dt) both products are at most 1. At the defaults
        that is 0.025 kg m^2: the unloaded plate rings at 100 Hz instead of about 500 Hz, above
        the 5 ms control period's 100 Hz Nyquist limit, and swinging the foot at 20 rad/s^2
        costs the ankle 0.5 N.m of its 300."""
        return (max(self.roll_stiffness * dt * dt, self.roll_damping * dt),
                max(self.pitch_stiffness * dt * dt, self.pitch_damping * dt))

    def explicit_decay(self, dt: float, moved_mass: float) -> float:
        """Spectral radius of one explicit step of the vertical spring-damper on the
        `moved_mass` kg below it (the plate and the hinge links): PyBullet's update is
        semi-implicit Euler on m x'' = -K x - C x', with a = K dt^2 / m, b = C dt / m the state
        (x, v dt) maps by [[1 - a, 1 - b], [-a, 1 - b]]; below 1 a disturbance decays, above it
        grows every step (for a + 2 b > 4). Roll and pitch need no such figure: their armature
        keeps a and b at most 1. An unloaded plate (a foot in the air) is where it matters: in
        contact the ground holds the plate and the robot's mass is above the spring."""
        a = self.vertical_stiffness * dt * dt / moved_mass
        b = self.vertical_damping * dt / moved_mass
        return float(max(abs(np.linalg.eigvals(np.array([[1 - a, 1 - b], [-a, 1 - b]])))))

    def stable_dt(self, moved_mass: float, dt: float, decay: float = 0.9) -> float:
        """The largest dt / n (n = 1, 2, ...) at which explicit_decay is at most `decay`: the
        physics step at which this bush integrates stably (dt / n divides any control period
        dt divides). 0.9: a disturbance of the plate loses at least 10 % a step, where a
        radius near 1 would ring for hundreds of steps."""
        for n in range(1, 65):
            if self.explicit_decay(dt / n, moved_mass) <= decay:
                return dt / n
        raise ValueError(f"the bush's vertical spring ({self.vertical_stiffness:g} N/m, "
                         f"{self.vertical_damping:g} N.s/m on {moved_mass:g} kg) needs a "
                         f"physics step below {dt / 64:g} s")

    def static_sink(self, load: float) -> float:
        """m, vertical deflection under `load` N."""
        return load / self.vertical_stiffness

    def scaled(self, factor: float) -> "Bush":
        """The stiffnesses (roll, pitch, vertical) times `factor`; damping and mass kept."""
        if not factor > 0:
            raise ValueError("the bush stiffness factor must be positive")
        return dataclasses.replace(self, roll_stiffness=self.roll_stiffness * factor,
                                   pitch_stiffness=self.pitch_stiffness * factor,
                                   vertical_stiffness=self.vertical_stiffness * factor)


@dataclass(frozen=True)
class SoleContact:
    """How the sole touches the ground.

    shape "spheres": `grid` (along x, along y) small spheres of `radius` whose bottoms lie in the
    sole plane on a regular grid spanning the sole polygon (corners included), so the support
    polygon is the model file's and each sphere gives one contact point on any terrain: boxes,
    tilted tiles, edges (a box sole on a box gives 4 points on flat ground but 1-2 on an edge or
    a height field: MEASURED_FACTS). shape "box": the model file's sole box.

    stiffness, damping: per contact point (PyBullet's contactStiffness / contactDamping,
    solved implicitly as ERP/CFM). lateral, spinning, rolling friction: Bullet's coefficients;
    Bullet combines a pair as the product of the lateral ones and as
    spinning_a * lateral_b + spinning_b * lateral_a for spinning and rolling.
    """

    shape: str = "spheres"
    grid: tuple = (3, 2)
    radius: float = 0.004              # m
    stiffness: float = 1.6e6           # N/m per point
    damping: float = 650.0             # N.s/m per point
    lateral_friction: float = 0.9
    spinning_friction: float = 0.012   # m
    rolling_friction: float = 0.0      # m

    @property
    def points(self) -> int:
        return self.grid[0] * self.grid[1] if self.shape == "spheres" else 4

    def static_sink(self, load: float) -> float:
        """m, the pad's compression under `load` N spread over all points."""
        return load / (self.points * self.stiffness)


@dataclass(frozen=True)
class Servos:
    """The joint servos: PyBullet POSITION_CONTROL, the model file's effort as torque limit.

    A PyBullet position motor is a velocity-level constraint, not a PD: each physics step sets
    the joint velocity to position_gain (q_target - q) / dt + v_target (velocity_gain 1), with
    at most the torque limit. It amounts to a servo of infinite static stiffness up to the torque
    limit (a load does not deflect it) with a first-order position bandwidth of
    position_gain / dt = 100 rad/s (16 Hz, a 10 ms time constant), as HRP-4C's high-gain PD joint
    servos behave for loads within their limits (II-C: the stabilizer is built on joint position
    servos). The 5 ms references are interpolated at the physics rate with their slope fed
    forward, as a servo layer does. Torque limits (model file): legs 300, chest 200, arms 100,
    neck 50, hands and face 10 N.m. No measurement has asked for a softer servo: the foot bush
    carries the compliance the paper's model needs.
    """

    position_gain: float = 0.1
    velocity_gain: float = 1.0
    velocity_feedforward: bool = True


# The neck, face, arm and hand joints: nothing in the stabilizer moves them (the FMU passes
# their references through; it moves the legs and the chest), and the patterns of this project
# hold them still.
HEAD_ARM_AND_HAND_JOINTS = (
    "NECK_Y", "NECK_R", "NECK_P", "EYEBROW_P", "EYELID_P", "EYE_P", "EYE_Y", "MOUTH_P",
    "LOWERLIP_P", "UPPERLIP_P", "CHEEK_P",
    *(f"{side}_{j}" for side in "RL" for j in ("SHOULDER_P", "SHOULDER_R", "SHOULDER_Y",
                                               "ELBOW_P", "WRIST_Y", "WRIST_R", "HAND_J0",
                                               "HAND_J1")))


@dataclass(frozen=True)
class Physics:
    """Fixed step 1 ms (the servos' and the bush's integration step) and 15 PGS iterations of
    Bullet's solver (against 200 iterations, a +-2 cm CoM sway differs by 1.2 mm of ZMP and
    0.1 mm of CoM; 20-50 are no better until 100).

    `lockable_joints`: servo joints that PyBullet simulates as fixed joints at their reference
    when the run's pattern holds that reference constant (`locked_joints_of`). Each position
    motor is a constraint row of Bullet's solver, and the 42 motors are most of its step's cost
    (75-85 %, measured when the plant was first built); a position motor holding a constant
    reference is already a rigid joint up to its torque limit (`Servos`), so the locked joint
    is the same model for as long as the servo would not saturate. Measured with a motor on
    every joint (`--servo-every-joint`): the largest torque of any of these joints is 3.4 N.m
    (NECK_P, 7 % of its limit) over the paper's 20-step walk, 3.7 N.m under a 26 N s sideways
    push standing. Locking them took the physics of the paper's 20-step walk from 3,271-3,997
    to 1,658-1,828 us a 5 ms period (two runs each); its outcomes and the outdoor and push campaigns' are the same but
    one push interval, the lateral tracking figures moved towards the 50-iteration ones (README,
    "Running the closed loop"). MuJoCo's servos cost little and it simulates every joint as a
    servo."""

    dt: float = 1e-3
    solver_iterations: int = 15
    lockable_joints: tuple = HEAD_ARM_AND_HAND_JOINTS


@dataclass(frozen=True)
class PlantDescription:
    name: str
    bush: Bush | None = field(default_factory=Bush)
    sole: SoleContact = field(default_factory=SoleContact)
    servos: Servos = field(default_factory=Servos)
    physics: Physics = field(default_factory=Physics)

    def with_bush_scale(self, factor: float) -> "PlantDescription":
        if self.bush is None:
            if factor != 1.0:
                raise ValueError(f"plant profile {self.name!r} has no bush to scale")
            return self
        return dataclasses.replace(self, name=f"{self.name}:x{factor:g}",
                                   bush=self.bush.scaled(factor))

    def static_sink(self, load_per_foot: float) -> float:
        """m, how far a sole sinks below where it first touches under `load_per_foot` N."""
        return ((self.bush.static_sink(load_per_foot) if self.bush else 0.0)
                + self.sole.static_sink(load_per_foot))

    def describe(self) -> dict:
        return dataclasses.asdict(self)


# The rigid profile's contact: 5e5 N/m and 9e3 N.s/m per corner, a 10 mm rubber sole of about
# 1.6 MPa over the polygon (2e6 N/m per foot, 0.12 mm standing sink); softer soles rolled a
# standing foot by 2 degrees, and rigid servos on a rigid double support are statically
# indeterminate (the load split drifts). No torsional friction: the plant of the first releases.
RIGID_SOLE = SoleContact(shape="box", stiffness=5e5, damping=9e3, spinning_friction=0.0,
                         rolling_friction=0.0)

PROFILES = {
    "compliant": PlantDescription("compliant"),
    "rigid": PlantDescription("rigid", bush=None, sole=RIGID_SOLE),
}


def locked_joints_of(description: PlantDescription, joint_names, ref_q) -> dict:
    """{joint name: angle} of the lockable joints whose reference (ref_q: (ticks, joints) in
    the order of joint_names) is the same at every tick."""
    ref_q = np.asarray(ref_q, float)
    out = {}
    for j, name in enumerate(joint_names):
        if name in description.physics.lockable_joints:
            col = ref_q[:, j]
            if np.all(col == col[0]) and np.isfinite(col[0]):
                out[name] = float(col[0])
    return out


def plant_description(profile: str = "compliant", bush_scale: float = 1.0) -> PlantDescription:
    """The description of a named profile, its bush stiffness scaled by `bush_scale`."""
    if profile not in PROFILES:
        raise ValueError(f"unknown plant profile {profile!r}; one of {', '.join(PROFILES)}")
    d = PROFILES[profile]
    return d if bush_scale == 1.0 else d.with_bush_scale(bush_scale)
