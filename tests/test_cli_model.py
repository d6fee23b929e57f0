"""``megarover model`` and the command-line contract (exit codes, one-line errors, JSON keys)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from megarover.cli import main

JSON_KEYS = {"v_left_m_s", "v_right_m_s", "speed_m_s", "yaw_rate_rad_s", "x_m", "y_m", "yaw_rad", "t95_s"}


def test_json_prints_one_object_with_the_final_state(capsys):
    assert main(["model", "--left", "80", "--right", "150", "--friction", "none", "--json"]) == 0
    out = capsys.readouterr().out
    obj = json.loads(out)
    assert set(obj) >= JSON_KEYS
    assert obj["v_right_m_s"] == pytest.approx(0.9695, abs=1e-4)
    assert obj["t95_s"] == pytest.approx(0.184, abs=1e-3)
    assert out.count("\n") == 1


def test_plot_is_written(tmp_path, capsys):
    png = tmp_path / "fig" / "model.png"
    assert main(["model", "--left", "80", "--right", "80", "--duration", "1", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "plot written to" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["model", "--left", "256", "--right", "80"], "--left = 256.0 is outside the allowed range [0, 255]"),
        (["model", "--left", "80", "--right", "80", "--dt", "0"], "--dt = 0.0 must be a finite number > 0"),
        (["model", "--left", "80", "--right", "80", "--friction", "ice"], "--friction = 'ice' is not one of"),
        (["model", "--left", "x", "--right", "80"], "argument --left: invalid float value: 'x'"),
        (["model", "--right", "80"], "the following arguments are required: --left"),
        (["nonsense"], "invalid choice: 'nonsense'"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(argv, fragment, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_installed_command_help_and_version():
    out = subprocess.run([sys.executable, "-m", "megarover", "--help"], capture_output=True, text=True,
                         check=True)
    assert "model" in out.stdout
    ver = subprocess.run([sys.executable, "-m", "megarover", "--version"], capture_output=True,
                         text=True, check=True)
    assert ver.stdout.startswith("megarover ")
    bad = subprocess.run([sys.executable, "-m", "megarover", "model", "--left", "999", "--right", "1"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
