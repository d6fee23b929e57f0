"""firmware/avr/check_core.sh: the AVR compile check must catch heap use and C++ library headers.

`make test` runs the check on the real core; here it must also fail on a core that breaks the rules,
or the green run would prove nothing.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "firmware" / "avr" / "check_core.sh"

pytestmark = pytest.mark.skipif(shutil.which("avr-g++") is None,
                                reason="avr-g++ is not installed (Debian gcc-avr; .ci/run installs it)")


def run_check(src: Path, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, ROVER_CORE_SRC=str(src))
    return subprocess.run(["bash", str(SCRIPT), str(tmp_path / "out")], capture_output=True, text=True,
                          env=env)


def write_core(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / "rover" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_clean_core_passes(tmp_path):
    src = write_core(tmp_path / "src", {
        "util/ok.h": "#pragma once\n#include <stdint.h>\n",
        "util/ok.cpp": '#include "rover/util/ok.h"\nint f(int x) { return x; }\n',
    })
    result = run_check(src, tmp_path)
    assert result.returncode == 0, result.stderr
    assert "2 sources" not in result.stdout and "1 sources" in result.stdout


def test_heap_use_fails(tmp_path):
    src = write_core(tmp_path / "src", {
        "util/heap.cpp": "#include <string.h>\nextern \"C\" void* malloc(unsigned int);\n"
                         "void* g(unsigned n) { return malloc(n); }\n",
        "util/new.cpp": "struct A { int a; };\nA* h() { return new A(); }\n",
    })
    result = run_check(src, tmp_path)
    assert result.returncode == 1
    assert "references malloc" in result.stderr
    assert "references _Znw" in result.stderr


def test_cxx_standard_header_fails(tmp_path):
    src = write_core(tmp_path / "src", {"util/std.h": "#pragma once\n#include <cstdint>\n"})
    result = run_check(src, tmp_path)
    assert result.returncode == 1
    assert "forbidden header <cstdint>" in result.stderr

