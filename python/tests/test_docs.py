"""docs/python.md's complete example runs as written."""

import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE

pytest.importorskip("torch")


def test_the_complete_example_runs():
    text = (SOURCE / "docs" / "python.md").read_text()
    example = text.split("## A complete example", 1)[1]
    code = re.search(r"```python\n(.*?)```", example, re.S).group(1)
    out = subprocess.run([sys.executable, "-c", code], cwd=SOURCE, capture_output=True, text=True, env=os.environ)
    assert out.returncode == 0, out.stderr
    lines = [l for l in out.stdout.splitlines() if l.startswith("sample ")]
    assert len(lines) == 8  # every sample decoded and was written
