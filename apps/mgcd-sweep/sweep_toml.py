"""A small TOML writer for mgcd-sweep: enough for scenarios (tables, arrays of tables, scalars,
arrays). Its output parses back (tomllib) to the document it was given
(tests/apps/test_sweep_files_fuzz.py)."""

from __future__ import annotations

import math


class WriteError(ValueError):
    """A value TOML cannot hold (a NaN, an infinity, an unknown type)."""


def toml_string(v: str) -> str:
    """A TOML basic string: quotes, backslashes and control characters (DEL included) escaped."""
    out = []
    for c in v:
        if c in '"\\':
            out.append("\\" + c)
        elif ord(c) < 0x20 or ord(c) == 0x7F:
            out.append(f"\\u{ord(c):04X}")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'


def toml_key(k: str) -> str:
    """A key as written: bare when TOML allows it, else quoted."""
    return k if k and all(c.isascii() and (c.isalnum() or c in "_-") for c in k) else toml_string(k)


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v) or math.isinf(v):
            raise WriteError(f"scenario value {v} cannot be written")
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise WriteError(f"cannot write scenario value {v!r}")


def toml_text(doc: dict, header: str) -> str:
    out = [header]

    def scalars(d: dict) -> list[str]:
        return [f"{toml_key(k)} = {toml_value(v)}" for k, v in d.items()
                if not isinstance(v, dict) and not (isinstance(v, list) and v and
                                                    all(isinstance(x, dict) for x in v))]

    def tables(d: dict, prefix: str) -> None:
        for k, v in d.items():
            name = f"{prefix}{toml_key(k)}"
            if isinstance(v, dict):
                out.append(f"\n[{name}]")
                out.extend(scalars(v))
                tables(v, name + ".")
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                for item in v:
                    out.append(f"\n[[{name}]]")
                    out.extend(scalars(item))
                    tables(item, name + ".")  # its sub-tables, if any (else they were lost)

    out.extend(scalars(doc))
    tables(doc, "")
    return "\n".join(out) + "\n"
