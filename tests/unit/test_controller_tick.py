"""The whole controller: build/HRP4CStabilizer.fmu, run through fmpy's low-level FMU2Slave,
against tests/reference/controller.ReferenceController tick by tick, every output variable
compared (docs/controller.md §2; <= 1e-9, relative for values above 1).

The input sequence is synthetic but realistic: a pattern made by this model's leg IK (standing,
a step on each foot with yaw, double support with the ZMP outside both soles, a flight phase,
perturbations, a fall) and measurements around it (encoders, IMU, F/T) with ZMP, force and
tilt perturbations and early/late touchdowns.
"""
import math

import numpy as np
import pytest

from reference import controller as refctrl
from reference.rotation import R_rpy
from reference.whole_body_ik import kinematics

TOL = 1e-9
# A leg whose modified pose is out of reach gets the IK's nearest solution, the exactly
# stretched knee (robot_model/leg_ik.py): it is held to the same tolerance as everything else.
IK_BOUNDARY_TOL = TOL


# --- the input sequence ---------------------------------------------------------------------
SEGMENTS = [("stand", 120), ("ds_neither", 100), ("ss_r", 160), ("ds_shift", 100),
            ("ss_l", 160), ("ds_settle", 60), ("none", 40), ("perturb", 160), ("stretch", 80),
            ("fall", 60)]


def smooth(s):
    s = min(max(s, 0.0), 1.0)
    return s * s * (3 - 2 * s)


