"""A scenario dict (the TOML's keys) as TOML text, for Scenario.from_dict.

Only what a scenario needs: tables, arrays of tables ([[species]]), scalars and arrays of
scalars. Python ints stay TOML integers and floats TOML floats, so the scenario parser sees the
types the user wrote (it refuses 3e5 where it wants an integer, as it does in a file).
"""

from __future__ import annotations

import json
import math
import numbers
import os
import re
from typing import Any

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: Any, where: str) -> str:
    if not isinstance(k, str):
        raise TypeError(f"scenario dict: key {k!r} in {where} is not a string")
    return k if _BARE_KEY.match(k) else json.dumps(k, ensure_ascii=False)


def _value(v: Any, where: str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, (str, os.PathLike)):
        return json.dumps(os.fspath(v), ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    raise TypeError(f"scenario dict: {where} = {v!r}: unsupported type {type(v).__name__}")


def _is_table_list(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _table(d: dict, path: list[str], out: list[str]) -> None:
    where = ".".join(path) if path else "the top level"
    nested = []
    for k, v in d.items():
        key = _key(k, where)
        if isinstance(v, dict) or _is_table_list(v):
            nested.append((key, v))
        else:
            out.append(f"{key} = {_value(v, '.'.join(path + [str(k)]))}")
    for key, v in nested:
        sub = path + [key]
        if isinstance(v, dict):
            out.append(f"\n[{'.'.join(sub)}]")
            _table(v, sub, out)
        else:
            for item in v:
                out.append(f"\n[[{'.'.join(sub)}]]")
                _table(item, sub, out)


def to_toml(d: dict) -> str:
    """The TOML text of a scenario dict."""
    if not isinstance(d, dict):
        raise TypeError(f"scenario dict: expected a dict, got {type(d).__name__}")
    out: list[str] = []
    _table(d, [], out)
    return "\n".join(out) + "\n"
