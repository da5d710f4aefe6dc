"""The FMUs' log messages in the tests, through fmpy's native printf proxy.

fmpy's proxy keeps one target per process: the latest `Log()` receives every message of the
instances created with its `callbacks`' logger after it; tests create one per use."""
from __future__ import annotations

import ctypes
import threading
from dataclasses import dataclass, field
from typing import NamedTuple

from fmpy import calloc, free
from fmpy.fmi2 import (
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

FMI2_ERROR = 3


class Record(NamedTuple):
    instance: str
    status: int
    category: str
    message: str


@dataclass
class Log:
    """Collects the FMUs' log messages."""

    records: list[Record] = field(default_factory=list)

    def __post_init__(self):
        self.lock = threading.Lock()
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(self._log)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(cb))
        self.callbacks = cb

    def _log(self, env, instance, status, category, message):
        dec = lambda b: b.decode("utf-8", "replace") if b else ""
        with self.lock:
            self.records.append(Record(dec(instance), status, dec(category), dec(message)))

    def errors_since(self, n: int) -> list[Record]:
        return [r for r in self.records[n:] if r.status >= FMI2_ERROR]

    def problems(self, min_status: int = 1) -> list[Record]:
        return [r for r in self.records if r.status >= min_status]


_anchor: Log | None = None


def reanchor() -> None:
    """Point fmpy's proxy at a Log that lives until the next call. The proxy keeps one target
    per process, the logger of the latest callbacks given to `addLoggerProxy`; fmpy's
    `simulate_fmu(logger=...)` makes that a callback object it frees when it returns, so any
    later instance created with fmpy's default callbacks (whose logger is the proxy itself)
    would log into freed memory: a crash of the test process, not of an FMU."""
    global _anchor
    _anchor = Log()
