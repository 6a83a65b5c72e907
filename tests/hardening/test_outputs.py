"""-o never replaces a device, a directory or an input, and every write error is one line, exit 2."""
import errno
import os

import pytest

from hardening.common import invoke, mini_cell, refused, tree

PATH = "x,y,z\n0,0,0.2\n0.1,0,0.2\n0.2,0.1,0.2\n0.3,0.1,0.2\n"


@pytest.fixture
def path_csv(tmp_path):
    p = tmp_path / "path.csv"
    p.write_text(PATH)
    return p


def test_a_device_or_pipe_is_never_replaced(tmp_path, path_csv):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    refused(invoke("profile", path_csv, "-o", fifo), "not a regular file")
    assert fifo.is_fifo()
    refused(invoke("profile", path_csv, "--plot", fifo), "not a regular file")
    assert fifo.is_fifo()


def test_a_directory_is_never_replaced(tmp_path, path_csv):
    (tmp_path / "d").mkdir()
    refused(invoke("profile", path_csv, "-o", tmp_path / "d"), "is a directory")
    assert (tmp_path / "d").is_dir()


def test_the_input_is_never_overwritten(tmp_path, path_csv):
    refused(invoke("profile", path_csv, "-o", path_csv), "is an input")
    assert path_csv.read_text() == PATH
    link = tmp_path / "alias.csv"
    link.symlink_to(path_csv)
    refused(invoke("profile", path_csv, "-o", link), "is an input")
    assert path_csv.read_text() == PATH


def test_a_path_under_a_file_is_one_line(tmp_path, path_csv):
    refused(invoke("profile", path_csv, "-o", path_csv / "x.csv"), "cannot")
    cell = mini_cell(tmp_path)
    refused(invoke("optimize", cell, "-o", path_csv / "out", "--no-figures"), "cannot")
    refused(invoke("optimize", cell, "-o", path_csv, "--no-figures"), "is not a directory")
    assert path_csv.read_text() == PATH


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EROFS, errno.EACCES])
def test_a_full_or_read_only_filesystem_is_one_line_and_leaves_no_temporary(tmp_path, path_csv, monkeypatch, code):
    import cobotplan.output.files as files

    def fail(*_):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(files.os, "replace", fail)
    before = tree(tmp_path)
    refused(invoke("profile", path_csv, "-o", tmp_path / "out.csv"), os.strerror(code))
    assert tree(tmp_path) == before
