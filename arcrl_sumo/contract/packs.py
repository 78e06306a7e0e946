"""Scalar packs of the numba kernels: named fields in a fixed order.

A pack is the contract between a kernel and its Python callers. A kernel that takes many
scalars takes them as one float64 array (unboxing one array is cheaper than dozens of
arguments) and reads it by index. Each such pack has one field
list, a tuple of names; the Python side builds the array from a name -> value mapping in
the tuple's order (:func:`pack`) and the kernel side reads it through index constants
taken from the same tuple (``NAME = FIELDS.index("name")``: module-level integers, which
numba compiles as constants). :func:`check_fields` guards a field list at import, and
:func:`check_reader` a hot-path function that reads the fields as a literal tuple of
attributes (faster than ``operator.attrgetter`` or a loop over the names).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

import numpy as np


def check_fields(fields: tuple[str, ...], known: Iterable[str] | None = None) -> None:
    """Raise ValueError unless ``fields`` are distinct names, all in ``known`` if given."""
    if len(set(fields)) != len(fields):
        raise ValueError(f"duplicate names in the field list {fields}")
    if known is not None:
        missing = set(fields) - set(known)
        if missing:
            raise ValueError(f"unknown names in the field list: {sorted(missing)}")


def pack(fields: tuple[str, ...], values: Mapping[str, float]) -> np.ndarray:
    """``values`` as a float64 array in the order of ``fields``, one entry per field.

    Raises:
        KeyError: A field has no value, or a value has no field.
    """
    if len(values) != len(fields):
        extra = sorted(set(values) - set(fields))
        missing = sorted(set(fields) - set(values))
        raise KeyError(f"pack of {fields}: missing {missing}, unknown {extra}")
    return np.fromiter(map(values.__getitem__, fields), np.float64, len(fields))


class _Names:
    """Every attribute read returns the attribute's name."""

    def __getattr__(self, name: str) -> str:
        return name


def check_reader(reader: Callable[[object], tuple], fields: tuple[str, ...]) -> None:
    """Raise ValueError unless ``reader(obj)`` reads exactly ``fields`` of obj, in order."""
    read = tuple(reader(_Names()))
    if read != fields:
        raise ValueError(f"{reader.__name__} reads {read}, not {fields}")
