"""grader.archive: hostile archives made here are refused, nothing is written outside the target, nothing leaks."""

from __future__ import annotations

import io
import os
import stat
import tarfile
import zipfile
from pathlib import Path

import pytest

from grader.archive import ArchiveError, Limits, check_name, extract


def make_zip(path: Path, members: dict, symlinks: dict | None = None, compression=zipfile.ZIP_DEFLATED) -> Path:
    with zipfile.ZipFile(path, "w", compression) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
        for name, target in (symlinks or {}).items():
            info = zipfile.ZipInfo(name)
            info.external_attr = (stat.S_IFLNK | 0o777) << 16
            zf.writestr(info, target)
    return path


def make_tar(path: Path, add) -> Path:
    with tarfile.open(path, "w:gz") as tf:
        add(tf)
    return path


def _file(tf, name: str, data: bytes = b"x") -> None:
    info = tarfile.TarInfo(name)
    info.size = len(data)
    tf.addfile(info, io.BytesIO(data))


def _special(tf, name: str, kind, linkname: str = "") -> None:
    info = tarfile.TarInfo(name)
    info.type = kind
    info.linkname = linkname
    tf.addfile(info)


def assert_refused(archive: Path, target: Path, words: str, limits: Limits = Limits()) -> None:
    with pytest.raises(ArchiveError) as err:
        extract(archive, target, limits)
    assert archive.name in str(err.value) and words in str(err.value), str(err.value)
    assert not target.exists()  # nothing left behind


def test_a_good_zip_is_unpacked(tmp_path):
    archive = make_zip(tmp_path / "class.zip", {"class/alice/blinn_phong/shader.frag": "void main(){}",
                                                "class/alice/blinn_phong/shader.vert": "v", "class/empty/": ""})
    out = extract(archive, tmp_path / "out")
    assert (out / "class/alice/blinn_phong/shader.frag").read_text() == "void main(){}"
    assert (out / "class/empty").is_dir()


def test_a_good_tar_is_unpacked(tmp_path):
    archive = make_tar(tmp_path / "class.tar.gz", lambda tf: _file(tf, "class/bob/phong/shader.vert", b"abc"))
    assert (extract(archive, tmp_path / "out") / "class/bob/phong/shader.vert").read_bytes() == b"abc"


@pytest.mark.parametrize("name, words", [
    ("../escape.txt", "'..'"),
    ("class/../../escape.txt", "'..'"),
    ("/tmp/escape.txt", "absolute"),
    ("C:/Windows/escape.txt", "absolute"),
    ("c:escape.txt", "absolute"),
    ("class\\..\\..\\escape.txt", "backslash"),
])
def test_paths_outside_the_target_are_refused(tmp_path, name, words):
    archive = make_zip(tmp_path / "evil.zip", {"class/ok.txt": "fine", name: "pwned"})
    assert_refused(archive, tmp_path / "deep" / "out", words)
    assert not list(tmp_path.rglob("escape.txt"))


def test_zip_symlink_is_refused(tmp_path):
    archive = make_zip(tmp_path / "link.zip", {"class/a.txt": "a"}, symlinks={"class/alice": "/etc"})
    assert_refused(archive, tmp_path / "out", "symbolic link")


@pytest.mark.parametrize("kind, words", [(tarfile.SYMTYPE, "symbolic link"), (tarfile.LNKTYPE, "hard link"),
                                         (tarfile.CHRTYPE, "device"), (tarfile.FIFOTYPE, "FIFO")])
def test_tar_links_and_devices_are_refused(tmp_path, kind, words):
    archive = make_tar(tmp_path / "evil.tar.gz", lambda tf: (_file(tf, "class/a"), _special(tf, "class/b", kind, "/etc/passwd")))
    assert_refused(archive, tmp_path / "out", words)


def test_a_zip_bomb_is_refused_by_its_compression_ratio(tmp_path):
    archive = make_zip(tmp_path / "bomb.zip", {"class/zeros.bin": b"\0" * (20 << 20)})
    assert archive.stat().st_size < 100_000
    assert_refused(archive, tmp_path / "out", "compression ratio")


def test_the_ratio_is_judged_on_the_bytes_written_too(tmp_path):
    # many small members, each under the per-member floor, add up to a bomb for the archive as a whole
    members = {f"class/f{i}.bin": b"\0" * 200_000 for i in range(20)}
    archive = make_zip(tmp_path / "bombs.zip", members)
    assert_refused(archive, tmp_path / "out", "times its size", Limits(ratio_floor_bytes=1_000_000))


def test_total_size_file_count_and_member_size_limits(tmp_path):
    noise = {f"class/f{i}.bin": os.urandom(600) for i in range(5)}
    archive = make_zip(tmp_path / "many.zip", noise)
    assert_refused(archive, tmp_path / "a", "more than 3 members", Limits(max_members=3))
    assert_refused(archive, tmp_path / "b", "more than 2,000 bytes", Limits(max_total_bytes=2000))
    assert_refused(archive, tmp_path / "c", "the limit is 500", Limits(max_member_bytes=500))


@pytest.mark.filterwarnings("ignore:Duplicate name")  # made on purpose
def test_duplicates_and_paths_through_files_are_refused(tmp_path):
    with zipfile.ZipFile(tmp_path / "dup.zip", "w") as zf:
        zf.writestr("class/a.txt", "1")
        zf.writestr("class/a.txt", "2")
    assert_refused(tmp_path / "dup.zip", tmp_path / "out", "appears twice")
    archive = make_zip(tmp_path / "through.zip", {"class/a": "file", "class/a/b": "under a file"})
    assert_refused(archive, tmp_path / "out2", "through a file")


def test_garbage_and_missing_archives_are_messages_not_tracebacks(tmp_path):
    junk = tmp_path / "junk.zip"
    junk.write_bytes(b"PK\x03\x04 this is not really a zip")
    assert_refused(junk, tmp_path / "out", "junk.zip")
    with pytest.raises(ArchiveError, match="no such file"):
        extract(tmp_path / "nope.zip", tmp_path / "out")


def test_an_existing_target_is_never_written_into(tmp_path):
    archive = make_zip(tmp_path / "ok.zip", {"a.txt": "a"})
    (tmp_path / "out").mkdir()
    with pytest.raises(ArchiveError, match="already exists"):
        extract(archive, tmp_path / "out")
    os.symlink(tmp_path / "elsewhere", tmp_path / "link")
    with pytest.raises(ArchiveError, match="already exists"):
        extract(archive, tmp_path / "link")


def test_check_name_accepts_ordinary_names():
    assert str(check_name("class/./alice//phong/shader.frag")) == "class/alice/phong/shader.frag"
    for bad in ("", "a\0b", "..", "/", "./"):
        with pytest.raises(ArchiveError):
            check_name(bad)
