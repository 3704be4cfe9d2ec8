"""Fuzzing benchmark: hostile inputs for every reader, bounded in time and memory.

Mutates the bundled samples and the project's writers' output (MCAP, ROS 1, ROS 2 sqlite3
and MCAP storage and their ``metadata.yaml``, CSV, track and simulator parameter files;
see ``tests/fuzz/``) and runs each mutant through the ``frenet`` command line in a
forked child with a time limit and an address-space limit. Prints the outcome table per
format × class (ok, clean error, unclean exit, traceback, hang, memory, crash) and the
flags (input modified, error line over 300 characters, control characters printed), then
each distinct finding: how often, where it escapes and one case that shows it.

Every new finding is shrunk (halves, quarters… deleted while it stays the same) and
saved under ``tests/data/hostile/<format>/`` with its command in
``tests/data/hostile/cases.json``, one file per distinct site, at most 2 MB in all.

Usage::

    python benchmarks/fuzz.py --count 3000 --seed 1     # 3000 executions
    python benchmarks/fuzz.py --seconds 600 --seed 2    # for ten minutes
    python benchmarks/fuzz.py --count 200 --no-save --no-samples
"""

from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

# Run as a script, this file's folder comes first on sys.path and its name would hide
# the harness package in tests/fuzz.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent / "tests"))

from fuzz import campaign  # noqa: E402
from fuzz.runner import FAILURES, Runner  # noqa: E402
from fuzz.seeds import build_corpus  # noqa: E402


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, help="executions to run")
    parser.add_argument("--seconds", type=float, help="run for this long instead (wall time)")
    parser.add_argument("--seed", type=int, default=1, help="campaign seed (default 1)")
    parser.add_argument("--start", type=int, default=0, help="first case number (default 0)")
    parser.add_argument(
        "--cases", help="run only these case numbers of the seed (comma-separated), e.g. 11,27"
    )
    parser.add_argument(
        "--time-limit", type=float, default=30.0, help="seconds per execution (default 30)"
    )
    parser.add_argument(
        "--memory-mb", type=float, default=1024, help="memory per execution, MiB (default 1024)"
    )
    parser.add_argument(
        "--no-samples", action="store_true", help="only the writers' output, not sample_data/"
    )
    parser.add_argument(
        "--no-save", action="store_true", help="do not add findings to tests/data/hostile/"
    )
    parser.add_argument("--examples", type=int, default=2, help="cases shown per finding")
    parser.add_argument(
        "--shrink-tries", type=int, default=60, help="executions to shrink a finding (default 60)"
    )
    args = parser.parse_args(argv)
    if args.count is None and args.seconds is None and args.cases is None:
        parser.error("give --count N, --seconds S or --cases N,…")
    return args


def _numbers(outcomes: list[campaign.Outcome]) -> str:
    numbers = [o.case.index for o in outcomes]
    if numbers == list(range(numbers[0], numbers[0] + len(numbers))):
        return f"{numbers[0]}..{numbers[-1]}"
    return ",".join(map(str, numbers))


def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    sys.stdout.reconfigure(line_buffering=True)  # type: ignore[union-attr]  # findings as found
    with tempfile.TemporaryDirectory(prefix="frenet-fuzz-") as folder:
        scratch = Path(folder)
        (scratch / "corpus").mkdir()
        seeds = build_corpus(scratch / "corpus", samples=not args.no_samples)
        if args.cases is not None:
            wanted = {int(number) for number in args.cases.split(",")}
            every = campaign.cases(seeds, args.seed, max(wanted) + 1)
            stream: Iterator[campaign.Case] = (c for c in every if c.index in wanted)
        else:
            stop = None if args.count is None else args.start + args.count
            stream = itertools.islice(campaign.cases(seeds, args.seed), args.start, stop)

        def progress(done: int, outcome: campaign.Outcome) -> None:
            if done % 100 == 0:
                print(f"  {done} executions, {time.monotonic() - started:.0f} s", file=sys.stderr)

        with Runner(
            seconds=args.time_limit, memory_mb=args.memory_mb, warm=campaign.warm_commands()
        ) as runner:
            unmutated = campaign.baseline(runner, seeds, scratch)
            failing = [o for o in unmutated if o.klass != "ok" or o.flags]
            print(f"{len(seeds)} seeds, {len(unmutated)} unmutated runs: {len(failing)} not ok")
            for outcome in failing:
                print(f"    {outcome.klass} {campaign.describe(outcome)}")
            started = time.monotonic()
            outcomes = campaign.run(
                runner, stream, scratch, seconds=args.seconds, progress=progress
            )
            elapsed = time.monotonic() - started
            slowest = max(outcomes, key=lambda o: o.execution.seconds)
            biggest = max(outcomes, key=lambda o: o.execution.peak_mb)
            print(
                f"seed {args.seed}, cases {_numbers(outcomes)}: "
                f"{len(outcomes)} executions in {elapsed:.0f} s; limits {args.time_limit:g} s, "
                f"{args.memory_mb:g} MiB; slowest {slowest.execution.seconds:.1f} s, "
                f"largest {biggest.execution.peak_mb:.0f} MiB"
            )
            print(campaign.table(outcomes))
            groups = campaign.sites(outcomes)
            print(f"\n{len(groups)} distinct findings")
            for signature, found in groups.items():
                print(f"\n[{len(found)}x] {signature}")
                for outcome in found[: args.examples]:
                    print(f"    {campaign.describe(outcome)}")
            if not args.no_save:  # crash sites first, then the flags, while there is room
                ordered = sorted(groups.values(), key=lambda found: found[0].klass not in FAILURES)
                for found in ordered:
                    _save(runner, found, scratch, args.shrink_tries)
    return 0


def _save(runner: Runner, found: list[campaign.Outcome], scratch: Path, tries: int) -> None:
    smallest = min(found, key=lambda o: campaign.footprint(o.case))
    if any(entry["found"] == smallest.signature for entry in campaign.load_manifest()):
        return
    if smallest.klass == "hang":  # each try would take the whole time limit: not shrunk
        mutant, emptied = smallest.case.mutant, []
    else:
        mutant, emptied = campaign.minimise(runner, smallest, scratch, tries)
    saved = campaign.save(smallest, mutant, emptied)
    state = "saved" if saved is not None else "not saved (too big)"
    where = saved.relative_to(_HERE.parent) if saved is not None else ""
    print(f"{smallest.signature}: {state} {where} ({len(mutant)} B)")


if __name__ == "__main__":
    sys.exit(main())
