"""Step response of the standing robot (paper IV-B, Fig. 9): the preliminary controller of
eq. 24 and a 2 cm step of the auxiliary ZMP input p_aux; identification of the ZMP delay T_p of
eq. 22 by fitting the model of eq. 22-23 closed by eq. 24 to the response.

Runs (scenario "stand", the FMU in lipm.mode 1 with k_p = -2.67, k_d = -0.34, every other
parameter at its default): a baseline without a step, one with p_aux.x = 0.02 m from t_step on
and one with p_aux.y = 0.02 m. p_aux is a tunable parameter, changed between two doSteps by the
master (RunSettings.parameter_schedule, `--param-at` on its command line). Quick
mode (make test): shorter runs, the sagittal step only. Full mode adds a diagnostic pair
(baseline and sagittal step) with the foot damping's return to neutral made negligible.

Besides the paper's model, the response is fitted with the damping-law model
(`damping_law_system`), which is what a robot stiff on its position servos under eq. 14 does.
The runs go to the campaign's worker pool (`_submit`): the analysis needs their columns, not
only their summaries; `python -m pybullet_host run` repeats each (the section prints it).

Everything is deterministic, so the response to the step is the difference of the step run and
the baseline run, sample by sample: the slow settling of the standing robot and of the attitude
estimate is the same in both and drops out (the two runs are bit-identical up to the step,
which the section checks).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy import linalg, optimize

from pybullet_host import master
from pybullet_host.master import RunSettings

from .campaign import command_line

# The experiment of the paper (IV-B, Fig. 9).
K_P = -2.67
K_D = -0.34
P_AUX = 0.02                 # m
T_P_PAPER = 0.05             # s
GRAVITY = 9.81
FIT_WINDOW = 3.0             # s after the step: the fit and the RMS deviations
# Standing time before the step, and after it (the runs end at settle + after).
FULL = dict(settle=4.0, after=4.0)
QUICK = dict(settle=2.0, after=2.6)
AXES = ("x", "y")
QUICK_AXES = ("x",)          # quick mode (make test): the sagittal step only
# Diagnostic variant (full mode, sagittal step): the foot damping's return to neutral (the
# delta / T term of eq. 14) made negligible over the window, to isolate the damping law.
NO_RETURN = {"foot_damping.T_support": 100.0}
# Columns kept from each run's trace for the analysis.
SIGNALS = ("est.com.{a}", "est.zmp.{a}", "est.com_vel.{a}", "truth.com.{a}", "truth.zmp.{a}",
           "truth.com_vel.{a}", "ctrl.zmp.{a}", "ctrl.foot.R.pitch", "ctrl.foot.L.pitch",
           "ctrl.foot.R.roll", "ctrl.foot.L.roll", "ctrl.z_ctrl")


# --- the runs -------------------------------------------------------------------------------

def experiment_parameters(extra: dict | None = None) -> dict:
    params = {"lipm.mode": 1, "lipm.k_p": K_P, "lipm.k_d": K_D}
    params.update(extra or {})
    return params


def experiment_settings(settle: float, after: float, axis: str | None,
                        extra: dict | None = None) -> RunSettings:
    """Standing for settle + after seconds, the preliminary controller of eq. 24, and the
    p_aux step on `axis` (None: the baseline) at t = settle."""
    schedule = () if axis is None else ((settle, {f"lipm.p_aux.{axis}": P_AUX}),)
    return RunSettings(scenario="stand", stand_start=settle, stand_end=after,
                       fmu_parameters=experiment_parameters(extra),
                       parameter_schedule=schedule, progress=False)


# The exploratory run the findings cite: foot damping D / 10, a sagittal step after 2 s.
SOFT_DAMPING_RUN = experiment_settings(2.0, 3.1, "x", {"foot_damping.D_pitch": 40.0,
                                                       "foot_damping.D_roll": 15.0})


def _columns(axis_signals=AXES):
    cols = ["time"]
    for a in axis_signals:
        for s in SIGNALS:
            c = s.format(a=a)
            if c not in cols:
                cols.append(c)
    return cols


def _work(fmu_path, out_dir, name, settings, keep_trace):
    """One run in a worker process: (name, summary, trace path, {column: values}, every
    column as a float array for the determinism check)."""
    result = master.run(settings, fmu_path, out_dir if keep_trace else None, name)
    data = result.trace.data
    cols = result.trace.column_index(_columns())
    kept = {c: data[:, i].copy() for c, i in zip(_columns(), cols)}
    return dict(name=name, summary=result.summary,
                trace_path=None if result.trace_path is None else str(result.trace_path),
                columns=kept, all=data.copy(), pattern_z_c=result.pattern.z_c)


# --- models -----------------------------------------------------------------------------------

def lipm_delay_system(T_p: float, z_c: float, k_p: float = K_P, k_d: float = K_D,
                      g: float = GRAVITY):
    """The paper's model, eq. 22-23 closed by eq. 24, for the deviations from the standing
    equilibrium: state s = (x, xdot, p), input u = p_aux:
        x'' = (g/z_c)(x - p),  T_p p' = p^{d*} - p,  p^{d*} = -k_p x - k_d x' - u.
    Returns (A, B, C) with outputs (x, xdot, p, p^{d*})."""
    w2 = g / z_c
    A = np.array([[0.0, 1.0, 0.0],
                  [w2, 0.0, -w2],
                  [-k_p / T_p, -k_d / T_p, -1.0 / T_p]])
    B = np.array([0.0, 0.0, -1.0 / T_p])
    C = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-k_p, -k_d, 0.0]])
    D = np.array([0.0, 0.0, 0.0, -1.0])
    return A, B, C, D


def damping_law_system(T_d: float, T_l: float, z_c: float, k_p: float = K_P,
                       k_d: float = K_D, g: float = GRAVITY):
    """The posture/force layer as this plant realises it: the foot torque damping law (eq. 14)
    on a robot whose position servos hold every joint, so that the ankles' damping rotation
    delta moves the CoM as a rigid body (x = -l delta, l the CoM height above the ankles),
    with the measured foot torque tau = M g (p - p_sole) shared by two feet:
        delta' = (tau^d - tau)/D - delta/T  ->  p = p^{d*} + T_d (x' + x/T_l),
    T_d = 2 D / (l M g), T_l = T (the return time constant of eq. 14); the pendulum
    x'' = (g/z_c)(x - p) and p^{d*} of eq. 24 as in the paper's model. State (x, xdot), input
    u = p_aux. Returns (A, B, C, D) with outputs (x, xdot, p, p^{d*})."""
    w2 = g / z_c
    a = -k_p + T_d / T_l          # p = a x + b x' - u
    b = T_d - k_d
    A = np.array([[0.0, 1.0], [w2 * (1.0 - a), -w2 * b]])
    B = np.array([0.0, w2])
    C = np.array([[1.0, 0.0], [0.0, 1.0], [a, b], [-k_p, -k_d]])
    D = np.array([0.0, 0.0, -1.0, -1.0])
    return A, B, C, D


def simulate_step(system, n: int, dt: float, u: float = P_AUX) -> np.ndarray:
    """Outputs (n, 4) of `system` = (A, B, C, D) at t = 0, dt, ..., (n-1) dt for the input
    stepping from 0 to u at t = 0, from rest (exact: zero-order hold)."""
    A, B, C, D = system
    m = len(A)
    M = np.zeros((m + 1, m + 1))
    M[:m, :m] = A * dt
    M[:m, m] = B * dt
    E = linalg.expm(M)
    Ad, Bd = E[:m, :m], E[:m, m]
    s = np.zeros(m)
    out = np.empty((n, C.shape[0]))
    for k in range(n):
        out[k] = C @ s + D * (u if k > 0 else 0.0)
        s = Ad @ s + Bd * u
    return out


def stability_limit(k_p: float = K_P, k_d: float = K_D) -> float:
    """The largest T_p for which the paper's closed loop (eq. 22-24) is stable: its
    characteristic polynomial T_p s^3 + s^2 - w^2 (T_p + k_d) s - w^2 (1 + k_p) is Hurwitz
    (Routh) for 0 < T_p < k_d / k_p whatever z_c (k_p < -1, k_d < 0)."""
    return k_d / k_p


# --- identification ---------------------------------------------------------------------------

@dataclasses.dataclass
class Response:
    """The response of one signal source (the FMU's estimate or the simulator's truth) to the
    step, on the time grid tau = 0, dt, ... from the moment the plant starts receiving the
    changed command (t_step - dt), in m and m/s: step run minus baseline run."""
    source: str
    axis: str
    tau: np.ndarray
    com: np.ndarray
    zmp: np.ndarray
    com_vel: np.ndarray
    zmp_ref: np.ndarray          # p^{d*} of the FMU (ctrl.zmp), on the same grid


def extract_response(step: dict, base: dict, axis: str, t_step: float, dt: float,
                     source: str) -> Response:
    """est.* of the row at t are computed from the sensors read at t - dt (the master reads the
    sensors at t_k, the tick is at t_k + dt); truth.* of the row at t are the plant at t. Both
    are put on the plant's time."""
    t = step["time"]
    k0 = int(round((t_step - dt) / dt))           # row of the onset (truth)
    assert abs(t[k0] - (t_step - dt)) < 1e-9
    shift = 1 if source == "est" else 0
    rows = np.arange(k0 + shift, len(t))
    def d(col):
        return step[col][rows] - base[col][rows]
    ref_rows = np.arange(k0, len(t) - shift)
    zmp_ref = step[f"ctrl.zmp.{axis}"][ref_rows] - base[f"ctrl.zmp.{axis}"][ref_rows]
    return Response(source, axis, (rows - rows[0]) * dt, d(f"{source}.com.{axis}"),
                    d(f"{source}.zmp.{axis}"), d(f"{source}.com_vel.{axis}"), zmp_ref)


