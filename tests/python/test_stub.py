"""The .pyi stub of the compiled module: what stubgen generates, and stubtest finds it true."""

import os
import pathlib
import subprocess
import sys

import pytest

import steadyhand
from conftest import SOURCE

sys.path.insert(0, str(SOURCE / "scripts"))
from python_stub_fixup import fixup  # noqa: E402

# Debian's mypy is compiled (mypyc): `python3 -m mypy.stubgen` does not run, its main() does.
STUBGEN = "from mypy.stubgen import main; main()"
STUBTEST = "import sys; from mypy.stubtest import main; sys.exit(main())"
ALLOWLIST = SOURCE / "python" / "stubtest-allowlist.txt"
STUB = pathlib.Path(steadyhand.__file__).parent / "_steadyhand.pyi"


def mypy_env(tmp_path) -> dict:
    env = dict(os.environ)
    env["MYPYPATH"] = str(STUB.parent.parent)
    env["MYPY_CACHE_DIR"] = str(tmp_path / "mypy_cache")
    return env


def test_the_stub_is_what_stubgen_generates(tmp_path):
    pytest.importorskip("mypy")
    subprocess.run([sys.executable, "-c", STUBGEN, "-p", "steadyhand._steadyhand", "-o", str(tmp_path)],
                   check=True, capture_output=True, env=mypy_env(tmp_path))
    fresh = fixup((tmp_path / "steadyhand" / "_steadyhand.pyi").read_text())
    assert fresh == STUB.read_text(), "regenerate python/steadyhand/_steadyhand.pyi with scripts/python-stub.sh"


def test_stubtest_finds_the_stub_true_to_the_module(tmp_path):
    pytest.importorskip("mypy")
    r = subprocess.run([sys.executable, "-c", STUBTEST, "steadyhand._steadyhand", "--allowlist", str(ALLOWLIST)],
                       capture_output=True, text=True, env=mypy_env(tmp_path))
    assert r.returncode == 0, r.stdout + r.stderr
