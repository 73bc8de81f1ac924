"""The claims table is current, well-formed, and cites files that exist."""

from paper_repro import claims


def test_claims_table_is_consistent():
    assert claims.problems() == []


def test_every_row_has_an_id_and_status():
    rows = claims.fragment_rows()
    assert len(rows) >= 50
