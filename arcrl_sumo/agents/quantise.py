"""Post-training quantisation of a policy's weights (the paper's 16-bit and 8-bit study).

:func:`quantise_` rounds a module's weights in place onto the grid of a precision and
returns what they occupy before and after, so the quantised policy runs on the same float32
kernels (simulated quantisation, as a deployment's dequantising kernels compute):

* ``fp32``: unchanged.
* ``fp16``: every parameter rounded to IEEE half precision (2 bytes each).
* ``int8``: every matrix (linear and recurrent weights) symmetric per output row, int8
  codes times one float32 scale a row; vectors (biases, normalisation) stay float32, the
  common practice for 8-bit weights.

Buffers (running input statistics) stay float32 in every precision.
"""

from __future__ import annotations

import torch
from torch import nn

PRECISIONS = ("fp32", "fp16", "int8")


def _bytes(param: torch.Tensor, precision: str) -> int:
    if precision == "fp16":
        return 2 * param.numel()
    if precision == "int8" and param.ndim >= 2:
        return param.numel() + 4 * param.shape[0]
    return 4 * param.numel()


@torch.no_grad()
def quantise_(module: nn.Module, precision: str) -> tuple[int, int]:
    """Round ``module``'s parameters onto ``precision``'s grid in place.

    Returns:
        (bytes of the parameters in float32, bytes in ``precision``).

    Raises:
        ValueError: for an unknown precision.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision: one of {PRECISIONS}, not {precision!r}")
    before = after = 0
    for param in module.parameters():
        before += 4 * param.numel()
        after += _bytes(param, precision)
        if precision == "fp16":
            param.copy_(param.half().float())
        elif precision == "int8" and param.ndim >= 2:
            rows = param.reshape(param.shape[0], -1)
            scale = rows.abs().amax(dim=1, keepdim=True).clamp(min=1e-12) / 127.0
            codes = torch.round(rows / scale).clamp(-127, 127)
            param.copy_((codes * scale).reshape(param.shape))
    return before, after
