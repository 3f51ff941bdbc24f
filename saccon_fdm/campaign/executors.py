"""Executors a campaign runs on, chosen by name: local processes, threads, or a Dask cluster.

All of them are :class:`concurrent.futures.Executor` objects.  Local worker processes exit
when the driver dies (:mod:`saccon_fdm.campaign.lifeline`).  The Dask one is the
``concurrent.futures``-compatible executor of a :class:`distributed.Client` connected to a
running scheduler (``tcp://HOST:PORT``); ``distributed`` is imported only when asked for.
"""

from __future__ import annotations

import logging
import os
import re
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Iterator

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.campaign.lifeline import exit_with_parent

__all__ = ["ExecutorSettings", "EXECUTORS", "open_executor"]

log = logging.getLogger(__name__)

_ADDRESS = re.compile(r"^(tcp|tls|inproc|ucx|ws|wss)://\S+$")


@dataclass(frozen=True)
class ExecutorSettings:
    """Where campaign batches run.

    Parameters
    ----------
    kind : str
        ``"process"`` (default), ``"thread"`` or ``"dask"`` (see :data:`EXECUTORS`).
    max_workers : int
        Local worker count for ``"process"`` and ``"thread"`` (default 2, both cores here).
    scheduler : str, optional
        Dask scheduler address ``tcp://HOST:PORT``; required for, and implies, ``"dask"``.
    """

    kind: str = setting("process", choices=("process", "thread", "dask"), doc="where the batches run")
    max_workers: int = setting(2, lo=1, integer=True, doc="local workers of process and thread")
    scheduler: str | None = None

    def __post_init__(self) -> None:
        if self.scheduler is not None:
            if not isinstance(self.scheduler, str) or not _ADDRESS.match(self.scheduler):
                raise SettingsError(f"ExecutorSettings.scheduler = {self.scheduler!r}: expected an address like "
                                 "'tcp://HOST:PORT'")
            object.__setattr__(self, "kind", "dask")
        if self.kind not in EXECUTORS:                  # a registry look-up: KeyError, as every registry
            raise KeyError(f"ExecutorSettings.kind = {self.kind!r}: unknown; valid: {sorted(EXECUTORS)}")
        if self.kind == "dask" and self.scheduler is None:
            raise SettingsError("ExecutorSettings.scheduler = None: kind 'dask' needs a scheduler address "
                                "'tcp://HOST:PORT'")
        check_fields(self, "ExecutorSettings")


@contextmanager
def _process(settings: ExecutorSettings) -> Iterator[Executor]:
    # workers exit when this process dies, even by SIGKILL (saccon_fdm.campaign.lifeline)
    pool = ProcessPoolExecutor(max_workers=settings.max_workers, initializer=exit_with_parent, initargs=(os.getpid(),))
    try:
        yield pool
    except BaseException:
        # Ctrl-C or an error: do not wait for long samples to finish (they are re-queued)
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def _thread(settings: ExecutorSettings) -> Iterator[Executor]:
    pool = ThreadPoolExecutor(max_workers=settings.max_workers)
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def _dask(settings: ExecutorSettings) -> Iterator[Executor]:
    try:
        from distributed import Client
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError(
            "a Dask scheduler was given but 'distributed' is not installed (pip install 'dask[distributed]')"
        ) from exc
    client = Client(settings.scheduler, set_as_default=False)
    log.info(
        "campaign on Dask scheduler %s (%d workers)",
        settings.scheduler,
        len(client.scheduler_info().get("workers", {})),
    )
    try:
        with client.get_executor(pure=False) as executor:
            yield executor
    finally:
        client.close()


EXECUTORS: dict[str, Callable[[ExecutorSettings], "contextmanager"]] = {
    "process": _process,
    "thread": _thread,
    "dask": _dask,
}
"""Executor factories by name; each is a context manager taking :class:`ExecutorSettings`."""


def open_executor(settings: ExecutorSettings | None = None, **kwargs):
    """Open the executor described by ``settings`` (or by keyword arguments of ExecutorSettings).

    Returns
    -------
    context manager yielding concurrent.futures.Executor

    Examples
    --------
    >>> with open_executor(scheduler="tcp://127.0.0.1:8786") as ex:   # doctest: +SKIP
    ...     run_campaign(source, conditions, store, executor=ex)
    """
    if settings is None:
        settings = ExecutorSettings(**kwargs)
    elif kwargs:
        raise TypeError("open_executor: give either settings or keyword arguments, not both")
    return EXECUTORS[settings.kind](settings)
