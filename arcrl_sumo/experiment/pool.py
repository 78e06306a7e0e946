"""Worker processes: the studies' pool and eval-shift's (one worker, one SUMO), and output.

:class:`TaskPool` starts ``workers`` spawned processes; each builds one worker object by
calling ``factory()`` (an importable class: it has a ``run(task) -> dict`` method and keeps
its own environment, so its libsumo simulation) and runs the tasks it is sent, one at a
time. :func:`run_tasks` runs a list of tasks on one, results in task order, with a progress
bar. A worker whose factory raises does not start SUMO again and again: its first task fails
with the reason, and so does the run.

Every failure ends the run with its error, never a hang: a worker's exception reaches the
parent as it was raised when it survives pickling, else as a :class:`WorkerError` with its
type and message (:func:`portable`), the worker's traceback attached as its cause; a worker
that dies (killed, crashed in SUMO) ends the run with a :class:`WorkerError` naming its exit
status. A worker whose parent dies exits within a second (:func:`exit_with_parent`), even in
the middle of an episode; Ctrl-C is the parent's to handle (workers ignore SIGINT).
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import pickle
import signal
import sys
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterator, Mapping, Sequence
from multiprocessing.connection import wait
from pathlib import Path

_WORKER = None
_START_ERROR = ""

ORPHANED_EXIT = 3
"""Exit status of a worker that ended itself because its parent died."""


class WorkerError(RuntimeError):
    """A worker process failed or died; the message says why in one line."""


class RemoteTraceback(Exception):
    """A worker's traceback, attached as the cause of the error it raised (``--debug``)."""

    def __init__(self, text: str) -> None:
        super().__init__(text)
        self.text = text

    def __str__(self) -> str:
        return self.text


def portable(error: BaseException) -> BaseException:
    """``error`` if it survives a pickling round trip, else a :class:`WorkerError`.

    The :class:`WorkerError` carries the error's type and message: an exception whose
    ``__init__`` takes other arguments than its ``args`` cannot be rebuilt in the parent
    (and a pool that cannot read a reply would wait for it forever).
    """
    try:
        clone = pickle.loads(pickle.dumps(error))
    except Exception:
        clone = None
    if type(clone) is type(error) and str(clone) == str(error):
        return error
    return WorkerError(f"{type(error).__name__}: {error}")


def ray_error(error: BaseException, what: str) -> Exception:
    """The error a Ray task raised, as it was raised, or one line on how ``what`` failed.

    A ``RayTaskError``'s own message holds the remote traceback; its ``cause`` is the
    original exception. An actor that died has no cause: its error's last line says why.
    """
    cause = getattr(error, "cause", None)
    if isinstance(cause, Exception):
        return cause
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    return WorkerError(f"{what} failed ({type(error).__name__}: {lines[-1] if lines else ''})")


def exit_with_parent(parent: int, interval_s: float = 0.5) -> threading.Thread:
    """End this process (``os._exit``) soon after process ``parent`` is no longer its parent.

    A daemon thread polls ``os.getppid()``: when the parent dies (even by ``kill -9``) the
    worker is re-parented and exits within ``interval_s``, instead of finishing its episode
    for a parent that will never read it. ``parent`` is the pid the parent passed at spawn
    time (a parent already dead when the worker starts is noticed too).
    """

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(ORPHANED_EXIT)
            time.sleep(interval_s)

    thread = threading.Thread(target=watch, name="exit-with-parent", daemon=True)
    thread.start()
    return thread


def worker_process_setup(parent: int) -> None:
    """What every spawned worker does first: exit with its parent, leave Ctrl-C to it."""
    exit_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _init_worker(factory: Callable[[], object]) -> None:
    global _WORKER, _START_ERROR
    import torch

    torch.set_num_threads(1)
    try:
        _WORKER = factory()
    except Exception as error:  # reported with the first task (a pool would restart it forever)
        _WORKER, _START_ERROR = None, f"{type(error).__name__}: {error}"


def _run(task) -> dict:
    if _WORKER is None:
        raise RuntimeError(f"a worker could not start ({_START_ERROR})")
    return _WORKER.run(task)


def _serve(connection, factory: Callable[[], object], parent: int) -> None:
    """Process entry point of a :class:`TaskPool` worker: run tasks until told to stop."""
    worker_process_setup(parent)
    _init_worker(factory)
    try:
        while True:
            try:
                command, task = connection.recv()
            except (EOFError, OSError):  # the parent is gone
                break
            if command != "run":
                break
            try:
                reply = ("ok", _run(task))
            except Exception as error:
                reply = ("error", (portable(error), traceback.format_exc()))
            try:
                connection.send(reply)
            except (BrokenPipeError, ConnectionError, EOFError):
                break
            except Exception as error:  # the result does not pickle (nothing was sent)
                message = f"a task's result could not be sent ({type(error).__name__}: {error})"
                connection.send(("error", (WorkerError(message), traceback.format_exc())))
    except Exception:  # the parent is gone mid-reply: nobody to tell, no traceback to print
        pass
    finally:
        close = getattr(_WORKER, "close", None)
        if close is not None:
            with contextlib.suppress(Exception):
                close()
        connection.close()


