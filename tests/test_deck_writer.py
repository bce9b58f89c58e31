"""Decks written by aerotailor read back to the same model (and MYSTRAN runs them: tests/test_mystran.py)."""

import numpy as np
from fe_models import new_deck, stiffened_composite_panel, write

from aerotailor.nastran.deck_writer import write_deck
from aerotailor.nastran.structure_reader import load_bdf, read_structure
from aerotailor.structure.modes import normal_modes


def test_written_deck_reads_back_to_the_same_modes(tmp_path) -> None:
    deck = new_deck(coupled_mass=False)
    spc_id = stiffened_composite_panel(deck)
    reference = normal_modes(read_structure(write(deck, tmp_path / "by_hand.bdf", spc_id=spc_id)), 8)
    path = write_deck(deck, tmp_path / "out" / "panel.bdf", n_modes=8, spc_id=spc_id)
    again = load_bdf(path)
    assert again.sol == 103
    assert again.case_control_deck.subcases[0].get_int_parameter("METHOD")[0] == min(again.methods)
    assert again.case_control_deck.subcases[0].get_int_parameter("SPC")[0] == spc_id
    assert not list(path.parent.glob(".*.tmp"))  # written atomically, nothing left behind
    modes = normal_modes(read_structure(path))
    assert len(modes.frequencies_hz) == 8  # from the EIGRL it wrote
    np.testing.assert_allclose(modes.frequencies_hz, reference.frequencies_hz, rtol=1e-10)
    assert modes.frequencies_hz[0] > 1.0


def test_a_read_deck_written_again_keeps_one_sol_line(tmp_path) -> None:
    deck = new_deck(coupled_mass=False)
    spc_id = stiffened_composite_panel(deck)
    first = write_deck(deck, tmp_path / "first.bdf", n_modes=4, spc_id=spc_id)
    second = write_deck(load_bdf(first), tmp_path / "second.bdf", n_modes=4, spc_id=spc_id)
    assert second.read_text().count("SOL 103") == 1
    np.testing.assert_allclose(normal_modes(read_structure(second)).frequencies_hz,
                               normal_modes(read_structure(first)).frequencies_hz, rtol=1e-12)


def test_n_modes_sets_the_decks_own_method(tmp_path) -> None:
    """A deck that has an EIGRL gets its ND from ``n_modes``; without ``n_modes`` its own ND stays."""
    deck = new_deck(coupled_mass=False)
    spc_id = stiffened_composite_panel(deck)
    first = load_bdf(write_deck(deck, tmp_path / "first.bdf", n_modes=7, spc_id=spc_id))
    assert [m.nd for m in first.methods.values()] == [7]
    kept = load_bdf(write_deck(first, tmp_path / "kept.bdf", spc_id=spc_id))
    assert [m.nd for m in kept.methods.values()] == [7]
    changed = write_deck(kept, tmp_path / "changed.bdf", n_modes=5, spc_id=spc_id)
    assert len(normal_modes(read_structure(changed)).frequencies_hz) == 5
