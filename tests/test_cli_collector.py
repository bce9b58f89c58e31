"""The CLI's handling of Python's cyclic garbage collector: paused while a command's modules are imported, those
objects kept out of its passes while the command runs, and the collector as the caller had it afterwards, on
success and on failure (the tests call ``main`` many times in one process)."""

import gc

import pytest

from aerotailor.cli import GC_THRESHOLD, main


@pytest.mark.parametrize("argv", [["trim", "--nz", "nan"], ["trim", "--modes", "0"]])
def test_collector_restored_after_a_failed_command(tmp_path, argv) -> None:
    before = gc.get_threshold(), gc.get_freeze_count(), gc.isenabled()
    assert main([*argv, "--out", str(tmp_path)]) == 1
    assert (gc.get_threshold(), gc.get_freeze_count(), gc.isenabled()) == before


def test_collector_during_a_command(tmp_path, monkeypatch) -> None:
    """While the command runs: the raised threshold, the command's modules frozen, the collector on."""
    import aerotailor.cli.trim as trim

    seen = {}

    def run(args) -> None:
        seen.update(threshold=gc.get_threshold()[0], frozen=gc.get_freeze_count(), enabled=gc.isenabled())

    monkeypatch.setattr(trim, "run", run)
    before = gc.get_threshold(), gc.get_freeze_count()
    assert main(["trim", "--out", str(tmp_path)]) == 0
    assert seen["threshold"] == GC_THRESHOLD and seen["frozen"] > 0 and seen["enabled"]
    assert (gc.get_threshold(), gc.get_freeze_count()) == before


def test_modules_a_command_imports_while_it_runs_are_frozen_too(tmp_path, monkeypatch) -> None:
    """The trim imports its modules after forking the figures' process: with the collector paused, and what they
    made frozen with the command's own modules until the command ends; outside a command nothing is frozen."""
    import aerotailor.cli.trim as trim
    from aerotailor.cli import paused_collector

    seen = {}

    def run(args) -> None:
        before = gc.get_freeze_count()
        with paused_collector():
            seen["paused"] = not gc.isenabled()
            made = [[] for _ in range(1000)]  # containers, as a module's import makes
        seen.update(made=len(made), added=gc.get_freeze_count() - before, enabled=gc.isenabled())

    monkeypatch.setattr(trim, "run", run)
    before = gc.get_threshold(), gc.get_freeze_count(), gc.isenabled()
    assert main(["trim", "--out", str(tmp_path)]) == 0
    assert seen["paused"] and seen["enabled"] and seen["added"] >= seen["made"]
    assert (gc.get_threshold(), gc.get_freeze_count(), gc.isenabled()) == before
    with paused_collector():  # (no command: nothing to unfreeze afterwards, so nothing is frozen)
        pass
    assert gc.get_freeze_count() == before[1]
