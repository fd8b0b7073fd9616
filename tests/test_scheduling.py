"""The order `make test` hands test groups to its workers in: the longest recorded group first."""

from __future__ import annotations

from dataclasses import dataclass

from tests.scheduling import UNKNOWN_FILE_S, longest_first, recorded_durations


@dataclass(eq=False)  # hashed by identity, as pytest's items are
class _Item:
    nodeid: str


def _items(*nodeids: str) -> list[_Item]:
    return [_Item(nodeid) for nodeid in nodeids]


def test_longest_group_goes_first_and_each_group_keeps_its_order() -> None:
    items = _items("a.py::one", "a.py::two", "b.py::one", "c.py::one", "d.py::one", "b.py::two")
    group_of_file = {"a.py": "a", "b.py": "b", "c.py": "cd", "d.py": "cd"}
    groups = {item: group_of_file[item.nodeid.split("::")[0]] for item in items}
    # b is the longest file, but c and d share a group whose sum is longer still
    longest_first(items, groups, {"a.py": 1.0, "b.py": 10.0, "c.py": 6.0, "d.py": 7.0})  # type: ignore[arg-type]
    assert [item.nodeid for item in items] == [
        "c.py::one", "d.py::one", "b.py::one", "b.py::two", "a.py::one", "a.py::two",
    ]  # fmt: skip


def test_a_file_without_a_record_counts_as_unknown() -> None:
    items = _items("old.py::t", "new.py::t")
    groups = {item: item.nodeid for item in items}
    longest_first(items, groups, {"old.py": UNKNOWN_FILE_S - 1})  # type: ignore[arg-type]
    assert [item.nodeid for item in items] == ["new.py::t", "old.py::t"]


def test_the_record_holds_positive_seconds_per_test_file() -> None:
    seconds = recorded_durations()
    assert seconds, "tests/durations.json is missing or empty"
    assert all(file.startswith("tests/") and file.endswith(".py") and value >= 0 for file, value in seconds.items())
