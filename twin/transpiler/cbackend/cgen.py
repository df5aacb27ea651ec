"""Checked AST → one C translation unit with the semantics of the Python backend (twin.transpiler.codegen).

Shape: UDTs, structs, FB instances and the program's globals (data blocks, kept temporaries, the error record)
are C structs; arrays are flat, 0-based C arrays. Every function takes the globals `g` first. FCs take
elementary inputs by value, structured parameters by pointer and elementary outputs and in-outs by pointer
(written on return only, as the Python backend returns them); FB bodies take the instance. Structured in-outs
of an FB are pointers in the instance. A run-time error records its code and SCL line in `g` and longjmps to
the entry function that Python called (`scl_run_*`, `scl_call_*`), which returns the code.

Evaluation order follows the Python backend: operands left to right, FC calls with elementary outputs or
in-outs before the expression that uses them, assignment values before their targets.
"""

from __future__ import annotations

import math
from typing import Any

from .. import ast as A
from .. import builtins as B
from .. import types as T
from ..analysis import accesses_globals, recursive_blocks, used_roots, written_roots
from ..checker import CallTarget, CheckedProgram, Scope, Var
from ..errors import SclSemanticError
from ..system_blocks import SYSTEM_FCS
from ..walk import end_line, walk_expr
from .runtime_c import (
    ERR_RECURSION,
    ERR_STEP,
    ERR_ZERO_DIVISION,
    HOST_HELPERS,
    HOST_HELPERS_CDEF,
    INCLUDES,
    PRELUDE,
)

RECURSION_LIMIT = 1000

_CTYPE = {"Bool": "_Bool", "SInt": "int8_t", "Int": "int16_t", "DInt": "int32_t", "LInt": "int64_t",
          "USInt": "uint8_t", "UInt": "uint16_t", "UDInt": "uint32_t", "ULInt": "uint64_t", "Byte": "uint8_t",
          "Word": "uint16_t", "DWord": "uint32_t", "LWord": "uint64_t", "Real": "float", "LReal": "double",
          "Time": "int32_t", "LTime": "int64_t"}

# names a struct member must not have in C (keywords, macros of the headers the module includes)
C_RESERVED = frozenset("""auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef union unsigned void
volatile while _Bool _Complex _Imaginary _Alignas _Alignof _Atomic _Generic _Noreturn _Static_assert
_Thread_local asm typeof bool true false NULL EOF errno stdin stdout stderr NAN INFINITY HUGE_VAL HUGE_VALF
HUGE_VALL FP_NAN FP_INFINITE FP_ZERO FP_SUBNORMAL FP_NORMAL M_E M_LOG2E M_LOG10E M_LN2 M_LN10 M_PI M_PI_2 M_PI_4
M_1_PI M_2_PI M_2_SQRTPI M_SQRT2 M_SQRT1_2 CHAR_BIT SIZE_MAX offsetof assert complex imaginary""".split())

SYSTEM_PYNAMES = {info.pyname for info in SYSTEM_FCS.values()}  # RUNTIME: in runtime_c.PRELUDE


class CBackendError(SclSemanticError):
    """SCL that the C backend cannot represent (located like any semantic error)."""


def ctype(t) -> str:
    if t is T.ANY_INT:
        return "int64_t"
    if t is T.ANY_REAL:
        return "double"
    if isinstance(t, T.ElemType):
        return _CTYPE[t.name]
    if isinstance(t, T.StructType):
        return t.pyclass
    return ctype(t.elem)


def c_double(v: float) -> str:
    if v != v:
        return "scl_nan"
    if math.isinf(v):
        return "scl_inf" if v > 0 else "(-scl_inf)"
    if v == 0.0:
        return "(-0.0)" if math.copysign(1.0, v) < 0 else "0.0"
    return f"({v.hex()})"


def c_value(v, t) -> str:
    """A C constant of elementary type `t` holding the Python value `v`."""
    if t.kind == "bool":
        return "1" if v else "0"
    if t.kind == "real":
        code = c_double(float(v))
        return f"((float){code})" if t.bits == 32 else code
    v = int(v)
    if t.bits == 64 and not t.signed:
        return f"((uint64_t){v & ((1 << 64) - 1)}ULL)"
    if v == -(1 << 63):
        return "(-9223372036854775807LL - 1)"
    return f"((int64_t){v}LL)" if v < 0 else f"{v}LL"


def _uses_string(t) -> bool:
    if isinstance(t, T.ElemType):
        return t.kind == "string"
    if isinstance(t, T.ArrayType):
        return _uses_string(t.elem)
    return False


