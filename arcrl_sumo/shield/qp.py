"""The projection QP (Eq. 12) with slack on the barrier rows (Eq. 13).

    a* = argmin  1/2 (a - a_t)^T W (a - a_t) + rho sum(xi)
         s.t.    G a + xi >= r,   xi >= 0,   lo <= a <= hi

a = (steering rate, acceleration), W = diag(weight_steer_rate, weight_accel); one row of
G, r per barrier; a fixed number of rows (unused rows padded with G = 0, r = -PAD_RHS, which
holds with xi = 0), so each problem is built once. Two solvers of the same problem:

- :class:`CvxpyProjection`: cvxpy with a parameter vector (DPP, canonicalised once),
  solved by Clarabel with ``warm_start=True`` (cvxpy then keeps the Clarabel solver and only
  updates its data between cycles).
- :class:`ClarabelProjection` (the fast path): the same QP handed to a persistent
  ``clarabel.DefaultSolver`` directly, with a fixed sparsity pattern whose values are
  updated in place each cycle (no canonicalisation, no symbolic factorisation after the
  first solve).

Clarabel is an interior-point solver: it does not take a primal-dual starting point, so
"warm start" means reuse of the solver and its factorisation structure, not of the iterate.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import clarabel
import cvxpy as cp
import numpy as np
import scipy.sparse as sp

PAD_RHS = 1.0e3
"""Padded rows read 0 a + xi >= -PAD_RHS (never binding) [m]."""


class QPResult(NamedTuple):
    """A solve of the projection QP.

    Attributes:
        action: a*, shape (2,) (NaN if the solver failed).
        slack: xi, shape (rows,).
        ok: The solver reported an optimal solution.
        status: The solver's status text.
        solve_time_s: Wall time of the solve call [s].
    """

    action: np.ndarray
    slack: np.ndarray
    ok: bool
    status: str
    solve_time_s: float


def padded(gradient: np.ndarray, rhs: np.ndarray, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """G (rows, 2) and r (rows,) with the given rows first and inactive padding after."""
    n = len(rhs)
    if n > rows:
        raise ValueError(f"{n} barrier rows exceed the QP's {rows}")
    g = np.zeros((rows, 2))
    r = np.full(rows, -PAD_RHS)
    g[:n] = gradient
    r[:n] = rhs
    return g, r


class CvxpyProjection:
    """The projection QP in cvxpy (DPP-compliant, built once), solved by Clarabel.

    All data enter through one parameter vector, ``data`` = (a_t, G row-major, r, lo, hi),
    and the named slices of it below: cvxpy validates every parameter on assignment, so one
    parameter instead of five saves about a tenth of a solve. Each solve then applies the
    parameters to the canonicalised problem (no re-canonicalisation: the problem is DPP and
    its compiled form is cached on the first solve) and updates the cached Clarabel solver
    (``warm_start=True``). Even so, cvxpy's parameter application and result unpacking cost
    about 0.9 ms per solve on top of Clarabel's 0.1 ms (see ``benchmarks/shield.py``).
    """

    def __init__(self, rows: int, weights: tuple[float, float], slack_penalty: float) -> None:
        """Build the parametrised problem.

        Args:
            rows: Fixed number of barrier rows.
            weights: Diagonal of W.
            slack_penalty: rho.
        """
        self.rows = m = rows
        self.action = cp.Variable(2, name="action")
        self.slack = cp.Variable(rows, nonneg=True, name="slack")
        self.data = cp.Parameter(3 * m + 6, name="data")
        self._buffer = np.zeros(3 * m + 6)
        self.proposal = self.data[0:2]
        self.gradient = cp.reshape(self.data[2 : 2 + 2 * m], (m, 2), order="C")
        self.rhs = self.data[2 + 2 * m : 2 + 3 * m]
        self.lower = self.data[2 + 3 * m : 4 + 3 * m]
        self.upper = self.data[4 + 3 * m : 6 + 3 * m]
        root = np.diag(np.sqrt(np.asarray(weights, dtype=float)))
        objective = 0.5 * cp.sum_squares(root @ (self.action - self.proposal))
        objective = objective + slack_penalty * cp.sum(self.slack)
        self.problem = cp.Problem(
            cp.Minimize(objective),
            [
                self.gradient @ self.action + self.slack >= self.rhs,
                self.action >= self.lower,
                self.action <= self.upper,
            ],
        )
        assert self.problem.is_dpp()

    def solve(
        self,
        proposal: np.ndarray,
        gradient: np.ndarray,
        rhs: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
    ) -> QPResult:
        """Solve with the given data (``gradient``/``rhs`` already padded to ``rows``)."""
        m, data = self.rows, self._buffer
        data[0:2] = proposal
        data[2 : 2 + 2 * m] = np.asarray(gradient, dtype=float).reshape(-1)
        data[2 + 2 * m : 2 + 3 * m] = rhs
        data[2 + 3 * m : 4 + 3 * m] = lower
        data[4 + 3 * m : 6 + 3 * m] = upper
        self.data.value = data
        start = time.perf_counter()
        try:
            self.problem.solve(solver=cp.CLARABEL, warm_start=True, ignore_dpp=False)
            status = str(self.problem.status)
        except cp.error.SolverError as error:
            status = f"error: {error}"
        elapsed = time.perf_counter() - start
        ok = status == cp.OPTIMAL and self.action.value is not None
        if ok:
            return QPResult(
                np.array(self.action.value, dtype=float),
                np.maximum(np.array(self.slack.value, dtype=float), 0.0),
                True,
                status,
                elapsed,
            )
        return QPResult(np.full(2, np.nan), np.full(self.rows, np.nan), False, status, elapsed)


class ClarabelProjection:
    """The projection QP handed to a persistent Clarabel solver (the fast path).

    Variables z = (a, xi) (2 + rows); Clarabel's form A z + s = b, s >= 0, with the rows
    -(G a + xi) <= -r, -xi <= 0, a <= hi, -a <= -lo. The sparsity pattern of A keeps every
    entry of G (zeros included), so each cycle only updates values.
    """

    def __init__(self, rows: int, weights: tuple[float, float], slack_penalty: float) -> None:
        """Build and factorise the structure once.

        Args:
            rows: Fixed number of barrier rows.
            weights: Diagonal of W.
            slack_penalty: rho.
        """
        self.rows = m = rows
        self.weights = np.asarray(weights, dtype=float)
        self._minus_weights = -self.weights
        n = 2 + m
        self._p = sp.csc_matrix((self.weights, (np.arange(2), np.arange(2))), shape=(n, n))
        # Column-major values: column 0 and 1 hold -G[:, j] in rows 0..m-1, then +1 (upper
        # bound row) and -1 (lower bound row); column 2 + k holds -1 in rows k and m + k.
        indptr = [0]
        indices: list[int] = []
        for j in range(2):
            indices += [*range(m), 2 * m + j, 2 * m + 2 + j]
            indptr.append(len(indices))
        for k in range(m):
            indices += [k, m + k]
            indptr.append(len(indices))
        self._nnz_action = m + 2
        data = np.empty(len(indices))
        data[:] = -1.0
        for j in range(2):
            base = j * self._nnz_action
            data[base : base + m] = 0.0
            data[base + m] = 1.0
            data[base + m + 1] = -1.0
        self._data = data
        self._a = sp.csc_matrix(
            (data.copy(), np.array(indices), np.array(indptr)), shape=(2 * m + 4, n)
        )
        self._q = np.zeros(n)
        self._q[2:] = slack_penalty
        self._b = np.zeros(2 * m + 4)
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.presolve_enable = False  # keeps data updates allowed
        settings.input_sparse_dropzeros = False
        self._settings = settings
        self._cones = [clarabel.NonnegativeConeT(2 * m + 4)]
        self._solver = clarabel.DefaultSolver(
            self._p, self._q, self._a, self._b, self._cones, settings
        )

    def solve(
        self,
        proposal: np.ndarray,
        gradient: np.ndarray,
        rhs: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
    ) -> QPResult:
        """Solve with the given data (``gradient``/``rhs`` already padded to ``rows``)."""
        m = self.rows
        data, q, b = self._data, self._q, self._b
        gradient = np.asarray(gradient, dtype=float)
        np.negative(gradient[:, 0], out=data[:m])
        np.negative(gradient[:, 1], out=data[self._nnz_action : self._nnz_action + m])
        np.multiply(self._minus_weights, proposal, out=q[:2])
        np.negative(rhs, out=b[:m])
        b[2 * m : 2 * m + 2] = upper
        np.negative(lower, out=b[2 * m + 2 :])
        start = time.perf_counter()
        try:
            self._solver.update(q=q, A=data, b=b)
            solution = self._solver.solve()
            status = str(solution.status)
        except Exception as error:  # Clarabel raises plain exceptions on bad data
            status = f"error: {error}"
            solution = None
        elapsed = time.perf_counter() - start
        if solution is not None and status in ("Solved", "AlmostSolved"):
            z = np.asarray(solution.x, dtype=float)
            return QPResult(z[:2].copy(), np.maximum(z[2:], 0.0), True, status, elapsed)
        return QPResult(np.full(2, np.nan), np.full(m, np.nan), False, status, elapsed)
