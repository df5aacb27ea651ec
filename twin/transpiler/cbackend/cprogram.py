"""The C backend's Program: the API of twin.transpiler.Program (call, function, instance, new, db) over the
compiled module; FB instances, UDT values and data blocks are C structs seen through the same views."""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .. import types as T
from ..errors import SclError, SclRuntimeError, combine
from ..program import _TRANSPILER, ProgramLookups, analyse, cache_dir, collect_files
from ..values import ArrayView, StructView, ValueError_, Values
from . import build
from .cgen import ctype, generate_c
from .runtime_c import ERR_CLOCK, ERR_INDEX_ABOVE, ERR_RECURSION, ERR_STEP, ERR_ZERO_DIVISION

_PACKAGE_DIR = Path(__file__).parent
_SOURCES = hashlib.sha256(b"".join(p.read_bytes() for p in sorted(_PACKAGE_DIR.glob("*.py")))).hexdigest()
_MEMORY: dict[str, tuple] = {}
_MESSAGES = {ERR_INDEX_ABOVE: "array index out of bounds", ERR_STEP: "FOR loop with step 0 never terminates",
             ERR_RECURSION: "recursion too deep",
             ERR_ZERO_DIVISION: "internal error in generated code: ZeroDivisionError: float division by zero"}


@dataclass
class CompiledC:
    source: str        # the C translation unit
    files: list        # file id -> SCL path (run-time error locations)
    blocks: dict
    udts: dict
    dbs: dict
    constants: dict


def _digest(files: list[Path], temps: str) -> str:
    key = hashlib.sha256(_TRANSPILER.encode() + _SOURCES.encode())
    key.update(b"c\0" + temps.encode() + b"\0" + " ".join(build.FLAGS).encode() + b"\0")
    key.update(build.compiler_version().encode() + b"\0" + " ".join(build.compiler_command()).encode() + b"\0")
    for f in files:
        key.update(str(f).encode() + b"\0")
        key.update(f.read_bytes())
        key.update(b"\0")
    return key.hexdigest()[:32]


@functools.lru_cache(maxsize=1)
def _private_dir() -> Path:
    """With the cache off (RUCKIG_SCL_CACHE=off) modules are built into a directory of this process."""
    return Path(tempfile.mkdtemp(prefix="ruckig-scl-c-"))


def compile_c(*paths, temps: str = "reset"):
    """(CompiledC, ffi, lib) of `paths`, from the cache or built; raises SclError (CBackendUnavailable without one)."""
    files = collect_files(paths)
    digest = _digest(files, temps)
    if digest in _MEMORY:
        return _MEMORY[digest]
    directory = cache_dir() or _private_dir()
    meta = directory / f"{digest}.cmeta.pickle"
    so = build.module_path(directory, digest)
    compiled = None
    if meta.exists() and so.exists():
        try:
            with open(meta, "rb") as fh:
                compiled = pickle.load(fh)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
            compiled = None
    if not isinstance(compiled, CompiledC):
        program, errors = analyse(files)
        if errors:
            raise combine(errors)
        try:
            result, errors = generate_c(program, temps)
        except RecursionError:
            raise SclError("the program is nested too deeply to translate (split long expressions)") from None
        if errors:
            raise combine(errors)
        source, cdef, locs, table = result
        build.build(directory, digest, source, cdef, locs)
        compiled = CompiledC(source, table, program.blocks, program.udts, program.dbs, program.constants)
        tmp = directory / f".{meta.name}.{os.getpid()}"
        tmp.write_bytes(pickle.dumps(compiled, protocol=pickle.HIGHEST_PROTOCOL))
        os.replace(tmp, meta)
    ffi, lib = build.load(so)
    _MEMORY[digest] = (compiled, ffi, lib)
    return _MEMORY[digest]


