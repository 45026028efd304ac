"""The kernel side of trusted grading: hand answers out as data, and call a function answer on request.

The grader (course/trusted.py) sends, in place of a test cell's hidden part,

    __import__("course.emit", fromlist=["_"]).answers(["M", "q1"], "token")

which displays the answers' wire data (course/wire.py) under the MIME type `wire.MIME`; for a function answer
it later sends `call("h1", "<json arguments>", "token")`. This code runs in the student's kernel, so a student
can change what it sends: that only changes the student's own answers, which they could have written anyway.
Nothing here decides a score, and nothing here ever sees a key.
"""

from __future__ import annotations

import sys

from . import wire

_handles: dict = {}


def _publish(payload: dict) -> None:
    from IPython.display import publish_display_data

    publish_display_data({wire.MIME: wire.dumps(payload)})


def answers(names: list[str], token: str) -> None:
    """Publish {name: wire value or {"missing": reason}} for the given names of the notebook's namespace."""
    namespace = vars(sys.modules["__main__"])
    out = {}
    for name in names:
        if name not in namespace:
            out[name] = {"t": "missing"}
            continue
        try:
            out[name] = wire.encode(namespace[name], _handles)
        except wire.WireError as e:
            out[name] = {"t": "bad", "v": str(e)}
        except Exception as e:  # a student object whose inspection raises
            out[name] = {"t": "bad", "v": f"reading it raised {type(e).__name__}"}
    _publish({"token": token, "answers": out})


def call(handle: str, arguments: str, token: str) -> None:
    """Call function answer `handle` with the wire-encoded arguments and publish its result as wire data."""
    f = _handles.get(handle)
    if f is None:
        _publish({"token": token, "status": "error", "error": "LookupError"})
        return
    args = [_plain(a) for a in wire.loads(arguments)]
    try:
        value = f(*args)
    except BaseException as e:  # SystemExit and KeyboardInterrupt included: the grader decides what they mean
        _publish({"token": token, "status": "error", "error": type(e).__name__})
        if isinstance(e, KeyboardInterrupt):
            raise
        return
    try:
        result = wire.encode(value, None)
    except Exception as e:
        _publish({"token": token, "status": "bad", "error": str(e)[:200]})
        return
    _publish({"token": token, "status": "ok", "value": result})


def _plain(data):
    """Arguments come from the trusted side; they are plain data, decoded without function handles."""
    return wire.decode(data, name="an argument")
