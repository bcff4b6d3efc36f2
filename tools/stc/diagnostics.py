"""Source coordinates and diagnostics: the one place that formats an error.

Every token and syntax-tree node carries a `Coord`; every problem the
compiler finds becomes a `Diagnostic` collected in a `DiagnosticSink`, so a
run reports all it can find instead of stopping at the first error.
"""
from __future__ import annotations

from dataclasses import dataclass, field

ERROR = "error"
WARNING = "warning"  # a lint finding: the program compiles, but is not portable or is risky


@dataclass(frozen=True, order=True)
class Coord:
    """A position in a source file; line and column count from 1."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Diagnostic:
    """One finding: where, what, how serious."""

    coord: Coord
    message: str
    severity: str = ERROR
    rule: str = field(default="", compare=False)  # lint: the group of checks it belongs to ("twincat")

    def format(self) -> str:
        """`file:line:col: error: message`, the only error format of the compiler."""
        return f"{self.coord}: {self.severity}: {self.message}"

    def format_lint(self) -> str:
        """`file:line:col: message`, as `ttb lint` prints a finding."""
        return f"{self.coord}: {self.message}"

    def __str__(self) -> str:
        return self.format()


@dataclass
class DiagnosticSink:
    """Collects diagnostics; `limit` stops a runaway cascade of follow-up errors."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    limit: int = 200

    def error(self, coord: Coord, message: str) -> None:
        self.add(Diagnostic(coord, message, ERROR))

    def warning(self, coord: Coord, message: str) -> None:
        self.add(Diagnostic(coord, message, WARNING))

    def add(self, diagnostic: Diagnostic) -> None:
        if len(self.diagnostics) >= self.limit:
            return
        if diagnostic in self.diagnostics:  # one message per place, however it was reached
            return
        self.diagnostics.append(diagnostic)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == ERROR]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == WARNING]

    def has_errors(self) -> bool:
        return any(d.severity == ERROR for d in self.diagnostics)

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.diagnostics, key=lambda d: (d.coord.file, d.coord.line, d.coord.column))


def format_all(diagnostics: list[Diagnostic]) -> str:
    """All diagnostics, one per line, in source order."""
    ordered = sorted(diagnostics, key=lambda d: (d.coord.file, d.coord.line, d.coord.column))
    return "\n".join(d.format() for d in ordered)