class CValues(Values):
    """Values of a C program: structs and arrays are cdata allocated here (views keep their owner alive)."""

    def __init__(self, ffi, lib):
        super().__init__({})
        self.ffi, self.lib = ffi, lib

    def default(self, t):
        ffi = self.ffi
        if isinstance(t, T.ElemType):
            return T.default_value(t)
        if isinstance(t, T.StructType):
            obj = ffi.new(f"{t.pyclass} *")
            getattr(self.lib, f"scl_init_{t.pyclass}")(obj)
            return obj
        arr = ffi.new(f"{ctype(t.elem)}[{t.size}]")
        if isinstance(t.elem, T.StructType):
            init = getattr(self.lib, f"scl_init_{t.elem.pyclass}")
            for i in range(t.size):
                init(arr + i)
        return arr

    def pointer(self, obj):
        return obj if self.ffi.typeof(obj).kind == "pointer" else self.ffi.addressof(obj)

    def fill_struct(self, obj, t: T.StructType, value, what: str):
        if isinstance(value, StructView):
            value = value._obj
        ffi = self.ffi
        if isinstance(value, ffi.CData) and t.fb is None and ffi.typeof(value) in (
                ffi.typeof(t.pyclass), ffi.typeof(f"{t.pyclass} *")):
            ffi.memmove(self.pointer(obj), self.pointer(value), ffi.sizeof(t.pyclass))
            return
        super().fill_struct(obj, t, value, what)

    def view(self, value, t, owner=None):
        if isinstance(t, T.StructType):
            return CStructView(self, value, t, owner if owner is not None else value)
        if isinstance(t, T.ArrayType):
            return CArrayView(self, value, t, owner=owner if owner is not None else value)
        return value


class CStructView(StructView):
    """A StructView over C memory; `_owner` keeps the allocation alive while the view (or a part) lives."""

    __slots__ = ("_owner",)

    def __init__(self, values, obj, t, owner):
        super().__init__(values, obj, t)
        object.__setattr__(self, "_owner", owner)

    def __getattr__(self, name: str):
        f = self._field(name)
        return self._values.view(getattr(self._obj, f.slot), f.type, self._owner)


class CArrayView(ArrayView):
    __slots__ = ("_owner",)
    _values: CValues

    def __init__(self, values, lst, t, offset=0, dim=0, owner=None):
        super().__init__(values, lst, t, offset, dim)
        self._owner = owner

    def __getitem__(self, key):
        flat, dim = self._flat(key)
        if dim < len(self._type.dims):
            return CArrayView(self._values, self._list, self._type, flat, dim, self._owner)
        return self._values.view(self._list[flat], self._type.elem, self._owner)