@dataclasses.dataclass
class Fit:
    model: str                   # "lipm_delay" or "damping_law"
    params: dict                 # identified (and fixed) parameters
    free: tuple                  # names of the identified ones
    rms_com_mm: float
    rms_zmp_mm: float
    max_com_mm: float
    max_zmp_mm: float
    output: np.ndarray           # (n, 4) x, xdot, p, p^{d*} of the model on the response grid
    success: bool = True


def _window(r: Response, window: float = FIT_WINDOW) -> np.ndarray:
    return r.tau <= window + 1e-9


def _score(model, params, free, r, dt, window=FIT_WINDOW, success=True) -> Fit:
    out = simulate_step(_system(model, params), len(r.tau), dt)
    w = _window(r, window)
    e_c = (out[w, 0] - r.com[w]) * 1000.0
    e_p = (out[w, 2] - r.zmp[w]) * 1000.0
    return Fit(model, dict(params), tuple(free), float(np.sqrt(np.mean(e_c ** 2))),
               float(np.sqrt(np.mean(e_p ** 2))), float(np.max(np.abs(e_c))),
               float(np.max(np.abs(e_p))), out, success)


def _system(model, p):
    if model == "lipm_delay":
        return lipm_delay_system(p["T_p"], p["z_c"])
    return damping_law_system(p["T_d"], p["T_l"], p["z_c"])