def exit_description(exitcode: int | None) -> str:
    """How a process ended, in words (``exit status 1``, ``killed by SIGKILL``)."""
    if exitcode is None:
        return "still running"
    if exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exit status {exitcode}"


class TaskPool:
    """``workers`` spawned processes, each with one ``factory()`` worker, running tasks.

    Use as a context manager: leaving it normally stops the workers (each closes its worker,
    so its SUMO); leaving it by an error kills them at once.
    """

    def __init__(self, factory: Callable[[], object], workers: int, name: str = "worker") -> None:
        """Start the processes (each builds its worker while the first tasks are sent)."""
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.name = name
        context = mp.get_context("spawn")
        self._connections: list = []
        self._processes: list = []
        try:
            for k in range(workers):
                parent, child = context.Pipe()
                process = context.Process(
                    target=_serve, args=(child, factory, os.getpid()), daemon=True,
                    name=f"{name}-{k}",
                )  # fmt: skip
                process.start()
                child.close()
                self._connections.append(parent)
                self._processes.append(process)
        except BaseException:
            self.close(abort=True)
            raise

    @property
    def size(self) -> int:
        """Number of workers."""
        return len(self._processes)

    def _died(self, k: int, doing: str) -> WorkerError:
        process = self._processes[k]
        process.join(timeout=5)
        return WorkerError(
            f"{self.name} {k} died ({exit_description(process.exitcode)}) while {doing}"
        )

    def _receive(self, k: int, doing: str):
        try:
            status, payload = self._connections[k].recv()
        except (EOFError, OSError):
            raise self._died(k, doing) from None
        except Exception as error:  # a reply that cannot be read back here
            raise WorkerError(
                f"{self.name} {k}: its reply could not be read while {doing} "
                f"({type(error).__name__}: {error})"
            ) from None
        if status == "error":
            error, text = payload
            raise error from RemoteTraceback(text)
        return payload

    def imap_unordered(
        self, tasks: Sequence, describe: Callable[[object], str] = repr
    ) -> Iterator[tuple[int, object]]:
        """(index in ``tasks``, result) of every task as it finishes; the first error ends it.

        Tasks go out in order, one to each idle worker. ``describe(task)`` names a task in
        the error of a worker that dies running it.
        """
        queue = deque(enumerate(tasks))
        idle = list(range(self.size))
        busy: dict[int, tuple[int, object]] = {}
        by_connection = {id(c): k for k, c in enumerate(self._connections)}
        while queue or busy:
            while queue and idle:
                k = idle.pop(0)
                index, task = queue.popleft()
                try:
                    self._connections[k].send(("run", task))
                except (BrokenPipeError, ConnectionError, OSError):
                    raise self._died(k, f"starting {describe(task)}") from None
                busy[k] = (index, task)
            for connection in wait([self._connections[k] for k in busy]):
                k = by_connection[id(connection)]
                index, task = busy.pop(k)
                result = self._receive(k, f"running {describe(task)}")
                idle.append(k)
                yield index, result

    def close(self, abort: bool = False) -> None:
        """Stop the workers: ask them to finish (``abort``: kill them now)."""
        if not abort:
            for connection in self._connections:
                with contextlib.suppress(BrokenPipeError, ConnectionError, OSError):
                    connection.send(("close", None))
        for process in self._processes:
            if abort and process.is_alive():
                process.kill()
            process.join(timeout=2 if abort else 10)
            if process.is_alive():
                process.kill()
                process.join(timeout=2)
        for connection in self._connections:
            connection.close()
        self._connections, self._processes = [], []

    def __enter__(self) -> TaskPool:
        return self

    def __exit__(self, exc_type, *exc: object) -> None:
        self.close(abort=exc_type is not None)


def run_tasks(
    factory: Callable[[], object], tasks: Sequence, workers: int, desc: str, progress: bool = True
) -> list[dict]:
    """``factory().run(task)`` of every task, in task order, from ``workers`` processes."""
    from tqdm import tqdm

    results: dict[int, dict] = {}
    with TaskPool(factory, max(1, min(workers, len(tasks) or 1)), "study worker") as pool:
        bar = tqdm(total=len(tasks), desc=desc, unit="ep", file=sys.stderr, disable=not progress)
        try:
            for index, result in pool.imap_unordered(tasks):
                results[index] = result
                bar.update(1)
        finally:
            bar.close()
    return [results[k] for k in range(len(tasks))]


def save(path: str | Path, result: Mapping, traces: Sequence[Mapping]) -> Path:
    """Write a study's report and its traces (or rows) as one JSON file, atomically."""
    import json

    from arcrl_sumo.results.store import atomic_write

    def write(tmp: Path) -> None:
        tmp.write_text(json.dumps({"report": result, "traces": list(traces)}), encoding="utf-8")

    return atomic_write(Path(path), write)
