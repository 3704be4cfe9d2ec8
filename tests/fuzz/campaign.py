"""A fuzzing campaign: deterministic cases, their outcomes, the table and the crash sites.

Case ``i`` of seed ``s`` is drawn from ``random.Random(f"{s}/{i}")``: the format (in turn),
one of its seed files, one of the commands that read it and the mutation, so any case is
reproduced on its own from its seed and index. :func:`run` executes the cases through a
:class:`fuzz.runner.Runner`; :func:`table` prints the outcome counts per format × class;
:func:`sites` groups the failures by where they escape (the exception and the innermost
project frame). :func:`minimise` shrinks a crashing input by deleting halves, quarters…
while the crash stays the same, and :func:`save` adds it to the regression set in
``tests/data/hostile/`` (``cases.json`` says which command reads each file).
"""

from __future__ import annotations

import functools
import hashlib
import json
import random
import shutil
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from fuzz.mutate import mutate
from fuzz.runner import CLASSES, FAILURES, FLAGS, Execution, Runner, classify
from fuzz.seeds import (
    SAMPLES,
    Seed,
    materialise,
    write_motion_csv,
    write_motion_track,
)

HOSTILE = Path(__file__).resolve().parents[1] / "data" / "hostile"
MANIFEST = HOSTILE / "cases.json"
#: The regression set stays small: at most this many bytes in all, and per input.
MAX_HOSTILE_BYTES = 2_000_000
MAX_INPUT_BYTES = 150_000
#: Kinds of file (:data:`fuzz.mutate.OPERATORS`) that are text.
TEXT_KINDS = ("csv", "yaml", "json")


@dataclass(frozen=True)
class Case:
    """One mutant and the command that reads it.

    Attributes:
        seed_number: The campaign seed.
        index: The case number within the campaign.
        seed: The input it was made from.
        command: Argv template (``{input}``, ``{csv}``).
        mutant: The mutated bytes of ``seed.target``.
        label: What the mutation did.
    """

    seed_number: int
    index: int
    seed: Seed
    command: tuple[str, ...]
    mutant: bytes
    label: str


@dataclass(frozen=True)
class Outcome:
    """A case with what its execution did.

    Attributes:
        case: The case.
        klass: One of :data:`fuzz.runner.CLASSES`.
        flags: Some of :data:`fuzz.runner.FLAGS`.
        execution: The run.
    """

    case: Case
    klass: str
    flags: tuple[str, ...]
    execution: Execution

    @property
    def signature(self) -> str:
        """What makes two failures the same: class, exception and the project frame.

        A hang stops wherever the timer fires, so hangs are told apart by the format and
        the verb; so are runs that are clean apart from their flags.
        """
        run = self.execution
        if self.klass == "hang":
            return f"hang in {self.case.command[0]} ({self.case.seed.format})"
        if self.klass in FAILURES:
            where = run.project_frame() or run.innermost_frame() or run.fault[-80:].strip()
            return f"{self.klass} {run.exception or '-'} at {where or '?'}"
        return f"{'+'.join(self.flags)} {self.case.seed.format} {self.case.command[0]}"


def cases(seeds: Sequence[Seed], seed_number: int, count: int | None = None) -> Iterator[Case]:
    """The cases of a campaign, in order (endless when ``count`` is None)."""
    formats = sorted({seed.format for seed in seeds})
    by_format = {fmt: [seed for seed in seeds if seed.format == fmt] for fmt in formats}
    contents = {seed: seed.target.read_bytes() for seed in seeds}
    index = 0
    while count is None or index < count:
        rng = random.Random(f"{seed_number}/{index}")
        seed = rng.choice(by_format[formats[index % len(formats)]])
        command = rng.choice(seed.commands)
        mutant, label = mutate(contents[seed], seed.kind, rng)
        yield Case(seed_number, index, seed, command, mutant, label)
        index += 1


