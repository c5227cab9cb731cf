# SPDX-License-Identifier: MIT
"""Every ```python block of README.md runs as written (the Python quick start)."""
import os
import re

README = os.path.join(os.path.dirname(__file__), "..", "..", "..", "README.md")


def test_readme_python_blocks_run():
    with open(README) as f:
        blocks = re.findall(r"^```python\n(.*?)^```", f.read(), flags=re.S | re.M)
    assert blocks, "README.md has no python block"
    for code in blocks:
        exec(compile(code, "README.md (python block)", "exec"), {})
