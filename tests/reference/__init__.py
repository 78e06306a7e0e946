"""Independent plain-Python references of the package's numba kernels.

Readable, uncompiled forms of what ``arcrl_sumo.vehicle.kernels``, ``arcrl_sumo.sim.kernels``,
``arcrl_sumo.shield.kernels`` and ``arcrl_sumo.perception.kernels`` compute, used only by
the equivalence tests (bitwise where the kernels keep the references' operation order, to a
stated tolerance where they do not). Nothing in the package imports them.
"""