def digest(folder: Path) -> str:
    """A hash of every file name and content under ``folder``."""
    hasher = hashlib.sha256()
    for path in sorted(folder.rglob("*")):
        hasher.update(path.relative_to(folder).as_posix().encode() + b"\0")
        if path.is_file():
            hasher.update(path.read_bytes())
    return hasher.hexdigest()


def warm_commands() -> list[list[str]]:
    """Commands that load every reader and verb (for :class:`fuzz.runner.Runner`)."""
    samples = SAMPLES
    return [
        ["analyze", str(samples / "wheelset_ros2.mcap"), "-q"],
        ["inspect", str(samples / "wheelset_ros1.bag")],
        ["analyze", str(samples / "wheelset_ros1.bag"), "-q"],
        ["analyze", str(samples / "wheelset_ros2_bag"), "-q"],
        ["inspect", str(samples / "wheelset_ros2_bag"), "--json"],
        ["analyze", str(samples / "wheelset_hunting.csv"), "-q", "--track", "seed-300m"],
        ["track", str(samples / "wheelset_ros_track.json")],
        ["simulate", "wheelset", "-q", "--set", "duration_s=0.1"],
        ["simulate", "three-piece", "-q", "--set", "duration_s=0.1"],
    ]


@functools.cache
def _helper(name: str) -> bytes:
    """The bytes of a helper file: ``motion.csv`` or ``track.yaml`` (see :func:`argv_for`)."""
    write = write_motion_csv if name == "motion.csv" else write_motion_track
    with tempfile.TemporaryDirectory() as folder:
        return write(Path(folder) / name).read_bytes()


def argv_for(command: Sequence[str], input_path: Path, folder: Path) -> list[str]:
    """Fill an argv template (see :data:`fuzz.seeds.RECORDING_COMMANDS`).

    ``{csv}`` and ``{track}`` become the small recording and its track, written into
    ``folder``.
    """
    argv = []
    for part in command:
        for placeholder, name in (("{csv}", "motion.csv"), ("{track}", "track.yaml")):
            if placeholder in part:
                (folder / name).write_bytes(_helper(name))
                part = part.replace(placeholder, str(folder / name))
        part = part.replace("{samples}", str(SAMPLES)).replace("{input}", str(input_path))
        argv.append(part)
    return argv


def check(
    runner: Runner, command: Sequence[str], lay_out: Callable[[Path], Path], folder: Path
) -> tuple[str, tuple[str, ...], Execution]:
    """Lay out an input in the empty ``folder``, run ``command`` on it and classify the run.

    Args:
        runner: Runs the command.
        command: Argv template (``{input}``, ``{csv}``).
        lay_out: Writes the input into the folder it is given; returns its path.
        folder: An empty directory, the command's working directory.

    Returns:
        The class, the flags and the execution; its messages name ``folder`` as ``CASE``
        (the length of a temporary path is not the program's).
    """
    input_path = lay_out(folder)
    argv = argv_for(command, input_path, folder)
    before = digest(folder)
    execution = runner.run(argv, folder)
    execution.modified = digest(folder) != before
    execution.stdout = execution.stdout.replace(str(folder), "CASE")
    execution.stderr = execution.stderr.replace(str(folder), "CASE")
    if execution.message is not None:
        execution.message = execution.message.replace(str(folder), "CASE")
    klass, flags = classify(execution, runner.memory_mb)
    return klass, flags, execution


def execute(
    runner: Runner,
    case: Case,
    scratch: Path,
    mutant: bytes | None = None,
    emptied: Sequence[str] = (),
) -> Outcome:
    """Lay out the case in ``scratch``, run and classify it.

    Args:
        runner: Runs the command.
        case: The case.
        scratch: Working directory.
        mutant: Other bytes for the mutated file (while minimising).
        emptied: Other members of a bag directory to cut to nothing (while minimising).
    """
    folder = scratch / "case"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    data = case.mutant if mutant is None else mutant
    klass, flags, execution = check(
        runner, case.command, lambda into: materialise(case.seed, data, into, emptied), folder
    )
    return Outcome(case, klass, flags, execution)


