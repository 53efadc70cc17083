"""Coordination scores: how far a group's positions are from the pattern wanted (Eq. 13–15).

A score is any callable ``score(P) -> γ`` of vertex positions ``P`` of shape ``(..., m, 2)``
(leading dimensions are candidate groups, evaluated at once), returning ``(...)`` values, 0 for
the pattern itself and larger the worse. Vertices come in the polygon's cyclic order: the
leader first, then the followers in the order given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["FixedOffsets", "RegularPolygon", "gamma_angle", "gamma_side"]


def _vertices(P) -> np.ndarray:
    P = np.asarray(P, dtype=float)
    if P.ndim < 2 or P.shape[-1] != 2 or P.shape[-2] < 2:
        raise InvalidInput(f"score: need vertices of shape (..., m, 2) with m >= 2, got {P.shape}")
    return P


def gamma_side(P) -> np.ndarray:
    """Eq. (14): the largest difference of consecutive side lengths over the longest side
    (sides ``|p1 p2|, |p2 p3|, …, |p_m p1|``; as in the paper, the last and first sides are not
    compared with each other)."""
    P = _vertices(P)
    d = np.linalg.norm(np.roll(P, -1, axis=-2) - P, axis=-1)  # d[k] = |p_{k+1} − p_k|
    num = np.max(np.abs(d[..., :-1] - d[..., 1:]), axis=-1)
    den = np.max(d, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0.0, num / den, 1.0)


def gamma_angle(P) -> np.ndarray:
    """Eq. (15): the largest difference of consecutive vertex-to-centroid distances over the
    largest of them."""
    P = _vertices(P)
    c = P.mean(axis=-2, keepdims=True)
    r = np.linalg.norm(P - c, axis=-1)
    num = np.max(np.abs(r[..., :-1] - r[..., 1:]), axis=-1)
    den = np.max(r, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0.0, num / den, 1.0)


def _weight(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{name} = {value!r}: need a number in [0, 1]") from None
    if not 0.0 <= v <= 1.0:
        raise InvalidInput(f"{name} = {value!r}: must be in [0, 1]")
    return v


@dataclass(frozen=True)
class RegularPolygon:
    """The paper's γ (Eq. 13): ``max(λ_side γ_side, λ_angle γ_angle)``, in [0, 1], zero exactly
    for regular polygons. With three vertices λ_angle = 0 suffices (an equilateral triangle is
    the only minimiser); with four or more give λ_angle > 0 (a rhombus has equal sides)."""

    lambda_side: float = 1.0
    lambda_angle: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "lambda_side", _weight("lambda_side", self.lambda_side))
        object.__setattr__(self, "lambda_angle", _weight("lambda_angle", self.lambda_angle))
        if self.lambda_side == 0.0 and self.lambda_angle == 0.0:
            raise InvalidInput("RegularPolygon: lambda_side and lambda_angle cannot both be 0")

    def __call__(self, P) -> np.ndarray:
        out = 0.0
        if self.lambda_side > 0.0:
            out = np.maximum(out, self.lambda_side * gamma_side(P))
        if self.lambda_angle > 0.0:
            out = np.maximum(out, self.lambda_angle * gamma_angle(P))
        return out


@dataclass(frozen=True)
class FixedOffsets:
    """Keep each follower at a fixed offset from the leader (a line abreast, an echelon, any
    rigid pattern that does not rotate): the largest miss ``|p_k − p_L − o_k|`` over the
    largest offset. ``offsets`` (m − 1, 2) in the followers' order."""

    offsets: tuple

    def __post_init__(self) -> None:
        o = np.asarray(self.offsets, dtype=float)
        if o.ndim != 2 or o.shape[1] != 2 or o.shape[0] < 1 or not np.isfinite(o).all():
            raise InvalidInput(f"FixedOffsets.offsets: need (followers, 2) finite numbers, got {o.shape}")
        if not np.any(np.hypot(o[:, 0], o[:, 1]) > 0):
            raise InvalidInput("FixedOffsets.offsets: at least one offset must be non-zero")
        object.__setattr__(self, "offsets", tuple(map(tuple, o.tolist())))

    def __call__(self, P) -> np.ndarray:
        P = _vertices(P)
        o = np.asarray(self.offsets)
        if P.shape[-2] != o.shape[0] + 1:
            raise InvalidInput(f"FixedOffsets: {o.shape[0]} offsets for {P.shape[-2] - 1} followers")
        miss = np.linalg.norm(P[..., 1:, :] - P[..., :1, :] - o, axis=-1)
        return np.max(miss, axis=-1) / np.max(np.hypot(o[:, 0], o[:, 1]))