class CProgram(ProgramLookups):
    """A loaded SCL program on the C backend (see twin.transpiler.Program)."""

    backend = "c"

    def __init__(self, compiled: CompiledC, ffi, lib):
        self._c, self._ffi, self._lib = compiled, ffi, lib
        self._g = ffi.new("scl_G *")
        lib.scl_init_globals(self._g)
        self._values = CValues(ffi, lib)
        self._clock, self._clock_error = None, ""
        self.unpack = ffi.unpack   # unpack(array, n): the first n elements of a raw C array as a list (a copy)

    def copier(self, targets: list, sources: list, n: int):
        """A callable without arguments copying the first `n` elements of each raw C array of `sources` into
        the one of `targets` (arrays of one element type): one C call when both lists are equally spaced in
        memory (adjacent members of a struct), else one memmove per array."""
        ffi = self._ffi
        size = n * ffi.sizeof(ffi.typeof(sources[0]).item)
        address = [int(ffi.cast("uintptr_t", a)) for a in (*targets, *sources)]
        k = len(targets)
        strides = {b - a for a, b in zip(address[:k - 1], address[1:k])} | \
            {b - a for a, b in zip(address[k:-1], address[k + 1:])}
        if len(strides) <= 1 and len(sources) == k:
            stride = strides.pop() if strides else 0
            blocks = ffi.new("scl_copy *", [ffi.cast("char *", targets[0]), ffi.cast("char *", sources[0]), size, k, stride])
            return functools.partial(self._lib.scl_copy_strided, blocks)
        pairs = list(zip(targets, sources))

        def copy() -> None:
            for target, source in pairs:
                ffi.memmove(target, source, size)
        return copy

    def set_runtime_clock(self, clock) -> None:
        """The counter [s] the RUNTIME instruction reads: a callable without arguments (default the host's
        monotonic clock, as time.perf_counter). An exception in it is the located run-time error of the RUNTIME call
        that the Python backend raises."""
        def failed(exc_type, exc, tb) -> float:
            self._clock_error = f"{exc_type.__name__}: {exc}"
            self._g.clock_failed = 1
            return 0.0

        self._clock = self._ffi.callback("double(void)", clock, onerror=failed)  # alive as long as the program
        self._g.clock = self._clock

    def runtime_error(self, code: int) -> SclRuntimeError:
        g = self._g
        if code == ERR_CLOCK:
            message = f"internal error in generated code: {self._clock_error}"   # as the Python backend says
        else:
            message = _MESSAGES.get(code) or f"array index {g.err_index} out of bounds [{g.err_lo}..{g.err_hi}]"
        err = SclRuntimeError(message, self._c.files[g.err_file], g.err_line, 0)
        err.source_line = None
        return err

    def _entry_args(self, info: T.BlockInfo, given: dict):
        """The pointer array of FC `info`'s entry from values by lower-case name: (args, structured objects,
        cells of the elementary parameters, the RET_VAL cell or None); the cdata must outlive the call."""
        ffi, values = self._ffi, self._values
        pointers, objects, cells = [], {}, {}
        for p in info.params:
            low = p.name.lower()
            if T.is_elementary(p.type):
                cell = cells[p.name] = ffi.new(f"{ctype(p.type)} *")
                if low in given and p.section != "VAR_OUTPUT":
                    cell[0] = values.internal(given[low][1], p.type, p.name)
                pointers.append(cell)
            else:
                obj = values.internal(given[low][1], p.type, p.name) if low in given else values.default(p.type)
                objects[p.name] = obj
                pointers.append(values.pointer(obj))
        ret = None if info.return_type is T.VOID else ffi.new(f"{ctype(info.return_type)} *")
        if ret is not None:
            pointers.append(ret)
        return ffi.new("void *[]", [ffi.cast("void *", x) for x in pointers]), objects, cells, ret

    def call(self, name: str, **kwargs) -> dict:
        """Call FC `name` with inputs/in-outs by name; returns RET_VAL and every output and in-out by name."""
        info = self._block(name, "FUNCTION")
        given = {k.lower(): (k, v) for k, v in kwargs.items()}
        for _low, (k, _) in given.items():
            p = info.param(k)
            if p is None or p.section == "VAR_OUTPUT" and T.is_elementary(p.type):
                raise ValueError_(f'function "{info.name}" has no input or in-out "{k}"')
        args, objects, cells, ret = self._entry_args(info, given)
        code = getattr(self._lib, f"scl_call_{info.pyname}")(self._g, args)
        if code:
            raise self.runtime_error(code)
        out = {"RET_VAL": None if ret is None else ret[0]}
        for p in info.params:
            if p.section != "VAR_INPUT" and T.is_elementary(p.type):
                out[p.name] = cells[p.name][0]
        for p in info.params:
            if p.section != "VAR_INPUT" and not T.is_elementary(p.type):
                out[p.name] = self._values.view(objects[p.name], p.type)
        return out

    def function(self, name: str):
        """The fast path of `call` (see twin.transpiler.Program.function): positional arguments are the inputs
        and the structured outputs and in-outs (their `raw` cdata, changed in place) in declaration order,
        then the elementary in-outs; returns RET_VAL, then the elementary outputs and in-outs."""
        info = self._block(name, "FUNCTION")
        ffi, g = self._ffi, self._g
        entry = getattr(self._lib, f"scl_call_{info.pyname}")
        first = [p.name for p in info.params if p.section == "VAR_INPUT" or not T.is_elementary(p.type)]
        in_outs = [p.name for p in info.params if p.section == "VAR_IN_OUT" and T.is_elementary(p.type)]
        slots = []   # per parameter: (name, cell type or None for a structured object)
        for p in info.params:
            slots.append((p.name, f"{ctype(p.type)} *" if T.is_elementary(p.type) else None))
        returned = [p.name for p in info.params if p.section != "VAR_INPUT" and T.is_elementary(p.type)]
        ret_type = None if info.return_type is T.VOID else f"{ctype(info.return_type)} *"
        pointer, cast = self._values.pointer, ffi.cast
        n = len(slots) + (ret_type is not None)

        def run(*positional):
            given = dict(zip(first + in_outs, positional))
            cells, pointers = {}, ffi.new("void *[]", n)
            for i, (name, cell_type) in enumerate(slots):
                if cell_type is None:
                    pointers[i] = cast("void *", pointer(given[name]))
                else:
                    cell = cells[name] = ffi.new(cell_type)
                    if name in given:
                        cell[0] = given[name]
                    pointers[i] = cell
            ret = ffi.new(ret_type) if ret_type else None
            if ret is not None:
                pointers[n - 1] = ret
            code = entry(g, pointers)
            if code:
                raise self.runtime_error(code)
            result = ([ret[0]] if ret is not None else []) + [cells[name][0] for name in returned]
            return None if not result else result[0] if len(result) == 1 else tuple(result)
        return run

    def instance(self, name: str) -> CInstance:
        """A fresh instance (instance DB with start values) of FB `name`."""
        info = self._block(name, "FUNCTION_BLOCK")
        return CInstance(self, self._values.default(info.instance), info)

    def new(self, type_name: str) -> StructView:
        st = self._c.udts.get(type_name.lower())
        if st is None:
            raise SclError(f'no data type "{type_name}" in the program')
        return self._values.view(self._values.default(st), st)

    def db(self, name: str):
        info = self._c.dbs.get(name.lower())
        if info is None:
            raise SclError(f'no data block "{name}" in the program')
        obj = self._ffi.addressof(self._g, info.pyname)
        if info.type.fb is not None:
            return CInstance(self, obj, info.type.fb, owner=self._g)
        return CStructView(self._values, obj, info.type, self._g)


