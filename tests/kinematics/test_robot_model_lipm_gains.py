"""Pole placement of the LIPM tracking controller (eq. 25-27)."""
import math

import numpy as np
import pytest

from robot_model.gain_design import default_gain_parameters, main
from robot_model.lipm_gains import lipm_gains, lipm_matrices

N = 2000
TOL = 1e-9


def random_designs(rng, n):
    """Parameters over the ranges of the variable table: z_c in [0.2, 2] m, T_p in [1e-3, 1] s,
    poles in [-1000, -0.01] 1/s (log-uniform), at least 20 % apart so that the eigenvalues of
    A - B K are well conditioned; g in [9, 10.5]."""
    z_c = rng.uniform(0.2, 2.0, n)
    T_p = 10 ** rng.uniform(-3, 0, n)
    g = rng.uniform(9.0, 10.5, n)
    poles = -(10 ** rng.uniform(-2, 3, (n, 3)))
    s = np.sort(np.abs(poles), axis=1)
    keep = np.all(s[:, 1:] / s[:, :-1] > 1.2, axis=1)
    return z_c[keep], T_p[keep], poles[keep], g[keep]


def closed_loop(z_c, T_p, g, K):
    A, B = lipm_matrices(z_c, T_p, g)
    return A - np.outer(B, K)


def characteristic(M):
    """(c2, c1, c0) of det(sI - M) = s^3 + c2 s^2 + c1 s + c0, by the trace, the principal 2x2
    minors and the determinant as explicit sums of products, and the sums of the absolute
    values of those products (their rounding error is a few eps times that)."""
    perms = [((0, 0), (1, 1), (2, 2), 1), ((0, 1), (1, 2), (2, 0), 1), ((0, 2), (1, 0), (2, 1), 1),
             ((0, 2), (1, 1), (2, 0), -1), ((0, 1), (1, 0), (2, 2), -1), ((0, 0), (1, 2), (2, 1), -1)]
    pairs = ((0, 1), (0, 2), (1, 2))
    c2 = -np.trace(M)
    c1 = sum(M[i, i] * M[j, j] - M[i, j] * M[j, i] for i, j in pairs)
    c0 = -sum(sign * M[a] * M[b] * M[c] for a, b, c, sign in perms)
    A = np.abs(M)
    size = np.array([np.trace(A), sum(A[i, i] * A[j, j] + A[i, j] * A[j, i] for i, j in pairs),
                     sum(A[a] * A[b] * A[c] for a, b, c, _ in perms)])
    return np.array([c2, c1, c0]), size


def test_eigenvalues_are_the_requested_poles(rng):
    """To 1e-9 (relative where large), plus the accuracy of the eigenvalue solver itself:
    LAPACK's eig is backward stable, its error on eigenvalue i is about eps ||M|| kappa_i
    (kappa_i = ||v_i|| ||w_i||, right and left eigenvectors). That term matters only for poles
    far slower than 1/T_p (e.g. all three near -0.01 1/s with T_p = 1 ms, ||M|| ~ 1e3), where
    eig cannot resolve 1e-9 of a pole; the coefficient test below covers K there."""
    z_c, T_p, poles, g = random_designs(rng, N)
    assert len(z_c) > N / 4
    K = lipm_gains(z_c, T_p, poles[:, 0], poles[:, 1], poles[:, 2], g)
    worst, worst_excess = 0.0, -np.inf
    for k in range(len(z_c)):
        M = closed_loop(z_c[k], T_p[k], g[k], K[k])
        eig, V = np.linalg.eig(M)
        kappa = np.linalg.norm(V, axis=0) * np.linalg.norm(np.linalg.inv(V), axis=1)
        order = np.argsort(eig.real)
        eig, kappa = eig[order], kappa[order]
        want = np.sort(poles[k])
        error = np.abs(eig - want)
        solver = 4 * np.finfo(float).eps * np.linalg.norm(M, 2) * kappa
        worst = max(worst, np.max(error / np.maximum(1.0, np.abs(want))))
        worst_excess = max(worst_excess, np.max(error - TOL * np.maximum(1.0, np.abs(want)) - solver))
    print(f"max relative |eig(A - BK) - pole|: {worst:.1e}")
    assert worst_excess <= 0.0


