"""Reference numbers for the spatial chain of `eom model chain --spatial`.

Derives the chain with SymPy's KanesMethod (`chain_spatial` of `xtask/sympy_chain.py`, the
chain `cargo xtask bench-sympy --spatial` times) at 4 two-axis links and 3 spherical ones,
evaluates M and F (rows in coordinate order a_1, b_1[, c_1], a_2, ...) at one state with
the generator's parameter values (m = 1, l = 0.5, J = m l^2/12, Ja = 0.001, g = 9.81), and
writes `tests/data/spatial_chain_reference.json`. Run it with

    python3 xtask/spatial_chain_reference.py

The project's tests read the JSON (`tests/it/spatial.rs`) and never need Python.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import sympy  # noqa: E402
from sympy_chain import chain_spatial  # noqa: E402


def values(symbols):
    out = {}
    for s in symbols:
        name = str(s)
        if name.startswith("m_"):
            out[s] = 1.0
        elif name.startswith("l_"):
            out[s] = 0.5
        elif name.startswith("Ja_"):
            out[s] = 0.001
        elif name.startswith("J_"):
            out[s] = 1.0 * 0.25 / 12
        elif name == "g":
            out[s] = 9.81
    return out


def main():
    cases = []
    for joint, n in [("two-axis", 4), ("spherical", 3)]:
        M, F, qu = chain_spatial(n, joint)
        k = len(qu) // 2
        q, u = qu[:k], qu[k:]
        qv = [0.1 + 0.07 * i for i in range(k)]
        uv = [0.5 - 0.13 * i for i in range(k)]
        sub = values(M.free_symbols | F.free_symbols)
        sub.update(dict(zip(u, uv)))
        sub.update(dict(zip(q, qv)))
        Mn = M.xreplace(sub).evalf(30)
        Fn = F.xreplace(sub).evalf(30)
        cases.append({
            "joint": joint,
            "links": n,
            "q": qv,
            "qd": uv,
            "M": [[float(Mn[i, j]) for j in range(k)] for i in range(k)],
            "F": [float(Fn[i]) for i in range(k)],
        })
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.path.join(root, "tests", "data", "spatial_chain_reference.json")
    with open(path, "w") as f:
        json.dump({"generated_by": "xtask/spatial_chain_reference.py", "sympy": sympy.__version__, "cases": cases}, f, indent=1)
        f.write("\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
