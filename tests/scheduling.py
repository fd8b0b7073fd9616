"""How the suite spreads over pytest-xdist's workers (`make test`: `-n 2 --dist loadgroup --no-loadscope-reorder`).

A group runs on one worker. Each file is a group of its own, so its module fixtures start once; the files that ask
for the mpnet embedder form one group, so that (the largest) model loads in one worker only.

Groups go out longest first, by the seconds each file took in a recorded run (`tests/durations.json`): with the
long ones first, the workers finish together, where xdist's own order (most tests first) left a 25-second
one-test file for the end. A file the record does not know counts as `UNKNOWN_FILE_S`. Record anew with
`make test-durations` (it runs on one worker, so each file's own cost is what is written; a run of some files
updates those).
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import pytest

DURATIONS = Path(__file__).with_name("durations.json")
UNKNOWN_FILE_S = 5.0


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--store-durations",
        action="store_true",
        help=f"write each test file's seconds (setup and teardown included) to {DURATIONS.name}",
    )


def _file(nodeid: str) -> str:
    return nodeid.split("::")[0]


def _group(item: pytest.Item, mpnet_files: set[Path]) -> str:
    return "mpnet-embedder" if item.path in mpnet_files else _file(item.nodeid)


def recorded_durations() -> dict[str, float]:
    return json.loads(DURATIONS.read_text()) if DURATIONS.exists() else {}


def longest_first(items: list[pytest.Item], groups: dict[pytest.Item, str], seconds: dict[str, float]) -> None:
    """Order `items` by their group's recorded seconds, longest first; each group's tests keep their order."""
    files: dict[str, set[str]] = defaultdict(set)
    for item in items:
        files[groups[item]].add(_file(item.nodeid))
    group_seconds = {group: sum(seconds.get(file, UNKNOWN_FILE_S) for file in names) for group, names in files.items()}
    first_seen = {group: index for index, group in enumerate(files)}
    items.sort(key=lambda item: (-group_seconds[groups[item]], first_seen[groups[item]]))


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    mpnet_files = {item.path for item in items if "mpnet_embedder_url" in getattr(item, "fixturenames", ())}
    groups = {}
    for item in items:
        marker = item.get_closest_marker("xdist_group")
        if marker is None:
            item.add_marker(pytest.mark.xdist_group(_group(item, mpnet_files)))
            marker = item.get_closest_marker("xdist_group")
        groups[item] = marker.args[0] if marker.args else marker.kwargs["name"]
    longest_first(items, groups, recorded_durations())


class DurationRecorder:
    """Sums each file's phases as their reports reach the controller (with xdist they come from every worker)."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        self.seconds[_file(report.nodeid)] += report.duration

    def pytest_sessionfinish(self) -> None:
        record = recorded_durations() | {file: round(seconds, 1) for file, seconds in self.seconds.items()}
        DURATIONS.write_text(json.dumps(dict(sorted(record.items())), indent=1) + "\n")  # files not run: kept


def pytest_configure(config: pytest.Config) -> None:
    if config.getoption("store_durations") and not hasattr(config, "workerinput"):  # the controller writes once
        config.pluginmanager.register(DurationRecorder(), "linguafluid-durations")