class Scenario:
    """Inputs of tick i (a dict of FMU input names), made once and cached."""

    def __init__(self, dt=0.005, seed=1, segments=SEGMENTS, heading=0.0, origin=(0.0, 0.0)):
        """heading, origin: the whole scene turned and moved in the world (a heading near pi
        makes the double-support ground-frame yaw average across +-pi)."""
        self.heading = heading
        self.origin = np.asarray(origin, dtype=float)
        self.kin = kin = kinematics()
        self.m = m = kin.model
        self.dt = dt
        self.rng = np.random.default_rng(seed)
        self.names = list(m.joint_names)
        self.Mg = m.mass * 9.81
        f0 = kin.fk([0, 0, m.pelvis_height], [0, 0, 0], np.zeros(m.nj))
        self.y0 = f0.sole_L_p[1]
        self.bounds = []
        t = 0
        for name, n in segments:
            self.bounds.append((name, t, t + n))
            t += n
        self.n = t
        self.q_offset = self.rng.normal(0, 0.004, m.nj)
        self.inputs = [self._make(i) for i in range(self.n)]

    def segment(self, i):
        if i < 0:                       # before the start: at rest in the first segment
            return self.bounds[0][0], 0.0, 0
        for name, a, b in self.bounds:
            if a <= i < b:
                return name, (i - a) / (b - a), i - a
        return self.bounds[-1][0], 1.0, 0

    def ramp_allowed(self, i):
        """Ticks where the FMU's command limiter may slow the commands (status 1024): the
        knees stretching to out of reach (their speed grows without bound near the straight
        knee), and the first ticks after it."""
        name, _, j = self.segment(i)
        return name == "stretch" or (name == "fall" and j < SWITCH_SETTLE_TICKS)

    def rot(self, v):
        """A horizontal vector of the scene in the world."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])

    def feet(self, name, s):
        """Pattern soles (x, y, z, yaw) of [right, left], in the world."""
        R, L = self._feet(name, s)
        out = []
        for f in (R, L):
            g = f.copy()
            g[:2] = self.rot(f[:2]) + self.origin
            g[3] = f[3] + self.heading
            out.append(g)
        return out

    def _feet(self, name, s):
        R0, L0 = np.array([0.0, -self.y0, 0.0, 0.0]), np.array([0.0, self.y0, 0.0, 0.0])
        L1 = np.array([0.12, self.y0 + 0.01, 0.0, 0.15])
        R1 = np.array([0.24, -self.y0 + 0.03, 0.0, 0.3])
        order = [n for n, _ in SEGMENTS]      # the stance a segment starts from
        k = order.index(name)
        if k < order.index("ss_r"):
            return R0, L0
        if name == "ss_r":
            L = L0 + (L1 - L0) * smooth(s)
            L[2] = 0.03 * math.sin(math.pi * s)
            return R0, L
        if k < order.index("ss_l"):
            return R0, L1
        if name == "ss_l":
            R = R0 + (R1 - R0) * smooth(s)
            R[2] = 0.025 * math.sin(math.pi * s)
            return R, L1
        return R1, L1

    def attitude(self, i):
        """The measured robot's pelvis (roll, pitch, yaw) at tick i: the pattern's plus a sway,
        a perturbation, and a fall at the end."""
        t = i * self.dt
        name, s, _ = self.segment(i)
        R, L = self.feet(name, s)
        roll = 0.01 * math.sin(2.1 * t) + 0.015 * math.sin(3.0 * t)
        pitch = 0.02 * math.sin(1.3 * t) + 0.01 * math.cos(2.0 * t)
        if name == "perturb":
            roll += 0.05 * math.sin(2 * math.pi * s)
        if name == "fall":
            roll += 0.7 * smooth(s)
        return roll, pitch, (R[3] + L[3]) / 2

    def _make(self, i):
        m, kin, rng, dt = self.m, self.kin, self.rng, self.dt
        t = i * dt
        name, s, j = self.segment(i)
        R, L = self.feet(name, s)
        mid = (R + L) / 2
        # pattern contacts
        cR, cL = {"ss_r": (True, False), "ss_l": (False, True), "none": (False, False)}.get(
            name, (True, True))
        # pelvis: over the support, mean foot yaw, small roll/pitch
        sway = {"ss_r": -0.03 * math.sin(math.pi * s), "ss_l": 0.03 * math.sin(math.pi * s)}.get(
            name, 0.0)
        depth = 0.06
        if name == "stretch":           # knees nearly straight: modified legs out of reach
            depth = 0.06 - 0.055 * smooth(2 * s)
        base_p = np.r_[mid[:2] + self.rot([-0.01, sway]), m.pelvis_height - depth]
        base_rpy = np.array([0.01 * math.sin(2.1 * t), 0.02 * math.sin(1.3 * t), mid[3]])
        B = R_rpy(*base_rpy)
        q = np.zeros(m.nj)
        for side, foot in ((0, R), (1, L)):
            p = np.array([foot[0], foot[1], foot[2]])
            Rs = R_rpy(0.0, 0.0, foot[3])
            q6, st = kin.leg_ik(side, B.T @ (p - base_p), B.T @ Rs)
            assert not st, (i, side)
            q[kin.leg_index[side]] = q6
        ci = kin.chest_index
        q[ci] = [0.05 + 0.03 * math.sin(0.9 * t), 0.02 * math.sin(1.1 * t), 0.05 * math.sin(0.7 * t)]
        ramp = smooth(min(s, 1.0 - s) / 0.3) if name == "perturb" else 0.0
        # chest roll near its limit: the chest control clamps (ramped in and out, a pattern
        # does not jump: the FMU's command limiter would slow the jump, status 1024)
        q[ci[1]] += (0.40 - q[ci[1]]) * ramp
        arms = np.arange(m.nj) >= kin.chest_index[-1] + 1
        q[arms] = np.clip(0.3 * np.sin(0.5 * t + np.arange(m.nj)[arms]), m.lower[arms],
                          m.upper[arms])
        # pattern ZMP
        pR, pL = R[:2], L[:2]
        if name == "stand":
            zmp = mid[:2] + 0.01 * self.rot([math.cos(3 * t), math.sin(3 * t)])
        elif name == "ds_neither":      # ahead of the feet, sweeping sideways
            zmp = mid[:2] + self.rot([0.2 * math.sin(math.pi * s),
                                      0.12 * math.sin(3 * math.pi * s)])
        elif name == "ss_r":            # sometimes outside the support sole
            zmp = pR + self.rot([0.02 + 0.12 * math.sin(2 * math.pi * s), 0.01])
        elif name == "ds_shift":
            zmp = pR + (pL - pR) * smooth(s)
        elif name == "ss_l":
            zmp = pL + self.rot([0.03 * math.sin(2 * math.pi * s), -0.06 * math.sin(math.pi * s)])
        elif name == "perturb":
            zmp = pL + (mid[:2] - pL) * smooth(s)
        elif name == "stretch":
            zmp = pL.copy()
        else:
            zmp = mid[:2].copy()
        # measured pelvis attitude; the gyro measures its body rates (plus bias and noise)
        roll, pitch, yaw = self.attitude(i)
        acc = R_rpy(roll, pitch, yaw).T @ np.array([0, 0, 9.81]) \
            + [0.3 * math.sin(5 * t), 0.2 * math.cos(4 * t), 0.0] + rng.normal(0, 0.05, 3)
        a1 = np.array(self.attitude(i + 1))
        a0 = np.array(self.attitude(i - 1))
        dphi, dtheta, dpsi = (a1 - a0) / (2 * dt)
        gyro = np.array([dphi - math.sin(pitch) * dpsi,
                         math.cos(roll) * dtheta + math.sin(roll) * math.cos(pitch) * dpsi,
                         -math.sin(roll) * dtheta + math.cos(roll) * math.cos(pitch) * dpsi]) \
            + [0.01, -0.005, 0.002] + rng.normal(0, 0.01, 3)
        # encoders
        sq = q + self.q_offset + 0.003 * np.sin(2 * t + np.arange(m.nj)) \
            + rng.normal(0, 5e-4, m.nj)
        sq[ci[1]] -= 0.08 * ramp        # chest rolled the other way
        # F/T: the weight split by a measured ratio, CoPs moving over the soles
        alpha_m = {"ss_r": 1.0, "ss_l": 0.0}.get(name, None)
        if alpha_m is None:
            d = pL - pR
            alpha_m = 1 - min(max(float((zmp - pR) @ d / (d @ d)), 0.0), 1.0)
            alpha_m = min(max(alpha_m + 0.1 * math.sin(1.7 * t), 0.0), 1.0)
        if name in ("perturb", "stretch"):
            alpha_m = 0.9               # on the right foot, the pattern wants the left
        fz = np.array([alpha_m, 1 - alpha_m]) * self.Mg + rng.normal(0, 3, 2)
        if name == "ss_r":
            fz[1] = 60.0 if s > 0.9 else 3.0 + rng.normal(0, 1)     # early touchdown
        if name == "ss_l":
            fz[0] = 60.0 if s > 0.9 else 3.0 + rng.normal(0, 1)
        if name == "ds_shift" and j < 10:
            fz[1] = 15.0                # late touchdown: pattern contact, force below threshold
        if name == "none":
            fz = np.array([5.0, 4.0]) + rng.normal(0, 1, 2)   # flight: ZMP not measurable
        u = {}
        for side, key in ((0, "R"), (1, "L")):
            cx = 0.02 + 0.03 * math.sin(1.7 * t + side)
            cy = 0.01 * math.sin(2.3 * t + side)
            if name == "perturb" and side == 0:
                cx, cy = 0.095, -0.04   # CoP at the toe: large torque errors, saturation
            f = np.array([5 * math.sin(t + side), 3 * math.cos(t), fz[side]])
            mom = np.cross([cx, cy, 0.0], f) + [0, 0, 0.5 * math.sin(t)]
            for c, val in zip(("fx", "fy", "fz", "mx", "my", "mz"), np.r_[f, mom]):
                u[f"sensor.ft.{key}.{c}"] = float(val)
        for c, val in zip("xyz", gyro):
            u[f"sensor.imu.gyro.{c}"] = float(val)
        for c, val in zip("xyz", acc):
            u[f"sensor.imu.acc.{c}"] = float(val)
        for c, val in zip(("x", "y", "z", "roll", "pitch", "yaw"), np.r_[base_p, base_rpy]):
            u[f"ref.base.{c}"] = float(val)
        u["ref.zmp.x"], u["ref.zmp.y"] = float(zmp[0]), float(zmp[1])
        u["ref.contact.R"], u["ref.contact.L"] = cR, cL
        for k, n in enumerate(self.names):
            u[f"sensor.q.{n}"] = float(sq[k])
            u[f"ref.q.{n}"] = float(q[k])
        return u


@pytest.fixture(scope="module")
def scenario():
    return Scenario()


@pytest.fixture(scope="module")
def turned_scenario():
    """The same scene facing almost -x, elsewhere: foot yaws 3.05 .. 3.35 rad, across pi."""
    return Scenario(seed=2, heading=3.05, origin=(1.5, -2.0))


# --- the FMU through fmpy -------------------------------------------------------------------
class Fmu:
    def __init__(self, fmu_path, unzipdir, params, start_time=0.0):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        self.md = md = read_model_description(str(fmu_path))
        self.vars = {v.name: v for v in md.modelVariables}
        unzip = extract(str(fmu_path), unzipdir=str(unzipdir))
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName="tick_test")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=start_time)
        self.set(params)
        self.fmu.enterInitializationMode()
        self.outputs = [v.name for v in md.modelVariables if v.causality == "output"]
        self._groups = {}

    def set(self, values):
        by_type = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for name, value in values.items():
            v = self.vars[name]
            by_type[v.type][0].append(v.valueReference)
            by_type[v.type][1].append(value)
        if by_type["Real"][0]:
            self.fmu.setReal(*by_type["Real"])
        if by_type["Integer"][0]:
            self.fmu.setInteger(by_type["Integer"][0], [int(x) for x in by_type["Integer"][1]])
        if by_type["Boolean"][0]:
            self.fmu.setBoolean(by_type["Boolean"][0], [bool(x) for x in by_type["Boolean"][1]])

    def get(self, names):
        key = tuple(names)
        if key not in self._groups:
            g = {"Real": [], "Integer": [], "Boolean": []}
            for n in names:
                g[self.vars[n].type].append(n)
            self._groups[key] = {t: (ns, [self.vars[n].valueReference for n in ns])
                                 for t, ns in g.items()}
        out = {}
        for t, (ns, vrs) in self._groups[key].items():
            if not vrs:
                continue
            vals = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                    "Boolean": self.fmu.getBoolean}[t](vrs)
            out.update(zip(ns, vals))
        return out

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


# --- comparison -----------------------------------------------------------------------------
# diag.status bits of the controller's tick (docs/controller.md 2.12), which the reference
# computes; the higher bits are the FMU's fault handling around the tick (model.c,
# docs/faults.md), outside the reference: the runs here must not wake it (else cmd.q would be
# the fault layer's, not the controller's), so those bits must be 0 in every compared tick.
CONTROLLER_STATUS_BITS = 511
# The fault handling's own actions that would change cmd.q in these runs are turned off: the
# fall behaviour (default fall.mode 2 crouches) and the blend after a switch change.
FAULT_LAYER_OFF = {"fall.mode": 0, "enable.blend_time": 0.0}
# A switch changed mid-run makes the controller's command jump (a chest modification of up to
# chest.max_angle vanishes at once): the FMU's command limiter ramps it at the joints' velocity
# limits (status 1024). For this many ticks after a change, cmd.q is not compared and bit 1024
# is allowed; after them the commands must be the controller's again.
SWITCH_SETTLE_TICKS = 40
RAMP_BIT = 1024


class Comparator:
    def __init__(self, ref, fmu_outputs):
        self.max_dev = {}
        self.ramped = 0
        self.leg_names = {side: [f"cmd.q.{n}" for n in ref.kin.model.joint_names
                                 if n.startswith("RL"[side] + "_")] for side in (0, 1)}
        assert set(fmu_outputs) == set(ref.outputs), \
            f"outputs differ: FMU only {set(fmu_outputs) - set(ref.outputs)}, reference only " \
            f"{set(ref.outputs) - set(fmu_outputs)}"

    def compare(self, c, r, what, ramping=False):
        """ramping: the FMU may be ramping a jump of the commands (see SWITCH_SETTLE_TICKS)."""
        bad = []
        if ramping and int(c["diag.status"]) & RAMP_BIT:
            self.ramped += 1
            c = dict(c, **{n: r[n] for n in r if n.startswith("cmd.q.")},
                     **{"diag.status": int(c["diag.status"]) & ~RAMP_BIT})
        status = r["diag.status"]
        loose = set()
        for side, bit in ((0, 1), (1, 2)):
            if status & bit:
                loose.update(self.leg_names[side])
        for name, rv in r.items():
            cv = c[name]
            if name == "diag.status":
                if int(cv) & ~CONTROLLER_STATUS_BITS:
                    bad.append(f"diag.status: C {cv}: the fault handling acted")
                if int(cv) & CONTROLLER_STATUS_BITS != rv:
                    bad.append(f"{name}: C {cv} vs reference {rv}")
                continue
            if isinstance(rv, bool) or isinstance(rv, int):
                if (bool(cv) if isinstance(rv, bool) else int(cv)) != rv:
                    bad.append(f"{name}: C {cv} vs reference {rv}")
                continue
            dev = abs(cv - rv) / max(1.0, abs(rv))
            self.max_dev[name] = max(self.max_dev.get(name, 0.0), dev)
            if dev > (IK_BOUNDARY_TOL if name in loose else TOL) or not math.isfinite(cv):
                bad.append(f"{name}: C {cv!r} vs reference {rv!r} (scaled deviation {dev:.3e})")
        assert not bad, f"{what}:\n  " + "\n  ".join(bad[:20])

    def summary(self, label):
        worst = sorted(self.max_dev.items(), key=lambda kv: -kv[1])[:5]
        print(f"\n[{label}] largest scaled deviations: " +
              ", ".join(f"{n} {d:.2e}" for n, d in worst))


def run_against_reference(fmu_path, tmp_path, scenario, params, h_factor=1, changes=None,
                          label="", ticks=None, hook=None, start_time=0.0):
    """Run FMU and reference side by side; h = h_factor * dt (doStep runs every tick of
    (t, t + h]); `changes` = {tick: {name: value}} of tunable parameters, applied before the
    step that runs that tick. Returns (reference outputs per tick, statistics)."""
    params = dict(FAULT_LAYER_OFF, **params)
    ref = refctrl.ReferenceController(params)
    fmu = Fmu(fmu_path, tmp_path / "fmu", params, start_time=start_time)
    cmp_ = Comparator(ref, fmu.outputs)
    n = scenario.n if ticks is None else ticks
    dt = ref.params["dt"]
    seen = []
    try:
        fmu.set(scenario.inputs[0])
        fmu.fmu.exitInitializationMode()
        r = ref.tick(scenario.inputs[0])
        ref.end_step()
        c = fmu.get(ref.outputs)
        cmp_.compare(c, r, "tick 0 (exitInitializationMode)")
        calc = fmu.get(["lipm.K1", "lipm.K2", "lipm.K3"])
        for k, val in ref.last_calculated.items():
            assert abs(calc[k] - val) <= TOL * max(1.0, abs(val)), (k, calc[k], val)
        seen.append((r, dict(ref.last)))
        k = 1                            # next tick to run
        step = 0
        h = h_factor * dt
        while k < n:
            t = start_time + step * h    # how masters compute the communication points
            # the ticks of (t, t + h]
            ticks_now = [kk for kk in range(k, k + int(h_factor) + 2)
                         if t - start_time < kk * dt <= t - start_time + h + 1e-9 * dt]
            if ticks_now and ticks_now[-1] >= n:
                break
            u = scenario.inputs[ticks_now[0] if ticks_now else k]
            if changes:
                for kk in ticks_now:
                    if kk in changes:
                        fmu.set(changes[kk])
                        ref.set_parameters(changes[kk])
            fmu.set(u)
            ref.set_inputs(u)
            if hook:                     # may set more inputs on both
                hook(fmu, ref, ticks_now)
            fmu.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            for kk in ticks_now:
                r = ref.tick()
                seen.append((r, dict(ref.last)))
            ref.end_step()
            k += len(ticks_now)
            c = fmu.get(ref.outputs)
            ramping = any(0 <= k - 1 - kk < SWITCH_SETTLE_TICKS for kk in (changes or {})) \
                or scenario.ramp_allowed(k - 1)
            cmp_.compare(c, r, f"{label} step {step} (t = {t:.4f}, last tick {k - 1})", ramping)
            assert c["diag.tick"] == k - 1
            calc = fmu.get(["lipm.K1", "lipm.K2", "lipm.K3"])
            for name, val in ref.last_calculated.items():
                assert abs(calc[name] - val) <= TOL * max(1.0, abs(val)), (step, name)
            step += 1
    finally:
        fmu.close()
    cmp_.summary(label)
    return seen, cmp_


def coverage(seen):
    """Which branches the run went through (by the reference's own classification)."""
    cov = {"phases": set(), "neither": 0, "single": 0, "ss_limited": 0, "not_measurable": 0,
           "contact_unconfirmed": 0, "ik_unreachable": 0, "joint_clamp": 0, "foot_sat": 0,
           "chest_sat": 0, "z_sat": 0, "fallen": 0, "tau0x_neg": 0, "tau0x_pos": 0,
           "late_touchdown": 0, "correction_bounded": 0, "landing_offset": 0,
           "ground_neutral": 0, "touchdown_gain": 0, "measured_ds_outside_pattern_ds": 0,
           "landing_modes": set()}
    for r, last in seen:
        cov["phases"].add(r["diag.phase"])
        d = last["dist"]
        cov["neither" if d.case_neither else "single"] += 1
        if d.case_neither:
            cov["tau0x_neg" if d.tau0_prime[0] < 0 else "tau0x_pos"] += 1
        st = r["diag.status"]
        cov["not_measurable"] += bool(st & 16)
        cov["ik_unreachable"] += bool(st & 3)
        cov["joint_clamp"] += bool(st & 4)
        cov["contact_unconfirmed"] += (r["diag.phase"] in (0, 1) and not r["diag.contact.R"]) or \
            (r["diag.phase"] in (0, 2) and not r["diag.contact.L"])
        cov["foot_sat"] += any(abs(r[f"ctrl.foot.{s}.{a}"]) == 0.15 for s in "RL"
                               for a in ("roll", "pitch"))
        cov["chest_sat"] += any(abs(r[f"ctrl.chest.{a}"]) == 0.15 for a in ("roll", "pitch"))
        cov["z_sat"] += abs(r["ctrl.z_ctrl"]) == 0.04
        cov["fallen"] += r["diag.fallen"]
        cov["late_touchdown"] += bool(st & 128)
        cov["correction_bounded"] += bool(st & 256)
        cov["landing_offset"] += r["ctrl.landing.R.z"] != 0 or r["ctrl.landing.L.z"] != 0
        cov["ground_neutral"] += bool(np.any(last["neutral"] != 0))
        cov["landing_modes"].update(last["landing_mode"])
        ph = r["diag.phase"]
        pc = (ph in (0, 1), ph in (0, 2))
        cov["touchdown_gain"] += any(not pc[i] and (r["diag.contact.R"], r["diag.contact.L"])[i]
                                     for i in (0, 1))
        cov["measured_ds_outside_pattern_ds"] += ph != 0 and r["diag.contact.R"] and \
            r["diag.contact.L"]
        if r["diag.phase"] in (1, 2):
            cov["ss_limited"] += bool(np.any(np.abs(d.p - np.array(
                [r["ctrl.zmp.x"], r["ctrl.zmp.y"]])) > 1e-12))
    return cov


# --- the tests ------------------------------------------------------------------------------
def test_default_parameters(fmu_path, tmp_path, scenario):
    """Default parameters, h = dt; mid-run changes of tunable parameters (a pole: the gains
    are recomputed; the chest control switched off and on again)."""
    changes = {500: {"lipm.pole1": -10.0}, 700: {"enable.chest": False},
               760: {"enable.chest": True}}
    seen, _ = run_against_reference(fmu_path, tmp_path, scenario, {}, changes=changes,
                                    label="defaults")
    cov = coverage(seen)
    print(f"\ncoverage: {cov}")
    assert cov["phases"] == {0, 1, 2, 3}
    for key in ("neither", "single", "ss_limited", "not_measurable", "contact_unconfirmed",
                "ik_unreachable", "joint_clamp", "foot_sat", "chest_sat", "fallen",
                "late_touchdown", "correction_bounded", "landing_offset", "ground_neutral",
                "touchdown_gain", "measured_ds_outside_pattern_ds"):
        assert cov[key] > 0, f"the run did not reach branch {key}: {cov}"
    assert cov["landing_modes"] == {0, 1, 2, 3}, cov


def test_variant_parameters(fmu_path, tmp_path, turned_scenario):
    """The other modes: the preliminary controller (eq. 24) with p_aux, the foot heights of
    eq. 19-20, a third pole of its own, no CoM velocity filter, gains that saturate z_ctrl."""
    params = {"lipm.mode": 1, "lipm.p_aux.x": 0.02, "lipm.p_aux.y": -0.01,
              "force_diff.mode": 1, "lipm.pole3_is_minus_omega": False, "lipm.pole3": -5.0,
              "estimator.com_vel_T": 0.0, "force_diff.D": 1500.0, "foot_damping.D_roll": 30.0,
              "chest.k_C": 20.0, "contact.fz_threshold": 40.0, "fall.tilt_limit": 0.3}
    changes = {600: {"lipm.mode": 0}}
    seen, _ = run_against_reference(fmu_path, tmp_path, turned_scenario, params,
                                    changes=changes, label="variant")
    cov = coverage(seen)
    print(f"\ncoverage: {cov}")
    assert cov["z_sat"] > 0 and cov["ik_unreachable"] > 0 and cov["fallen"] > 0


def test_all_blocks_disabled_pass_ref_q(fmu_path, tmp_path, scenario):
    """enable.* all false: cmd.q == ref.q exactly, every tick; all other outputs compared."""
    params = {"enable.lipm": False, "enable.chest": False, "enable.foot_damping": False,
              "enable.force_diff": False, "enable.landing": False}
    names = [f"cmd.q.{n}" for n in scenario.names]
    exact = []

    def hook(fmu, ref, ticks):
        exact.append(ticks)

    seen, _ = run_against_reference(fmu_path, tmp_path, scenario, params, label="disabled",
                                    ticks=300, hook=hook)
    # the comparison above is to 1e-9; here bit for bit, from the FMU itself
    fmu = Fmu(fmu_path, tmp_path / "fmu2", dict(FAULT_LAYER_OFF, **params))
    try:
        fmu.set(scenario.inputs[0])
        fmu.fmu.exitInitializationMode()
        for k in range(0, 500):
            if k:
                fmu.set(scenario.inputs[k])
                fmu.fmu.doStep(currentCommunicationPoint=(k - 1) * 0.005,
                               communicationStepSize=0.005)
            got = fmu.get(names)
            want = scenario.inputs[k]
            assert all(got[n] == want[n.replace("cmd.q.", "ref.q.")] for n in names), k
            out = fmu.get(["ctrl.zmp.x", "ctrl.z_ctrl", "ctrl.pelvis_roll", "ctrl.chest.roll",
                           "ctrl.foot.R.pitch"])
            assert out["ctrl.z_ctrl"] == 0 and out["ctrl.pelvis_roll"] == 0
            assert out["ctrl.chest.roll"] == 0 and out["ctrl.foot.R.pitch"] == 0
    finally:
        fmu.close()


@pytest.mark.parametrize("h_factor, start_time", [(2, 0.0), (0.5, 0.0), (1, 0.37)])
def test_communication_step_not_dt(fmu_path, tmp_path, scenario, h_factor, start_time):
    """doStep(t, h) runs every tick k with t0 + k dt in (t, t + h]: two ticks per step for
    h = 2 dt (the inputs held over the step), one tick every other step for h = dt / 2; a start
    time t0 other than 0."""
    run_against_reference(fmu_path, tmp_path, scenario, {}, h_factor=h_factor,
                          label=f"h = {h_factor} dt, t0 = {start_time}", ticks=200,
                          start_time=start_time)


@pytest.mark.parametrize("h_factor", [1, 2])
def test_rejected_input(fmu_path, tmp_path, h_factor):
    """A non-finite input: fmi2SetReal rejects it (the last good value is kept) and every tick
    of that communication step sets status bit 32, so the master sees it after fmi2DoStep
    whatever h is; the next step is clean. Alone and inside a batch of valid values."""
    from fmpy.fmi1 import FMICallException
    sc = Scenario(segments=[("stand", 60)])
    log = []

    def hook(fmu, ref, ticks):
        if ticks[0] == 21:
            bad = {"sensor.ft.R.fz": float("nan")}
        elif ticks[0] == 41:
            bad = dict(sc.inputs[41], **{"ref.zmp.x": float("inf"), "sensor.q.R_KNEE_P": 1.0})
        else:
            return
        try:
            fmu.set(bad)
            log.append((ticks[0], "accepted"))
        except FMICallException as e:
            log.append((ticks[0], f"status {e.status}"))
        ref.set_inputs(bad)

    seen, _ = run_against_reference(fmu_path, tmp_path, sc, {}, label="rejected", hook=hook,
                                    h_factor=h_factor)
    status = [r["diag.status"] & 32 for r, _ in seen]
    expected = [21, 41] if h_factor == 1 else [21, 22, 41, 42]
    assert [k for k, st in enumerate(status) if st] == expected, status
    print(f"\nfmi2SetReal of a non-finite value: {log}")


def test_reset_restarts(fmu_path, tmp_path, scenario):
    """fmi2Reset: the second run from tick 0 is the reference's first run again."""
    fmu = Fmu(fmu_path, tmp_path / "fmu", {})
    ref = refctrl.ReferenceController()
    cmp_ = Comparator(ref, fmu.outputs)
    try:
        for run in range(2):
            ref.reset()
            fmu.set(scenario.inputs[0])
            fmu.fmu.exitInitializationMode()
            cmp_.compare(fmu.get(ref.outputs), ref.tick(scenario.inputs[0]), f"run {run} tick 0")
            ref.end_step()
            for k in range(1, 80):
                fmu.set(scenario.inputs[k])
                fmu.fmu.doStep(currentCommunicationPoint=(k - 1) * 0.005,
                               communicationStepSize=0.005)
                cmp_.compare(fmu.get(ref.outputs), ref.tick(scenario.inputs[k]),
                             f"run {run} tick {k}")
                ref.end_step()
            if run == 0:
                fmu.fmu.reset()
                fmu.fmu.setupExperiment(startTime=0.0)
                fmu.fmu.enterInitializationMode()
    finally:
        fmu.close()


@pytest.mark.parametrize("where", ["right sole", "left sole", "between the soles",
                                   "ahead of both soles"])
def test_reference_with_a_perfect_plant_comes_to_rest(where):
    """Physical consistency of the reference as a whole (sign conventions end to end): a plant
    that realises the reference forces and torques of the last tick exactly (F/T sensors read
    f = f^d, m = -tau^d, eq. 6 convention), with encoders and IMU equal to the pattern. Then the
    measured ZMP is the distributed ZMP, the LIPM error vanishes (p^{d*} -> p^d, eq. 26 with
    x = x^d), and the damping controllers stay at rest. Between the soles and ahead of both
    the distributor splits by eq. 7-13; ahead of both with zmp.limit_double_support off (on,
    that reference is moved into the soles' hull and the ZMP measured is not p^d)."""
    sc = Scenario(segments=[("stand", 1)])
    u = dict(sc.inputs[0])
    for c in ("roll", "pitch"):
        u[f"ref.base.{c}"] = 0.0
    u["ref.base.yaw"] = 0.4
    ctrl = refctrl.ReferenceController()
    kin = ctrl.kin
    q = np.array([u[f"ref.q.{n}"] for n in ctrl.joint_names])
    # the soles must stay where the pattern has them: re-solve the legs for the new yaw
    base_p = np.array([u["ref.base.x"], u["ref.base.y"], u["ref.base.z"]])
    B = R_rpy(0, 0, 0.4)
    y0 = sc.y0
    soles = [np.array([0.1 * math.cos(0.4) + y0 * math.sin(0.4),
                       0.1 * math.sin(0.4) - y0 * math.cos(0.4), 0.0]),
             np.array([-y0 * math.sin(0.4), y0 * math.cos(0.4), 0.0])]
    for side in (0, 1):
        q6, st = kin.leg_ik(side, B.T @ (soles[side] - base_p), B.T @ R_rpy(0, 0, 0.4))
        assert not st
        q[kin.leg_index[side]] = q6
    for k, n in enumerate(ctrl.joint_names):
        u[f"ref.q.{n}"] = u[f"sensor.q.{n}"] = float(q[k])
    acc = R_rpy(0, 0, 0.4).T @ np.array([0, 0, 9.81])
    for c, val in zip("xyz", acc):
        u[f"sensor.imu.acc.{c}"] = float(val)
        u[f"sensor.imu.gyro.{c}"] = 0.0
    zmp = {"right sole": soles[0][:2] + [0.03, 0.01], "left sole": soles[1][:2] - [0.02, 0.0],
           "between the soles": (soles[0][:2] + soles[1][:2]) / 2 + [0.01, 0.005],
           "ahead of both soles": (soles[0][:2] + soles[1][:2]) / 2 + [0.15, 0.02]}[where]
    if where == "ahead of both soles":
        ctrl.params["zmp.limit_double_support"] = False
    u["ref.zmp.x"], u["ref.zmp.y"] = float(zmp[0]), float(zmp[1])
    Mg = ctrl.params["robot.mass"] * ctrl.params["gravity"]
    f = [Mg / 2, Mg / 2]
    tau = np.zeros((2, 2))
    deltas = {}
    for k in range(401):
        for s, key in ((0, "R"), (1, "L")):
            # flat pattern soles: sole-frame vertical = world vertical
            vals = (0.0, 0.0, f[s], -tau[s, 0], -tau[s, 1], 0.0)
            for c, val in zip(("fx", "fy", "fz", "mx", "my", "mz"), vals):
                u[f"sensor.ft.{key}.{c}"] = float(val)
        out = ctrl.tick(u)
        d = ctrl.last["dist"]
        f = list(d.f_z)
        tau = d.tau_sole.copy()
        if k in (300, 400):
            deltas[k] = np.r_[ctrl.foot.delta.ravel(), ctrl.force_diff.z_ctrl]
    assert d.case_neither == (where in ("between the soles", "ahead of both soles"))
    tol = 1e-6
    assert abs(out["ctrl.zmp.x"] - zmp[0]) < tol and abs(out["ctrl.zmp.y"] - zmp[1]) < tol
    assert abs(out["est.zmp.x"] - out["ctrl.zmp.x"]) < tol
    assert abs(out["est.zmp.y"] - out["ctrl.zmp.y"]) < tol
    for s in "RL":
        for a in "xy":
            assert abs(out[f"est.tau.{s}.{a}"] - out[f"ctrl.tau.{s}.{a}"]) < tol
    # the foot deltas of the start-up transient return to neutral with the time constant
    # T_support of loaded feet (and so does z_ctrl, with its own T)
    # (T_swing for a foot the plant leaves unloaded, below contact.fz_threshold)
    T = [ctrl.params["foot_damping.T_support" if c else "foot_damping.T_swing"]
         for c in ctrl.last["contact"]]
    decay = np.r_[[(1 - 0.005 / T[0]) ** 100] * 2, [(1 - 0.005 / T[1]) ** 100] * 2,
                  (1 - 0.005 / ctrl.params["force_diff.T"]) ** 100]
    assert np.allclose(deltas[400], deltas[300] * decay, rtol=1e-3, atol=1e-12)
    assert np.max(np.abs(deltas[400])) < 1e-3
    for a in "xyz":
        assert abs(out[f"est.com.{a}"] - out[f"pattern.com.{a}"]) < tol
    assert abs(out["ctrl.chest.roll"]) < tol and abs(out["ctrl.chest.pitch"]) < tol
    assert out["diag.status"] == 0
    thr = ctrl.params["contact.fz_threshold"]
    assert out["diag.contact.R"] == (f[0] >= thr) and out["diag.contact.L"] == (f[1] >= thr)
    assert max(abs(out[f"cmd.q.{n}"] - u[f"ref.q.{n}"]) for n in ctrl.joint_names) < 1e-3


def test_reference_run_over_a_table(scenario):
    """run(): a recorded input table (structured array or dict of columns) gives the outputs
    of tick-by-tick use, one tick per row."""
    rows = scenario.inputs[:40]
    names = list(rows[0])
    dtype = [("time", float)] + [(n, bool if isinstance(rows[0][n], bool) else float)
                                 for n in names]
    table = np.zeros(len(rows), dtype=dtype)
    table["time"] = np.arange(len(rows)) * 0.005
    for n in names:
        table[n] = [r[n] for r in rows]
    out = refctrl.run(table)
    ctrl = refctrl.ReferenceController()
    want = []
    for r in rows:
        want.append(ctrl.tick(r))
        ctrl.end_step()
    assert out.dtype.names[0] == "time" and np.all(out["time"] == table["time"])
    for n in ctrl.outputs:
        assert np.all(out[n] == np.array([w[n] for w in want])), n
    out2 = refctrl.run({n: table[n] for n in names})
    for n in ctrl.outputs:
        assert np.all(out2[n] == out[n]), n


def test_defaults_are_the_model_descriptions(fmu_path):
    """The reference reads its defaults from variables.csv; the FMU's modelDescription.xml is
    generated from the same table: the start values agree."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu_path))
    params, inputs = refctrl.default_parameters(), refctrl.default_inputs()
    for v in md.modelVariables:
        if v.causality not in ("parameter", "input"):
            continue
        want = (params if v.causality == "parameter" else inputs)[v.name]
        if v.type == "Real":
            assert abs(float(v.start) - want) <= 1e-12 * max(1, abs(want)), v.name
        elif v.type == "Boolean":
            assert (str(v.start).lower() in ("true", "1")) == want, v.name
        else:
            assert int(v.start) == want, v.name
    assert len(params) + len(inputs) == sum(v.causality in ("parameter", "input")
                                            for v in md.modelVariables)


def test_new_blocks_variants(fmu_path, tmp_path, scenario):
    """The IMU calibration over the standing start (yaw 0 there), the ZMP-delay feed-forward,
    tight correction bounds, the force-difference control only in the pattern's double support,
    the swing foot returning to the pattern's orientation, no bumpless start, the pelvis-roll
    mode of eq. 21; mid-run, a margin, the landing and the accelerometer compensation switched
    off."""
    params = {"enable.imu_calibration": True, "calibration.duration": 0.4, "lipm.T_ff": 0.05,
              "lipm.max_correction.x": 0.02, "lipm.max_correction.y": 0.015,
              "force_diff.in_measured_ds": False, "foot_damping.follow_ground": False,
              "enable.posture_start": False, "force_diff.mode": 0, "zmp.polygon_margin": 0.03}
    changes = {450: {"zmp.polygon_margin": 0.0}, 560: {"enable.landing": False},
               590: {"estimator.acc_compensation": False}}
    seen, _ = run_against_reference(fmu_path, tmp_path, scenario, params, changes=changes,
                                    label="new blocks", ticks=620)
    st = [r["diag.status"] for r, _ in seen]
    calib = [k for k, s in enumerate(st) if s & 64]
    assert calib == list(range(80)), calib          # 0.4 s standing at 5 ms
    last = seen[-1][0]
    # the pelvis sways while standing (up to 0.07 rad/s): the gyro "bias" is beyond its bound
    # and not believed; the accelerometer's is believed or flagged (bit 8)
    assert all(last[f"est.gyro_bias.{a}"] == 0 for a in "xyz")
    assert bool(st[-1] & 8) == all(last[f"est.acc_bias.{a}"] == 0 for a in "xyz")
    assert sum(bool(s & 256) for s in st) > 50
    assert all(r["ctrl.landing.R.z"] == 0 == r["ctrl.landing.L.z"] for r, _ in seen[561:])
    assert all(not np.any(l["neutral"]) for _, l in seen)


def test_calibration_kinematic_attitude_with_a_turned_pelvis(fmu_path, tmp_path):
    """The standing calibration with the robot facing ~-x (pelvis yaw 3.05 rad): the kinematic
    attitude is that of the soles in the pelvis frame (imu_calibration.h), whatever the yaw.
    (The C of the start of this work took the soles of an FK with the pelvis at (0, 0,
    ref.base.yaw), i.e. in the world: roll and pitch were turned by the yaw, and this failed.)"""
    sc = Scenario(seed=2, heading=3.05, origin=(1.5, -2.0), segments=[("stand", 60)])
    params = {"enable.imu_calibration": True, "calibration.duration": 0.2,
              "calibration.max_gyro_bias": 1.0, "calibration.max_acc_bias": 1.0}
    seen, _ = run_against_reference(fmu_path, tmp_path, sc, params, label="calibration, yaw 3.05")
    assert [bool(r["diag.status"] & 64) for r, _ in seen] == [k < 40 for k in range(60)]
