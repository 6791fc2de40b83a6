#!/usr/bin/env python3
"""The one change made to stubgen's output for python/steadyhand/_steadyhand.pyi: pybind11 2.10
writes array arguments as `numpy.ndarray[numpy.float64]`, which is not a valid numpy type (ndarray
takes two type arguments); they take anything numpy converts, so they become numpy.typing.ArrayLike.

  python_stub_fixup.py STUB   (rewrites STUB in place)
"""

import re
import sys


def fixup(text: str) -> str:
    text = re.sub(r"numpy\.ndarray\[numpy\.\w+\]", "numpy.typing.ArrayLike", text)
    return text.replace("import numpy\n", "import numpy\nimport numpy.typing\n", 1)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        t = fixup(f.read())
    with open(sys.argv[1], "w", encoding="utf-8") as f:
        f.write(t)
