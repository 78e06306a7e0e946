"""The one SUMO simulation of this process (libsumo, or traci for sumo-gui).

libsumo runs a single simulation per process and cannot be used from threads; workers are
processes. ``libsumo.start`` with sumo-gui kills the process, so the GUI path goes through
traci with the same calls.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from pathlib import Path

from arcrl_sumo.contract import CONTROL_PERIOD_S
from arcrl_sumo.networks.plainxml import sumo_binary

# Options every episode runs with. Collisions: `warn` is the only action that reports a
# remote-controlled ego (teleport/none detect nothing for it); junction collisions on; the
# min-gap factor 0 flags contact, not 2.5 m before it. Jams among background vehicles are
# resolved the SUMO way: junction blockers are ignored after 20 s, impatience grows within
# 30 s, and vehicles jammed for 150 s are teleported. The ego is declared stuck before that
# (see events.STUCK_WAITING_S), so SUMO never teleports it; an ego teleport is an error.
BASE_OPTIONS: tuple[str, ...] = (
    "--step-length", str(CONTROL_PERIOD_S),
    "--collision.action", "warn",
    "--collision.check-junctions", "true",
    "--collision.mingap-factor", "0",
    "--time-to-teleport", "150",
    "--ignore-junction-blocker", "20",
    "--time-to-impatience", "30",
    "--no-step-log", "true",
    "--no-warnings", "true",
    "--duration-log.disable", "true",
    "--max-depart-delay", "20",
)  # fmt: skip


class SumoError(RuntimeError):
    """SUMO failed inside an episode; the episode ends with an error status."""


class SumoSession:
    """Owns this process's SUMO: start, step, close; exposes the traci-compatible API."""

    _active: SumoSession | None = None

    def __init__(self, gui: bool = False) -> None:
        """Prepare a session (nothing starts until :meth:`start`)."""
        self.gui = gui
        self.api = None
        self.running = False

    def start(
        self,
        net_file: str | Path,
        seed: int,
        additional_files: Sequence[str | Path] = (),
        extra_options: Sequence[str] = (),
    ):
        """Start SUMO on a network; closes a previous run of this session first.

        Returns:
            The API module (libsumo, or traci with the GUI).

        Raises:
            SumoError: if another session of this process is running, or SUMO fails.
        """
        if SumoSession._active is not None and SumoSession._active is not self:
            raise SumoError("another SumoSession is running in this process (libsumo allows one)")
        self.close()
        binary = sumo_binary("sumo-gui") if self.gui else "sumo"
        command = [binary, "-n", str(net_file), "--seed", str(int(seed)), *BASE_OPTIONS]
        if additional_files:
            command += ["-a", ",".join(str(p) for p in additional_files)]
        command += list(extra_options)
        if self.gui:
            import traci as api

            command += ["--start", "true", "--quit-on-end", "true"]
        else:
            import libsumo as api
        try:
            api.start(command)
        except Exception as error:
            raise SumoError(f"SUMO failed to start on {net_file}: {error}") from error
        self.api = api
        self.running = True
        SumoSession._active = self
        return api

    def step(self) -> None:
        """Advance SUMO by one step.

        Raises:
            SumoError: when SUMO raises (the caller ends the episode).
        """
        try:
            self.api.simulationStep()
        except Exception as error:
            raise SumoError(f"SUMO step failed: {error}") from error

    def close(self) -> None:
        """Close SUMO if running (errors on close are ignored: the run is over anyway)."""
        if self.running:
            with contextlib.suppress(Exception):
                self.api.close()
            self.running = False
        if SumoSession._active is self:
            SumoSession._active = None
