"""A generator of random, well-typed ST programs in the portable subset.

Each program has inputs of several types, outputs, local state kept between
scans and a function block instance; its body mixes assignments of random
expressions (arithmetic, comparisons, logic, bit operations, conversions,
standard functions), IF/ELSIF/ELSE, CASE, FOR loops and FB calls. Integer
divisors are kept away from zero and -1 and shift counts within the width,
so every program is defined in matiec's C as well as ours: any difference
between the backends is a compiler bug.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass, field

INPUT_TYPES = ("BOOL", "INT", "DINT", "REAL", "LREAL", "UINT", "WORD")
INT_TYPES = ("SINT", "INT", "DINT", "LINT", "USINT", "UINT", "UDINT")
SIGNED = {"SINT", "INT", "DINT", "LINT"}
BIT_TYPES = ("BYTE", "WORD", "DWORD")
WIDTH = {"SINT": 8, "INT": 16, "DINT": 32, "LINT": 64, "USINT": 8, "UINT": 16, "UDINT": 32, "ULINT": 64,
         "BYTE": 8, "WORD": 16, "DWORD": 32, "LWORD": 64}
LOCAL_TYPES = ("BOOL", "SINT", "INT", "DINT", "LINT", "USINT", "UINT", "UDINT", "REAL", "LREAL", "BYTE", "WORD",
               "DWORD")


@dataclass
class Scope:
    vars: dict[str, str] = field(default_factory=dict)  # name -> type
    writable: set[str] = field(default_factory=set)

    def of_type(self, t: str) -> list[str]:
        return [n for n, vt in self.vars.items() if vt == t]


class Generator:
    def __init__(self, seed: int) -> None:
        self.rng = random.Random(seed)
        self.counter = 0

    # ------------------------------------------------------------ literals
    def int_literal(self, t: str) -> str:
        r = self.rng
        width = WIDTH[t]
        if t in SIGNED:
            bound = min(1 << (width - 1), 1000) if r.random() < 0.8 else (1 << (width - 1))
            value = r.randint(-bound, bound - 1)
        else:
            bound = min((1 << width) - 1, 1000) if r.random() < 0.8 else (1 << width) - 1
            value = r.randint(0, bound)
        if r.random() < 0.3:
            return f"{t}#{value}"
        if value < 0:
            return f"({value})"
        if r.random() < 0.2 and value >= 0:
            return f"16#{value:X}"
        return str(value)

    def real_literal(self) -> str:
        r = self.rng
        value = r.choice([0.0, 0.5, 1.0, 2.0, 0.001, 0.1, 3.25, 100.0, 1.0e-3, 12.75, 1.5e3])
        if r.random() < 0.3:
            value = round(r.uniform(-50, 50), r.randint(0, 4))
        text = repr(float(value))
        if "e" in text:
            mantissa, exponent = text.split("e")
            if "." not in mantissa:
                mantissa += ".0"
            text = f"{mantissa}E{exponent}"
        if value < 0:
            return f"({text})"
        return text

    # ------------------------------------------------------------ expressions
    def expr(self, t: str, scope: Scope, depth: int) -> str:
        r = self.rng
        if depth <= 0 or r.random() < 0.25:
            return self.leaf(t, scope)
        if t == "BOOL":
            return self.bool_expr(scope, depth)
        if t in INT_TYPES:
            return self.int_expr(t, scope, depth)
        if t in ("REAL", "LREAL"):
            return self.real_expr(t, scope, depth)
        return self.bit_expr(t, scope, depth)

    def has_var(self, text: str, scope: Scope) -> bool:
        """Does an expression text name a variable? (Literal-only arithmetic is folded by matiec and
        rejected when it overflows, so every operation keeps a variable in it.)"""
        # a word after '#' or a digit is a digit of a based literal (16#4B), not a name
        return any(word in scope.vars for word in re.findall(r"(?<![#\w])[A-Za-z_]\w*", text))

    def var_leaf(self, t: str, scope: Scope) -> str:
        return self.rng.choice(scope.of_type(t))

    def pair(self, t: str, scope: Scope, depth: int) -> tuple[str, str]:
        left, right = self.expr(t, scope, depth - 1), self.expr(t, scope, depth - 1)
        if not self.has_var(left, scope) and not self.has_var(right, scope):
            left = self.var_leaf(t, scope)
        return left, right

    def special_leaf(self, t: str, scope: Scope) -> str | None:
        """Array elements, timer outputs, enumeration tests and function calls, where the scope has them."""
        r = self.rng
        if "Arr" in scope.vars and t == "INT" and r.random() < 0.3:
            return f"Arr[{self.index('Arr', 0, 7, scope)}]"
        if "Mat" in scope.vars and t == "REAL" and r.random() < 0.3:
            return f"Mat[{self.index('Mat', 1, 2, scope)}, {self.index('Mat', 1, 3, scope)}]"
        if "Timer" in scope.vars and t == "BOOL" and r.random() < 0.2:
            return r.choice(["Timer.Q", f"(Timer.ET >= T#{r.randint(0, 6)}ms)", "(Timer.ET < T#1.5ms)"])
        if "Mode" in scope.vars and t == "BOOL" and r.random() < 0.2:
            return f"(Mode {r.choice(['=', '<>'])} {r.choice(scope.vars['Mode.values'].split())})"
        return None

    def index(self, array: str, low: int, high: int, scope: Scope) -> str:
        """An index expression always within low..high."""
        n = high - low + 1
        k = self.var_leaf("INT", scope)
        return f"(({k} MOD {n} + {n}) MOD {n} + {low})" if low else f"(({k} MOD {n} + {n}) MOD {n})"

    def leaf(self, t: str, scope: Scope) -> str:
        special = self.special_leaf(t, scope)
        if special is not None:
            return special
        names = scope.of_type(t)
        if names and self.rng.random() < 0.75:
            return self.rng.choice(names)
        if t == "BOOL":
            return self.rng.choice(["TRUE", "FALSE"])
        if t in ("REAL", "LREAL"):
            return self.real_literal()
        if t in BIT_TYPES:
            return f"{t}#16#{self.rng.randint(0, (1 << WIDTH[t]) - 1):X}"
        return self.int_literal(t)

    def bool_expr(self, scope: Scope, depth: int) -> str:
        r = self.rng
        choice = r.randrange(6)
        if choice == 0:
            return f"NOT ({self.expr('BOOL', scope, depth - 1)})"
        if choice == 1:
            op = r.choice(["AND", "OR", "XOR", "&"])
            return f"({self.expr('BOOL', scope, depth - 1)} {op} {self.expr('BOOL', scope, depth - 1)})"
        t = r.choice(("INT", "DINT", "REAL", "LREAL", "UINT", "WORD", "BOOL"))
        op = r.choice(["=", "<>", "<", ">", "<=", ">="])
        return f"({self.expr(t, scope, depth - 1)} {op} {self.expr(t, scope, depth - 1)})"

    def divisor(self, t: str, scope: Scope, depth: int) -> str:
        """A divisor of type t that is never 0 nor -1."""
        if t in SIGNED:
            return f"(({self.var_leaf(t, scope)}) MOD 5 + {t}#7)"
        return f"(({self.var_leaf(t, scope)}) MOD 5 + 1)"

    def int_expr(self, t: str, scope: Scope, depth: int) -> str:
        r = self.rng
        choice = r.randrange(9)
        a = lambda: self.expr(t, scope, depth - 1)  # noqa: E731
        if choice <= 2:
            op = r.choice(["+", "-", "*"])
            left, right = self.pair(t, scope, depth)
            return f"({left} {op} {right})"
        if choice == 3:
            op = r.choice(["/", "MOD"])
            return f"({self.var_leaf(t, scope)} {op} {self.divisor(t, scope, depth)})"
        if choice == 4:
            fn = r.choice(["MAX", "MIN"])
            return f"{fn}({a()}, {a()})"
        if choice == 5:
            return f"LIMIT({a()}, {a()}, {a()})"
        if choice == 6:
            return f"SEL({self.expr('BOOL', scope, depth - 1)}, {a()}, {a()})"
        if choice == 7:
            src = r.choice(("REAL", "LREAL"))
            return f"{src}_TO_{t}({self.expr(src, scope, depth - 1)})"
        src = r.choice([s for s in ("SINT", "INT", "DINT", "UINT", "BOOL") if s != t])
        if t in SIGNED and r.random() < 0.3:
            return f"(-{self.var_leaf(t, scope)})" if r.random() < 0.5 else f"ABS({self.var_leaf(t, scope)})"
        return f"{src}_TO_{t}({self.expr(src, scope, depth - 1)})"

    def real_expr(self, t: str, scope: Scope, depth: int) -> str:
        r = self.rng
        choice = r.randrange(10)
        a = lambda: self.expr(t, scope, depth - 1)  # noqa: E731
        if choice <= 3:
            op = r.choice(["+", "-", "*", "/"])
            left, right = self.pair(t, scope, depth)
            if op == "/" and not self.has_var(right, scope):
                right = self.var_leaf(t, scope)  # matiec refuses a constant divisor of zero
            return f"({left} {op} {right})"
        if choice == 4:
            fn = r.choice(["SQRT", "SIN", "COS", "ATAN", "EXP", "LN"])
            inner = f"ABS({a()})" if fn in ("SQRT", "LN") else f"LIMIT(-10.0, {a()}, 10.0)"
            return f"{fn}({inner})"
        if choice == 5:
            fn = r.choice(["MAX", "MIN"])
            return f"{fn}({a()}, {a()}, {a()})" if r.random() < 0.3 else f"{fn}({a()}, {a()})"
        if choice == 6:
            return f"LIMIT({a()}, {a()}, {a()})"
        if choice == 7:
            src = r.choice(("INT", "DINT", "UINT", "SINT"))
            return f"{src}_TO_{t}({self.expr(src, scope, depth - 1)})"
        if choice == 8:
            other = "LREAL" if t == "REAL" else "REAL"
            return f"{other}_TO_{t}({self.expr(other, scope, depth - 1)})"
        return f"(LIMIT(-4.0, {self.var_leaf(t, scope)}, 4.0) ** {r.choice(['2.0', '0.5', '3', '1.5'])})" \
            if r.random() < 0.5 else f"(-{self.var_leaf(t, scope)})"

    def bit_expr(self, t: str, scope: Scope, depth: int) -> str:
        r = self.rng
        choice = r.randrange(6)
        a = lambda: self.expr(t, scope, depth - 1)  # noqa: E731
        if choice <= 1:
            op = r.choice(["AND", "OR", "XOR"])
            left, right = self.pair(t, scope, depth)
            return f"({left} {op} {right})"
        if choice == 2:
            return f"NOT {self.var_leaf(t, scope)}"
        if choice == 3:
            fn = r.choice(["SHL", "SHR", "ROL", "ROR"])
            return f"{fn}({a()}, {r.randint(0, WIDTH[t] - 1)})"
        if choice == 4:
            src = r.choice(("INT", "UINT", "DINT"))
            return f"{src}_TO_{t}({self.expr(src, scope, depth - 1)})"
        return f"MAX({a()}, {a()})"

    # ------------------------------------------------------------ statements
    def stmts(self, scope: Scope, depth: int, count: int, indent: str, loop_vars: list[str]) -> list[str]:
        out: list[str] = []
        for _ in range(count):
            out.extend(self.stmt(scope, depth, indent, loop_vars))
        return out

    def assignment(self, scope: Scope, indent: str, loop_vars: list[str]) -> list[str]:
        targets = [n for n in sorted(scope.writable) if n not in loop_vars]  # sorted: a set's order varies by process
        name = self.rng.choice(targets)
        t = scope.vars[name]
        return [f"{indent}{name} := {self.expr(t, scope, self.rng.randint(1, 4))};"]

    def stmt(self, scope: Scope, depth: int, indent: str, loop_vars: list[str]) -> list[str]:
        r = self.rng
        choice = r.randrange(10) if depth > 0 else 0
        if choice <= 4:
            return self.assignment(scope, indent, loop_vars)
        if choice <= 6:
            lines = [f"{indent}IF {self.expr('BOOL', scope, 3)} THEN"]
            lines += self.stmts(scope, depth - 1, r.randint(1, 3), indent + "  ", loop_vars)
            if r.random() < 0.5:
                lines.append(f"{indent}ELSIF {self.expr('BOOL', scope, 2)} THEN")
                lines += self.stmts(scope, depth - 1, r.randint(1, 2), indent + "  ", loop_vars)
            if r.random() < 0.6:
                lines.append(f"{indent}ELSE")
                lines += self.stmts(scope, depth - 1, r.randint(1, 2), indent + "  ", loop_vars)
            lines.append(f"{indent}END_IF;")
            return lines
        if choice == 7 and scope.of_type("INT"):
            selector = r.choice(scope.of_type("INT"))
            lines = [f"{indent}CASE {selector} OF"]
            used: set[int] = set()
            for _ in range(r.randint(1, 3)):
                low = r.randint(-5, 5)
                if low in used:
                    continue
                used.add(low)
                label = f"{low}..{low + r.randint(1, 3)}" if r.random() < 0.3 else str(low)
                if r.random() < 0.3:
                    extra = r.randint(6, 20)
                    label += f", {extra}"
                lines.append(f"{indent}  {label}:")
                lines += self.stmts(scope, depth - 1, r.randint(1, 2), indent + "    ", loop_vars)
            if r.random() < 0.5:
                lines.append(f"{indent}ELSE")
                lines += self.stmts(scope, depth - 1, 1, indent + "  ", loop_vars)
            lines.append(f"{indent}END_CASE;")
            return lines
        if choice == 8:
            free = [v for v in ("I", "J") if v not in loop_vars and v in scope.vars]
            if not free:
                return self.assignment(scope, indent, loop_vars)
            var = free[0]
            start, end = r.randint(-2, 3), r.randint(-2, 6)
            step = r.choice([None, 1, 2, -1, 3])
            by = f" BY {step}" if step is not None else ""
            lines = [f"{indent}FOR {var} := {start} TO {end}{by} DO"]
            lines += self.stmts(scope, depth - 1, r.randint(1, 2), indent + "  ", loop_vars + [var])
            if r.random() < 0.2:
                lines.append(f"{indent}  IF {self.expr('BOOL', scope, 2)} THEN EXIT; END_IF;")
            lines.append(f"{indent}END_FOR;")
            return lines
        if "Block" not in scope.vars:
            return self.assignment(scope, indent, loop_vars)
        extra = r.randrange(8)
        if extra == 0 and "Arr" in scope.vars:
            return [f"{indent}Arr[{self.index('Arr', 0, 7, scope)}] := {self.expr('INT', scope, 2)};"]
        if extra == 1 and "Mat" in scope.vars:
            return [f"{indent}Mat[{self.index('Mat', 1, 2, scope)}, {self.index('Mat', 1, 3, scope)}] := "
                    f"{self.expr('REAL', scope, 2)};"]
        if extra == 5 and "Fn" in scope.vars:
            # matiec's C links a call with VAR_IN_OUT only as the whole right-hand side of an assignment
            target = r.choice([n for n in sorted(scope.writable) if scope.vars[n] == "REAL"] or ["Out0"])
            if scope.vars.get(target) == "REAL":
                return [f"{indent}{target} := {scope.vars['Fn']}({self.expr('DINT', scope, 2)}, "
                        f"{self.expr('REAL', scope, 2)}, N0);"]
        if extra == 2 and "Timer" in scope.vars:
            return [f"{indent}Timer(IN := {self.expr('BOOL', scope, 2)}, PT := T#{r.randint(0, 5)}ms);"]
        if extra == 3 and "Mode" in scope.vars and "W" not in loop_vars:
            limit = r.randint(0, 4)
            body = self.stmts(scope, depth - 1, 1, indent + "  ", loop_vars + ["W"])
            if r.random() < 0.5:
                return [f"{indent}W := 0;", f"{indent}WHILE W < {limit} DO", *body, f"{indent}  W := W + 1;",
                        f"{indent}END_WHILE;"]
            return [f"{indent}W := 0;", f"{indent}REPEAT", *body, f"{indent}  W := W + 1;",
                    f"{indent}UNTIL W >= {limit}", f"{indent}END_REPEAT;"]
        if extra == 4 and "Mode" in scope.vars:
            values = scope.vars["Mode.values"].split()
            lines = [f"{indent}CASE Mode OF"]
            for v in r.sample(values, r.randint(1, len(values))):
                lines.append(f"{indent}  {v}:")
                lines += self.stmts(scope, depth - 1, 1, indent + "    ", loop_vars)
                lines.append(f"{indent}    Mode := {r.choice(values)};")
            lines.append(f"{indent}ELSE")
            lines.append(f"{indent}  Mode := {r.choice(values)};")
            lines.append(f"{indent}END_CASE;")
            return lines
        return [f"{indent}Block(In1 := {self.expr('DINT', scope, 2)}, In2 := {self.expr('REAL', scope, 2)}, "
                f"Flag := {self.expr('BOOL', scope, 2)});",
                f"{indent}{r.choice(scope.of_type('DINT'))} := Block.Out1;"]

    # ------------------------------------------------------------ programs
    def function_block(self, name: str) -> str:
        scope = Scope({"In1": "DINT", "In2": "REAL", "Flag": "BOOL", "Out1": "DINT", "Out2": "REAL",
                       "Acc": "LREAL", "Cnt": "INT"}, {"Out1", "Out2", "Acc", "Cnt"})
        extra = [(f"T{k}", t) for k, t in enumerate(LOCAL_TYPES)]
        for n, t in extra:
            scope.vars[n] = t
            scope.writable.add(n)
        body = self.stmts(scope, 2, self.rng.randint(2, 5), "", [])
        return "\n".join([
            f"FUNCTION_BLOCK {name}",
            "VAR_INPUT", "  In1 : DINT;", "  In2 : REAL;", "  Flag : BOOL;", "END_VAR",
            "VAR_OUTPUT", "  Out1 : DINT;", "  Out2 : REAL;", "END_VAR",
            "VAR", "  Acc : LREAL;", "  Cnt : INT := 3;", *[f"  {n} : {t};" for n, t in extra], "END_VAR",
            *body,
            "END_FUNCTION_BLOCK", ""])

    def function(self, name: str) -> str:
        scope = Scope({"A": "DINT", "B": "REAL", "C": "INT", "Tmp": "REAL", "K": "INT", "Flag": "BOOL"},
                      {"C", "Tmp", "K", "Flag"})
        extra = [(f"T{k}", t) for k, t in enumerate(LOCAL_TYPES)]
        for n, t in extra:
            scope.vars[n] = t
            scope.writable.add(n)
        body = self.stmts(scope, 2, self.rng.randint(1, 4), "", [])
        result = self.expr("REAL", scope, 3)
        return "\n".join([
            f"FUNCTION {name} : REAL",
            "VAR_INPUT", "  A : DINT;", "  B : REAL;", "END_VAR",
            "VAR_IN_OUT", "  C : INT;", "END_VAR",
            "VAR", "  Tmp : REAL := 1.5;", "  K : INT;", "  Flag : BOOL;", *[f"  {n} : {t};" for n, t in extra],
            "END_VAR",
            *body,
            "C := C + 1;",
            f"{name} := {result};",
            "END_FUNCTION", ""])

    def program(self, index: int) -> tuple[str, str, list[tuple[str, str]], list[tuple[str, str]]]:
        """(POU text, program name, inputs, outputs) of one random program with its FB."""
        r = self.rng
        fb_name = f"FB_Rand{index}"
        name = f"P_Rand{index}"
        inputs = [(f"In{k}", r.choice(INPUT_TYPES)) for k in range(r.randint(2, 5))]
        outputs = [(f"Out{k}", r.choice(LOCAL_TYPES)) for k in range(r.randint(2, 5))]
        locals_ = [(f"L{k}", r.choice(LOCAL_TYPES)) for k in range(r.randint(2, 6))]
        locals_ += [(f"V{k}", t) for k, t in enumerate(LOCAL_TYPES + ("UINT", "WORD"))]
        locals_ += [("D0", "DINT"), ("N0", "INT"), ("I", "INT"), ("J", "INT")]
        scope = Scope()
        for n, t in inputs + outputs + locals_:
            scope.vars[n] = t
        scope.writable = {n for n, _ in outputs + locals_} - {"I", "J"}
        fn_name = f"F_Rand{index}"
        fn_text = self.function(fn_name)
        values = [f"RV{index}_{v}" for v in ("IDLE", "RUN", "STOP")]
        scope.vars.update({"Block": fb_name, "Arr": "ARRAY", "Mat": "ARRAY", "Timer": "TON", "Mode": f"E_Rand{index}",
                           "Fn": fn_name, "W": "WINT", "Mode.values": " ".join(values)})
        body = self.stmts(scope, 3, r.randint(4, 9), "", [])
        decl = lambda items: [f"  {n} : {t};" for n, t in items]  # noqa: E731
        text = "\n".join([
            f"TYPE E_Rand{index} : ({', '.join(values)}); END_TYPE",
            fn_text,
            self.function_block(fb_name),
            f"PROGRAM {name}",
            "VAR_INPUT", *decl(inputs), "END_VAR",
            "VAR_OUTPUT", *decl(outputs), "END_VAR",
            "VAR", *decl(locals_), f"  Block : {fb_name};",
            "  Arr : ARRAY [0..7] OF INT := [1, 2, 3(7), -4];",
            "  Mat : ARRAY [1..2, 1..3] OF REAL := [6(0.5)];",
            "  Timer : TON;", f"  Mode : E_Rand{index};", "  W : INT;", "END_VAR",
            *body,
            "END_PROGRAM", ""])
        return text, name, inputs, outputs

    def input_value(self, t: str) -> object:
        r = self.rng
        if t == "BOOL":
            return r.random() < 0.5
        if t in ("REAL", "LREAL"):
            return r.choice([0.0, -0.0, 1.0, 0.5, -2.5]) if r.random() < 0.2 else r.uniform(-1000, 1000)
        if t in ("INT",):
            return r.randint(-32768, 32767) if r.random() < 0.3 else r.randint(-100, 100)
        if t == "DINT":
            return r.randint(-2**31, 2**31 - 1) if r.random() < 0.3 else r.randint(-100, 100)
        if t in ("UINT", "WORD"):
            return r.randint(0, 65535)
        raise ValueError(t)


def project(seed: int, count: int) -> tuple[str, list[str]]:
    """ST text of `count` random programs and a CONFIGURATION running them all, and the program names."""
    gen = Generator(seed)
    texts = []
    names = []
    for k in range(count):
        text, name, _, _ = gen.program(k)
        texts.append(text)
        names.append(name)
    instances = "\n".join(f"    PROGRAM Inst{k} WITH Tick : {n};" for k, n in enumerate(names))
    config = ("CONFIGURATION RandomConfig\n  RESOURCE Res0 ON PLC\n"
              "    TASK Tick(INTERVAL := T#1ms, PRIORITY := 0);\n"
              f"{instances}\n  END_RESOURCE\nEND_CONFIGURATION\n")
    return "\n".join(texts) + config, names
