"""What a second hostile pass over the command line found (issue 14, second hunt):
repeated YAML keys, control characters echoed to the terminal, devices and FIFOs
as outputs, endless inputs, SIGTERM."""
from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import threading


import pytest

from drake_dcg.cli import main


def test_a_key_given_twice_in_a_scene_is_refused(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("robot_pose: [0, 0, 0]\nrobot_pose: [3, 3, 0]\nobjects: []\n")
    assert main(["scene", str(path)]) == 2
    err = capsys.readouterr().err
    assert "'robot_pose' is given twice" in err and "line 2" in err


def test_a_key_given_twice_in_an_object_is_refused(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("objects:\n  - {name: a, type: box, pose: [2, 1, 0], pose: [0, 0, 0]}\n")
    assert main(["scene", str(path)]) == 2
    assert "'pose' is given twice" in capsys.readouterr().err


def test_control_characters_in_the_input_are_not_echoed_raw(capsys):
    assert main(["ground", "go to the \x1b[2Jred box"]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\\x1b" in err


def test_a_fifo_as_output_is_written_into_not_replaced(tmp_path):
    """The same path as /dev/null or /dev/stderr (not tested on /dev/null itself: a regression
    would replace the machine's device with a file)."""
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    got = {}

    def read():
        with open(fifo) as f:
            got["text"] = f.read()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    assert main(["scene", "--json", str(fifo)]) == 0
    reader.join(timeout=60)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert json.loads(got["text"])["scene"]["objects"]


def test_an_endless_input_is_refused(capsys):
    assert main(["scene", "/dev/zero"]) == 2
    assert "larger than" in capsys.readouterr().err


@pytest.mark.slow
def test_sigterm_ends_a_run_like_ctrl_c(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    out = tmp_path / "run.json"
    p = subprocess.Popen([sys.executable, "-m", "drake_dcg", "run", "go to the red box", "--json", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    p.stdout.readline()  # grounded: the handler is installed, planning has begun
    p.send_signal(signal.SIGTERM)
    try:
        rc = p.wait(timeout=300)
    finally:
        if p.poll() is None:
            p.kill()
    assert rc == 130 and "interrupted" in p.stderr.read()
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))