# Bounds of the identified parameters: the FMU's table ranges (lipm.T_p 0.001-1 s,
# lipm.z_c 0.2-2 m); the damping-law time constants from 1 ms to 100 s.
BOUNDS = {"T_p": (0.001, 1.0), "z_c": (0.2, 2.0), "T_d": (0.001, 100.0), "T_l": (0.001, 100.0)}


def fit_model(model: str, r: Response, dt: float, fixed: dict, free: tuple,
              window: float = FIT_WINDOW) -> Fit:
    """Least squares (scipy.optimize.least_squares) of the model's CoM and ZMP against the
    response over `window` s after the step, CoM and ZMP errors in m with equal weights; the
    free parameters in log scale, started from the best point of a coarse grid (the cost has
    several local minima in T_p near the stability limit)."""
    w = _window(r, window)
    n = int(np.count_nonzero(w))
    target = np.concatenate([r.com[w], r.zmp[w]])

    def params_of(theta):
        p = dict(fixed)
        p.update({k: float(np.exp(v)) for k, v in zip(free, theta)})
        return p

    def residual(theta):
        out = simulate_step(_system(model, params_of(theta)), n, dt)
        res = np.concatenate([out[:, 0], out[:, 2]]) - target
        if not np.all(np.isfinite(res)):
            return np.full_like(target, 1.0)
        return np.clip(res, -1.0, 1.0)

    grids = {"T_p": np.geomspace(0.002, 0.9, 25), "z_c": np.geomspace(0.3, 1.8, 9),
             "T_d": np.geomspace(0.01, 30.0, 19), "T_l": np.geomspace(0.05, 50.0, 13)}
    mesh = np.meshgrid(*[np.log(grids[k]) for k in free], indexing="ij")
    candidates = np.stack([m.ravel() for m in mesh], axis=1)
    costs = [float(np.sum(residual(c) ** 2)) for c in candidates]
    theta0 = candidates[int(np.argmin(costs))]
    lo = [math.log(BOUNDS[k][0]) for k in free]
    hi = [math.log(BOUNDS[k][1]) for k in free]
    sol = optimize.least_squares(residual, theta0, bounds=(lo, hi), x_scale=1.0,
                                 diff_step=1e-4, xtol=1e-10, ftol=1e-12)
    return _score(model, params_of(sol.x), free, r, dt, window, bool(sol.success))


