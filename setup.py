"""Build of the compiled FK kernel (``cablefk.learn._fastfk``) and the exact FK refinement
(``cablefk.physics._exactfk``); everything else is in pyproject.toml.

The extension is optional: without a C compiler the install still succeeds and cablefk
falls back to its numpy path (``cablefk.learn.lolimot.BACKEND`` says which one is in use).
"""

import numpy
from setuptools import Extension, setup

setup(ext_modules=[Extension(
    "cablefk.learn._fastfk", ["src/cablefk/learn/_fastfk.c"], include_dirs=[numpy.get_include()],
    # -O3 and the OpenMP simd pragmas (no OpenMP runtime) vectorise the neuron loops; no
    # -ffast-math: the NaN checks and the rounding trick in fexp must hold.
    extra_compile_args=["-O3", "-std=gnu11", "-fno-math-errno", "-fno-trapping-math", "-fopenmp-simd"], optional=True),
    # The exact FK refinement (cablefk.physics.exact): scalar code; -O3 without -ffast-math keeps
    # IEEE arithmetic (no reassociation, no FMA contraction on baseline x86-64).
    Extension("cablefk.physics._exactfk", ["src/cablefk/physics/_exactfk.c"],
              include_dirs=[numpy.get_include()],
              extra_compile_args=["-O3", "-std=gnu11", "-fno-math-errno"], optional=True)])
