"""The validation report: sections of experiments, each with its text, metrics and figures,
assembled into build/validation/report.md (and report.json with every metric)."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pybullet_host.trace import jsonable

from .campaign import Campaign


@dataclass
class Context:
    """What a section gets: the FMU under test, its own output folder, the shared campaign
    (two runs at a time), `quick` for the short subset that `make test` runs, and the sections
    this invocation has already run on the campaign's engine, by module name (a section that
    compares them reuses them instead of running them again)."""
    fmu_path: Path
    out_dir: Path
    campaign: Campaign
    quick: bool = False
    earlier: dict = field(default_factory=dict)

    def subdir(self, name: str) -> Path:
        d = self.out_dir / name
        d.mkdir(parents=True, exist_ok=True)
        return d


@dataclass
class Section:
    title: str
    markdown: str                      # the section's text: tables, findings, commands
    metrics: dict = field(default_factory=dict)
    figures: list = field(default_factory=list)   # paths (shown after the text)
    main_table: list = field(default_factory=list)  # rows (quantity, value, reference) for the summary table


def md_table(header: list[str], rows: list[list]) -> str:
    def cell(v):
        if isinstance(v, float):
            return "n/a" if not np.isfinite(v) else f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
        return str(v)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)




def write_report(out_dir: Path, sections: list[Section], header: str) -> Path:
    out_dir = Path(out_dir)
    lines = [header, "", "## Main results", ""]
    main = [row for s in sections for row in s.main_table]
    if main:
        lines.append(md_table(["quantity", "result", "paper / bound"], main))
        lines.append("")
    for s in sections:
        lines += [f"## {s.title}", "", s.markdown.strip(), ""]
        for f in s.figures:
            rel = Path(f).resolve().relative_to(out_dir.resolve())
            lines += [f"![{rel.stem}]({rel.as_posix()})", ""]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines) + "\n")
    (out_dir / "report.json").write_text(
        json.dumps({s.title: s.metrics for s in sections}, indent=2, sort_keys=True,
                   default=jsonable) + "\n")
    return path
