"""The kernel pins that make a rebuild on another x86-64 CPU run the same numeric code."""

import json
import os
import subprocess
import sys

import pytest

from cablefk.determinism import PINNED, cpu_flags, cpuinfo_field, pin, pinned_environment

CPUINFO = """processor\t: 0
model name\t: Example CPU 9000
flags\t\t: fpu sse2 avx avx2 fma
"""


def test_cpuinfo_fields_are_read_and_a_missing_file_gives_none(tmp_path):
    path = tmp_path / "cpuinfo"
    path.write_text(CPUINFO)
    assert cpuinfo_field("model name", path) == "Example CPU 9000"
    assert cpu_flags(path) == {"fpu", "sse2", "avx", "avx2", "fma"}
    assert cpuinfo_field("flags", tmp_path / "absent") is None
    assert cpu_flags(tmp_path / "absent") is None


def test_openblas_is_pinned_only_where_its_kernels_run():
    assert pinned_environment({"avx2", "fma"}) == PINNED
    # Without AVX2 (or FMA) the Haswell kernels would stop with an illegal instruction.
    for flags in ({"avx", "fma"}, {"avx2"}, None):
        assert pinned_environment(flags) == {
            "NPY_DISABLE_CPU_FEATURES": PINNED["NPY_DISABLE_CPU_FEATURES"]}


def test_pin_keeps_what_the_user_set():
    env = {"OPENBLAS_CORETYPE": "Zen"}
    assert pin(env, {"avx2", "fma"}) == {**PINNED, "OPENBLAS_CORETYPE": "Zen"}
    assert env["NPY_DISABLE_CPU_FEATURES"] == PINNED["NPY_DISABLE_CPU_FEATURES"]


@pytest.mark.skipif(sys.platform != "linux", reason="NumPy's dispatch names are x86 Linux's")
def test_numpy_in_a_pinned_process_takes_no_avx512_path():
    env = dict(os.environ)
    pin(env)
    code = ("import json, numpy._core._multiarray_umath as m; "
            "print(json.dumps([m.__cpu_features__, m.__cpu_dispatch__]))")
    # -W default: NumPy reports a name it cannot disable as an ImportWarning, hidden otherwise.
    out = subprocess.run([sys.executable, "-W", "default", "-c", code], env=env,
                         capture_output=True, text=True, check=True)
    features, dispatch = json.loads(out.stdout)
    assert not features.get("X86_V4") and not features.get("AVX512_ICL")
    # Every pinned name is one NumPy dispatches to, so none is silently ignored.
    assert set(PINNED["NPY_DISABLE_CPU_FEATURES"].split()) <= set(dispatch)
    assert "cannot disable" not in out.stderr, out.stderr
