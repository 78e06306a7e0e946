"""The projection QP (Eq. 12) with slack on the barrier rows (Eq. 13).

    a* = argmin  1/2 (a - a_t)^T W (a - a_t) + rho sum(xi)
         s.t.    G a + xi >= r,   xi >= 0,   lo <= a <= hi

a = (steering rate, acceleration), W = diag(weight_steer_rate, weight_accel); one row of
G, r per barrier; a fixed number of rows (unused rows padded with G = 0, r = -PAD_RHS, which
holds with xi = 0), so each problem is built once. Two solvers of the same problem:

- :class:`CvxpyProjection`: cvxpy with a parameter vector (DPP, canonicalised once by
  ``Problem.get_problem_data``), its parameters applied through cvxpy's parametrised cone
  program each solve, solved by a cached Clarabel solver whose data are updated in place
  (the warm start of cvxpy's Clarabel interface), without ``Problem.solve``'s per-call
  rebuilding of scipy matrices and dual recovery.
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
from cvxpy.cvxcore.python import canonInterface
from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import dims_to_solver_cones
from cvxpy.reductions.solvers.conic_solvers.conic_solver import ConicSolver

from arcrl_sumo.shield import kernels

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
    and the named slices of it below. The problem is canonicalised once, at construction,
    by cvxpy's documented lower-level API, ``Problem.get_problem_data(CLARABEL)``: DPP
    compilation leaves a parametrised cone program (``data["param_prob"]``, a
    ``ParamConeProg``) whose problem data are affine in the parameter vector, held as
    cvxpy's reduced tensors. Each solve then does what ``Problem.solve(warm_start=True)``
    does, without the parts that dominate its cost on a problem this small (about 2 ms
    of cvxpy against 0.1 ms of Clarabel, see ``benchmarks/shield.py``):

    1. the parameter value is assigned (validated by cvxpy) and cvxpy's parameter vector
       built from it (``canonInterface.get_parameter_vector``);
    2. the parameters are applied with the same products ``ParamConeProg.apply_parameters``
       uses (reduced tensor times parameter vector, giving the CSC values of the stuffed
       A | b and of q | offset), but the values go straight into arrays of the fixed
       sparsity pattern instead of fresh scipy matrices (whose construction and slicing
       were about two thirds of a solve);
    3. the cached Clarabel solver, built once from the canonical data exactly as cvxpy's
       Clarabel interface builds it, is updated in place (``update(q, A, b)``: the warm
       start of cvxpy's interface, without rebuilding triu(P) and the settings) and
       solved;
    4. the primal solution is read off cvxpy's canonical variable vector with
       ``ParamConeProg.split_solution`` (the columns cvxpy assigned to each variable), and
       the status through cvxpy's Clarabel status map; the full ``chain.invert`` would also
       recover every dual value (about 0.25 ms), which the shield does not use.

    The problem, its canonicalisation, its parameters and the solver are cvxpy's and
    Clarabel's; what is left of cvxpy's overhead is about 0.15 ms per solve (the two
    sparse products, the parameter's validation, the solution split).
    ``tests/test_shield.py`` checks the result against a plain ``Problem.solve``.
    """

    def __init__(self, rows: int, weights: tuple[float, float], slack_penalty: float) -> None:
        """Build the parametrised problem and canonicalise it.

        Args:
            rows: Fixed number of barrier rows.
            weights: Diagonal of W.
            slack_penalty: rho.
        """
        self.rows = m = rows
        self.action = cp.Variable(2, name="action")
        # Nonnegativity as a constraint rather than a variable attribute: cvxpy then keeps
        # the slack variable itself in the canonical program (the attribute would make it
        # substitute a new variable), so split_solution returns it directly.
        self.slack = cp.Variable(rows, name="slack")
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
                self.slack >= 0.0,
                self.action >= self.lower,
                self.action <= self.upper,
            ],
        )
        assert self.problem.is_dpp()
        self.data.value = self._buffer
        data, chain, _ = self.problem.get_problem_data(cp.CLARABEL, enforce_dpp=True)
        program = data[cp.settings.PARAM_PROB]
        self.program = program
        self._interface = chain.solver
        n = program.x.size
        program.reduced_A.cache()
        self._tensor_ab = program.reduced_A.reduced_mat.tocsr()
        indices, indptr, shape = program.reduced_A.problem_data_index
        self._nnz_a = int(indptr[n])
        self._b_rows = np.asarray(indices[self._nnz_a :])
        self._b = np.zeros(shape[0])
        self._tensor_q = program.q.tocsr()
        self._n = n
        # The first solver exactly as cvxpy's Clarabel interface builds it (triu(P), the
        # cones of the canonical dims, default settings); its sparsity pattern is that of
        # the reduced tensor, so every later data set is an in-place update.
        self._cones = dims_to_solver_cones(data[ConicSolver.DIMS])
        self._settings = self._interface.parse_solver_opts(False, {})
        self._p = sp.triu(data[cp.settings.P]).tocsc()
        if program.reduced_P.reduced_mat[:, :-1].count_nonzero():
            raise ValueError("CvxpyProjection: P must not depend on the parameters")
        # A from the tensor's own pattern (cvxpy's data["A"] may drop entries that happen
        # to be zero at these parameter values), explicit zeros kept.
        self._a_indices = np.asarray(indices[: self._nnz_a])
        self._a_indptr = np.asarray(indptr[: n + 1])
        self._a_shape = (shape[0], n)
        self._solver = self._new_solver(*self._apply_parameters())

    def _new_solver(self, q: np.ndarray, a: np.ndarray, b: np.ndarray):
        """A Clarabel solver for canonical data (A as values of the fixed pattern)."""
        matrix = sp.csc_matrix((a, self._a_indices, self._a_indptr), shape=self._a_shape)
        return clarabel.DefaultSolver(self._p, q, matrix, b, self._cones, self._settings)

    def _apply_parameters(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Canonical (q, values of A, b) at the parameter's current value."""
        program = self.program
        vector = canonInterface.get_parameter_vector(
            program.total_param_size,
            program.param_id_to_col,
            program.param_id_to_size,
            self._parameter_value,
        )
        values = self._tensor_ab @ vector
        q = (self._tensor_q @ vector)[: self._n]
        # ConicSolver.apply hands Clarabel -A (A x + s = b, s in the cones).
        a = -values[: self._nnz_a]
        b = self._b.copy()
        b[self._b_rows] = values[self._nnz_a :]
        return q, a, b

    def solve(
        self,
        proposal: np.ndarray,
        gradient: np.ndarray,
        rhs: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
    ) -> QPResult:
        """Solve with the given data (``gradient``/``rhs`` already padded to ``rows``)."""
        m, data, program = self.rows, self._buffer, self.program
        data[0:2] = proposal
        data[2 : 2 + 2 * m] = np.asarray(gradient, dtype=float).reshape(-1)
        data[2 + 2 * m : 2 + 3 * m] = rhs
        data[2 + 3 * m : 4 + 3 * m] = lower
        data[4 + 3 * m : 6 + 3 * m] = upper
        start = time.perf_counter()
        self.data.value = data
        q, a, b = self._apply_parameters()
        try:
            try:  # lists convert to the solver's vectors faster than numpy arrays
                self._solver.update(q=q.tolist(), A=a.tolist(), b=b.tolist())
            except Exception:  # as cvxpy's interface: a solver that refuses, rebuilt
                self._solver = self._new_solver(q, a, b)
            solution = self._solver.solve()
            status = self._interface.STATUS_MAP.get(str(solution.status), cp.SOLVER_ERROR)
        except Exception as error:  # Clarabel raises plain exceptions on bad data
            status, solution = f"error: {error}", None
        elapsed = time.perf_counter() - start
        if status == cp.OPTIMAL:
            values = program.split_solution(np.asarray(solution.x), (self.action.id, self.slack.id))
            return QPResult(
                np.array(values[self.action.id], dtype=float),
                np.maximum(np.array(values[self.slack.id], dtype=float), 0.0),
                True,
                status,
                elapsed,
            )
        return QPResult(np.full(2, np.nan), np.full(self.rows, np.nan), False, status, elapsed)

    def _parameter_value(self, parameter_id: int) -> np.ndarray:
        """The value of a parameter of the canonical program, by id."""
        return np.asarray(self.program.id_to_param[parameter_id].value)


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
        # Compile (or load) the data kernel now rather than in the first solve.
        zeros = np.zeros(2)
        kernels.fill_qp(
            zeros, np.zeros((m, 2)), np.zeros(m), zeros, zeros, self._minus_weights,
            self._nnz_action, self._data.copy(), self._q.copy(), self._b.copy(),
        )  # fmt: skip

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
        # The values in place, in one compiled call (six numpy calls cost more).
        kernels.fill_qp(
            np.asarray(proposal, dtype=float),
            np.asarray(gradient, dtype=float),
            np.asarray(rhs, dtype=float),
            np.asarray(lower, dtype=float),
            np.asarray(upper, dtype=float),
            self._minus_weights,
            self._nnz_action,
            data,
            q,
            b,
        )
        start = time.perf_counter()
        try:
            # Lists convert to the solver's vectors about twice as fast as numpy arrays.
            self._solver.update(q=q.tolist(), A=data.tolist(), b=b.tolist())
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
