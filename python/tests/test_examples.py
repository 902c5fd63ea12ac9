"""The examples of examples/python run and write their figures (to a temporary folder)."""
import os
import subprocess
import sys

import pytest

EXAMPLES = [("fig5.py", "fig5.png", []), ("pd_vs_ctc.py", "pd_vs_ctc.png", []), ("mc_histogram.py", "mc_histogram.png", ["4"])]


@pytest.mark.parametrize("script,figure,args", EXAMPLES)
def test_example_runs(source, tmp_path, script, figure, args):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(source / "examples/python" / script), str(tmp_path), *args],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / figure).stat().st_size > 1000


def test_readme_example_runs(source, monkeypatch, capsys):
    text = (source / "README.md").read_text()
    start = text.index("```python\nimport biped") + len("```python\n")
    code = text[start:text.index("```", start)]
    monkeypatch.chdir(source)
    exec(compile(code, "README.md", "exec"), {})
    assert "(601, 4)" in capsys.readouterr().out
