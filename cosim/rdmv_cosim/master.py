"""The co-simulation master: a plant FMU and a controller FMU coupled by names
(FMI 2.0 or FMI 3.0 co-simulation FMUs, each driven by its own `fmiVersion`).

Wiring (`connections`): every controller input whose name is a plant output is
fed from that output, every controller output whose name is a plant input
feeds that input. Nothing else is connected: an unconnected input keeps its
start value (or the value given as a parameter).

Master algorithms, at each communication point t_k (step h, t_{k+1} = t_k + h):

* Gauss-Seidel (default): read the plant's outputs y(t_k), set them on the
  controller, step the controller over [t_k, t_k+h], read its outputs u_k, set
  them on the plant, step the plant. The plant integrates over [t_k, t_k+h]
  with the input the controller computed from y(t_k): no delay.
* Jacobi: read the plant's outputs y(t_k) and the controller's outputs u(t_k)
  (what it computed in the previous step), set each on the other, step both.
  Every FMU steps on the values of the last communication point: the plant
  integrates u(t_k) = u_{k-1}, one step of delay.

Recording: row k holds t_k, every plant output read at t_k and every controller
output as exchanged at t_k (Gauss-Seidel: after the controller's step at t_k;
Jacobi: before it). The last row, at the end time, holds the plant's final
outputs and the controller's outputs as it holds them then (no further step).
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass, field

import numpy as np

from .fmu import CosimError, Description, Instance, access_type, base_type, convert
from .result import Result

MASTERS = ("gauss-seidel", "jacobi")


@dataclass(frozen=True)
class Connection:
    source: str  # "plant" or "controller"
    name: str    # the same name on both sides


def connections(plant: Description, ctrl: Description) -> list[Connection]:
    """The name-based wiring of a plant and a controller (see the module doc)."""
    p_out, p_in = set(plant.outputs), set(plant.inputs)
    conns = [Connection("plant", n) for n in ctrl.inputs if n in p_out]
    conns += [Connection("controller", n) for n in ctrl.outputs if n in p_in]
    for c in conns:
        a, b = plant.variable(c.name), ctrl.variable(c.name)
        if base_type(a) != base_type(b):
            raise CosimError(f"connection '{c.name}': plant {a.type} vs controller {b.type}")
        if plant.size(c.name) != ctrl.size(c.name):
            raise CosimError(f"connection '{c.name}': plant {plant.size(c.name)} values vs "
                             f"controller {ctrl.size(c.name)}")
        if base_type(a) == "String":
            raise CosimError(f"connection '{c.name}': String variables are not exchanged")
    if not any(c.source == "plant" for c in conns) or not any(c.source == "controller" for c in conns):
        raise CosimError(
            f"no closed loop between {plant.model_identifier} and {ctrl.model_identifier}: "
            f"plant outputs {plant.outputs} / controller inputs {ctrl.inputs}, "
            f"controller outputs {ctrl.outputs} / plant inputs {plant.inputs}")
    return conns


class _Group:
    """The variables of one type of a `_Port`: their value positions in the port's values
    (an FMI 3.0 array has as many as it has elements), value references, the ctypes buffer and
    its numpy view, the getter and setter (fmpy's), and for FMI 2.0 the library's own functions
    (`Instance.raw`: no fmpy wrapper per call; None when fmpy is to log the calls)."""

    __slots__ = ("type", "idx", "vrs", "n", "buf", "view", "get", "put", "gname", "pname",
                 "raw_get", "raw_put", "what")

    def __init__(self, inst: Instance, fmi: int, t: str, g: list[tuple[list[int], int]], ctype, name: str):
        f = inst.fmu
        self.type = t
        self.idx = _positions(np.array([i for ii, _ in g for i in ii], dtype=int))
        self.n = len(g)
        self.vrs = (ctypes.c_uint * self.n)(*[vr for _, vr in g])
        n_values = sum(len(ii) for ii, _ in g)
        self.buf = (ctype * n_values)()
        self.view = np.ctypeslib.as_array(self.buf)
        self.gname, self.pname = f"fmi{fmi}Get{name}", f"fmi{fmi}Set{name}"
        self.get, self.put = getattr(f, self.gname), getattr(f, self.pname)
        if fmi == 3:  # fmi3Get/Set*(instance, vrs, nvr, values, nValues)
            self.get = _with_count(self.get, n_values)
            self.put = _with_count(self.put, n_values)
            self.raw_get = self.raw_put = None
        else:
            self.raw_get, self.raw_put = inst.raw(self.gname), inst.raw(self.pname)
        self.what = f"get {t} outputs"


def _positions(idx):
    """idx as a slice when it is a run of consecutive positions (a view, not a gather)."""
    if len(idx) and list(idx) == list(range(idx[0], idx[0] + len(idx))):
        return slice(int(idx[0]), int(idx[0]) + len(idx))
    return idx


class _Port:
    """Fast typed get/set of a fixed list of variables of one instance: the
    value-reference and value buffers are made once, each exchange is one
    fmi2Get*/fmi2Set* (fmi3Get*/fmi3Set*) call per type. An FMI 3.0 array fills
    as many consecutive values as it has elements (`Description.elements`). The
    FMI 2.0 calls are made on the library's functions directly (not through
    fmpy's per-call wrapper), their status checked as `Instance.call` checks it."""

    _CTYPES = {2: {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int},
               3: {"Real": ctypes.c_double, "Integer": ctypes.c_int32, "Int64": ctypes.c_int64,
                   "Boolean": ctypes.c_bool}}
    _FUNCTIONS = {2: {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean"},
                  3: {"Real": "Float64", "Integer": "Int32", "Int64": "Int64", "Boolean": "Boolean"}}

    def __init__(self, inst: Instance, names: list[str]):
        self.inst = inst
        self.names = names
        fmi = inst.desc.fmi
        groups: dict[str, list[tuple[list[int], int]]] = {}
        pos = 0
        for n in names:
            v = inst.desc.variable(n)
            size = inst.desc.size(n)
            groups.setdefault(access_type(v, fmi), []).append((list(range(pos, pos + size)), v.valueReference))
            pos += size
        #: the number of values (columns): the elements of every variable
        self.size = pos
        if "String" in groups:
            raise CosimError(f"String variables cannot be exchanged or recorded: {names}")
        self.groups = [_Group(inst, fmi, t, g, self._CTYPES[fmi][t], self._FUNCTIONS[fmi][t])
                       for t, g in groups.items()]
        # the common case: one Real group of raw FMI 2.0 calls in the list's order (one call
        # and one copy per exchange)
        g0 = self.groups[0] if self.groups else None
        self.real_only = (len(self.groups) == 1 and g0.type == "Real" and g0.raw_get is not None
                          and isinstance(g0.idx, slice) and g0.idx == slice(0, self.size))

    def get(self) -> np.ndarray:
        inst = self.inst
        c = inst.fmu.component
        if self.real_only:
            g = self.groups[0]
            inst.check(g.gname, g.raw_get(c, g.vrs, g.n, g.buf), g.what)
            return g.view.copy()
        out = np.empty(self.size)
        for g in self.groups:
            if g.raw_get is not None:
                inst.check(g.gname, g.raw_get(c, g.vrs, g.n, g.buf), g.what)
            else:
                inst.call(g.what, g.get, c, g.vrs, g.n, g.buf)
            out[g.idx] = g.view
        return out

    def set(self, values: np.ndarray):
        inst = self.inst
        c = inst.fmu.component
        for g in self.groups:
            if self.real_only:
                g.view[:] = values
            elif g.type == "Real":
                g.view[:] = values[g.idx]
            elif g.type in ("Integer", "Int64"):
                g.view[:] = np.asarray(values[g.idx]).astype(int)
            elif inst.desc.fmi == 3:  # fmi3Boolean: C bool
                g.view[:] = np.asarray(values[g.idx]) != 0
            else:  # fmi2Boolean: fmi2True = 1
                g.view[:] = (np.asarray(values[g.idx]) != 0).astype(int)
            if g.raw_put is not None:
                inst.check(g.pname, g.raw_put(c, g.vrs, g.n, g.buf), "set inputs")
            else:
                inst.call("set inputs", g.put, c, g.vrs, g.n, g.buf)


def _with_count(fn, n_values: int):
    """An fmi3Get*/fmi3Set* called as its FMI 2.0 counterpart: nValues appended."""
    return lambda c, vrs, nvr, buf: fn(c, vrs, nvr, buf, n_values)


@dataclass
class Coupling:
    """A plant FMU and a controller FMU, wired by names. `run()` simulates."""

    plant_fmu: str
    controller_fmu: str
    #: folders where each FMU is already extracted (every run loads it from there), or None:
    #: each run extracts the FMU to a temporary folder of its own and removes it
    plant_unzipdir: str | None = None
    controller_unzipdir: str | None = None
    plant: Description = field(init=False)
    controller: Description = field(init=False)
    wiring: list[Connection] = field(init=False)

    def __post_init__(self):
        self.plant = Description(self.plant_fmu)
        self.controller = Description(self.controller_fmu)
        self.wiring = connections(self.plant, self.controller)

    def check_parameters(self, plant_params: dict, ctrl_params: dict):
        """Resolve and convert every parameter before anything is instantiated."""
        for desc, params in ((self.plant, plant_params), (self.controller, ctrl_params)):
            for name, value in params.items():
                v = desc.variable(name)
                if v.causality not in ("parameter", "input") or v.variability == "constant":
                    raise CosimError(
                        f"{desc.model_identifier}.{name} is a {v.variability} {v.causality}: "
                        "only parameters and input start values can be set")
                convert(v, value)

    def run(self, duration: float, step: float | None = None, *, start_time: float = 0.0,
            master: str = "gauss-seidel", plant_params: dict | None = None,
            ctrl_params: dict | None = None, progress: bool = False, meta: dict | None = None,
            on_step=None) -> Result:
        """Simulate [start_time, start_time + duration] and return the recording.

        Both FMUs are instantiated once and freed before returning, also when
        the run fails (the error is raised as CosimError)."""
        plant_params = dict(plant_params or {})
        ctrl_params = dict(ctrl_params or {})
        if master not in MASTERS:
            raise CosimError(f"master must be one of {MASTERS}, not {master!r}")
        if step is None:
            step = self.controller.default_step or self.plant.default_step
        if step is None or not step > 0:
            raise CosimError(f"communication step must be positive, got {step}")
        n = steps(duration, step)
        self.check_parameters(plant_params, ctrl_params)
        rec = Recording(self, n)

        plant = ctrl = None
        bar = None
        stepping = False
        try:
            plant = Instance(self.plant, "plant", unzipdir=self.plant_unzipdir)
            ctrl = Instance(self.controller, "controller", unzipdir=self.controller_unzipdir)
            initialize(plant, ctrl, plant_params, ctrl_params, start_time)
            P_out, C_out, C_in, P_in = rec.ports(plant, ctrl)
            if progress:
                from tqdm import tqdm
                # shown on a terminal only, once a run has taken 2 s
                bar = tqdm(total=n, unit="step", delay=2.0, leave=False, disable=None,
                           desc=f"{self.controller.model_identifier} {master}")
            t = start_time
            gs = master == "gauss-seidel"
            stepping = True
            for k in range(n):
                y = P_out.get()
                C_in.set(y[rec.i_to_ctrl])
                if gs:
                    ctrl.do_step(t, step)
                    u = C_out.get()
                    P_in.set(u[rec.i_to_plant])
                else:
                    u = C_out.get()
                    P_in.set(u[rec.i_to_plant])
                    ctrl.do_step(t, step)
                plant.do_step(t, step)
                rec.record(k, t, y, u)
                t = t + step  # what the FMUs compute as the next communication point
                if bar is not None:
                    bar.update(1)
                if on_step is not None:
                    on_step(k)
            rec.record(n, t, P_out.get(), C_out.get())
            warnings = {"plant": plant.warnings, "controller": ctrl.warnings}
        except CosimError as e:
            e.stepping = stepping  # failed before the first step, or stopped on the way
            raise
        finally:
            if bar is not None:
                bar.close()
            for inst in (ctrl, plant):
                if inst is not None:
                    inst.close()
        info = dict(meta or {})
        info.update(master=master, step=step, duration=duration, start_time=start_time,
                    plant_fmu=str(self.plant_fmu), controller_fmu=str(self.controller_fmu),
                    plant_params=plant_params, ctrl_params=ctrl_params,
                    fmu_warnings=warnings)
        return rec.result(info)


def steps(duration: float, step: float) -> int:
    """The number of communication steps in `duration`; CosimError unless it is a positive
    whole number of steps."""
    n = int(round(duration / step))
    if n < 1 or abs(n * step - duration) > 1e-9 * max(1.0, duration):
        raise CosimError(f"duration {duration} is not a positive multiple of the step {step}")
    return n


def initialize(plant: Instance, ctrl: Instance, plant_params: dict, ctrl_params: dict, start_time: float):
    """Set the given parameters and take both instances through initialization (both set up
    and in Initialization Mode before either leaves it)."""
    for inst, params in ((plant, plant_params), (ctrl, ctrl_params)):
        for name, value in params.items():
            inst.set(name, value)
    for inst in (plant, ctrl):
        inst.setup(start_time)
        inst.enter_init()
    for inst in (plant, ctrl):
        inst.exit_init()


class Recording:
    """The recording of one closed loop of n steps (the module doc's rows), shared by the
    package's runners: every non-String output of both FMUs, a column per element (a
    controller column whose name the plant also has is prefixed `controller.`), and where the
    exchanged values stand within a recorded row."""

    def __init__(self, coupling: Coupling, n: int):
        plant_d, ctrl_d = coupling.plant, coupling.controller
        self.p_out = [x for x in plant_d.outputs if plant_d.variable(x).type != "String"]
        self.c_out = [x for x in ctrl_d.outputs if ctrl_d.variable(x).type != "String"]
        self.to_ctrl = [c.name for c in coupling.wiring if c.source == "plant"]
        self.to_plant = [c.name for c in coupling.wiring if c.source == "controller"]
        p_cols = [e for x in self.p_out for e in plant_d.elements(x)]
        c_cols = [e for x in self.c_out for e in ctrl_d.elements(x)]
        self.columns = p_cols + [("controller." + c if c in p_cols else c) for c in c_cols]
        #: positions of the values the plant gives the controller within the plant's part of a
        #: row, and of those the controller gives the plant within the controller's part
        self.i_to_ctrl = np.array([p_cols.index(e) for x in self.to_ctrl for e in plant_d.elements(x)])
        self.i_to_plant = np.array([c_cols.index(e) for x in self.to_plant for e in ctrl_d.elements(x)])
        self.n_plant = len(p_cols)
        self.time = np.empty(n + 1)
        self.data = np.empty((n + 1, len(self.columns)))

    def ports(self, plant: Instance, ctrl: Instance) -> tuple[_Port, _Port, _Port, _Port]:
        """The typed ports of the loop: the plant's and the controller's recorded outputs, the
        controller's and the plant's coupled inputs."""
        return (_Port(plant, self.p_out), _Port(ctrl, self.c_out),
                _Port(ctrl, self.to_ctrl), _Port(plant, self.to_plant))

    def record(self, k: int, t: float, y: np.ndarray, u: np.ndarray):
        """Row k: time t, the plant's outputs y and the controller's outputs u."""
        self.time[k] = t
        self.data[k, :self.n_plant] = y
        self.data[k, self.n_plant:] = u

    def result(self, meta: dict) -> Result:
        """The recorded rows as a Result with `meta`."""
        return Result(time=self.time, columns=self.columns, data=self.data, meta=meta)
