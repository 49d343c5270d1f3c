#!/usr/bin/env python3
"""Pack the FMU.

    python fmu_src/package_fmu.py --fmu-dir build/fmu --sources fmu_src build/generated \\
        --out build/HRP4CStabilizer.fmu

copies every .c and .h file of the --sources directories (not recursive, nothing else) into
<fmu-dir>/sources/ and zips

    modelDescription.xml
    binaries/linux64/<modelIdentifier>.so
    documentation/...
    sources/*.c, *.h

into --out, deterministically (fixed order, timestamps and permissions: the same inputs give the
same bytes). The `<SourceFiles>` list of the packed modelDescription.xml is the list of .c files
actually packed, so an importer compiling sources/ (fmpy compile) gets every file even if a .c
was added after modelDescription.xml was generated.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

PLATFORM = "linux64"
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


class PackageError(RuntimeError):
    pass


def read_model_identifier(xml_text: str) -> str:
    root = ET.fromstring(xml_text)
    cs = root.find("CoSimulation")
    if root.get("fmiVersion") != "2.0" or cs is None or not cs.get("modelIdentifier"):
        raise PackageError("modelDescription.xml is not an FMI 2.0 co-simulation description "
                           "with a modelIdentifier")
    if not root.get("guid"):
        raise PackageError("modelDescription.xml has no guid")
    return cs.get("modelIdentifier")


SOURCE_FILES = re.compile(r"(?P<indent>[ \t]*)<SourceFiles>.*?</SourceFiles>|"
                          r"(?P<indent2>[ \t]*)<SourceFiles\s*/>", re.S)


def with_source_files(xml_text: str, names: list) -> str:
    """modelDescription.xml with its <SourceFiles> element listing `names` (the element that
    generate.py wrote is replaced textually, the rest of the file is kept byte for byte)."""
    match = SOURCE_FILES.search(xml_text)
    if not match:
        raise PackageError("modelDescription.xml has no <SourceFiles> element in <CoSimulation>")
    indent = match.group("indent") if match.group("indent") is not None else match.group("indent2")
    lines = [f"{indent}<SourceFiles>"]
    lines += [f'{indent}  <File name="{name}" />' for name in names]
    lines.append(f"{indent}</SourceFiles>")
    new = xml_text[:match.start()] + "\n".join(lines) + xml_text[match.end():]
    ET.fromstring(new)  # still well-formed
    return new


def collect_sources(dirs: list) -> list:
    files, seen = [], {}
    for d in dirs:
        d = Path(d)
        if not d.is_dir():
            raise PackageError(f"source directory {d} does not exist")
        for p in sorted(d.iterdir()):
            if p.is_file() and p.suffix in (".c", ".h"):
                if p.name in seen:
                    raise PackageError(f"{p} and {seen[p.name]} have the same name: sources/ is "
                                       "flat")
                seen[p.name] = p
                files.append(p)
    if not any(p.suffix == ".c" for p in files):
        raise PackageError(f"no .c files in {', '.join(map(str, dirs))}")
    return files


def zip_entry(zf: zipfile.ZipFile, arcname: str, data: bytes) -> None:
    info = zipfile.ZipInfo(arcname, date_time=ZIP_DATE)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = (0o100644 << 16)
    info.create_system = 3  # unix, so that the permissions above are read back
    zf.writestr(info, data, compresslevel=9)


def package(fmu_dir: Path, source_dirs: list, out: Path) -> dict:
    fmu_dir = Path(fmu_dir)
    md_path = fmu_dir / "modelDescription.xml"
    doc_dir = fmu_dir / "documentation"
    missing = [str(p) for p in (md_path, doc_dir / "index.html") if not p.exists()]
    if missing:
        raise PackageError(f"missing {', '.join(missing)}: run modelDescription/generate.py "
                           "(make generate)")
    xml_text = md_path.read_text(encoding="utf-8")
    model_identifier = read_model_identifier(xml_text)
    binary = fmu_dir / "binaries" / PLATFORM / f"{model_identifier}.so"
    if not binary.is_file():
        raise PackageError(f"missing the binary {binary}: build it first (make fmu)")

    sources = collect_sources(source_dirs)
    sources_dir = fmu_dir / "sources"
    if sources_dir.exists():
        shutil.rmtree(sources_dir)
    sources_dir.mkdir(parents=True)
    for p in sources:
        shutil.copyfile(p, sources_dir / p.name)
    c_files = sorted(p.name for p in sources if p.suffix == ".c")
    packed_xml = with_source_files(xml_text, c_files)

    entries = [("modelDescription.xml", packed_xml.encode("utf-8")),
               (f"binaries/{PLATFORM}/{model_identifier}.so", binary.read_bytes())]
    for p in sorted(doc_dir.rglob("*")):
        if p.is_file():
            entries.append((p.relative_to(fmu_dir).as_posix(), p.read_bytes()))
    for name in sorted(p.name for p in sources):
        entries.append((f"sources/{name}", (sources_dir / name).read_bytes()))

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w") as zf:
        for arcname, data in entries:
            zip_entry(zf, arcname, data)
    os.replace(tmp, out)
    return {"entries": len(entries), "sources": len(sources), "c_files": c_files,
            "source_list_rewritten": packed_xml != xml_text}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu-dir", required=True, type=Path)
    parser.add_argument("--sources", required=True, nargs="+", type=Path)
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)
    try:
        info = package(args.fmu_dir, args.sources, args.out)
    except PackageError as e:
        print(f"package_fmu.py: error: {e}", file=sys.stderr)
        return 1
    note = (" (the <SourceFiles> list of modelDescription.xml was updated to the packed files)"
            if info["source_list_rewritten"] else "")
    print(f"package_fmu.py: {args.out}: {info['entries']} files, {len(info['c_files'])} C "
          f"sources{note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
