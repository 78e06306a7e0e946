"""Linear probes of a learnt representation: logistic regression and balanced accuracy.

What ``arcrl probe`` asks of the context estimator (issue 24, "the context estimator
identifies the context"): can a linear read-out of the posterior mean tell a condition
from nominal driving? The probe is L2-regularised logistic regression on standardised
features, fitted by Newton's method (the problem is convex, so the fit is the unique
optimum and deterministic), with the two classes weighted equally; it is scored by
balanced accuracy (the mean of the two classes' recalls: 0.5 for a read-out that knows
nothing, whatever the class shares).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LinearProbe:
    """A fitted logistic read-out: p(y = 1 | x) = sigmoid(w . (x - mean) / std + b)."""

    weights: np.ndarray
    bias: float
    mean: np.ndarray
    std: np.ndarray

    def decision(self, x: np.ndarray) -> np.ndarray:
        """The logit of each row of ``x`` (N, D)."""
        z = (np.asarray(x, dtype=np.float64) - self.mean) / self.std
        return z @ self.weights + self.bias

    def predict(self, x: np.ndarray) -> np.ndarray:
        """0/1 labels of the rows of ``x``."""
        return (self.decision(x) > 0.0).astype(np.int64)


def fit_probe(x: np.ndarray, y: np.ndarray, l2: float = 1e-2, iterations: int = 50) -> LinearProbe:
    """Fit a class-balanced L2 logistic regression to features ``x`` (N, D), labels ``y``.

    Raises:
        ValueError: for mismatched shapes or labels that are not both 0 and 1.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.ndim != 2 or len(x) != len(y):
        raise ValueError(f"fit_probe: features (N, D) and N labels, got {x.shape}, {y.shape}")
    if set(np.unique(y).tolist()) != {0.0, 1.0}:
        raise ValueError("fit_probe: needs examples of both classes (labels 0 and 1)")
    mean, std = x.mean(axis=0), x.std(axis=0)
    std = np.where(std > 1e-12, std, 1.0)
    z = np.hstack([(x - mean) / std, np.ones((len(x), 1))])
    positives = y.sum()
    weight = np.where(y > 0, 0.5 / positives, 0.5 / (len(y) - positives))
    theta = np.zeros(z.shape[1])
    ridge = np.full(z.shape[1], l2)
    ridge[-1] = 0.0  # the bias is not shrunk
    for _ in range(iterations):
        p = 1.0 / (1.0 + np.exp(-np.clip(z @ theta, -30.0, 30.0)))
        gradient = z.T @ (weight * (p - y)) + ridge * theta
        hessian = (z * (weight * p * (1.0 - p))[:, None]).T @ z + np.diag(ridge + 1e-10)
        step = np.linalg.solve(hessian, gradient)
        theta -= step
        if np.max(np.abs(step)) < 1e-10:
            break
    return LinearProbe(theta[:-1], float(theta[-1]), mean, std)


def balanced_accuracy(y: np.ndarray, predicted: np.ndarray) -> float:
    """Mean recall of classes 0 and 1 (NaN when either is absent from ``y``)."""
    y, predicted = np.asarray(y), np.asarray(predicted)
    recalls = []
    for label in (0, 1):
        members = y == label
        if not members.any():
            return float("nan")
        recalls.append(float((predicted[members] == label).mean()))
    return float(np.mean(recalls))
