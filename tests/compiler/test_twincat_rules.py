"""The lint rules of what TwinCAT runs differently (tagged "twincat"; `ttb export twincat` refuses them),
and the behaviour of both C backends the FOR rule rests on."""
from __future__ import annotations

import pytest

from compiler_helpers import formatted, plan_for, run_plan
from tools.stc.lint import TWINCAT, lint_sources, twincat_findings

FOR_PASSES = """PROGRAM P_ForPasses
VAR_OUTPUT
  OneToOne : DINT; (* passes of FOR 1 TO 1 *)
  OneToTwo : DINT; (* passes of FOR 1 TO 2 *)
  ByFive : DINT; (* passes of FOR 1 TO 2 BY 5 *)
  Down : DINT; (* passes of FOR 3 TO 3 BY -1 *)
  ByTwo : DINT; (* passes of FOR 1 TO 10 BY 2 *)
  Empty : DINT; (* passes of FOR 2 TO 1 *)
END_VAR
VAR
  I : DINT; (* loop counter *)
END_VAR
OneToOne := 0; OneToTwo := 0; ByFive := 0; Down := 0; ByTwo := 0; Empty := 0;
FOR I := 1 TO 1 DO OneToOne := OneToOne + 1; END_FOR;
FOR I := 1 TO 2 DO OneToTwo := OneToTwo + 1; END_FOR;
FOR I := 1 TO 2 BY 5 DO ByFive := ByFive + 1; END_FOR;
FOR I := 3 TO 3 BY -1 DO Down := Down + 1; END_FOR;
FOR I := 1 TO 10 BY 2 DO ByTwo := ByTwo + 1; END_FOR;
FOR I := 2 TO 1 DO Empty := Empty + 1; END_FOR;
END_PROGRAM
"""
# TwinCAT (Beckhoff: the counter is tested against the end value before each pass) runs 1, 2, 1, 1, 5, 0.
C_PASSES = {"OneToOne": "0", "OneToTwo": "2", "ByFive": "0", "Down": "0", "ByTwo": "5", "Empty": "0"}


def _passes(backend: str) -> dict[str, str]:
    plan = plan_for([("P_ForPasses.st", FOR_PASSES)])
    row = formatted(plan, run_plan(plan, backend, 1, [[]]))[0]
    return {k: v for k, v in row.items() if k != "scan"}


def test_the_builtin_backend_runs_a_loop_whose_first_value_is_its_last_zero_times():
    assert _passes("builtin") == C_PASSES


def test_matiec_runs_a_loop_whose_first_value_is_its_last_zero_times(matiec):
    assert _passes("matiec") == C_PASSES


def test_the_for_rule_flags_exactly_the_loops_twincat_runs_another_number_of_times():
    found = [(d.coord.line, d.coord.column) for d in twincat_findings([("P_ForPasses.st", FOR_PASSES)])]
    assert found == [(14, 1), (16, 1), (17, 1)]


def _program(decls: str, body: str) -> str:
    """A PROGRAM P with the declarations from line 3; a first one of X goes in VAR_INPUT (any value)."""
    lines = decls.splitlines()
    if lines[0].startswith("  X :"):
        return (f"PROGRAM P\nVAR_INPUT\n{lines[0]}\nEND_VAR\nVAR\n" + "\n".join(lines[1:])
                + f"\nEND_VAR\n{body}\nEND_PROGRAM\n")
    return f"PROGRAM P\nVAR\n{decls}\nEND_VAR\n{body}\nEND_PROGRAM\n"


REFUSED = [
    (_program("  I : INT;\n  N : INT;", "FOR I := 0 TO 32767 DO\n  N := I;\nEND_FOR;"), 6, 1, "never ends"),
    (_program("  A : DINT;\n  B : DINT;", "A := DIV(A, B);"), 6, 13, "may be zero"),
    (_program("  A : DINT;\n  B : DINT;", "IF B > 0 OR A > 0 THEN\n  A := A MOD B;\nEND_IF;"), 7, 14, "may be zero"),
    (_program("  T : TIME;", "T := T#-5s;"), 5, 6, "no negative durations"),
    (_program("  T : TIME;", "T := T#49d17h2m47s296ms;"), 5, 6, "beyond T#49d17h2m47s295ms"),
    (_program("  T : TIME;", "T := T#1.5ms;"), 5, 6, "whole milliseconds"),
    (_program("  X : LREAL;\n  N : LINT;", "N := LREAL_TO_LINT(X * 2.0);"), 8, 6, "not bounded to LINT's range"),
    (_program("  X : REAL;\n  N : UINT;", "N := REAL_TO_UINT(MIN(X, 10.0));"), 8, 6, "(it may be -inf..10)"),
    (_program("  X : REAL;\n  N : DINT;", "N := TRUNC(LIMIT(-2147483648.0, X, 2147483647.0));"), 8, 6,
     "LIMIT(-2147483648.0, x, 2147483520.0)"),
]

PASSING = [
    _program("  I : INT;\n  N : INT;", "FOR I := 0 TO 32766 DO\n  N := I;\nEND_FOR;"),
    _program("  A : DINT;\n  B : DINT;", "IF B > 0 THEN\n  A := DIV(A, B);\nEND_IF;\nA := A MOD MAX(B, 1);"),
    _program("  T : TIME;", "T := T#49d17h2m47s295ms;"),
    _program("  X : REAL;\n  N : UINT;\n  Y : REAL;", "Y := MAX(MIN(X, 10.0), 0.0);\nN := REAL_TO_UINT(Y);"),
    _program("  X : REAL;\n  N : DINT;", "N := TRUNC(LIMIT(-2147483648.0, X, 2147483520.0));"),
    _program("  K : INT;\n  N : DINT;", "N := REAL_TO_DINT(INT_TO_REAL(K) * 1000.0);"),
]


@pytest.mark.parametrize("text,line,column,fragment", REFUSED, ids=[r[3] for r in REFUSED])
def test_each_rule_names_the_construct_at_its_place(text, line, column, fragment):
    found = [d for d in lint_sources([("t.st", text)]) if d.rule == TWINCAT]
    assert [(d.coord.line, d.coord.column) for d in found] == [(line, column)], [d.format() for d in found]
    assert fragment in found[0].message


@pytest.mark.parametrize("text", PASSING)
def test_what_twincat_runs_the_same_way_passes(text):
    assert twincat_findings([("t.st", text)]) == []
