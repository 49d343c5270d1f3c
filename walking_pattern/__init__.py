"""Walking pattern generator for the HRP-4C stabilizer FMU.

footsteps -> ZMP reference -> CoM by preview control (Kajita 2003) -> swing feet -> pelvis and
joints by the FMU's own leg IK, written as a trace of the FMU's ref.* inputs.

- ``footsteps``: scenarios and footstep plans (``make_plan``, ``FootstepPlan``, ``GaitParameters``);
- ``zmp_reference``: the ZMP reference inside the support polygon;
- ``preview_control``: ``PreviewController`` (cart-table model, gains by the DARE);
- ``swing``: swing-foot trajectories;
- ``whole_body``: pelvis placement under the planned CoM, leg IK, relaxed upper body;
- ``generator``: ``generate(scenario, ...) -> Pattern``;
- ``trace_file``: ``write_trace`` / ``read_trace`` (CSV for ``fmpy simulate --input-file`` + JSON);
- ``cli``: ``python -m walking_pattern --help``.
"""