class CInstance(CStructView):
    """An FB instance of a C program: `inst(x=1.0)` runs one call; `run`, `runner` as twin.transpiler.Instance."""

    __slots__ = ("_program", "_info", "_entry")

    def __init__(self, program: CProgram, obj, info: T.BlockInfo, owner=None):
        super().__init__(program._values, obj, info.instance, owner if owner is not None else obj)
        object.__setattr__(self, "_program", program)
        object.__setattr__(self, "_info", info)
        object.__setattr__(self, "_entry", getattr(program._lib, f"scl_run_{info.pyname}"))

    def __call__(self, **kwargs) -> CInstance:
        for k, v in kwargs.items():
            f = self._type.field(k)
            if f is None or f.section not in ("VAR_INPUT", "VAR_IN_OUT"):
                raise ValueError_(f'function block "{self._info.name}" has no input or in-out "{k}"')
            self._values.assign(self._obj, f, v, f.name)
        return CInstance.run(self)   # (a member named "run" wins over the method as an attribute)

    def run(self) -> CInstance:
        program = object.__getattribute__(self, "_program")
        code = object.__getattribute__(self, "_entry")(program._g, object.__getattribute__(self, "_obj"))
        if code:
            raise program.runtime_error(code)
        return self

    def runner(self):
        """A callable without arguments making one call with the inputs as they are (raises located errors)."""
        program = object.__getattribute__(self, "_program")
        entry, g, obj = object.__getattribute__(self, "_entry"), program._g, object.__getattribute__(self, "_obj")

        def run() -> None:
            code = entry(g, obj)
            if code:
                raise program.runtime_error(code)
        return run
