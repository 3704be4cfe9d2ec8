"""The fuzzing campaign in CI: one fixed seed, a few hundred executions over every format.

Each execution must end cleanly (exit 0, or one ``frenet: error:`` line and exit 1 or 2):
no traceback, no hang (10 s), no run over 1 GiB, no crash; error lines short and printable,
inputs left as they were. ``python benchmarks/fuzz.py`` runs longer campaigns.
"""

from __future__ import annotations

import pytest
from fuzz import campaign
from fuzz.runner import FAILURES, Runner
from fuzz.seeds import build_corpus

SEED = 14
COUNT = 256
FORMATS = {"csv", "mcap", "params", "ros1", "ros2-mcap", "ros2-sqlite", "ros2-yaml", "track"}


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> list[campaign.Outcome]:
    folder = tmp_path_factory.mktemp("fuzz")
    (folder / "corpus").mkdir()
    seeds = build_corpus(folder / "corpus")
    with Runner(seconds=10.0, memory_mb=1024, warm=campaign.warm_commands()) as runner:
        return campaign.run(runner, campaign.cases(seeds, SEED, COUNT), folder)


def _report(findings: list[campaign.Outcome]) -> str:
    lines = []
    for signature, found in campaign.sites(findings).items():
        lines.append(f"[{len(found)}x] {signature}")
        lines += [f"    {campaign.describe(outcome)}" for outcome in found[:2]]
    return "\n".join(lines)


def test_every_format_is_fuzzed(outcomes: list[campaign.Outcome]) -> None:
    assert {outcome.case.seed.format for outcome in outcomes} == FORMATS
    assert len(outcomes) == COUNT


def test_no_traceback_hang_memory_or_crash(outcomes: list[campaign.Outcome]) -> None:
    failures = [outcome for outcome in outcomes if outcome.klass in FAILURES]
    if failures:
        pytest.fail(f"\n{campaign.table(outcomes)}\n{_report(failures)}", pytrace=False)


def test_errors_short_and_printable_inputs_untouched(outcomes: list[campaign.Outcome]) -> None:
    flagged = [outcome for outcome in outcomes if outcome.flags]
    if flagged:
        pytest.fail(f"\n{campaign.table(outcomes)}\n{_report(flagged)}", pytrace=False)
