"""What would run differently under TwinCAT is refused, at file:line, before
anything is written; the libraries the sources need are named."""
from __future__ import annotations

import re

import pytest

from tools.backends.base import SourceFile
from tools.twincat import ExportError, export_twincat
from tools.twincat.portability import needed_libraries

TIME_CONVERSION = """FUNCTION F_Seconds : REAL
VAR_INPUT
  Elapsed : TIME; (* elapsed time *)
END_VAR
F_Seconds := TIME_TO_REAL(Elapsed);
END_FUNCTION
"""

SUB_MS = """FUNCTION_BLOCK FB_Short
VAR_OUTPUT
  Done : BOOL; (* TRUE when elapsed *)
END_VAR
VAR CONSTANT
  HALF_MS : TIME := T#0.5ms; (* too short for TwinCAT's TIME *)
END_VAR
Done := TRUE;
END_FUNCTION_BLOCK
"""

RESERVED = """FUNCTION_BLOCK FB_Reserved
VAR
  Pointer : REAL; (* a name TwinCAT keeps for itself *)
END_VAR
Pointer := 1.0;
END_FUNCTION_BLOCK
"""


def _refused(tmp_path, plc) -> str:
    out = tmp_path / "out"
    with pytest.raises(ExportError) as caught:
        export_twincat(out, plc_dir=plc)
    assert not out.exists(), "nothing is written when the sources are refused"
    return str(caught.value)


def test_time_conversions_are_refused_with_their_place(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/F_Seconds.st": TIME_CONVERSION}))
    assert re.search(r"plc/POUs/F_Seconds\.st:5:14: TIME_TO_REAL: matiec counts TIME in seconds, TwinCAT in "
                     r"milliseconds", message)


def test_durations_finer_than_a_millisecond_are_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/FB_Short.st": SUB_MS}))
    assert "plc/POUs/FB_Short.st:6:21: T#0.5ms: TwinCAT's TIME counts whole milliseconds" in message


def test_names_twincat_reserves_are_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/FB_Reserved.st": RESERVED}))
    assert "plc/POUs/FB_Reserved.st:3:3: 'Pointer' is reserved in TwinCAT" in message


def test_a_var_external_of_another_type_than_the_io_definition_is_refused(tmp_path, plc_copy):
    plc = plc_copy()
    main = plc / "POUs" / "Programs" / "PRG_Main.st"
    text = main.read_text(encoding="utf-8")
    assert "  PosExtRaw : DINT;" in text
    main.write_text(text.replace("  PosExtRaw : DINT;", "  PosExtRaw : INT;", 1), encoding="utf-8")
    message = _refused(tmp_path, plc)
    assert re.search(r"PRG_Main\.st:\d+:3: VAR_EXTERNAL PosExtRaw : INT but io\.toml declares it DINT", message)


PERIOD_DUT = """TYPE
  ST_ExtraTiming :
  STRUCT
    TaskPeriod_s : REAL := 0.002; (* [s] the period this code was written for *)
  END_STRUCT;
END_TYPE
"""


def test_a_period_constant_other_than_the_task_period_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"DUTs/ST_ExtraTiming.st": PERIOD_DUT}))
    assert ("plc/DUTs/ST_ExtraTiming.st:4:5: TaskPeriod_s = 0.002 s, but the task runs every 0.001 s "
            "(io.toml task_period_ms)") in message


