"""Experiment running: the episode loop, rollouts, training and evaluation runners, backends.

Results go to the store in :mod:`arcrl_sumo.results`.
"""