# --- the section ------------------------------------------------------------------------------

def _submit(ctx, name, settings, keep_trace=True):
    """One run of this section in the campaign's worker pool (the campaign's own jobs cannot
    carry timed parameter changes, so the section submits its worker function to the same
    pool: the two-runs-at-a-time budget is shared)."""
    return ctx.campaign.submit(_work, ctx.fmu_path, ctx.campaign.out_dir, name, settings,
                               keep_trace)


def _identical_before(step_all: np.ndarray, base_all: np.ndarray, k0: int) -> bool:
    """The step run and the baseline are the same run up to the onset row k0 (determinism)."""
    a, b = step_all[:k0 + 1], base_all[:k0 + 1]
    return bool(np.array_equal(np.nan_to_num(a, nan=1e300), np.nan_to_num(b, nan=1e300)))


def _rms_mm(x):
    return float(1000.0 * np.sqrt(np.mean(np.square(x))))


def analyse(runs: dict, t_step: float, dt: float, z_c: float, window: float = FIT_WINDOW,
            axes=AXES):
    """Responses of truth and estimate, the fits per axis. runs: {"base"|"x"|"y": _work dict}."""
    out = {}
    base = runs["base"]["columns"]
    k0 = int(round((t_step - dt) / dt))
    for axis in axes:
        step = runs[axis]["columns"]
        truth = extract_response(step, base, axis, t_step, dt, "truth")
        est = extract_response(step, base, axis, t_step, dt, "est")
        fixed = {"z_c": z_c}
        fit_tp = fit_model("lipm_delay", truth, dt, fixed, ("T_p",), window)
        fit_both = fit_model("lipm_delay", truth, dt, {}, ("T_p", "z_c"), window)
        paper = _score("lipm_delay", {"T_p": T_P_PAPER, "z_c": z_c}, (), truth, dt, window)
        fit_est = fit_model("lipm_delay", est, dt, fixed, ("T_p",), window)
        fit_damp = fit_model("damping_law", truth, dt, fixed, ("T_d", "T_l"), window)
        w = _window(truth, window)
        tail = slice(-40, None)      # the last 0.2 s of the window
        out[axis] = dict(truth=truth, est=est, fit=fit_tp, fit_zc=fit_both, paper=paper,
                         fit_est=fit_est, fit_damp=fit_damp,
                         T_p_at_bound=bool(fit_tp.params["T_p"] < 1.05 * BOUNDS["T_p"][0]
                                           or fit_tp.params["T_p"] > 0.95 * BOUNDS["T_p"][1]),
                         end_zmp_minus_ref_mm=1000.0 * float(np.mean(truth.zmp[w][tail])
                                                             - np.mean(truth.zmp_ref[w][tail])),
                         identical_before=_identical_before(runs[axis]["all"],
                                                            runs["base"]["all"], k0),
                         response_rms_com_mm=_rms_mm(truth.com[w]),
                         response_rms_zmp_mm=_rms_mm(truth.zmp[w]),
                         final_com_mm=1000.0 * float(np.mean(truth.com[w][tail])))
    return out


def steady_state_com(k_p: float = K_P, u: float = P_AUX) -> float:
    """The CoM offset the model settles to (x'' = 0 and p = x with p^{d*} = p): u / (-k_p - 1)."""
    return u / (-k_p - 1.0)


