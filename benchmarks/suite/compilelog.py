"""pytest plugin (``-p compilelog`` with benchmarks/suite on PYTHONPATH): log every numba compile (a cache
miss) with the test running, pid, nesting depth, wall and CPU time, as JSON lines in $COMPILELOG.
See docs/testing.md."""
import os, time, json
CUR = {"test": "<collect>"}
OUT = os.environ.get("COMPILELOG", "/tmp/compilelog.jsonl")

def _register():
    from numba.core import event
    class L(event.Listener):
        depth = 0
        def on_start(self, ev):
            d = ev.data.get("dispatcher")
            f = getattr(d, "py_func", None)
            L.depth += 1
            self._w("s", f, ev)
        def on_end(self, ev):
            d = ev.data.get("dispatcher")
            f = getattr(d, "py_func", None)
            L.depth -= 1
            self._w("e", f, ev)
        def _w(self, k, f, ev):
            rec = {"k": k, "t": time.time(), "c": time.process_time(), "pid": os.getpid(), "depth": L.depth,
                   "mod": getattr(f, "__module__", "?"), "fn": getattr(f, "__qualname__", "?"),
                   "test": CUR["test"], "sig": str(ev.data.get("args"))[:200] if k == "s" else ""}
            with open(OUT, "a") as fh:
                fh.write(json.dumps(rec) + "\n")
    event.register("numba:compile", L())

def pytest_configure(config):
    try:
        _register()
    except Exception as e:
        print("compilelog: no numba", e)

import pytest
@pytest.hookimpl(tryfirst=True)
def pytest_runtest_protocol(item, nextitem):
    CUR["test"] = item.nodeid
    with open(OUT, "a") as fh:
        fh.write(json.dumps({"k": "T", "t": time.time(), "c": time.process_time(), "pid": os.getpid(), "test": item.nodeid}) + "\n")

def pytest_runtest_logfinish(nodeid, location):
    with open(OUT, "a") as fh:
        fh.write(json.dumps({"k": "F", "t": time.time(), "c": time.process_time(), "pid": os.getpid(), "test": nodeid}) + "\n")
