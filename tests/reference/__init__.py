"""Independent NumPy reference of the stabilizer (docs/controller.md and Kajita et al., IROS 2010).

One module per C block of ``fmu_src/`` (same names), written from the specification and the
paper only, never from the C sources. ``controller.ReferenceController`` runs a whole tick and
``controller.run`` a whole recorded input table. Kinematics (FK, leg and chest IK) come from the
CasADi functions of ``robot_model``; everything else is NumPy here.

Side index 0 is the right foot, 1 the left foot, everywhere (as in the C blocks).
Matrices are ordinary 3x3 ``np.ndarray`` (row i, column j); the C bindings in
``tests/cblocks.py`` convert to and from the column-major layout of the C code.
"""