def run(ctx):
    from .figures import fig9_step_response
    from .report import Section, md_table

    cfg = QUICK if ctx.quick else FULL
    axes = QUICK_AXES if ctx.quick else AXES
    settle, after = cfg["settle"], cfg["after"]
    window = min(FIT_WINDOW, after - 0.1)
    names = {"base": "step_response_base", "x": "step_response_x", "y": "step_response_y"}
    keys = ("base",) + tuple(axes)
    settings = {key: experiment_settings(settle, after, None if key == "base" else key)
                for key in keys}
    futures = {key: _submit(ctx, names[key], settings[key]) for key in keys}
    diag_names = {"base": "step_response_no_return_base", "x": "step_response_no_return_x"}
    diag_settings = {} if ctx.quick else {
        key: experiment_settings(settle, after, None if key == "base" else key, NO_RETURN)
        for key in ("base", "x")}
    diag_futures = {key: _submit(ctx, diag_names[key], st) for key, st in diag_settings.items()}
    runs = {key: f.result() for key, f in futures.items()}
    diag_runs = {key: f.result() for key, f in diag_futures.items()}
    t = runs["base"]["columns"]["time"]
    dt = float(t[1] - t[0])
    z_c = runs["base"]["pattern_z_c"]
    res = analyse(runs, settle, dt, z_c, window, axes)
    diag = analyse(diag_runs, settle, dt, z_c, window, ("x",))["x"] if diag_runs else None

    d = ctx.subdir("step_response")
    fig = fig9_step_response(res, d / "fig9_step_response.png", window=window)

    mass = load_mass()
    metrics = {"k_p": K_P, "k_d": K_D, "p_aux_m": P_AUX, "z_c_m": z_c, "t_step_s": settle,
               "fit_window_s": window, "T_p_stability_limit_s": stability_limit(),
               "T_p_search_bounds_s": BOUNDS["T_p"], "dt_s": dt, "robot_mass_kg": mass,
               "steady_state_com_model_mm": 1000 * steady_state_com()}
    rows, rows_alt = [], []
    fell = {k: r["summary"]["fell"] for k, r in runs.items()}
    for axis in axes:
        r = res[axis]
        f, fz, fp, fe, fd = r["fit"], r["fit_zc"], r["paper"], r["fit_est"], r["fit_damp"]
        metrics[axis] = {
            "T_p_s": f.params["T_p"], "T_p_at_search_bound": r["T_p_at_bound"],
            "rms_com_mm": f.rms_com_mm, "rms_zmp_mm": f.rms_zmp_mm,
            "max_com_mm": f.max_com_mm, "max_zmp_mm": f.max_zmp_mm, "fit_success": f.success,
            "T_p_s_with_z_c_free": fz.params["T_p"], "z_c_free_m": fz.params["z_c"],
            "rms_com_mm_z_c_free": fz.rms_com_mm, "rms_zmp_mm_z_c_free": fz.rms_zmp_mm,
            "rms_com_mm_T_p_paper": fp.rms_com_mm, "rms_zmp_mm_T_p_paper": fp.rms_zmp_mm,
            "T_p_s_from_estimate": fe.params["T_p"],
            "damping_law_T_d_s": fd.params["T_d"], "damping_law_T_l_s": fd.params["T_l"],
            "damping_law_rms_com_mm": fd.rms_com_mm, "damping_law_rms_zmp_mm": fd.rms_zmp_mm,
            "response_rms_com_mm": r["response_rms_com_mm"],
            "response_rms_zmp_mm": r["response_rms_zmp_mm"],
            "final_com_mm": r["final_com_mm"], "end_zmp_minus_ref_mm": r["end_zmp_minus_ref_mm"],
            "runs_identical_before_step": r["identical_before"], "fell": fell[axis]}
        tp = f"{1000 * f.params['T_p']:.1f}" + (" (search bound)" if r["T_p_at_bound"] else "")
        rows.append([f"{axis} ({'sagittal' if axis == 'x' else 'lateral'})", tp,
                     f"{f.rms_com_mm:.2f}", f"{f.rms_zmp_mm:.2f}", f"{fp.rms_com_mm:.2f}",
                     f"{fp.rms_zmp_mm:.2f}", f"{r['response_rms_com_mm']:.2f}",
                     f"{r['response_rms_zmp_mm']:.2f}"])
        rows_alt.append([axis, f"{1000 * fz.params['T_p']:.1f} / {fz.params['z_c']:.2f}",
                         f"{fz.rms_com_mm:.2f} / {fz.rms_zmp_mm:.2f}",
                         f"{1000 * fe.params['T_p']:.1f}",
                         f"{fd.params['T_d']:.2f} / {fd.params['T_l']:.2f}",
                         f"{fd.rms_com_mm:.2f} / {fd.rms_zmp_mm:.2f}",
                         f"{1000 * steady_state_com():.1f} / {r['final_com_mm']:.1f}",
                         f"{r['end_zmp_minus_ref_mm']:.1f}"])
    metrics["fell"] = fell
    if diag is not None:
        metrics["no_return_x"] = {
            "fmu_parameters": NO_RETURN, "T_p_s": diag["fit"].params["T_p"],
            "T_p_at_search_bound": diag["T_p_at_bound"],
            "rms_com_mm": diag["fit"].rms_com_mm, "rms_zmp_mm": diag["fit"].rms_zmp_mm,
            "damping_law_T_d_s": diag["fit_damp"].params["T_d"],
            "damping_law_T_l_s": diag["fit_damp"].params["T_l"],
            "damping_law_rms_com_mm": diag["fit_damp"].rms_com_mm,
            "damping_law_rms_zmp_mm": diag["fit_damp"].rms_zmp_mm,
            "response_rms_com_mm": diag["response_rms_com_mm"],
            "response_rms_zmp_mm": diag["response_rms_zmp_mm"],
            "fell": any(r["summary"]["fell"] for r in diag_runs.values())}
        r = diag
        rows_alt.append(["x, foot_damping.T_support = 100 s",
                         f"{1000 * r['fit_zc'].params['T_p']:.1f} / {r['fit_zc'].params['z_c']:.2f}",
                         f"{r['fit_zc'].rms_com_mm:.2f} / {r['fit_zc'].rms_zmp_mm:.2f}",
                         f"{1000 * r['fit_est'].params['T_p']:.1f}",
                         f"{r['fit_damp'].params['T_d']:.2f} / {r['fit_damp'].params['T_l']:.2f}",
                         f"{r['fit_damp'].rms_com_mm:.2f} / {r['fit_damp'].rms_zmp_mm:.2f}",
                         f"{1000 * steady_state_com():.1f} / {r['final_com_mm']:.1f}",
                         f"{r['end_zmp_minus_ref_mm']:.1f}"])

    out = str(ctx.campaign.out_dir)
    cmds = [command_line(settings[k], names[k], out) for k in keys]
    cmds += [command_line(st, diag_names[k], out) for k, st in diag_settings.items()]
    table = md_table(["axis", "identified T_p [ms]", "model RMS CoM [mm]", "model RMS ZMP [mm]",
                      "RMS CoM, T_p = 50 ms [mm]", "RMS ZMP, T_p = 50 ms [mm]",
                      "RMS of the response CoM [mm]", "RMS of the response ZMP [mm]"], rows)
    table_alt = md_table(["axis", "T_p [ms] / z_c [m], both fitted", "their RMS CoM / ZMP [mm]",
                          "T_p [ms], fit to the FMU's estimate",
                          "damping law T_d / T_l [s]", "its RMS CoM / ZMP [mm]",
                          "CoM offset, model / plant, end of window [mm]",
                          "plant ZMP - p^{d*}, end of window [mm]"], rows_alt)
    ident = all(res[a]["identical_before"] for a in axes)
    findings = []
    fd_params = foot_damping_defaults(ctx.fmu_path)
    metrics["foot_damping_defaults"] = fd_params
    for axis in axes:
        r = res[axis]
        tp = r["fit"].params["T_p"]
        explained = r["fit"].rms_com_mm < r["response_rms_com_mm"] and \
            r["fit"].rms_zmp_mm < r["response_rms_zmp_mm"]
        if r["T_p_at_bound"]:
            findings.append(
                f"- **{axis}: T_p is not identifiable on this plant: the fit runs to the bound "
                f"of its search ({1000 * tp:.1f} ms), and the model of eq. 22-23 does not "
                f"describe the response** (RMS deviation {r['fit'].rms_com_mm:.1f} mm CoM, "
                f"{r['fit'].rms_zmp_mm:.1f} mm ZMP, against a response whose own RMS is "
                f"{r['response_rms_com_mm']:.1f} / {r['response_rms_zmp_mm']:.1f} mm; with the "
                f"paper's 50 ms: {r['paper'].rms_com_mm:.1f} / {r['paper'].rms_zmp_mm:.1f} mm).")
        elif abs(tp - T_P_PAPER) > 0.005:
            findings.append(
                f"- **{axis}: the identified T_p = {1000 * tp:.1f} ms differs from the paper's "
                f"(and the FMU default's) 50 ms.**")
        else:
            findings.append(f"- {axis}: the identified T_p = {1000 * tp:.1f} ms agrees with the "
                            f"paper's 50 ms to within 5 ms.")
        if not explained and not r["T_p_at_bound"]:
            findings.append(f"- {axis}: the model's RMS deviation exceeds the RMS of the "
                            f"response itself: the model does not describe the plant.")
        findings.append(
            f"- {axis}: the model settles the CoM at {1000 * steady_state_com():.1f} mm "
            f"(p_aux / (-k_p - 1)), the plant at {r['final_com_mm']:.1f} mm; at the end of the "
            f"window the plant's ZMP sits {r['end_zmp_minus_ref_mm']:.1f} mm from the modified "
            f"reference p^{{d*}} although eq. 22 has unit static gain. The ZMP does not follow "
            f"p^{{d*}} with a lag: 5 ms after the onset it has already moved by "
            f"{1000 * r['truth'].zmp[1]:.1f} mm (p^{{d*}} by {1000 * r['truth'].zmp_ref[1]:.1f} "
            f"mm), then it relaxes towards the CoM. The damping-law model (`damping_law_system`: the robot stiff on its "
            f"position servos, the CoM moved by the ankles' damping rotation of eq. 14, "
            f"p = p^{{d*}} + T_d (x' + x / T_l)) fits with T_d = "
            f"{r['fit_damp'].params['T_d']:.2f} s, T_l = {r['fit_damp'].params['T_l']:.2f} s "
            f"(RMS {r['fit_damp'].rms_com_mm:.2f} / {r['fit_damp'].rms_zmp_mm:.2f} mm); the "
            f"derivation gives T_d = 2 D / (l M g) ~ {_T_d_pred(fd_params, axis, z_c, mass):.1f} s "
            f"(D = {fd_params['D_pitch' if axis == 'x' else 'D_roll']:g} N m s/rad, "
            f"M = {mass:.1f} kg, l ~ z_c) and T_l = foot_damping.T_support = {fd_params['T_support']:g} s: the "
            f"same orders of magnitude (the other three blocks act too).")
    if diag is not None:
        T_d_pred = _T_d_pred(fd_params, "x", z_c, mass)
        findings.append(
            f"- Diagnostic (last row of the second table): with the return to neutral of "
            f"eq. 14 made negligible (`foot_damping.T_support` = 100 s), the LIPM-with-delay fit "
            f"still gives T_p = {1000 * diag['fit'].params['T_p']:.1f} ms"
            + (" (search bound)" if diag["T_p_at_bound"] else "")
            + f" with RMS {diag['fit'].rms_com_mm:.2f} / {diag['fit'].rms_zmp_mm:.2f} mm "
            f"(response RMS {diag['response_rms_com_mm']:.2f} / "
            f"{diag['response_rms_zmp_mm']:.2f} mm), while the damping law fits to "
            f"{diag['fit_damp'].rms_com_mm:.2f} / {diag['fit_damp'].rms_zmp_mm:.2f} mm with "
            f"T_d = {diag['fit_damp'].params['T_d']:.2f} s (2 D_pitch / (z_c M g) = "
            f"{T_d_pred:.1f} s). So on this plant the CoM does not move as a "
            f"free pendulum whose ZMP lags the reference: the robot is stiff on its position "
            f"servos, the CoM moves with the ankles' damping rotation, x' ~ (p - p^{{d*}}) / "
            f"T_d, and T_d is {diag['fit_damp'].params['T_d'] / math.sqrt(z_c / GRAVITY):.0f} "
            f"times the pendulum's time constant 1 / omega_c = "
            f"{math.sqrt(z_c / GRAVITY):.2f} s. The paper's premise that the "
            f"foot torque control lets the CoM move freely (IV-B) needs a much smaller D; "
            f"an exploratory run with D / 10 (`{command_line(SOFT_DAMPING_RUN, 'soft_damping')}`,"
            f" not part of this report) made the standing robot rock "
            f"on its sole edges (the ZMP swinging by +-0.1 m), so there is no quick parameter "
            f"fix.")
    if any(res[a]["T_p_at_bound"] or abs(res[a]["fit"].params["T_p"] - T_P_PAPER) > 0.005
           for a in axes):
        findings.append(
            "- The FMU's `lipm.T_p` default (50 ms, the paper's value, with which the gains of "
            "eq. 26 are designed) is kept: gains placed on a delay this short destabilize the "
            "walk (docs/controller.md 2.6: the paper's 20-step walk falls after 5 steps at "
            "`lipm.T_p` = 5 ms and tracks worse at 25 ms). The walking sections below use the "
            "default.")
    if any(fell.values()):
        findings.append(f"- A run fell: {fell}.")
    findings.append(
        f"- The step runs and the baseline are bit-identical up to the step: "
        f"{'yes' if ident else 'NO'} (the response is their difference, so the slow settling "
        f"of the standing robot drops out).")
    md = f"""The standing robot (scenario `stand`, all control blocks on) with the preliminary
controller of eq. 24 instead of the LIPM tracking controller (`lipm.mode` = 1, k_p = {K_P},
k_d = {K_D}); after {settle:g} s of standing the auxiliary input `lipm.p_aux` steps by
{100 * P_AUX:g} cm ({', '.join('sagittal (x)' if a == 'x' else 'lateral (y)' for a in axes)},
one run each), and a run without the step is the baseline. The response is step run minus
baseline, sample by sample, from the moment the plant receives the first changed command. The ZMP
delay T_p of eq. 22 is identified by least squares of the model of eq. 22-23 closed by eq. 24
(z_c = {z_c:.3f} m, the pattern's CoM height, as the FMU's `lipm.z_c`) against the simulator's
CoM and ZMP over {window:g} s (search {1000 * BOUNDS['T_p'][0]:g} ms - {BOUNDS['T_p'][1]:g} s);
the model trace of the figure is that model with the identified T_p. The closed loop of the model
is stable only for T_p < k_d / k_p = {1000 * stability_limit():.0f} ms.

{table}

Other fits of the same response: T_p and z_c together; T_p from the FMU's own CoM/ZMP
measurement (est.*) instead of the ground truth; the damping-law model.

{table_alt}

Findings:

{chr(10).join(findings)}

Commands (the step is the master's `--param-at`):

```
{chr(10).join(cmds)}
```
"""
    main_table = [(f"step response: identified T_p, {a} [ms]",
                   f"{1000 * res[a]['fit'].params['T_p']:.1f}"
                   + (" (search bound: not identifiable)" if res[a]["T_p_at_bound"] else ""),
                   "50 (paper)") for a in axes]
    main_table += [(f"step response: model RMS CoM / ZMP, {a} [mm]",
                    f"{res[a]['fit'].rms_com_mm:.2f} / {res[a]['fit'].rms_zmp_mm:.2f}",
                    f"< response RMS {res[a]['response_rms_com_mm']:.1f} / "
                    f"{res[a]['response_rms_zmp_mm']:.1f}; good correspondence (paper)")
                   for a in axes]
    return Section("Step response and ZMP delay (IV-B, Fig. 9)", md, metrics, [fig], main_table)


def foot_damping_defaults(fmu_path) -> dict:
    """The FMU's start values of the foot torque damping gains (its modelDescription.xml)."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu_path))
    start = {v.name: v.start for v in md.modelVariables}
    return {k: float(start[f"foot_damping.{k}"]) for k in ("D_pitch", "D_roll", "T_support")}


def _T_d_pred(fd_params: dict, axis: str, z_c: float, mass: float) -> float:
    """2 D / (z_c M g): the damping law's T_d for l = z_c (a lower bound: l < z_c)."""
    D = fd_params["D_pitch" if axis == "x" else "D_roll"]
    return 2.0 * D / (z_c * mass * GRAVITY)


def load_mass() -> float:
    """The model's total mass (kg), robot_model/hrp4c.urdf."""
    from robot_model import load_model
    return float(load_model().mass)
