"""The model version reads the vehicle schema's table by its data: an edit of a bound or a unit moves
it, an edit of the table's comments or layout does not."""

from __future__ import annotations

import shutil
from pathlib import Path

from wheelmaint.wear import fingerprint as fp

PACKAGE = Path(__file__).resolve().parents[2] / "wheelmaint"


def _version_of_copy(tmp_path: Path, monkeypatch, edit=lambda text: text) -> str:
    root = tmp_path / "pkg"
    for entry in fp._PHYSICS_SOURCES:
        source, target = PACKAGE / entry, root / entry
        if source.is_dir():
            shutil.copytree(source, target, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(source, target)
    table = root / "parameter_specs.toml"
    table.write_text(edit(table.read_text(encoding="utf-8")), encoding="utf-8")
    monkeypatch.setattr(fp, "_PACKAGE", root)
    return fp.model_version.__wrapped__()


def test_the_table_enters_the_model_version_by_its_data(tmp_path, monkeypatch):
    assert "parameter_specs.toml" in fp._PHYSICS_SOURCES
    shipped = fp.model_version.__wrapped__()  # of the package itself, before _PACKAGE is patched
    assert _version_of_copy(tmp_path / "same", monkeypatch) == shipped
    relaid = _version_of_copy(tmp_path / "relaid", monkeypatch, lambda t: "# a note\n" + t.replace(" = ", "="))
    assert relaid == shipped
    rescaled = _version_of_copy(tmp_path / "edited", monkeypatch, lambda t: t.replace('unit = "mm"', 'unit = "um"', 1))
    assert rescaled != shipped
    respelled = _version_of_copy(
        tmp_path / "respelled", monkeypatch, lambda t: t.replace("above = 0\n", "above = 0.0\n")
    )
    assert respelled == shipped  # the same bound, spelled as a float