def test_every_finding_is_listed_not_only_the_first(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/F_Seconds.st": TIME_CONVERSION, "POUs/FB_Short.st": SUB_MS}))
    assert "TIME_TO_REAL" in message and "T#0.5ms" in message


def test_tc2_standard_is_needed_exactly_when_its_blocks_are_used():
    edge = SourceFile("plc/a.st", "FUNCTION_BLOCK FB_A\nVAR\n  Edge : R_TRIG;\nEND_VAR\nEdge(CLK := TRUE);\n"
                                  "END_FUNCTION_BLOCK\n")
    plain = SourceFile("plc/b.st", "FUNCTION F_B : REAL\nVAR_INPUT\n  X : REAL;\nEND_VAR\n"
                                   "F_B := LIMIT(0.0, X, 1.0);\nEND_FUNCTION\n")
    assert needed_libraries([edge, plain]) == ["Tc2_Standard"]
    assert needed_libraries([plain]) == [], "LIMIT and the conversions are built into TwinCAT's compiler"


# ---- what both compilers accept but TwinCAT runs differently (tools/stc/lint.py, rules tagged "twincat")

def _exports(tmp_path, plc) -> None:
    export_twincat(tmp_path / "out", plc_dir=plc)


FOR_ONCE = """FUNCTION_BLOCK FB_ForOnce
VAR_OUTPUT
  Passes : INT; (* passes of the loop *)
END_VAR
VAR
  I : INT; (* loop counter *)
END_VAR
Passes := 0;
FOR I := 1 TO 1 DO
  Passes := Passes + 1;
END_FOR;
END_FUNCTION_BLOCK
"""


def test_a_for_loop_twincat_runs_once_and_matiec_never_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/FB_ForOnce.st": FOR_ONCE}))
    assert ("plc/POUs/FB_ForOnce.st:9:1: FOR from 1 TO 1: TwinCAT runs this loop once, matiec's C skips it"
            in message)


def test_a_for_loop_with_the_same_passes_everywhere_is_exported(tmp_path, plc_copy):
    _exports(tmp_path, plc_copy({"POUs/FB_ForOnce.st": FOR_ONCE.replace("TO 1 DO", "TO 3 DO")}))


def test_a_for_loop_twincat_never_ends_is_refused(tmp_path, plc_copy):
    looping = FOR_ONCE.replace("I : INT;", "I : SINT;").replace("Passes : INT;", "Passes : DINT;")
    message = _refused(tmp_path, plc_copy({"POUs/FB_ForOnce.st": looping.replace("1 TO 1 DO", "0 TO 127 DO")}))
    assert ("plc/POUs/FB_ForOnce.st:9:1: FOR TO 127: after its last pass TwinCAT steps the SINT counter to 128, "
            "past the type's upper bound") in message


DIVISION = """FUNCTION F_Share : DINT
VAR_INPUT
  Total : DINT; (* to share *)
  Parts : DINT; (* how many parts *)
END_VAR
F_Share := Total / Parts;
END_FUNCTION
"""

GUARDED_DIVISION = """FUNCTION F_Share : DINT
VAR_INPUT
  Total : DINT; (* to share *)
  Parts : DINT; (* how many parts *)
END_VAR
IF Parts <> 0 THEN
  F_Share := Total / Parts + Total MOD Parts;
ELSE
  F_Share := 0;
END_IF;
END_FUNCTION
"""


def test_an_unguarded_integer_division_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/F_Share.st": DIVISION}))
    assert ("plc/POUs/F_Share.st:6:20: integer division by 'PARTS', which may be zero: TwinCAT raises a "
            "divide-by-zero exception and stops the task") in message


def test_an_unguarded_integer_mod_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/F_Share.st": DIVISION.replace("Total / Parts", "Total MOD Parts")}))
    assert "plc/POUs/F_Share.st:6:22: integer MOD by 'PARTS', which may be zero" in message


def test_a_division_guarded_by_an_enclosing_if_is_exported(tmp_path, plc_copy):
    _exports(tmp_path, plc_copy({"POUs/F_Share.st": GUARDED_DIVISION}))


LONG_TIME = """FUNCTION_BLOCK FB_Long
VAR_OUTPUT
  Done : BOOL; (* TRUE when elapsed *)
END_VAR
VAR CONSTANT
  WAIT : TIME := T#50d; (* longer than TwinCAT's TIME holds *)
END_VAR
Done := TRUE;
END_FUNCTION_BLOCK
"""


def test_a_duration_beyond_twincats_time_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/FB_Long.st": LONG_TIME}))
    assert ("plc/POUs/FB_Long.st:6:18: T#50d: beyond T#49d17h2m47s295ms, the most TwinCAT's 32-bit millisecond "
            "TIME holds") in message


def test_the_longest_duration_twincats_time_holds_is_exported(tmp_path, plc_copy):
    _exports(tmp_path, plc_copy({"POUs/FB_Long.st": LONG_TIME.replace("T#50d", "T#49d17h2m47s295ms")}))


CONVERSION = """FUNCTION F_ToCounts : INT
VAR_INPUT
  Value : REAL; (* in counts *)
END_VAR
VAR
  Bounded : REAL; (* Value within INT *)
END_VAR
Bounded := LIMIT(-32768.0, Value, 32767.0);
F_ToCounts := REAL_TO_INT(Value) + REAL_TO_INT(Bounded);
END_FUNCTION
"""


def test_a_real_to_int_conversion_of_an_unbounded_value_is_refused(tmp_path, plc_copy):
    message = _refused(tmp_path, plc_copy({"POUs/F_ToCounts.st": CONVERSION}))
    assert ("plc/POUs/F_ToCounts.st:9:15: REAL_TO_INT of a value not bounded to INT's range -32768..32767: out of "
            "range TwinCAT's result is undefined") in message
    assert "F_ToCounts.st:9:37" not in message, "a variable assigned only from LIMIT is bounded"


def test_a_conversion_whose_limit_is_wider_than_the_target_is_refused(tmp_path, plc_copy):
    wide = CONVERSION.replace("REAL_TO_INT(Value) + ", "").replace("32767.0", "40000.0")
    message = _refused(tmp_path, plc_copy({"POUs/F_ToCounts.st": wide}))
    assert "plc/POUs/F_ToCounts.st:9:15: REAL_TO_INT of a value not bounded to INT's range -32768..32767 " \
           "(it may be -32768..40000)" in message


def test_a_real_to_int_conversion_of_a_bounded_value_is_exported(tmp_path, plc_copy):
    bounded = CONVERSION.replace("REAL_TO_INT(Value)", "REAL_TO_INT(LIMIT(-100.0, Value, 100.0) * 300.0)")
    _exports(tmp_path, plc_copy({"POUs/F_ToCounts.st": bounded}))
