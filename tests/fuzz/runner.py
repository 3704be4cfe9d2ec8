"""Run ``frenet`` commands on hostile input, bounded in time and memory, and classify them.

A worker process (this file run as a script) imports the toolkit once, runs a few warm-up
commands so that the lazily imported readers are loaded, then forks one child per
execution. The child calls the real entry point ``frenet.cli.main(argv)`` with
``sys.stdout``/``sys.stderr`` captured, under

* a time limit: an interval timer raises :class:`Timeout` where the code is (so a hang
  has a traceback too); a child that does not answer a few seconds later is killed;
* a memory limit: ``RLIMIT_AS`` set to the worker's address space plus the budget, so an
  allocation beyond it raises ``MemoryError``; the child's peak resident memory is
  measured as well.

Forking keeps each execution as fast as an in-process call and isolated from the others;
a fresh interpreter (not the test process) keeps the warnings filters and environment
those of a user's shell. :func:`classify` sorts an :class:`Execution` into
:data:`CLASSES` and adds :data:`FLAGS`.
"""

from __future__ import annotations

import faulthandler
import io
import json
import os
import resource
import select
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[2]
PROJECT_DIRS = ("frenet/", "ingest/")

#: Outcome classes: ``ok`` exit 0; ``clean`` exit 1 or 2 with exactly one
#: ``frenet: error:`` line and no traceback; ``unclean`` any other exit; ``traceback`` an
#: uncaught exception; ``hang`` over the time limit; ``memory`` a ``MemoryError`` or over
#: the memory budget; ``crash`` killed by a signal (a fault in a C extension).
CLASSES = ("ok", "clean", "unclean", "traceback", "hang", "memory", "crash")
#: Classes that break the contract for bad input.
FAILURES = ("unclean", "traceback", "hang", "memory", "crash")
#: Flags beside the class: the input changed on disk, an error line over
#: :data:`MAX_ERROR_CHARS` characters, control characters (terminal escapes, NUL) printed.
FLAGS = ("modified", "long-error", "control")
MAX_ERROR_CHARS = 300
_KEEP_CHARS = 1 << 16  # output kept per stream (the rest is counted)
_GRACE_S = 5.0  # after the time limit, before the child is killed


class Timeout(BaseException):  # a BaseException, like KeyboardInterrupt
    """Raised in the child when the time limit is reached."""


@dataclass
class Execution:
    """What one run of the command did.

    Attributes:
        argv: The arguments (without the program name).
        status: Exit status, or None when the command did not return.
        stdout: The first 64 Ki characters written to stdout.
        stderr: The first 64 Ki characters written to stderr.
        stdout_chars: Characters written to stdout in all.
        stderr_chars: Characters written to stderr in all.
        exception: Type name of an uncaught exception, or None.
        message: Its message, cut to 300 characters.
        memory_error: Whether the uncaught exception is a ``MemoryError``.
        frames: Traceback as (file, line, function), innermost last; files of the project
            relative to the repository, of libraries from ``site-packages``.
        seconds: Wall time of the run in s.
        peak_mb: Growth of the child's peak resident memory over the worker's, MiB.
        signal: Signal that ended the child, or None.
        timed_out: Whether the child had to be killed after the time limit.
        fault: The end of the child's own output (faulthandler) when it was killed.
        modified: Whether the input changed on disk (set by the caller).
    """

    argv: list[str]
    status: int | None = None
    stdout: str = ""
    stderr: str = ""
    stdout_chars: int = 0
    stderr_chars: int = 0
    exception: str | None = None
    message: str | None = None
    memory_error: bool = False
    frames: list[tuple[str, int, str]] = field(default_factory=list)
    seconds: float = 0.0
    peak_mb: float = 0.0
    signal: int | None = None
    timed_out: bool = False
    fault: str = ""
    modified: bool = False

    def project_frame(self) -> str | None:
        """The innermost traceback frame in the project, ``file:line:function``."""
        for file, line, function in reversed(self.frames):
            if file.startswith(PROJECT_DIRS):
                return f"{file}:{line}:{function}"
        return None

    def innermost_frame(self) -> str | None:
        """The innermost traceback frame, ``file:line:function``."""
        if not self.frames:
            return None
        file, line, function = self.frames[-1]
        return f"{file}:{line}:{function}"


def _control(text: str) -> bool:
    """Whether ``text`` holds a control character other than newline and tab."""
    return any((ord(c) < 32 and c not in "\n\t") or 127 <= ord(c) < 160 for c in text)


