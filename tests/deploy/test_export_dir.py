"""The export folder: written when missing, empty or holding only an earlier export's
unchanged files; anything else is a typed error naming the field, with nothing written,
changed or removed."""

from __future__ import annotations

import json
import os

import pytest

from fuzzy_l1._deploy.export_dir import MANIFEST, check_export, write_export
from fuzzy_l1.errors import ConfigError, FuzzyL1Error, OutputError

FILES = {"l1_ctrl.h": b"/* h */\n", "l1_ctrl.c": b"/* c */\n", "tests/v.bin": b"\x00\x01"}


def _snapshot(root):
    out = {}
    for dirpath, _, names in os.walk(root):
        for name in names:
            p = os.path.join(dirpath, name)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, root)] = fh.read()
    return out


def test_writes_into_a_missing_folder_with_a_manifest(tmp_path):
    out = write_export(tmp_path / "a" / "b", FILES, "dir")
    snap = _snapshot(out)
    assert {k: snap[k] for k in FILES} == FILES
    manifest = json.loads(snap[MANIFEST])
    assert sorted(manifest["files"]) == sorted(FILES)


def test_an_empty_folder_is_accepted(tmp_path):
    write_export(tmp_path, FILES, "dir")
    assert (tmp_path / "l1_ctrl.c").read_bytes() == FILES["l1_ctrl.c"]


def test_a_rerun_replaces_its_own_files_and_removes_stale_ones(tmp_path):
    write_export(tmp_path, FILES, "dir")
    write_export(tmp_path, {"l1_ctrl.h": b"new\n"}, "dir")
    snap = _snapshot(tmp_path)
    assert set(snap) == {"l1_ctrl.h", MANIFEST}
    assert snap["l1_ctrl.h"] == b"new\n"
    assert not (tmp_path / "tests").exists()


@pytest.mark.parametrize("stranger", ["notes.txt", "tests/extra.rs"])
def test_a_foreign_file_is_refused_and_nothing_changes(tmp_path, stranger):
    write_export(tmp_path, FILES, "dir")
    (tmp_path / stranger).write_bytes(b"mine")
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError) as info:
        write_export(tmp_path, {"l1_ctrl.h": b"other"}, "out")
    assert info.value.field == "out" and "not written by fuzzy_l1" in str(info.value)
    assert isinstance(info.value, (FuzzyL1Error, ConfigError, ValueError))
    assert _snapshot(tmp_path) == before


def test_a_folder_of_someone_elses_files_is_refused_before_any_work(tmp_path):
    (tmp_path / "main.c").write_bytes(b"int main(void) { return 0; }\n")
    with pytest.raises(OutputError) as info:
        check_export(tmp_path, "dir")
    assert info.value.field == "dir" and "main.c" in str(info.value)
    assert _snapshot(tmp_path) == {"main.c": b"int main(void) { return 0; }\n"}


def test_an_exported_file_edited_by_hand_is_not_overwritten(tmp_path):
    write_export(tmp_path, FILES, "dir")
    (tmp_path / "l1_ctrl.c").write_bytes(b"/* tuned by hand */\n")
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError, match="changed since it was exported"):
        write_export(tmp_path, FILES, "dir")
    assert _snapshot(tmp_path) == before


def test_a_forged_or_broken_manifest_is_refused(tmp_path):
    (tmp_path / MANIFEST).write_text("{not json")
    with pytest.raises(OutputError, match="not an export manifest"):
        write_export(tmp_path, FILES, "dir")
    (tmp_path / MANIFEST).write_text(json.dumps({"format": "something else", "files": {}}))
    with pytest.raises(OutputError, match="not a fuzzy_l1 export manifest"):
        write_export(tmp_path, FILES, "dir")


def test_a_link_in_the_folder_is_refused(tmp_path):
    write_export(tmp_path, FILES, "dir")
    (tmp_path / "l1_ctrl.c").unlink()
    (tmp_path / "l1_ctrl.c").symlink_to(tmp_path / "l1_ctrl.h")
    with pytest.raises(OutputError, match="not written by fuzzy_l1"):
        write_export(tmp_path, FILES, "dir")


def test_a_file_where_the_folder_should_be_is_refused(tmp_path):
    target = tmp_path / "out"
    target.write_bytes(b"x")
    with pytest.raises(OutputError) as info:
        write_export(target, FILES, "dir")
    assert info.value.field == "dir"
    assert target.read_bytes() == b"x"
