import gzip
import io
import subprocess
import sys
import tarfile

import numpy as np
import xarray as xr

from rollnoise import archive, datasets


def _make_archive(tmp_path):
    res = tmp_path / "results"
    ds = xr.Dataset({"a": ("x", np.arange(4.0) + 1j)})
    ds["a"].attrs.update(units="m", long_name="a")
    datasets.write(ds, res / "w" / "d.nc")
    (res / "tables").mkdir()
    (res / "tables" / "t.csv").write_text("a,b\n1,2\n")
    files = [res / "w" / "d.nc", res / "tables" / "t.csv"]
    return archive.write_archive(files, res / "archive" / "s.tar.gz", {"k": 1}, root=res)


def _rewrite(src, dst, edit):
    with tarfile.open(src, "r:gz") as tar:
        members = {m.name: tar.extractfile(m).read() for m in tar.getmembers()}
    members = edit(members)
    with tarfile.open(dst, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return dst


def test_intact_archive_verifies_and_is_reproducible(tmp_path):
    path = _make_archive(tmp_path)
    assert archive.verify_archive(path) == []
    again = archive.write_archive(
        [tmp_path / "results/w/d.nc", tmp_path / "results/tables/t.csv"],
        tmp_path / "again.tar.gz", {"k": 1}, root=tmp_path / "results")
    assert again.read_bytes() == path.read_bytes()


def test_one_modified_byte_is_reported(tmp_path):
    path = _make_archive(tmp_path)
    # one byte of one member changed, archive re-packed consistently otherwise
    def flip(m):
        data = bytearray(m["tables/t.csv"])
        data[0] ^= 1
        m["tables/t.csv"] = bytes(data)
        return m
    bad = _rewrite(path, tmp_path / "bad.tar.gz", flip)
    problems = archive.verify_archive(bad)
    assert any("tables/t.csv" in p and "modified" in p for p in problems)
    # one byte of the compressed file itself changed
    original = path.read_bytes()
    for position in range(20, len(original), max(1, len(original) // 25)):
        raw = bytearray(original)
        raw[position] ^= 0xFF
        (tmp_path / "raw.tar.gz").write_bytes(bytes(raw))
        assert archive.verify_archive(tmp_path / "raw.tar.gz"), position


def test_missing_member_is_reported(tmp_path):
    path = _make_archive(tmp_path)
    bad = _rewrite(path, tmp_path / "miss.tar.gz",
                   lambda m: {k: v for k, v in m.items() if k != "w/d.nc"})
    assert any("w/d.nc" in p and "missing" in p for p in archive.verify_archive(bad))


def test_cli_exit_codes(tmp_path):
    path = _make_archive(tmp_path)
    ok = subprocess.run([sys.executable, "-m", "rollnoise.cli", "verify", str(path)],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    (tmp_path / "junk.tar.gz").write_bytes(gzip.compress(b"not a tar"))
    bad = subprocess.run([sys.executable, "-m", "rollnoise.cli", "verify",
                          str(tmp_path / "junk.tar.gz")], capture_output=True, text=True)
    assert bad.returncode == 1 and "FAIL" in bad.stderr
