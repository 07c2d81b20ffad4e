"""The results pages' summary tables agree with the artefacts kept in the repository, and the generator reads
what the rows name (a changed artefact changes the table; a missing one is an error)."""

import shutil

import pytest
import yaml

from nrnh_torchrl.results_pages import (
    DOCS,
    ArtefactError,
    main,
    md_tables,
    pages,
    read_cell,
    regenerate,
    table,
    verdict,
)


def test_every_page_table_matches_its_artefacts():
    assert main(["--check"]) == 0
    assert {page.name for _, page, _ in pages()} >= {"README.md", "spherenav.md", "nrnh-ar.md", "ur3.md"}


def test_a_changed_artefact_changes_the_table(tmp_path):
    docs = tmp_path / "docs"
    shutil.copytree(DOCS / "curriculum_full", docs / "curriculum_full")
    spec = {"rows": [{"item": "stage 5", "paper": 0.96, "n": 100, "command": "c", "section": "#s",
                      "source": {"file": "curriculum_full/gate_log.csv", "format": "csv",
                                 "row": {"stage": "stage5", "stage_frames": "75000"}, "column": "success_rate",
                                 "interval": ["success_lo", "success_hi"]}}]}
    before = table(spec, docs)
    assert "| 0.95 | 100 | [0.888, 0.978] | level |" in before
    csv_path = docs / "curriculum_full" / "gate_log.csv"
    csv_path.write_text(csv_path.read_text().replace("stage5,75000,", "stage5,75000,").replace(
        ",0.95,0.8882", ",0.50,0.8882"))
    assert table(spec, docs) != before


def test_pooled_rows_and_cells_with_intervals(tmp_path):
    (tmp_path / "r.csv").write_text("run,final,n,success_rate\na,True,200,0.965\nb,True,200,0.96\nc,False,200,0.1\n")
    cell = read_cell({"file": "r.csv", "format": "csv", "row": {"final": "True"},
                      "pool": {"rate": "success_rate", "n": "n"}}, tmp_path)
    assert cell.text.startswith("0.963 (385/400") and cell.n == "400" and 0.93 < cell.interval[0] < cell.interval[1]
    (tmp_path / "t.md").write_text("| method | SR |\n|---|---|\n| SAC | 200/200 [0.981, 1.000] |\n")
    cell = read_cell({"file": "t.md", "format": "md_table", "row": {"method": "SAC"}, "column": "SR"}, tmp_path)
    assert cell.interval == (0.981, 1.0) and cell.n == "200"
    assert (verdict(1.0, cell.interval), verdict(0.9, cell.interval), verdict(0.8, (0.6, 0.7))) == \
        ("level", "above", "below")
    assert md_tables("text\n| a | b |\n|---|---|\n| 1 | 2 |\n\n| c |\n|---|\n| 3 |\n") == [[{"a": "1", "b": "2"}],
                                                                                   [{"c": "3"}]]


def test_a_row_that_names_nothing_is_an_error(tmp_path):
    (tmp_path / "t.md").write_text("| method | SR |\n|---|---|\n| SAC | 0.9 |\n")
    with pytest.raises(ArtefactError, match="0 rows match"):
        read_cell({"file": "t.md", "format": "md_table", "row": {"method": "TD3"}, "column": "SR"}, tmp_path)
    with pytest.raises(ArtefactError, match="no column 'CR'"):
        read_cell({"file": "t.md", "format": "md_table", "row": {"method": "SAC"}, "column": "CR"}, tmp_path)
    with pytest.raises(ArtefactError, match="does not exist"):
        read_cell({"file": "gone.csv", "format": "csv", "row": {}, "column": "x"}, tmp_path)


def test_a_hand_edited_table_is_stale(tmp_path):
    spec_path, page, prefix = next(p for p in pages() if p[1].name == "ur3.md")
    copy = tmp_path / "ur3.md"
    text = page.read_text()
    first_row = text.index("| ", text.index("|---|"))
    copy.write_text(text[:first_row] + "| edited by hand " + text[first_row + 1:])
    old, new = regenerate(copy, spec_path, link_prefix=prefix)
    assert old != new and yaml.safe_load(spec_path.read_text())["rows"]