class CGen:
    def __init__(self, program: CheckedProgram, temps: str):
        self.p = program
        self.temps = temps
        self.lines: list[str] = []
        self.locs: list = []            # C line (0-based in `lines`) -> (path, line)
        self.files: list[str] = []
        self.file_ids: dict[str, int] = {}
        self.structs_done: set[str] = set()
        self.struct_defs: list[str] = []
        self.struct_order: list[T.StructType] = []
        self.holders: list[tuple[str, object]] = []   # kept temporaries in g: (member, type)
        self.errors: list = []
        self.constants: list[str] = []  # static const arrays of structured constants
        self.recursive: set[str] = set()
        self.tmp = 0
        self.indent = 1
        self.loc: tuple[str, int] | None = None
        # per function
        self.scope: Scope | None = None
        self.bound: dict[str, str] = {}
        self.fb: T.BlockInfo | None = None
        self.pre: list[str] = []
        self.loops: list[str] = []
        self.ret_code = "return;"
        self.line = 0
        self.file = 0

    # ------------------------------------------------------------ helpers
    def error(self, loc: A.Loc, message: str):
        self.errors.append((loc, message))

    def file_id(self, path: str) -> int:
        if path not in self.file_ids:
            self.file_ids[path] = len(self.files)
            self.files.append(path)
        return self.file_ids[path]

    def new_tmp(self, prefix="t") -> str:
        self.tmp += 1
        return f"_{prefix}{self.tmp}"

    def emit(self, text: str):
        self.lines.append("    " * self.indent + text)
        self.locs.append(self.loc)

    def flush(self):
        for line in self.pre:
            self.emit(line)
        self.pre = []

    def at(self, node: A.Node):
        self.loc = (node.loc.path, node.loc.line)
        self.line = node.loc.line
        self.file = self.file_id(node.loc.path)

    # ------------------------------------------------------------ types
    def check_type(self, t, loc):
        if _uses_string(t):
            self.error(loc, "data type String is not supported by the C backend")
            return False
        if isinstance(t, T.StructType):
            self.struct(t, loc)
        elif isinstance(t, T.ArrayType):
            self.check_type(t.elem, loc)
        return True

    def struct(self, st: T.StructType, loc):
        if st.pyclass in self.structs_done:
            return
        self.structs_done.add(st.pyclass)
        for f in st.fields.values():
            if f.slot in C_RESERVED:
                self.error(loc, f'member name "{f.name}" of {st} is reserved in C; the C backend cannot use it')
            if isinstance(f.type, T.StructType):
                self.struct(f.type, loc)
            elif isinstance(f.type, T.ArrayType):
                self.check_type(f.type, loc)
            elif _uses_string(f.type):
                self.error(loc, f'member "{f.name}" of {st}: data type String is not supported by the C backend')
        members = [self.member_decl(f, st) for f in st.fields.values() if not _uses_string(f.type)]
        if st.fb is not None:
            for f in st.fields.values():
                if f.section == "VAR_IN_OUT" and not T.is_elementary(f.type):
                    members.append(self.decl(f.type, f"scl_own_{f.slot}"))
        if not members:
            members.append("char scl_empty;")
        self.struct_defs.append(f"struct {st.pyclass} {{\n" + "".join(f"    {m}\n" for m in members) + "};")
        self.struct_order.append(st)

    def decl(self, t, name: str) -> str:
        if isinstance(t, T.ArrayType):
            return f"{ctype(t.elem)} {name}[{t.size}];"
        return f"{ctype(t)} {name};"

    def member_decl(self, f: T.Field, st: T.StructType) -> str:
        if st.fb is not None and f.section == "VAR_IN_OUT" and not T.is_elementary(f.type):
            return f"{ctype(f.type)} *{f.slot};"   # bound to the caller's object by each call
        return self.decl(f.type, f.slot)

    # ------------------------------------------------------------ start values
    def init_lines(self, target: str, t, value) -> list[str]:
        """Statements giving the lvalue `target` of type `t` its start values (type's, then `value`'s)."""
        if isinstance(t, T.ElemType):
            return [f"{target} = {c_value(value if value is not None else T.default_value(t), t)};"]
        if isinstance(t, T.StructType):
            return [f"scl_init_{t.pyclass}(&{target});"] + self.override_lines(target, t, value)
        if isinstance(t.elem, T.ElemType):
            values = list(value or []) + [None] * (t.size - len(value or []))
            if all(v is None for v in values):
                zero = c_value(T.default_value(t.elem), t.elem)
                return [f"for (int i = 0; i < {t.size}; i++) {target}[i] = {zero};"]
            return [f"{target}[{i}] = {c_value(v if v is not None else T.default_value(t.elem), t.elem)};"
                    for i, v in enumerate(values)]
        lines = [f"for (int i = 0; i < {t.size}; i++) scl_init_{t.elem.pyclass}(&{target}[i]);"]
        for i, v in enumerate(value or []):
            if v is not None:
                lines.extend(self.override_lines(f"{target}[{i}]", t.elem, v))
        return lines

    def override_lines(self, target: str, t, value) -> list[str]:
        if value is None:
            return []
        if isinstance(t, T.ElemType):
            return [f"{target} = {c_value(value, t)};"]
        if isinstance(t, T.StructType):
            lines = []
            for key, v in value.items():
                f = t.fields[key]
                lines.extend(self.override_lines(f"{target}.{f.slot}", f.type, v))
            return lines
        lines = []
        for i, v in enumerate(value):
            lines.extend(self.override_lines(f"{target}[{i}]", t.elem, v))
        if isinstance(t.elem, T.ElemType):
            zero = c_value(T.default_value(t.elem), t.elem)
            lines.extend(f"{target}[{i}] = {zero};" for i in range(len(value), t.size))
        return lines

    def init_function(self, st: T.StructType) -> list[str]:
        out = [f"void scl_init_{st.pyclass}({st.pyclass} *o) {{"]
        for f in st.fields.values():
            if st.fb is not None and f.section == "VAR_IN_OUT" and not T.is_elementary(f.type):
                own = f"o->scl_own_{f.slot}"
                out.extend("    " + x for x in self.init_lines(own, f.type, f.init))
                out.append(f"    o->{f.slot} = {'&' if isinstance(f.type, T.StructType) else ''}{own};")
            else:
                out.extend("    " + x for x in self.init_lines(f"o->{f.slot}", f.type, f.init))
        out.append("}")
        return out

    def poison_lines(self, target: str, t) -> list[str]:
        if isinstance(t, T.ElemType):
            return [f"{target} = {c_value(T.poison_value(t), t)};"]
        if isinstance(t, T.StructType):
            lines = []
            for f in t.fields.values():
                lines.extend(self.poison_lines(f"{target}.{f.slot}", f.type))
            return lines
        if isinstance(t.elem, T.ElemType):
            return [f"for (int i = 0; i < {t.size}; i++) {target}[i] = {c_value(T.poison_value(t.elem), t.elem)};"]
        k = self.new_tmp("p")
        inner = self.poison_lines(f"{target}[{k}]", t.elem)
        return [f"for (int {k} = 0; {k} < {t.size}; {k}++) {{"] + ["    " + x for x in inner] + ["}"]

    def temp_lines(self, target: str, t) -> list[str]:
        """A temporary as a call starts it under the policy (start values, or poison values)."""
        if self.temps == "poison":
            return self.poison_lines(target, t)
        return self.init_lines(target, t, None)

    # ------------------------------------------------------------ module
    def module(self):
        p = self.p
        type_locs = {b.name.lower(): b.name_loc for f in p.files for b in f.blocks if isinstance(b, A.TypeBlock)}
        for key, st in p.udts.items():
            self.struct(st, type_locs[key])
        for key, info in p.blocks.items():
            block = p.code[key]
            if info.instance is not None:
                self.struct(info.instance, block.name_loc)
            scope = p.scopes[key]
            for var in scope.vars.values():
                if var.type is not None:
                    self.check_type(var.type, var.loc)
            if info.return_type is not T.VOID and not T.is_elementary(info.return_type):
                self.error(block.name_loc, f'function "{info.name}" returns {info.return_type}: the C backend '
                                           'supports elementary return values only')
        for key, db in p.dbs.items():
            self.struct(db.type, p.db_blocks[key].name_loc)
        self.recursive = recursive_blocks(p)
        if self.errors:
            return None
        for key, _block in p.code.items():
            scope = p.scopes[key]
            info = p.blocks[key]
            if info.pyname in self.recursive:
                continue
            for var in scope.vars.values():
                if var.section == "VAR_TEMP" and var.type is not None and not T.is_elementary(var.type) \
                        and self.temps == "kept":
                    self.holders.append((f"T_{info.pyname}_{var.slot}", var.type))
        body_start = len(self.lines)
        protos = []
        for key, _block in p.code.items():
            protos.append(self.signature(p.blocks[key]) + ";")
        for key, block in p.code.items():
            self.lines.append("")
            self.locs.append(None)
            self.function(key, block)
        functions = self.lines[body_start:]
        function_locs = self.locs[body_start:]
        return functions, function_locs, protos

    def globals_struct(self) -> tuple[str, str]:
        members = ["int32_t err_code;", "int32_t err_file;", "int32_t err_line;", "int64_t err_index;",
                   "int64_t err_lo;", "int64_t err_hi;", "int32_t depth;", "double (*clock)(void);",
                   "int32_t clock_failed;"]
        for db in self.p.dbs.values():
            members.append(f"{db.type.pyclass} {db.pyname};")
        for name, t in self.holders:
            members.append(self.decl(t, name))
        body = "".join(f"    {m}\n" for m in members)
        full = "struct scl_G {\n" + body + "    jmp_buf jmp;\n};"
        partial = "struct scl_G {\n" + body + "    ...;\n};"
        return full, partial

    def init_globals(self) -> list[str]:
        out = ["void scl_init_globals(scl_G *g) {", "    g->clock = scl_monotonic;"]
        ty: Any  # the struct or array type along a start value's path
        for key, db in self.p.dbs.items():
            out.append(f"    scl_init_{db.type.pyclass}(&g->{db.pyname});")
            for steps, value in self.p.db_values.get(key, []):
                target, ty = f"g->{db.pyname}", db.type
                for kind, x in steps:
                    if kind == "field":
                        f = next(f for f in ty.fields.values() if f.slot == x)
                        target, ty = f"{target}.{x}", f.type
                    else:
                        target, ty = f"{target}[{x}]", ty.elem
                out.extend("    " + line for line in self.init_lines(target, ty, value))
        for name, t in self.holders:
            out.extend("    " + line for line in self.init_lines(f"g->{name}", t, None))
        out.append("}")
        return out

    def source(self):
        """(C source, cdef text, C line -> SCL location, file table) or None with self.errors set."""
        result = self.module()
        if result is None:
            return None
        functions, function_locs, protos = result
        full_g, partial_g = self.globals_struct()
        typedefs = [f"typedef struct {st.pyclass} {st.pyclass};" for st in self.struct_order]
        typedefs.append("typedef struct scl_G scl_G;")
        inits = [f"void scl_init_{st.pyclass}({st.pyclass} *o);" for st in self.struct_order]
        entries, entry_decls = self.entries()
        cdef = "\n".join(typedefs + self.struct_defs + [partial_g] + inits + ["void scl_init_globals(scl_G *g);"]
                         + entry_decls + [HOST_HELPERS_CDEF]) + "\n"
        if self.errors:
            return None
        head = (INCLUDES + "\n".join(typedefs + self.struct_defs + [full_g]) + "\n" + PRELUDE + HOST_HELPERS + "\n"
                + "\n".join(protos + self.constants) + "\n")
        init_code = []
        for st in self.struct_order:
            init_code.extend(self.init_function(st))
        init_code.extend(self.init_globals())
        head_lines = (head + "\n".join(init_code)).split("\n")
        lines = head_lines + functions + [""] + entries
        locs = [None] * len(head_lines) + function_locs + [None] * (1 + len(entries))
        return "\n".join(lines) + "\n", cdef, locs, list(self.files)

    # ------------------------------------------------------------ entries (what Python calls)
    def entries(self):
        lines, decls = [], []
        for _key, info in self.p.blocks.items():
            if info.kind == "FUNCTION_BLOCK":
                assert info.instance is not None  # every FB has its instance type
                sig = f"int scl_run_{info.pyname}(scl_G *g, {info.instance.pyclass} *s)"
                decls.append(sig + ";")
                lines += [sig + " {", "    if (setjmp(g->jmp)) { g->depth = 0; return g->err_code; }",
                          f"    {info.pyname}(g, s);", "    return 0;", "}"]
            elif info.kind == "FUNCTION":
                # one pointer per parameter in declaration order (elementary inputs too), then RET_VAL: a
                # small cffi wrapper per FC whatever its interface
                args = ["g"]
                for i, prm in enumerate(info.params):
                    value = f"(({ctype(prm.type)} *)a[{i}])"
                    args.append(f"*{value}" if T.is_elementary(prm.type) and prm.section == "VAR_INPUT" else value)
                sig = f"int scl_call_{info.pyname}(scl_G *g, void **a)"
                decls.append(sig + ";")
                call = f"{info.pyname}({', '.join(args)})"
                ret = "" if info.return_type is T.VOID else f"*({ctype(info.return_type)} *)a[{len(info.params)}] = "
                lines += [sig + " {", "    if (setjmp(g->jmp)) { g->depth = 0; return g->err_code; }",
                          f"    {ret}{call};", "    return 0;", "}"]
        return lines, decls

    def param_decls(self, info: T.BlockInfo) -> list[tuple[str, str]]:
        out = []
        for prm in info.params:
            if T.is_elementary(prm.type):
                if prm.section == "VAR_INPUT":
                    out.append((f"{ctype(prm.type)} ", f"p_{prm.slot}"))
                else:
                    out.append((f"{ctype(prm.type)} *", f"p_{prm.slot}"))
            else:
                out.append((f"{ctype(prm.type)} *", f"p_{prm.slot}"))
        return out

    def signature(self, info: T.BlockInfo) -> str:
        if info.kind == "FUNCTION_BLOCK":
            assert info.instance is not None  # every FB has its instance type
            return f"static void {info.pyname}(scl_G *g, {info.instance.pyclass} *s)"
        ret = "void" if info.return_type is T.VOID else ctype(info.return_type)
        params = ", ".join(["scl_G *g"] + [f"{t}{n}" for t, n in self.param_decls(info)])
        return f"static {ret} {info.pyname}({params})"

    # ------------------------------------------------------------ functions
    def function(self, key: str, block: A.CodeBlock):
        p = self.p
        info = p.blocks[key]
        scope = p.scopes[key]
        self.scope, self.bound, self.pre, self.loops, self.tmp = scope, {}, [], [], 0
        self.fb = info if info.kind == "FUNCTION_BLOCK" else None
        self.at(block)
        self.indent = 0
        self.emit(self.signature(info) + " {")
        self.indent = 1
        written = written_roots(block.body)
        exit_lines = []
        if info.pyname in self.recursive:
            self.emit(f"if (++g->depth > {RECURSION_LIMIT}) scl_fail(g, {ERR_RECURSION}, {self.file}, {self.line}, "
                      "0, 0, 0);")
            exit_lines.append("g->depth--;")
        if self.fb is not None:
            safe = not (any(db.type is info.instance for db in p.dbs.values()) and accesses_globals(p))
            used = used_roots(block.body)
            for var in scope.vars.values():
                low = var.name.lower()
                if var.section in ("CONSTANT",) or var.type is None:
                    continue
                if var.section == "VAR_TEMP":
                    self.temp_var(info, var)
                    continue
                if T.is_elementary(var.type) and safe and low in used:
                    name = f"v_{var.slot}"
                    self.bound[low] = name
                    self.emit(f"{ctype(var.type)} {name} = s->{var.slot};")
                    if low in written:
                        exit_lines.append(f"s->{var.slot} = {name};")
        else:
            for prm in info.params:
                var = scope.vars[prm.name.lower()]
                low = prm.name.lower()
                name = f"v_{var.slot}"
                self.bound[low] = name
                if T.is_elementary(prm.type):
                    if prm.section == "VAR_INPUT":
                        self.emit(f"{ctype(prm.type)} {name} = p_{prm.slot};")
                    elif prm.section == "VAR_IN_OUT":
                        self.emit(f"{ctype(prm.type)} {name} = *p_{prm.slot};")
                        exit_lines.append(f"*p_{prm.slot} = {name};")
                    else:
                        self.emit(f"{ctype(prm.type)} {name};")
                        self.emit_all(self.temp_lines(name, prm.type))
                        exit_lines.append(f"*p_{prm.slot} = {name};")
                elif prm.section == "VAR_INPUT" and low in written:
                    copy = f"c_{prm.slot}"
                    self.emit(self.decl(prm.type, copy))
                    self.emit(self.copy_line(copy, f"{'*' if isinstance(prm.type, T.StructType) else ''}"
                                                   f"p_{prm.slot}", prm.type))
                    self.bound[low] = copy
                else:
                    self.bound[low] = self.pointee(f"p_{prm.slot}", prm.type)
            for var in scope.vars.values():
                if var.type is None:
                    continue
                if var.section == "VAR_TEMP":
                    self.temp_var(info, var)
                elif var.section == "RET":
                    self.bound[var.name.lower()] = "scl_ret"
                    self.emit(f"{ctype(var.type)} scl_ret;")
                    self.emit_all(self.temp_lines("scl_ret", var.type))
        ret_value = " scl_ret" if info.kind == "FUNCTION" and info.return_type is not T.VOID else ""
        self.ret_code = "".join(x + " " for x in exit_lines) + f"return{ret_value};"
        self.stmts(block.body)
        self.loc = (block.loc.path, end_line(block))
        self.emit(self.ret_code)
        self.indent = 0
        self.emit("}")
        self.scope = self.fb = None

    def emit_all(self, lines):
        for line in lines:
            self.emit(line)

    def pointee(self, name: str, t) -> str:
        """The C lvalue of a structured parameter passed as the pointer `name` (an array decays to it)."""
        return f"(*{name})" if isinstance(t, T.StructType) else name

    def copy_line(self, dst: str, src: str, t, src_type=None) -> str:
        """Copy a struct or array value; an anonymous STRUCT of the same layout is another C type."""
        if isinstance(t, T.StructType):
            if src_type is None or src_type is t:
                return f"{dst} = {src};"
            return f"memmove(&({dst}), &({src}), sizeof({ctype(t)}));"
        return f"memmove({dst}, {src}, sizeof({ctype(t.elem)}) * {t.size});"

    def temp_var(self, info: T.BlockInfo, var: Var):
        low = var.name.lower()
        t = var.type
        if not T.is_elementary(t) and info.pyname not in self.recursive and self.temps == "kept":
            self.bound[low] = f"g->T_{info.pyname}_{var.slot}"
            return
        name = f"v_{var.slot}"
        self.bound[low] = name
        self.emit(self.decl(t, name))
        self.emit_all(self.temp_lines(name, t))

    # ------------------------------------------------------------ statements
    def stmts(self, stmts):
        for s in stmts:
            self.stmt(s)

    def block(self, stmts):
        self.indent += 1
        self.stmts(stmts)
        self.indent -= 1

    def stmt(self, s: A.Stmt):
        self.at(s)
        if isinstance(s, A.Assign):
            self.assign(s)
        elif isinstance(s, A.CallStmt):
            self.call_stmt(s.call)
        elif isinstance(s, A.If):
            self.if_stmt(s)
        elif isinstance(s, A.Case):
            self.case_stmt(s)
        elif isinstance(s, A.For):
            self.for_stmt(s)
        elif isinstance(s, A.While):
            self.emit("for (;;) {")
            self.indent += 1
            cond = self.ex(s.cond)
            self.flush()
            self.emit(f"if (!({cond})) break;")
            self.loops.append("continue;")
            self.stmts(s.body)
            self.loops.pop()
            self.indent -= 1
            self.emit("}")
        elif isinstance(s, A.Repeat):
            label = self.new_tmp("until")
            self.emit("for (;;) {")
            self.indent += 1
            self.loops.append(f"goto {label};")
            self.stmts(s.body)
            self.loops.pop()
            self.at(s.cond)
            self.emit(f"{label}: ;")
            cond = self.ex(s.cond)
            self.flush()
            self.emit(f"if ({cond}) break;")
            self.indent -= 1
            self.emit("}")
        elif isinstance(s, A.Exit):
            self.emit("break;")
        elif isinstance(s, A.Continue):
            self.emit(self.loops[-1])
        elif isinstance(s, A.Return):
            self.emit(self.ret_code)
        elif isinstance(s, A.Region):
            self.stmts(s.body)

    def assign(self, s: A.Assign):
        t = s.target.ty
        if isinstance(s.target, A.Slice):
            base_t = s.target.base.ty
            width = {"X": 1, "B": 8, "W": 16, "D": 32}[s.target.kind]
            old = self.new_tmp()
            self.pre.append(f"{ctype(base_t)} {old} = {self.ex(s.target.base)};")
            v = self.new_tmp()
            self.pre.append(f"{ctype(s.value.ty)} {v} = {self.ex(s.value)};")
            base = self.ex(s.target.base)
            self.flush()
            self.emit(f"{base} = ({ctype(base_t)})scl_setbits({self.unsigned(old, base_t)}, "
                      f"{s.target.number * width}, {width}, (uint64_t){v}, {base_t.bits});")
            return
        if isinstance(t, T.ElemType):
            value = self.ex(s.value)
            if self.has_effects_target(s.target):
                v = self.new_tmp()
                self.pre.append(f"{ctype(t)} {v} = {value};")
                value = v
            target = self.ex(s.target)
            self.flush()
            self.emit(f"{target} = {value};")
        elif isinstance(t, T.ArrayType) and isinstance(t.elem, T.ElemType):
            value = self.ex(s.value)
            v = self.new_tmp()
            self.pre.append(f"{ctype(t.elem)} *{v} = {value};")
            target = self.ex(s.target)
            self.flush()
            self.emit(self.copy_line(target, v, t))
        else:
            target = self.ex(s.target)
            d = self.new_tmp()
            self.pre.append(f"{ctype(t)} *{d} = {self.addr(target, t)};")
            value = self.ex(s.value)
            self.flush()
            self.emit(self.copy_line(f"*{d}" if isinstance(t, T.StructType) else d, value, t, s.value.ty))

    def addr(self, code: str, t) -> str:
        return f"&{code}" if isinstance(t, T.StructType) else code

    def has_effects_target(self, e: A.Expr) -> bool:
        return any(isinstance(x, A.Index) and any(ix.const is None for ix in x.indices) or
                   isinstance(x, A.Call) for x in walk_expr(e))

    def if_stmt(self, s: A.If):
        depth = 0
        first = True
        for cond, body in s.branches:
            if not first:
                self.at(cond)
                self.emit("} else {")
                self.indent += 1
                depth += 1
            code = self.ex(cond)
            self.flush()
            self.emit(f"if ({code}) {{")
            self.block(body)
            first = False
        if s.orelse:
            self.emit("} else {")
            self.block(s.orelse)
        self.emit("}")
        for _ in range(depth):
            self.indent -= 1
            self.emit("}")

    def case_stmt(self, s: A.Case):
        sel = self.ex(s.selector)
        tmp = self.new_tmp("c")
        self.flush()
        self.emit(f"{{ {ctype(s.selector.ty)} {tmp} = {sel};")
        keyword = "if"
        for labels, body in s.branches:
            tests = []
            for label in labels:
                lo = label.low.const
                hi = label.high.const if label.high is not None else lo
                if lo == hi:
                    tests.append(f"{tmp} == {c_value(lo, s.selector.ty)}")
                else:
                    tests.append(f"({c_value(lo, s.selector.ty)} <= {tmp} && {tmp} <= {c_value(hi, s.selector.ty)})")
            self.emit(f"{keyword} ({' || '.join(tests)}) {{")
            keyword = "} else if"
            self.block(body)
        if s.orelse:
            if keyword == "if":
                self.emit("{")
            else:
                self.emit("} else {")
            self.block(s.orelse)
            self.emit("}")
        elif keyword != "if":
            self.emit("}")
        self.emit("}")

    def for_stmt(self, s: A.For):
        assert isinstance(s.var, A.Name)  # the checker refused any other FOR variable
        var_name = s.var.name.lower()
        t = s.var.ty
        counter = self.ex(s.var)
        start = self.ex(s.start)
        st = self.new_tmp("s")
        self.pre.append(f"{ctype(t)} {st} = {start};")
        end = self.ex(s.end)
        step_c = s.step.const if s.step is not None else 1
        assigned = var_name in written_roots(s.body)
        w = "__int128" if t.bits == 64 else "int64_t"
        if not assigned and step_c not in (None, 0):
            e = self.new_tmp("e")
            i = self.new_tmp("i")
            self.pre.append(f"{w} {e} = {end};")
            self.flush()
            cmp = "<=" if step_c > 0 else ">="
            self.emit(f"for ({w} {i} = {st}; {i} {cmp} {e}; {i} += {int(step_c)}) {{")
            self.indent += 1
            self.emit(f"{counter} = ({ctype(t)}){i};")
            self.loops.append("continue;")
            self.stmts(s.body)
            self.loops.pop()
            self.indent -= 1
            self.emit("}")
            return
        e, stp = self.new_tmp("e"), self.new_tmp("st")
        self.pre.append(f"{counter} = {st};")
        self.pre.append(f"{ctype(t)} {e} = {end};")
        step = self.ex(s.step) if s.step is not None else "1"
        self.pre.append(f"{ctype(t)} {stp} = {step};")
        self.flush()
        if step_c is None:
            self.emit(f"if ({stp} == 0) scl_fail(g, {ERR_STEP}, {self.file}, {self.line}, 0, 0, 0);")
            cond = f"({stp} > 0 ? {counter} <= {e} : {counter} >= {e})"
        elif step_c == 0:
            self.emit(f"scl_fail(g, {ERR_STEP}, {self.file}, {self.line}, 0, 0, 0);")
            cond = "0"
        else:
            cond = f"{counter} {'<=' if step_c > 0 else '>='} {e}"
        incr = f"{counter} = ({ctype(t)})((uint64_t){counter} + (uint64_t){stp})"
        self.emit(f"for (; {cond}; {incr}) {{")
        self.loops.append("continue;")
        self.block(s.body)
        self.loops.pop()
        self.emit("}")

    # ------------------------------------------------------------ calls
    def call_stmt(self, c: A.Call):
        target: CallTarget = c.target
        if target.kind == "fb":
            self.fb_call(c)
            return
        code = self.fc_call(c, statement=True)
        self.flush()
        if code:
            self.emit(f"{code};")

    def fb_call(self, c: A.Call):
        target: CallTarget = c.target
        info: T.BlockInfo = target.info
        inst = self.new_tmp("in")
        assert info.instance is not None  # every FB has its instance type
        self.pre.append(f"{info.instance.pyclass} *{inst} = &{self.ex(target.instance)};")
        after = []
        for prm in info.params:
            a = target.args.get(prm.name.lower())
            if a is None:
                continue
            field = f"{inst}->{prm.slot}"
            if prm.section == "VAR_INPUT":
                value = self.ex(a.value)
                if T.is_elementary(prm.type):
                    self.pre.append(f"{field} = {value};")
                else:
                    self.pre.append(self.copy_line(field, value, prm.type, a.value.ty))
            elif prm.section == "VAR_IN_OUT":
                value = self.ex(a.value)
                if T.is_elementary(prm.type):
                    self.pre.append(f"{field} = {value};")
                    after.append((a.value, field, prm.type, "value"))
                else:
                    self.pre.append(f"{field} = ({ctype(prm.type)} *){self.addr(value, prm.type)};")
            else:
                after.append((a.value, field, prm.type, "out"))
        self.flush()
        self.emit(f"{info.pyname}(g, {inst});")
        for value, field, ptype, kind in after:
            if T.is_elementary(ptype):
                converted = field if kind == "value" else self.convert_code(field, ptype, value.ty)
                v = self.new_tmp()
                self.pre.append(f"{ctype(value.ty)} {v} = {converted};")
                target_code = self.ex(value)
                self.flush()
                self.emit(f"{target_code} = {v};")
            else:
                target_code = self.ex(value)
                self.flush()
                self.emit(self.copy_line(target_code, field, value.ty, ptype))

    def fc_call(self, c: A.Call, statement: bool) -> str:
        """An FC call: arguments bound in the Python backend's order (inputs and structured parameters in
        declaration order, then elementary in-outs); with elementary outputs or in-outs the call becomes
        statements before the expression (as there), the outputs assigned after it."""
        target: CallTarget = c.target
        info: T.BlockInfo = target.info
        params = info.params
        ordered = [p for p in params if p.section == "VAR_INPUT" or not T.is_elementary(p.type)] + \
                  [p for p in params if p.section == "VAR_IN_OUT" and T.is_elementary(p.type)]
        binds, names = [], {}
        for prm in ordered:
            a = target.args[prm.name.lower()]
            v = names[prm.name.lower()] = self.new_tmp("a")
            code = self.ex(a.value)
            if T.is_elementary(prm.type):
                binds.append(f"{ctype(prm.type)} {v} = {code};")
            else:
                binds.append(f"{ctype(prm.type)} *{v} = ({ctype(prm.type)} *){self.addr(code, prm.type)};")
        outs = [p for p in params if p.section in ("VAR_OUTPUT", "VAR_IN_OUT") and T.is_elementary(p.type)]
        for prm in outs:
            if prm.section == "VAR_OUTPUT":
                v = names[prm.name.lower()] = self.new_tmp("o")
                binds.append(f"{ctype(prm.type)} {v} = 0;")
        call_args = ["g"] + [f"&{names[p.name.lower()]}" if p in outs else names[p.name.lower()] for p in params]
        if info.pyname in SYSTEM_PYNAMES:   # a system instruction (runtime_c.PRELUDE) names the call's location
            call_args += [str(self.file), str(self.line)]
        call = f"{info.pyname}({', '.join(call_args)})"
        if not outs:
            return "({ " + " ".join(binds) + f" {call}; }})" if binds else call
        has_ret = info.return_type is not T.VOID
        r = self.new_tmp("r")
        self.pre.extend(binds)
        self.pre.append(f"{ctype(info.return_type)} {r} = {call};" if has_ret else f"{call};")
        direct, converted = [], []
        for prm in outs:
            a = target.args[prm.name.lower()]
            v = names[prm.name.lower()]
            if _same_python_value(prm.type, a.value.ty):
                direct.append((a.value, v))
            else:
                converted.append((a.value, self.convert_code(v, prm.type, a.value.ty)))
        for value, code in direct + converted:   # Python assigns the plain targets first, then converts
            self.pre.append(f"{self.ex(value)} = {code};")
        return "" if statement else (r if has_ret else "")

    # ------------------------------------------------------------ expressions
    def ex(self, e: A.Expr) -> str:
        if isinstance(e.ty, T.ElemType) and e.ty.kind == "string" or _uses_string(e.ty):
            self.error(e.loc, "data type String is not supported by the C backend")
            return "0"
        if e.const is not None and not isinstance(e, A.Call):
            if not isinstance(e.ty, T.ElemType):
                return self.constant_array(e)
            return c_value(e.const, e.ty if e.ty.bits else (T.LREAL if e.ty.kind == "real" else T.LINT))
        return getattr(self, "x_" + type(e).__name__)(e)

    def constant_array(self, e: A.Expr) -> str:
        """A structured constant (VAR CONSTANT array of elementary values) as a static const C array."""
        t = e.ty
        if not (isinstance(t, T.ArrayType) and isinstance(t.elem, T.ElemType)):
            self.error(e.loc, f"a constant of type {t} is not supported by the C backend")
            return "0"
        values = list(e.const) + [T.default_value(t.elem)] * (t.size - len(e.const))
        name = f"scl_K{len(self.constants)}"
        self.constants.append(f"static const {ctype(t.elem)} {name}[{t.size}] = "
                              f"{{{', '.join(c_value(v, t.elem) for v in values)}}};")
        return f"(({ctype(t.elem)} *){name})"

    def effects(self, e: A.Expr) -> bool:
        """Whether evaluating `e` may raise or change state (then operands before it are evaluated first)."""
        return any(isinstance(x, A.Call) and x.target is not None and x.target.kind == "fc" or
                   isinstance(x, A.Index) and any(ix.const is None for ix in x.indices) for x in walk_expr(e))

    def x_Literal(self, e):
        return c_value(e.value, e.ty)

    def x_Name(self, e: A.Name):
        sym = e.sym
        if isinstance(sym, tuple):
            if sym[0] == "db":
                return f"g->{sym[1].pyname}"
            raise AssertionError(sym)
        low = sym.name.lower()
        if low in self.bound:
            return self.bound[low]
        if sym.section == "VAR_IN_OUT" and not T.is_elementary(sym.type):
            return f"(*s->{sym.slot})" if isinstance(sym.type, T.StructType) else f"s->{sym.slot}"
        return f"s->{sym.slot}"

    def x_Member(self, e: A.Member):
        base = self.ex(e.base)
        owner = e.base.ty
        f = owner.field(e.name)
        if owner.fb is not None and f.section == "VAR_IN_OUT" and not T.is_elementary(f.type):
            return f"(*{base}.{f.slot})" if isinstance(f.type, T.StructType) else f"{base}.{f.slot}"
        return f"{base}.{f.slot}"

    def index_check(self, ix: A.Expr, lo: int, hi: int, multi: bool) -> str:
        code = self.ex(ix)
        unsigned = ix.ty.bits == 64 and not ix.ty.signed
        fn = ("scl_ixn" if multi else "scl_ix1") + ("u" if unsigned else "")
        cast = "uint64_t" if unsigned else "int64_t"
        return f"{fn}(g, ({cast})({code}), {lo}, {hi}, {self.file}, {self.line})"

    def x_Index(self, e: A.Index):
        base = self.ex(e.base)
        at: T.ArrayType = e.base.ty
        if len(at.dims) == 1:
            (lo, hi), = at.dims
            ix = e.indices[0]
            if ix.const is not None:
                return f"{base}[{ix.const - lo}]"
            return f"{base}[{self.index_check(ix, lo, hi, False)}]"
        binds, parts, offset = [], [], 0
        for ix, (lo, hi), stride in zip(e.indices, at.dims, at.strides):
            if ix.const is not None:
                offset += (ix.const - lo) * stride
                continue
            k = self.new_tmp("k")
            binds.append(f"int64_t {k} = {self.index_check(ix, lo, hi, True)};")
            parts.append(k if stride == 1 else f"{k} * {stride}")
        parts.append(str(offset))
        if not binds:
            return f"{base}[{' + '.join(parts)}]"
        return f"{base}[({{ {' '.join(binds)} {' + '.join(parts)}; }})]"

    def unsigned(self, code: str, t) -> str:
        """`code` of integer type `t` as the uint64_t of its bits (two's complement, zero-extended)."""
        if t.kind == "bool":
            return f"(uint64_t)({code})"
        return f"(uint64_t)(uint{t.bits}_t)({code})"

    def x_Slice(self, e: A.Slice):
        width = {"X": 1, "B": 8, "W": 16, "D": 32}[e.kind]
        base = self.unsigned(self.ex(e.base), e.base.ty)
        shift = e.number * width
        if width == 1:
            return f"((_Bool)(({base} >> {shift}) & 1))"
        return f"(({ctype(e.ty)})(({base} >> {shift}) & {(1 << width) - 1}ULL))"

    def x_Convert(self, e: A.Convert):
        return self.convert_code(self.ex(e.operand), e.operand.ty, e.ty)

    def convert_code(self, code: str, src, dst) -> str:
        if not (isinstance(src, T.ElemType) and isinstance(dst, T.ElemType)) or src == dst:
            return code
        if dst.kind == "real":
            if src.kind == "real":
                return code if dst.bits >= src.bits else f"((float)({code}))"
            # an integer becomes a double first (Python's float(int)), REAL then rounds that double
            return f"((double)({code}))" if dst.bits == 64 else f"((float)(double)({code}))"
        if dst.kind in ("int", "bits") and src.kind in ("int", "bits", "bool"):
            return f"(({ctype(dst)})({code}))"
        if dst.kind == "time" and src.kind == "time" and dst.bits != src.bits:
            if dst.bits == 64:
                return f"((int64_t)((uint64_t)(int64_t)({code}) * 1000000ULL))"
            return f"((int32_t)scl_idiv_s((int64_t)({code}), 1000000))"
        return f"(({ctype(dst)})({code}))"

    def seq2(self, e: A.Binary, ta, tb, make) -> str:
        """`make(a, b)` with `a` evaluated before `b` when either may have effects (C leaves the order open)."""
        a, b = self.ex(e.left), self.ex(e.right)
        if (self.effects(e.left) or self.effects(e.right)) and not _is_constant_code(e.left) \
                and not _is_constant_code(e.right):
            x, y = self.new_tmp("l"), self.new_tmp("r")
            return f"({{ {ta} {x} = {a}; {tb} {y} = {b}; {make(x, y)}; }})"
        return make(a, b)

    def real_division(self, e: A.Binary, ta, tb) -> str:
        """A / B in the Python backend's order. Its `(a / b if b else _fdiv0(a, b))` tests a divisor that is a
        plain name or member path before `a` and reads it again after `a` (so a dividend that changes it
        divides by the new value; to zero: a ZeroDivisionError); any other divisor is evaluated once, before
        `a` (a walrus temporary)."""
        a, b = self.ex(e.left), self.ex(e.right)
        if self.effects(e.left) and _python_simple(e.right):
            x, y0, y1 = self.new_tmp("l"), self.new_tmp("r"), self.new_tmp("r")
            fail = f"scl_fail(g, {ERR_ZERO_DIVISION}, {self.file}, {self.line}, 0, 0, 0)"
            return (f"({{ {tb} {y0} = {b}; {ta} {x} = {a}; {tb} {y1} = {b}; if ({y0} != 0 && {y1} == 0) {fail}; "
                    f"{y0} != 0 ? (double)({x}) / (double)({y1}) : scl_fdiv0((double)({x}), (double)({y1})); }})")
        if (self.effects(e.left) or self.effects(e.right)) and not _is_constant_code(e.right) \
                and not _is_constant_code(e.left):
            x, y = self.new_tmp("l"), self.new_tmp("r")
            return f"({{ {tb} {y} = {b}; {ta} {x} = {a}; scl_fdiv((double)({x}), (double)({y})); }})"
        return f"scl_fdiv((double)({a}), (double)({b}))"

    def x_Unary(self, e: A.Unary):
        code = self.ex(e.operand)
        t = e.ty
        if e.op == "-":
            if T.is_real(t):
                return f"(-({code}))"
            return f"(({ctype(t)})((uint64_t)0 - (uint64_t)({code})))"
        if t == T.BOOL:
            return f"(!({code}))"
        return f"(({ctype(t)})~({code}))"

    def x_Binary(self, e: A.Binary):
        op, t = e.op, e.ty
        lt, rt = e.left.ty, e.right.ty
        cl, cr = ctype(lt), ctype(rt)
        if op in ("=", "<>", "<", "<=", ">", ">="):
            cop = {"=": "==", "<>": "!="}.get(op, op)
            return self.seq2(e, cl, cr, lambda a, b: f"((_Bool)({a} {cop} {b}))")
        if op in ("AND", "OR", "XOR"):
            if t == T.BOOL:
                if op != "XOR" and not self.effects(e.right):
                    cop = "&&" if op == "AND" else "||"
                    return f"((_Bool)({self.ex(e.left)} {cop} {self.ex(e.right)}))"
                cop = {"AND": "&", "OR": "|", "XOR": "^"}[op]
                return self.seq2(e, cl, cr, lambda a, b: f"((_Bool)({a} {cop} {b}))")
            cop = {"AND": "&", "OR": "|", "XOR": "^"}[op]
            return self.seq2(e, cl, cr, lambda a, b: f"(({ctype(t)})({a} {cop} {b}))")
        if op == "**":
            if t == T.REAL:
                return self.seq2(e, cl, cr, lambda a, b: f"((float)scl_pow((double)({a}), (double)({b})))")
            return self.seq2(e, cl, cr, lambda a, b: f"scl_pow((double)({a}), (double)({b}))")
        if T.is_real(t):
            if op == "/":
                if e.right.const is not None and e.right.const != 0:
                    def make(a, b):
                        return f"((double)({a}) / (double)({b}))"
                else:
                    code = self.real_division(e, cl, cr)
                    return f"((float){code})" if t == T.REAL else code
            else:
                def make(a, b):
                    return f"((double)({a}) {op} (double)({b}))"
            if t == T.REAL:
                return self.seq2(e, cl, cr, lambda a, b: f"((float){make(a, b)})")
            return self.seq2(e, cl, cr, make)
        ct = ctype(t)
        if op in ("/", "MOD"):
            narrow = lt.bits <= 32 and rt.bits <= 32 or (lt.signed and rt.signed)
            if narrow:
                fn = "scl_idiv_s" if op == "/" else "scl_imod_s"
                return self.seq2(e, cl, cr, lambda a, b: f"(({ct}){fn}((int64_t)({a}), (int64_t)({b})))")
            fn = "scl_idiv_w" if op == "/" else "scl_imod_w"
            return self.seq2(e, cl, cr, lambda a, b: f"(({ct}){fn}((__int128)({a}), (__int128)({b})))")
        return self.seq2(e, cl, cr, lambda a, b: f"(({ct})((uint64_t)({a}) {op} (uint64_t)({b})))")

    def x_Call(self, e: A.Call):
        target: CallTarget = e.target
        if target.kind == "fc":
            return self.fc_call(e, statement=False)
        if target.kind == "builtin":
            if e.const is not None:
                return c_value(e.const, e.ty)
            return self.builtin_code(target.info, target, e.ty)
        raise AssertionError("FB call in an expression")

    # ------------------------------------------------------------ built-ins
    def args_bound(self, exprs: list[A.Expr]) -> tuple[list[str], list[str]]:
        """The argument codes, bound to temporaries in order when more than one may have effects."""
        codes = [self.ex(a) for a in exprs]
        if not any(self.effects(a) for a in exprs) or len(exprs) == 1:
            return [], codes
        binds, names = [], []
        for a, code in zip(exprs, codes):
            v = self.new_tmp("b")
            binds.append(f"{ctype(a.ty)} {v} = {code};")
            names.append(v)
        return binds, names

    def builtin_code(self, name: str, target: CallTarget, ty) -> str:
        exprs = target.args
        if name == "SEL":
            g, a, b = (self.ex(x) for x in exprs)
            return f"(({ctype(ty)})(({g}) ? ({b}) : ({a})))"
        binds, args = self.args_bound(exprs)
        code = self.builtin_value(name, target, args, ty, exprs)
        if binds:
            return f"({{ {' '.join(binds)} {code}; }})"
        return code

    def builtin_value(self, name, target, args, ty, exprs) -> str:
        x = args[0] if args else ""
        ct = ctype(ty)
        if name in B.MATH1:
            code = f"scl_{name.lower()}((double)({x}))"
            return f"((float){code})" if ty == T.REAL else code
        if name == "ABS":
            if T.is_real(ty):
                return f"(({ct})fabs({x}))"
            return f"({{ {ct} _v = {x}; ({ct})(_v < 0 ? (uint64_t)0 - (uint64_t)_v : (uint64_t)_v); }})"
        if name == "SQR":
            if T.is_real(ty):
                return f"({{ double _v = (double)({x}); ({ct})(_v * _v); }})"
            return f"({{ uint64_t _v = (uint64_t)({x}); ({ct})(_v * _v); }})"
        if name in ("MIN", "MAX"):
            cmp = "<" if name == "MIN" else ">"
            v = self.new_tmp("m")
            parts = [f"{ct} {v} = {args[0]};"]
            for _i, a in enumerate(args[1:]):
                w = self.new_tmp("m")
                parts.append(f"{ct} {w} = {a}; if ({w} {cmp} {v}) {v} = {w};")
            return f"({{ {' '.join(parts)} {v}; }})"
        if name == "LIMIT":
            mn, v, mx = (self.new_tmp("lim") for _ in range(3))
            return (f"({{ {ct} {mn} = {args[0]}; {ct} {v} = {args[1]}; {ct} {mx} = {args[2]}; "
                    f"{v} < {mn} ? {mn} : ({v} > {mx} ? {mx} : {v}); }})")
        if name in B.SHIFTS:
            signed = ty.signed and ty.kind != "bits"
            n = f"(__int128)({args[1]})"
            u = self.unsigned(x, ty)
            if name == "SHL":
                return f"(({ct})scl_shl({u}, {n}, {ty.bits}))"
            if name == "SHR":
                if signed:
                    return f"(({ct})scl_shr_s((int64_t)({x}), {n}, {ty.bits}))"
                return f"(({ct})scl_shr_u({u}, {n}, {ty.bits}))"
            return f"(({ct})scl_{name.lower()}({u}, {n}, {ty.bits}))"
        if B.conversion(name) is not None:
            src, dst = target.extra
            if dst.kind == "bool":
                return f"((_Bool)(({x}) != 0))"
            if src.kind == "real" and dst.kind in ("int", "bits", "time"):
                return f"(({ct})scl_to_int((double)({x}), 0))"
            if dst.kind in ("int", "bits", "time") and src.kind in ("int", "bits", "time") \
                    and not (dst.kind == "time" and src.kind == "time"):
                return f"(({ct})({x}))"
            return self.convert_code(x, src, dst)
        mode, rt = target.extra
        m = {"ROUND": 0, "TRUNC": 1, "CEIL": 2, "FLOOR": 3}[mode]
        if rt.kind == "real":
            code = f"scl_to_real_integral((double)({x}), {m})"
            return f"((float){code})" if rt == T.REAL else code
        return f"(({ct})scl_to_int((double)({x}), {m}))"


