#!/usr/bin/env python3
"""Build and run the FMU's fuzzer (fmi_fuzz.c) under AddressSanitizer and
UndefinedBehaviorSanitizer.

    python tests/fuzz/fuzz.py [--time 180] [--engine auto|libfuzzer|driver] [--seed 1]
                              [--runs N] [--out build/fuzz]

The FMU's C sources (both FMI glues, the core, the controller, the generated code) are compiled
together with the fuzz target. Engines:
  libfuzzer  clang -fsanitize=fuzzer: coverage-guided, corpus in <out>/corpus (kept between
             runs), crashes written to <out>/;
  driver     the seeded random driver fuzz_driver.c, with clang or gcc (where libFuzzer is not
             installed): reproducible, the short run of `make test`.
`auto` takes libFuzzer when clang can link it. Exits non-zero on any sanitizer report, failed
invariant (fmi_fuzz.c) or hang.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
GENERATED = ROOT / "build" / "generated"
# Few ticks per step: a huge step is refused just the same, and each run stays quick.
DEFINES = ["-DFMU_MAX_TICKS_PER_STEP=64"]
SANITIZERS = ["-fsanitize=address,undefined,float-cast-overflow", "-fno-sanitize-recover=all",
              "-fno-omit-frame-pointer", "-g", "-O1"]
# The sources of the FMU as the Makefile lists them: everything in fmu_src/ and the generated C.
SOURCES = sorted((ROOT / "fmu_src").glob("*.c")) + sorted(GENERATED.glob("*.c"))
ENV = dict(os.environ,
           ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:allocator_may_return_null=0",
           UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")


def fmi_headers() -> Path:
    import fmpy
    return Path(fmpy.__file__).parent / "c-code"


def libfuzzer_available(cc: str = "clang") -> bool:
    """Whether `cc` links a libFuzzer target here (Debian: the libclang-rt-dev package)."""
    if shutil.which(cc) is None:
        return False
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "t.c"
        src.write_text("#include <stddef.h>\n#include <stdint.h>\n"
                       "int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)"
                       "{(void)d; (void)n; return 0;}\n")
        r = subprocess.run([cc, "-fsanitize=fuzzer,address", str(src), "-o", str(Path(d) / "t")],
                           capture_output=True)
        return r.returncode == 0


def _objects(cc: str, flags: list, out: Path) -> list:
    """The FMU's sources compiled once per compiler and flags (two at a time)."""
    objdir = out / ("obj_" + Path(cc).name + ("_fuzzer" if "-fsanitize=fuzzer" in flags else ""))
    objdir.mkdir(parents=True, exist_ok=True)
    compile_flags = [f.replace("-fsanitize=fuzzer", "-fsanitize=fuzzer-no-link") for f in flags]
    # An object is stale when its source or any header is newer (the generated headers carry
    # the variable table and the instantiation token: an object older than them is of
    # another build).
    headers = max(h.stat().st_mtime for d in (ROOT / "fmu_src", GENERATED) for h in d.glob("*.h"))
    jobs, objects = [], []
    for src in SOURCES:
        obj = objdir / (src.stem + ".o")
        objects.append(obj)
        if obj.exists() and obj.stat().st_mtime >= max(src.stat().st_mtime, headers):
            continue
        jobs.append([cc, "-std=c99", *SANITIZERS, *compile_flags, *DEFINES,
                     f"-I{fmi_headers()}", f"-I{ROOT / 'fmu_src'}", f"-I{GENERATED}", "-c",
                     str(src), "-o", str(obj)])
    running = []
    for job in jobs:
        running.append(subprocess.Popen(job))
        if len(running) == 2:
            if running.pop(0).wait() != 0:
                raise subprocess.CalledProcessError(1, job)
    for p in running:
        if p.wait() != 0:
            raise subprocess.CalledProcessError(1, "cc")
    return objects


def build(out: Path, engine: str = "auto", cc: str | None = None,
          defines: tuple = ()) -> tuple[Path, str]:
    """The fuzzer binary and the engine it uses. defines: extra -D of the fuzz target alone
    (the FMU's objects are the same)."""
    if not (GENERATED / "fmu_variables.h").exists():
        raise FileNotFoundError(f"{GENERATED} is missing: run `make generate` first")
    if engine == "auto":
        engine = "libfuzzer" if libfuzzer_available() else "driver"
    if engine == "libfuzzer":
        cc = cc or "clang"
        flags = ["-fsanitize=fuzzer"]
        extra = []
    else:
        cc = cc or ("gcc" if shutil.which("gcc") else "clang")
        flags = []
        extra = [str(HERE / "fuzz_driver.c")]
    out.mkdir(parents=True, exist_ok=True)
    objects = _objects(cc, flags, out)
    suffix = "".join("_" + d.lower() for d in defines)
    binary = out / f"fmi_fuzz_{engine}{suffix}"
    cmd = [cc, "-std=c99", *SANITIZERS, *flags, *DEFINES, *(f"-D{d}" for d in defines),
           f"-I{fmi_headers()}", f"-I{ROOT / 'fmu_src'}", f"-I{GENERATED}", "-o", str(binary),
           str(HERE / "fmi_fuzz.c"), *extra, *map(str, objects), "-lm"]
    subprocess.run(cmd, check=True)
    return binary, engine


def run(binary: Path, engine: str, seconds: float, seed: int = 1, runs: int | None = None,
        out: Path | None = None, timeout: int = 20) -> subprocess.CompletedProcess:
    args = [str(binary), f"-seed={seed}", f"-timeout={timeout}", "-max_len=4096"]
    if seconds:
        args.append(f"-max_total_time={int(seconds)}")
    if runs is not None:
        args.append(f"-runs={runs}")
    if engine == "libfuzzer":
        corpus = (out or binary.parent) / "corpus"
        corpus.mkdir(parents=True, exist_ok=True)
        args += [f"-artifact_prefix={(out or binary.parent)}/", "-print_final_stats=1",
                 str(corpus)]
    return subprocess.run(args, env=ENV, capture_output=True, text=True,
                          timeout=(seconds or 600) + 120)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--time", type=float, default=180.0, help="seconds to fuzz (default 180)")
    p.add_argument("--engine", choices=("auto", "libfuzzer", "driver"), default="auto")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs", type=int, default=None, help="stop after this many inputs")
    p.add_argument("--out", type=Path, default=ROOT / "build" / "fuzz")
    args = p.parse_args(argv)
    binary, engine = build(args.out, args.engine)
    print(f"fuzz.py: {engine} build {binary}; fuzzing for {args.time:g} s", flush=True)
    r = run(binary, engine, args.time, args.seed, args.runs, args.out)
    tail = "\n".join((r.stdout + r.stderr).strip().splitlines()[-25:])
    print(tail)
    if r.returncode != 0:
        print(f"fuzz.py: FAILED (exit {r.returncode})", file=sys.stderr)
        return 1
    print("fuzz.py: no sanitizer report, no failed invariant, no hang")
    return 0


if __name__ == "__main__":
    sys.exit(main())
