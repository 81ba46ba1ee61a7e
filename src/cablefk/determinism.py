"""One set of floating-point code paths on every x86-64 CPU, so that a rebuild reproduces bytes.

NumPy and OpenBLAS pick their kernels at run time from the CPU: NumPy's ufuncs take AVX-512
paths (``X86_V4``) where the CPU has AVX-512 and AVX2 paths (``X86_V3``) otherwise, and
OpenBLAS picks a kernel family per CPU (``SkylakeX`` on an AVX-512 Xeon, ``Haswell`` or
``Zen`` elsewhere). The kernels sum in different orders, so the same lock gives results that
differ in the last bits between CPUs; a trajectory simulated for tens of seconds amplifies that
to a visible difference (measured: Fig. 3 differed in 24 antialiased pixels between an Intel
Xeon and an AMD EPYC). :data:`PINNED` caps both at the AVX2 level, which every x86-64 CPU of the
last decade has, so such machines run the same instructions in the same order.

What this does not pin: MuJoCo and the compiled FK kernels are built for a fixed instruction
set (no run-time dispatch), and glibc's libm picks its FMA variants on every CPU with AVX2 and
FMA. A CPU without AVX2 gets no OpenBLAS pin (the Haswell kernels would not run there) and may
then differ in the last digits: :func:`pin` says so in what it returns, and the provenance
record keeps it.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping
from pathlib import Path

#: Environment variables that cap NumPy's dispatch and OpenBLAS's kernels at AVX2.
PINNED: dict[str, str] = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
    "OPENBLAS_CORETYPE": "Haswell",
}
#: CPU flags (as in /proc/cpuinfo) the OpenBLAS pin needs.
OPENBLAS_NEEDS = ("avx2", "fma")


def cpuinfo_field(name: str, cpuinfo: str | Path = "/proc/cpuinfo") -> str | None:
    """The first value of ``name`` in ``cpuinfo`` (e.g. ``"model name"``), or ``None`` where
    it cannot be read (not Linux)."""
    try:
        text = Path(cpuinfo).read_text()
    except OSError:
        return None
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() == name:
            return value.strip()
    return None


def cpu_flags(cpuinfo: str | Path = "/proc/cpuinfo") -> set[str] | None:
    """The CPU's feature flags, or ``None`` where they cannot be read."""
    flags = cpuinfo_field("flags", cpuinfo)
    return None if flags is None else set(flags.split())


def pinned_environment(flags: set[str] | None) -> dict[str, str]:
    """The variables of :data:`PINNED` that are safe on a CPU with ``flags``.

    The NumPy cap only removes paths, so it is safe everywhere. The OpenBLAS pin needs AVX2 and
    FMA; with unknown flags (``None``) it is left out, since a wrong pin stops the program with
    an illegal instruction.
    """
    env = {"NPY_DISABLE_CPU_FEATURES": PINNED["NPY_DISABLE_CPU_FEATURES"]}
    if flags is not None and all(f in flags for f in OPENBLAS_NEEDS):
        env["OPENBLAS_CORETYPE"] = PINNED["OPENBLAS_CORETYPE"]
    return env


def pin(environ: MutableMapping[str, str] | None = None,
        flags: set[str] | None = None) -> dict[str, str]:
    """Set the pins in ``environ`` (default ``os.environ``) where the user has not set them.

    Takes effect in processes started afterwards (NumPy and OpenBLAS read these at import):
    the Snakefile calls it, so every job, local or on a cluster, inherits it.

    Args:
        environ: the mapping to update.
        flags: the CPU's flags; default: read by :func:`cpu_flags`.

    Returns:
        The variables as they now stand (a user's own value kept), for the provenance record.
    """
    environ = os.environ if environ is None else environ
    wanted = pinned_environment(cpu_flags() if flags is None else flags)
    for key, value in wanted.items():
        environ.setdefault(key, value)
    return current_pins(environ)


def current_pins(environ: MutableMapping[str, str] | None = None) -> dict[str, str]:
    """The variables of :data:`PINNED` set in ``environ`` (default ``os.environ``), whoever
    set them."""
    environ = os.environ if environ is None else environ
    return {key: environ[key] for key in PINNED if key in environ}
