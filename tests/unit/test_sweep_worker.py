"""A sweep worker keeps its libraries' temporary files inside the case's own folder."""

from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

from hvacsim.sweep import worker


def test_temporary_files_of_python_and_child_processes_go_into_the_case_folder(tmp_path):
    folder = tmp_path / "case" / "tmp"
    folder.parent.mkdir()
    before_dir, before_env = tempfile.gettempdir(), os.environ.get("TMPDIR")
    with worker._temporary_files_in(folder):
        fd, made = tempfile.mkstemp(suffix="pynumero.nl")
        os.close(fd)
        # a child process (the compiler ctypes.util.find_library runs) reads TMPDIR
        child = subprocess.run(["mktemp"], capture_output=True, text=True, check=True)
    assert Path(made).parent == folder
    assert Path(child.stdout.strip()).parent == folder
    assert tempfile.gettempdir() == before_dir
    assert os.environ.get("TMPDIR") == before_env


def test_the_temporary_folder_is_restored_when_the_case_raises(tmp_path):
    before_dir, before_env = tempfile.gettempdir(), os.environ.get("TMPDIR")
    try:
        with worker._temporary_files_in(tmp_path / "tmp"):
            raise RuntimeError("the case failed")
    except RuntimeError:
        pass
    assert tempfile.gettempdir() == before_dir
    assert os.environ.get("TMPDIR") == before_env