def test_characteristic_polynomial_for_any_real_poles(rng):
    """Coefficient form: holds for repeated, zero and unstable poles too, where eigenvalues of
    a defective matrix are ill-conditioned and eig could not check it."""
    n = 500
    z_c, T_p, g = rng.uniform(0.2, 2.0, n), 10 ** rng.uniform(-3, 0, n), rng.uniform(9, 10.5, n)
    poles = rng.uniform(-50, 50, (n, 3))
    poles[: n // 5, 1] = poles[: n // 5, 0]          # double poles
    poles[n // 5: 2 * n // 5, 1:] = poles[n // 5: 2 * n // 5, :1]  # triple poles
    poles[2 * n // 5: 2 * n // 5 + 10, 2] = 0.0
    K = lipm_gains(z_c, T_p, poles[:, 0], poles[:, 1], poles[:, 2], g)
    assert np.all(np.isfinite(K))
    worst = 0.0
    for k in range(n):
        got, got_size = characteristic(closed_loop(z_c[k], T_p[k], g[k], K[k]))
        want = np.poly(poles[k])[1:]
        _, want_size = characteristic(np.diag(np.abs(poles[k])))
        # Relative to the sizes of the sums that make the coefficients (their rounding scale).
        worst = max(worst, np.max(np.abs(got - want) / (got_size + want_size)))
    print(f"max |char. poly - requested| / size of its terms: {worst:.1e}")
    assert worst <= TOL


def test_error_dynamics_of_eq_27(rng):
    """u = K (x^d - x) + p^d on eq. 25 gives d/dt (x - x^d) = (A - BK)(x - x^d) for any x^d
    that itself obeys eq. 25 with input p^d."""
    z_c, T_p, g = 0.87, 0.05, 9.81
    K = lipm_gains(z_c, T_p, -13.0, -3.0, -math.sqrt(g / z_c), g)
    A, B = lipm_matrices(z_c, T_p, g)
    for _ in range(20):
        x, x_d, p_d = rng.normal(size=3), rng.normal(size=3), rng.normal()
        u = K @ (x_d - x) + p_d
        rate_error = (A @ x + B * u) - (A @ x_d + B * p_d)
        np.testing.assert_allclose(rate_error, closed_loop(z_c, T_p, g, K) @ (x - x_d),
                                   atol=1e-12, rtol=0)


def test_default_gains(capsys):
    """The defaults of the variable table: g 9.81, z_c 0.87, T_p 0.05, poles (-13, -3, -omega_c)
    (IV-C) give K ~ [-1.5486, -0.4612, -0.0321] (the expected value, to the digits given)."""
    p = default_gain_parameters()
    assert p["p3"] == pytest.approx(-math.sqrt(p["g"] / p["z_c"]), rel=1e-15)
    K = lipm_gains(**p)
    np.testing.assert_allclose(K, [-1.5486, -0.4612, -0.0321], atol=5e-5, rtol=0)
    main([])
    assert "K            = [-1.548608" in capsys.readouterr().out


def test_hrpsys_base_gains():
    """An outside reference: hrpsys-base's Stabilizer ships (-1.41429, -0.404082, -0.18) (times
    0.9), which is this placement for poles (-13, -4, -omega) with z_c 0.8 m, T_p 0.04 s,
    g 9.8, to the digits it prints."""
    g, z_c = 9.8, 0.8
    K = lipm_gains(z_c, 0.04, -13.0, -4.0, -math.sqrt(g / z_c), g)
    np.testing.assert_allclose(K, [-1.41429, -0.404082, -0.18], atol=5e-6, rtol=0)


def test_pole3_from_the_table_when_not_minus_omega(tmp_path):
    from robot_model.gain_design import VARIABLES_CSV

    text = VARIABLES_CSV.read_text()
    lines = []
    for line in text.splitlines():
        if line.startswith("lipm.pole3,"):
            line = line.replace("@minus_omega_c", "-7.5")
        if line.startswith("lipm.pole3_is_minus_omega,"):
            line = line.replace(",true,", ",false,")
        lines.append(line)
    path = tmp_path / "variables.csv"
    path.write_text("\n".join(lines) + "\n")
    assert default_gain_parameters(path)["p3"] == -7.5