def classify(execution: Execution, memory_mb: float) -> tuple[str, tuple[str, ...]]:
    """Return the class (one of :data:`CLASSES`) and the flags of an execution.

    Args:
        execution: The run.
        memory_mb: The memory budget it ran with, MiB.
    """
    errors = [line for line in execution.stderr.splitlines() if line.startswith("frenet: error:")]
    said = [line for line in execution.stderr.splitlines() if line.startswith("frenet:")]
    flags = []
    if execution.modified:
        flags.append("modified")
    if any(len(line) > MAX_ERROR_CHARS for line in errors):
        flags.append("long-error")
    if any(_control(line) for line in said) or _control(execution.stdout):
        flags.append("control")
    if execution.timed_out or execution.exception == Timeout.__name__:
        klass = "hang"
    elif execution.memory_error or execution.signal == signal.SIGKILL:
        klass = "memory"
    elif execution.signal is not None:
        klass = "crash"
    elif execution.exception is not None:
        klass = "traceback"
    elif execution.peak_mb > memory_mb or any("out of memory" in line for line in errors):
        klass = "memory"  # the CLI turns a MemoryError into one line: still a memory outcome
    elif execution.status == 0:
        klass = "ok"
    elif (
        execution.status in (1, 2)
        and len(errors) == 1
        and "Traceback (most recent call last)" not in execution.stderr
    ):
        klass = "clean"
    else:
        klass = "unclean"
    return klass, tuple(flags)


# ---------------------------------------------------------------- the parent side


class Runner:
    """A worker process that runs commands one at a time (a context manager).

    Args:
        seconds: Time limit per execution, s.
        memory_mb: Memory budget per execution over the warm worker, MiB.
        warm: Commands the worker runs once, unbounded, before the first execution (to
            import what they need).
    """

    def __init__(
        self, *, seconds: float = 10.0, memory_mb: float = 1024, warm: Iterable[Sequence[str]] = ()
    ) -> None:
        self.seconds = seconds
        self.memory_mb = memory_mb
        self._warm = [list(argv) for argv in warm]
        self._process: subprocess.Popen[str] | None = None

    def __enter__(self) -> Runner:
        self._start()
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def _start(self) -> None:
        env = {
            **os.environ,
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
            "PYTHONHASHSEED": "0",
        }
        env.pop("PYTHONWARNINGS", None)
        self._process = subprocess.Popen(
            [sys.executable, __file__],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd=REPO,
        )
        for argv in self._warm:
            self._ask({"warm": argv, "cwd": str(REPO)}, timeout=120.0)

    def close(self) -> None:
        """Stop the worker."""
        if self._process is not None:
            self._process.kill()
            self._process.wait()
            self._process = None

    def _ask(self, request: dict[str, Any], timeout: float) -> dict[str, Any] | None:
        """Send a request and wait for the answer; None if the worker died or stalled."""
        process = self._process
        assert process is not None
        assert process.stdin is not None
        assert process.stdout is not None
        try:
            process.stdin.write(json.dumps(request) + "\n")
            process.stdin.flush()
        except BrokenPipeError:
            return None
        ready, _, _ = select.select([process.stdout], [], [], timeout)
        line = process.stdout.readline() if ready else ""
        if not line:
            return None
        answer: dict[str, Any] = json.loads(line)
        return answer

    def run(self, argv: Sequence[str], cwd: Path) -> Execution:
        """Run ``frenet ARGV`` in ``cwd`` under the limits and return what happened."""
        request = {
            "argv": list(argv),
            "cwd": str(cwd),
            "seconds": self.seconds,
            "memory_mb": self.memory_mb,
        }
        answer = self._ask(request, timeout=self.seconds + 60.0)
        if answer is None:  # the worker itself failed: start a new one
            self.close()
            self._start()
            return Execution(list(argv), timed_out=True, fault="the worker stopped answering")
        answer["frames"] = [tuple(frame) for frame in answer.get("frames", ())]
        return Execution(**answer)


# ---------------------------------------------------------------- the worker side


class _Capture(io.TextIOBase):
    """A text stream that keeps the first characters written and counts the rest."""

    def __init__(self) -> None:
        self.parts: list[str] = []
        self.kept = 0
        self.chars = 0

    def write(self, text: str) -> int:
        self.chars += len(text)
        if self.kept < _KEEP_CHARS:
            piece = text[: _KEEP_CHARS - self.kept]
            self.parts.append(piece)
            self.kept += len(piece)
        return len(text)

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        return False

    def getvalue(self) -> str:
        return "".join(self.parts)


