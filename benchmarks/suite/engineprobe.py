"""pytest plugin: record which engine (and entry point) each test needs first, without compiling it."""
import os, json
OUT = os.environ.get("PROBELOG", "/tmp/probe.jsonl")
CUR = {"test": "<collect>"}

class NeedsEngine(Exception):
    pass

def pytest_configure(config):
    from stickslip._kernel import build
    orig = build._lock_compiles if hasattr(build, "_lock_compiles") else None
    def probe(mod, path):
        from numba.core.registry import CPUDispatcher
        for name, value in list(vars(mod).items()):
            if isinstance(value, CPUDispatcher) and getattr(value.py_func, "__module__", None) == mod.__name__:
                def compile(sig, _n=name, _m=mod.__name__):
                    with open(OUT, "a") as fh:
                        fh.write(json.dumps({"test": CUR["test"], "mod": _m, "fn": _n}) + "\n")
                    raise NeedsEngine(_m + "." + _n)
                value.compile = compile
    build._lock_compiles = probe

import pytest
@pytest.hookimpl(tryfirst=True)
def pytest_runtest_protocol(item, nextitem):
    CUR["test"] = item.nodeid