def baseline(runner: Runner, seeds: Sequence[Seed], scratch: Path) -> list[Outcome]:
    """Run every seed, unmutated, through each of its commands (all should be ``ok``)."""
    return [
        execute(runner, Case(-1, -1, seed, command, seed.target.read_bytes(), "unmutated"), scratch)
        for seed in seeds
        for command in seed.commands
    ]


def run(
    runner: Runner,
    stream: Iterator[Case],
    scratch: Path,
    *,
    seconds: float | None = None,
    progress: Callable[[int, Outcome], None] | None = None,
) -> list[Outcome]:
    """Execute cases from ``stream`` until it ends or ``seconds`` have passed.

    ``progress`` is called after each execution with the number done and the outcome.
    """
    outcomes = []
    start = time.monotonic()
    for case in stream:
        if seconds is not None and time.monotonic() - start > seconds:
            break
        outcome = execute(runner, case, scratch)
        outcomes.append(outcome)
        if progress is not None:
            progress(len(outcomes), outcome)
    return outcomes


def is_finding(outcome: Outcome) -> bool:
    """Whether an outcome breaks the contract: a failure class or a flag."""
    return outcome.klass in FAILURES or bool(outcome.flags)


def table(outcomes: Sequence[Outcome]) -> str:
    """The outcome counts per format × class, with the flags, as fixed-width text."""
    formats = sorted({o.case.seed.format for o in outcomes})
    counts = Counter((o.case.seed.format, o.klass) for o in outcomes)
    flagged = Counter((o.case.seed.format, flag) for o in outcomes for flag in o.flags)
    columns = [*CLASSES, *FLAGS, "total"]
    lines = [f"{'format':<12}" + "".join(f"{c:>11}" for c in columns)]
    for fmt in [*formats, "all"]:
        row = []
        for column in columns:
            wanted = formats if fmt == "all" else [fmt]
            if column == "total":
                value = sum(1 for o in outcomes if o.case.seed.format in wanted)
            elif column in FLAGS:
                value = sum(flagged[(f, column)] for f in wanted)
            else:
                value = sum(counts[(f, column)] for f in wanted)
            row.append(f"{value:>11}")
        lines.append(f"{fmt:<12}" + "".join(row))
    return "\n".join(lines)


def sites(outcomes: Sequence[Outcome]) -> dict[str, list[Outcome]]:
    """The findings grouped by :attr:`Outcome.signature`, most frequent first."""
    groups: dict[str, list[Outcome]] = {}
    for outcome in outcomes:
        if is_finding(outcome):
            groups.setdefault(outcome.signature, []).append(outcome)
    return dict(sorted(groups.items(), key=lambda item: -len(item[1])))


def describe(outcome: Outcome) -> str:
    """One line on a finding: where it came from, what ran, what it did."""
    case, run_ = outcome.case, outcome.execution
    command = " ".join(case.command)
    error = next((line for line in run_.stderr.splitlines() if line.startswith("frenet: ")), "")
    said = f"{run_.exception}: {run_.message}" if run_.exception else error
    said = said[:160].encode("unicode_escape").decode()
    if run_.exception and run_.innermost_frame() != run_.project_frame():
        said += f" (raised at {run_.innermost_frame()})"
    return (
        f"seed {case.seed_number} case {case.index}: {case.seed.format}/{case.seed.name} "
        f"[{case.label[:60]}] `frenet {command}` -> {said}"
    )


def footprint(case: Case) -> int:
    """Bytes the case's input takes on disk (a bag directory: all its members)."""
    seed = case.seed
    if seed.member is None:
        return len(case.mutant)
    others = sum(p.stat().st_size for p in seed.path.iterdir() if p.name != seed.member)
    return len(case.mutant) + others