def _status_kb(key: str) -> int:
    """A ``/proc/self/status`` value (``VmSize``, ``VmRSS``) in KiB."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise KeyError(key)


def _where(file: str) -> str:
    path = Path(file)
    if path.is_relative_to(REPO) and "site-packages" not in path.parts:
        return path.relative_to(REPO).as_posix()
    parts = path.parts
    if "site-packages" in parts:
        return "/".join(parts[parts.index("site-packages") + 1 :])
    return file


def _on_alarm(signum: int, frame: object) -> None:
    raise Timeout("time limit reached")


def _child(request: dict[str, Any]) -> dict[str, Any]:
    """Run one command in the forked child; return the fields of an :class:`Execution`."""
    from frenet.cli import main

    os.chdir(request["cwd"])
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    budget = int(request["memory_mb"] * 2**20)
    resource.setrlimit(resource.RLIMIT_AS, (_status_kb("VmSize") * 1024 + budget, hard))
    signal.signal(signal.SIGALRM, _on_alarm)
    out, err = _Capture(), _Capture()
    sys.stdout, sys.stderr = out, err
    result: dict[str, Any] = {"argv": request["argv"]}
    start = time.perf_counter()
    signal.setitimer(signal.ITIMER_REAL, request["seconds"])
    try:
        status = main(request["argv"])
        result["status"] = status if isinstance(status, int) else 1
    except SystemExit as exc:
        code = exc.code
        result["status"] = code if isinstance(code, int) else (0 if code is None else 1)
    except BaseException as exc:  # every escape is the finding
        signal.setitimer(signal.ITIMER_REAL, 0)
        result["exception"] = type(exc).__name__
        result["memory_error"] = isinstance(exc, MemoryError)
        frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename != __file__]
        exc.__traceback__ = None  # let the frames (and their arrays) go
        result["frames"] = [(_where(f.filename), f.lineno or 0, f.name) for f in frames][-40:]
        try:
            result["message"] = str(exc)[:300]
        except Exception:
            result["message"] = "(unprintable)"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        result["seconds"] = time.perf_counter() - start
        resource.setrlimit(resource.RLIMIT_AS, (hard, hard))
        sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
    result.update(
        stdout=out.getvalue(), stderr=err.getvalue(), stdout_chars=out.chars, stderr_chars=err.chars
    )
    return result


def _fork(request: dict[str, Any]) -> dict[str, Any]:
    """Fork a child for ``request``, wait for it within the time limit, return its result."""
    with tempfile.TemporaryFile() as log:  # the child's own output (faulthandler)
        read_end, write_end = os.pipe()
        base_kb = _status_kb("VmRSS")
        start = time.perf_counter()
        pid = os.fork()
        if pid == 0:  # the child: nothing of it may reach the worker's stdout
            os.close(read_end)
            os.dup2(log.fileno(), 1)
            os.dup2(log.fileno(), 2)
            faulthandler.enable(file=log)
            try:
                payload = json.dumps(_child(request)).encode()
            except BaseException as exc:
                payload = json.dumps({"argv": request["argv"], "fault": repr(exc)[:300]}).encode()
            view = memoryview(payload)
            while view:
                view = view[os.write(write_end, view) :]
            os._exit(0)
        os.close(write_end)
        chunks, timed_out = _collect(read_end, start + request["seconds"] + _GRACE_S)
        if timed_out:
            os.kill(pid, signal.SIGKILL)
        _, status, usage = os.wait4(pid, 0)
        os.close(read_end)
        if chunks and not timed_out:
            result: dict[str, Any] = json.loads(b"".join(chunks))
        else:
            log.seek(0)
            result = {
                "argv": request["argv"],
                "timed_out": timed_out,
                "fault": log.read()[-2000:].decode("utf-8", "replace"),
                "seconds": time.perf_counter() - start,
            }
    if os.WIFSIGNALED(status) and not timed_out:
        result["signal"] = os.WTERMSIG(status)
    result["peak_mb"] = max(usage.ru_maxrss - base_kb, 0) / 1024
    return result


def _collect(read_end: int, deadline: float) -> tuple[list[bytes], bool]:
    """Read the child's answer until it closes the pipe; also say whether time ran out."""
    chunks: list[bytes] = []
    while True:
        remaining = deadline - time.perf_counter()
        if remaining <= 0 or not select.select([read_end], [], [], remaining)[0]:
            return chunks, True
        chunk = os.read(read_end, 1 << 16)
        if not chunk:
            return chunks, False
        chunks.append(chunk)


def _serve() -> None:
    """Answer the requests on stdin, one JSON line each, with one JSON line on stdout."""
    import frenet.cli

    channel = sys.stdout
    sys.stdout = sys.stderr  # stray prints of warm-up runs must not reach the channel
    for line in sys.stdin:
        request = json.loads(line)
        if "warm" in request:
            with open(os.devnull, "w") as sink:
                sys.stdout, sys.stderr = sink, sink
                try:
                    frenet.cli.main(request["warm"])
                finally:
                    sys.stdout, sys.stderr = sys.__stderr__, sys.__stderr__
            answer: dict[str, Any] = {}
        else:
            answer = _fork(request)
        channel.write(json.dumps(answer) + "\n")
        channel.flush()


if __name__ == "__main__":
    _serve()
