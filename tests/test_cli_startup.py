"""Start-up (issue 15): the commands that neither plan nor simulate import no Drake
and no matplotlib; the benchmark measuring whole processes is `bench startup`."""
from __future__ import annotations

import os
import subprocess
import sys

PROBE = """
import sys
from drake_dcg.cli import main
for argv in (["parse", "go to the red box"], ["scene"], ["ground", "go to the red box", "-q"],
             ["eval", sys.argv[1], "-q"]):
    assert main(argv) == 0, argv
print(sorted({m.split(".")[0] for m in sys.modules} & {"pydrake", "matplotlib"}))
"""


def test_parse_scene_ground_and_eval_import_neither_drake_nor_matplotlib(tmp_path):
    from drake_dcg.resources import bench_cases_path

    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    out = subprocess.run([sys.executable, "-c", PROBE, str(bench_cases_path())], capture_output=True, text=True,
                         env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_training_code_is_not_imported_to_ground():
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    probe = ("import sys\nfrom drake_dcg.inference import load_model\nfrom drake_dcg.resources import "
             "default_model_dir\nload_model(default_model_dir())\nimport drake_dcg.factors\n"
             "print('_minimize' in vars(drake_dcg.factors) and 'minimize' not in vars(drake_dcg.factors))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=600)
    assert out.stdout.strip() == "True", out.stderr


def test_parse_and_ground_import_no_nltk():
    """nltk's package import runs all of nltk (scipy.stats with it: most of a second); the parser
    runs nltk's chart algorithm compiled (language/chart.py) and imports nltk only to diagnose an
    unparseable instruction or suggest a spelling."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    probe = ("import sys\nfrom drake_dcg.cli import main\n"
             "for argv in (['parse', 'go to the red box, then face the chair'], ['ground', 'go within 1 m of the red box', '-q']):\n"
             "    assert main(argv) == 0, argv\n"
             "print(sorted({m.split('.')[0] for m in sys.modules} & {'nltk', 'scipy.stats'}), 'scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[] False"