def minimise(
    runner: Runner, outcome: Outcome, scratch: Path, budget: int = 60
) -> tuple[bytes, list[str]]:
    """Shrink a finding while its signature stays the same.

    Deletes halves of the mutant, then quarters, eighths… (of its lines, for text); in a
    bag directory, also cuts each other member to nothing.

    Args:
        runner: Runs the candidates.
        outcome: The finding.
        scratch: Working directory.
        budget: Most executions to spend on the mutant.

    Returns:
        The smallest mutant found and the members that could be emptied.
    """

    def same(candidate: bytes, emptied: list[str]) -> bool:
        again = execute(runner, outcome.case, scratch, candidate, emptied)
        return again.signature == outcome.signature

    # text is cut at line ends (a cut line is a different error), other files anywhere
    data = outcome.case.mutant
    text = outcome.case.seed.kind in TEXT_KINDS
    units = data.splitlines(keepends=True) if text else [data[i : i + 1] for i in range(len(data))]
    chunk = len(units) // 2
    tries = 0
    while chunk >= (1 if text else 16) and tries < budget:
        start = 0
        while start < len(units) and tries < budget:
            candidate = units[:start] + units[start + chunk :]
            tries += 1
            if same(b"".join(candidate), []):
                units = candidate
            else:
                start += chunk
        chunk //= 2
    data = b"".join(units)
    emptied: list[str] = []
    seed = outcome.case.seed
    if seed.member is not None:
        for other in sorted(p.name for p in seed.path.iterdir() if p.name != seed.member):
            if same(data, [*emptied, other]):
                emptied.append(other)
    return data, emptied


def _size(path: Path) -> int:
    if path.is_dir():
        return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())
    return path.stat().st_size if path.exists() else 0


def load_manifest() -> list[dict[str, str | list[str]]]:
    """The entries of ``tests/data/hostile/cases.json`` (empty when there is none)."""
    if not MANIFEST.exists():
        return []
    entries: list[dict[str, str | list[str]]] = json.loads(MANIFEST.read_text())
    return entries


def save(outcome: Outcome, mutant: bytes, emptied: Sequence[str] = ()) -> Path | None:
    """Add a finding to the regression set; None when its site is there already or too big.

    The file goes to ``tests/data/hostile/<format>/<short name>`` (a bag directory is
    copied whole) and ``cases.json`` gets its command and what it did when found.
    """
    entries = load_manifest()
    if any(entry["found"] == outcome.signature for entry in entries):
        return None
    case = outcome.case
    short = hashlib.sha256(outcome.signature.encode()).hexdigest()[:6]
    run_ = outcome.execution
    stem = (run_.exception or "-".join(outcome.flags) or outcome.klass).lower()
    frame = (run_.project_frame() or "").split(":")
    where = Path(frame[0]).stem if frame[0] else outcome.klass
    name = f"{stem}-{where}-{short}".replace("_", "-")
    folder = HOSTILE / case.seed.format
    folder.mkdir(parents=True, exist_ok=True)
    suffix = case.seed.path.suffix if case.seed.member is None else ""
    target = folder / f"{name}{suffix}"
    total = _size(HOSTILE)
    scratch = folder / f".{name}.tmp"
    scratch.mkdir()
    laid_out = materialise(case.seed, mutant, scratch, emptied)
    if _size(laid_out) > MAX_INPUT_BYTES or total + _size(laid_out) > MAX_HOSTILE_BYTES:
        shutil.rmtree(scratch)
        return None
    laid_out.rename(target)
    scratch.rmdir()
    entries.append(
        {
            "file": target.relative_to(HOSTILE).as_posix(),
            "argv": list(case.command),
            "found": outcome.signature,
            "mutation": f"{case.seed.format}/{case.seed.name} {case.label}",
            "case": f"seed {case.seed_number} case {case.index}",
        }
    )
    MANIFEST.write_text(json.dumps(entries, indent=1, ensure_ascii=False) + "\n")
    return target
