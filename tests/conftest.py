"""The suite's set-up: the simulators' kernels compiled once before the tests (ehsa.warmup).

On an empty numba cache each of pytest-xdist's workers would compile the
kernels its first tests reach, the same kernels side by side. When the whole
suite runs (no file or test named on the command line), the controller warms
every group of ``ehsa.warmup.KERNEL_GROUPS`` up before the workers start,
two groups at a time, and the workers load them from the cache. A run of a
few files skips it: it would compile kernels those files may not need.
"""

from pathlib import Path

import pytest

_ROOT = Path(__file__).resolve().parents[1]
_WARMUP = pytest.StashKey()


def _whole_suite(config) -> bool:
    """Whether the command line names no file or test beyond the configured test paths."""
    testpaths = {(_ROOT / p).resolve() for p in config.getini("testpaths")}
    for arg in config.args:
        path = Path(arg.split("::")[0])
        path = (path if path.is_absolute() else Path(config.invocation_params.dir) / path).resolve()
        if path not in testpaths and path != _ROOT:
            return False
    return True


def pytest_configure(config):
    if hasattr(config, "workerinput") or not _whole_suite(config):  # a worker, or some files only
        return
    if config.option.collectonly or config.option.help:
        return
    import time

    from ehsa.warmup import warm_up_all

    t0 = time.perf_counter()
    status = warm_up_all(2)
    config.stash[_WARMUP] = (time.perf_counter() - t0, status)


def pytest_report_header(config):
    if _WARMUP not in config.stash:
        return None
    seconds, status = config.stash[_WARMUP]
    groups = ", ".join(f"{g} {'ok' if rc == 0 else f'failed (exit {rc})'}" for g, rc in status.items())
    return f"ehsa kernels warmed up before the tests (ehsa.warmup) in {seconds:.1f} s: {groups}"