def _same_python_value(src, dst) -> bool:
    """Whether the Python backend assigns a value of type `src` to a `dst` target without a conversion."""
    if src == dst:
        return True
    if src.kind == "real" and dst.kind == "real":
        return dst.bits >= src.bits
    if src.kind in ("int", "bits") and dst.kind in ("int", "bits"):
        return src.kind == dst.kind == "bits" or bool(src.bits) and src.min >= dst.min and src.max <= dst.max
    return False


def _python_simple(e: A.Expr) -> bool:
    """Whether the Python backend writes `e` as a plain name or attribute chain (no call, index, conversion)."""
    while isinstance(e, A.Convert) and T.is_real(e.ty) and T.is_real(e.operand.ty) and e.ty.bits >= e.operand.ty.bits:
        e = e.operand
    while isinstance(e, A.Member):
        e = e.base
    return isinstance(e, A.Name) and e.const is None and not isinstance(e.sym, tuple) or \
        isinstance(e, A.Name) and isinstance(e.sym, tuple) and e.sym[0] == "db"


def _is_constant_code(e: A.Expr) -> bool:
    return e.const is not None and not isinstance(e, A.Call)


def generate_c(program: CheckedProgram, temps: str):
    """(C source, cdef, C line -> SCL location, file table), or raises the located CBackendErrors."""
    gen = CGen(program, temps)
    result = gen.source()
    if result is None:
        texts = {f.path: f.text for f in program.files}
        errors = []
        for loc, message in gen.errors:
            lines = texts.get(loc.path, "").splitlines()
            src = lines[loc.line - 1] if 0 < loc.line <= len(lines) else None
            errors.append(CBackendError(message, loc.path, loc.line, loc.column, src))
        return None, errors
    return result, []
