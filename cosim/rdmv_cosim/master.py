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


class _Port:
    """Fast typed get/set of a fixed list of variables of one instance: the
    value-reference and value buffers are made once, each exchange is one
    fmi2Get*/fmi2Set* (fmi3Get*/fmi3Set*) call per type. An FMI 3.0 array fills
    as many consecutive values as it has elements (`Description.elements`)."""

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
        f = inst.fmu
        self.groups = []
        for t, g in groups.items():
            idx = np.array([i for ii, _ in g for i in ii], dtype=int)
            vrs = (ctypes.c_uint * len(g))(*[vr for _, vr in g])
            buf = (self._CTYPES[fmi][t] * len(idx))()
            name = self._FUNCTIONS[fmi][t]
            get, put = getattr(f, f"fmi{fmi}Get{name}"), getattr(f, f"fmi{fmi}Set{name}")
            if fmi == 3:  # fmi3Get/Set*(instance, vrs, nvr, values, nValues)
                get = _with_count(get, len(idx))
                put = _with_count(put, len(idx))
            self.groups.append((t, idx, vrs, buf, np.ctypeslib.as_array(buf), get, put))

    def get(self) -> np.ndarray:
        out = np.empty(self.size)
        c = self.inst.fmu.component
        for t, idx, vrs, buf, view, get, _ in self.groups:
            self.inst.call(f"get {t} outputs", get, c, vrs, len(vrs), buf)
            out[idx] = view
        return out

    def set(self, values: np.ndarray):
        c = self.inst.fmu.component
        for t, idx, vrs, buf, view, _, put in self.groups:
            if t == "Real":
                view[:] = values[idx]
            elif t in ("Integer", "Int64"):
                view[:] = np.asarray(values[idx]).astype(int)
            elif self.inst.desc.fmi == 3:  # fmi3Boolean: C bool
                view[:] = np.asarray(values[idx]) != 0
            else:  # fmi2Boolean: fmi2True = 1
                view[:] = (np.asarray(values[idx]) != 0).astype(int)
            self.inst.call("set inputs", put, c, vrs, len(vrs), buf)


def _with_count(fn, n_values: int):
    """An fmi3Get*/fmi3Set* called as its FMI 2.0 counterpart: nValues appended."""
    return lambda c, vrs, nvr, buf: fn(c, vrs, nvr, buf, n_values)


@dataclass
class Coupling:
    """A plant FMU and a controller FMU, wired by names. `run()` simulates."""

    plant_fmu: str
    controller_fmu: str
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
        n = int(round(duration / step))
        if n < 1 or abs(n * step - duration) > 1e-9 * max(1.0, duration):
            raise CosimError(f"duration {duration} is not a positive multiple of the step {step}")
        self.check_parameters(plant_params, ctrl_params)

        # every non-String output of both FMUs is recorded
        p_out = [n_ for n_ in self.plant.outputs if self.plant.variable(n_).type != "String"]
        c_out = [n_ for n_ in self.controller.outputs if self.controller.variable(n_).type != "String"]
        to_ctrl = [c.name for c in self.wiring if c.source == "plant"]
        to_plant = [c.name for c in self.wiring if c.source == "controller"]
        p_cols = [e for n_ in p_out for e in self.plant.elements(n_)]
        c_cols = [e for n_ in c_out for e in self.controller.elements(n_)]
        columns = p_cols + [("controller." + c if c in p_cols else c) for c in c_cols]
        data = np.empty((n + 1, len(columns)))
        time = np.empty(n + 1)
        # positions of the exchanged values within the recorded rows
        i_to_ctrl = np.array([p_cols.index(e) for x in to_ctrl for e in self.plant.elements(x)])
        i_to_plant = np.array([c_cols.index(e) for x in to_plant for e in self.controller.elements(x)])
        np_ = len(p_cols)

        plant = ctrl = None
        bar = None
        try:
            plant = Instance(self.plant, "plant")
            ctrl = Instance(self.controller, "controller")
            for inst, params in ((plant, plant_params), (ctrl, ctrl_params)):
                for name, value in params.items():
                    inst.set(name, value)
            for inst in (plant, ctrl):
                inst.setup(start_time)
                inst.enter_init()
            for inst in (plant, ctrl):
                inst.exit_init()
            P_out, C_out = _Port(plant, p_out), _Port(ctrl, c_out)
            C_in, P_in = _Port(ctrl, to_ctrl), _Port(plant, to_plant)
            if progress:
                from tqdm import tqdm
                # shown on a terminal only, once a run has taken 2 s
                bar = tqdm(total=n, unit="step", delay=2.0, leave=False, disable=None,
                           desc=f"{self.controller.model_identifier} {master}")
            t = start_time
            gs = master == "gauss-seidel"
            for k in range(n):
                y = P_out.get()
                C_in.set(y[i_to_ctrl])
                if gs:
                    ctrl.do_step(t, step)
                    u = C_out.get()
                    P_in.set(u[i_to_plant])
                else:
                    u = C_out.get()
                    P_in.set(u[i_to_plant])
                    ctrl.do_step(t, step)
                plant.do_step(t, step)
                time[k] = t
                data[k, :np_] = y
                data[k, np_:] = u
                t = t + step  # what the FMUs compute as the next communication point
                if bar is not None:
                    bar.update(1)
                if on_step is not None:
                    on_step(k)
            time[n] = t
            data[n, :np_] = P_out.get()
            data[n, np_:] = C_out.get()
            warnings = {"plant": plant.warnings, "controller": ctrl.warnings}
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
        return Result(time=time, columns=columns, data=data, meta=info)
