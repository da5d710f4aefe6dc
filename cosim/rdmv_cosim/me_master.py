"""A closed loop with the plant as a Model Exchange FMU: the plant's continuous states are
integrated by a variable-step solver between the communication points of a Co-Simulation
controller FMU (FMI 2.0 or 3.0, each FMU by its own `fmiVersion`).

At each communication point t_k (Gauss-Seidel, as `master.Coupling` with master="gauss-seidel"):
the plant enters Event Mode at t_k (the controller's new inputs are an input event, t_k on the
noise grid a time event) and updates its discrete states (the noise of the period that begins);
its outputs y(t_k) go to the controller, which steps over [t_k, t_k + h]; its outputs u_k are set
on the plant in Event Mode, the event iteration runs again, the plant enters Continuous-Time Mode
and its states are integrated to t_k + h with u_k held, stopping at every time event the plant
announces (nextEventTime) and at every state event (a sign change of an event indicator); after
each accepted solver step fmi2CompletedIntegratorStep. terminateSimulation (a domain boundary of
the plant) ends the run with a CosimError that carries the plant's reason.

Solvers (`solver=`):
- "dopri": ours, the embedded Runge-Kutta 5(4) pair of Dormand and Prince with step-size control
  on the error estimate (relative tolerance `rtol`, absolute tolerance rtol * nominal of each
  state), stopping exactly at each communication point and time event; a state event is located
  by bisection of the step to 1e-10 s;
- "cvode": fmpy's CVode wrapper (`fmpy.sundials.CVodeSolver`: BDF, Newton, error control with the
  same tolerances; `CV_NORMAL`, so it integrates past a stop point and interpolates back), reset
  after every event.

Recording: row k holds t_k, every plant output at t_k (after its event update) and every
controller output as exchanged at t_k, as `master.Coupling.run` records them, so the metrics of
Tables 7-8 (`Result.metrics`) read the same columns.
"""
from __future__ import annotations

import ctypes

import numpy as np
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from .fmu import CosimError, Description, Instance
from .master import Coupling, Recording, initialize, steps
from .result import Result

SOLVERS = ("dopri", "cvode")


class ModelExchangeInstance(Instance):
    """A plant FMU instantiated for Model Exchange (fmpy's FMU2Model / FMU3Model), with the
    Co-Simulation `Instance`'s logging, parameter setting, checked calls and freeing."""

    def __init__(self, desc: Description, role: str = "plant"):
        if desc.md.modelExchange is None:
            raise CosimError(f"{desc.model_identifier} has no Model Exchange interface")
        # the Co-Simulation constructor's bookkeeping without its instantiation
        import collections

        from fmpy import extract

        self.desc, self.role = desc, role
        self.log = collections.deque(maxlen=40)
        self.warnings = 0
        self.time = None
        self._own_unzip = True
        self.unzipdir = extract(desc.path)
        self._broken = None
        self._do_step = None
        self._initialized = False
        self.fmu = None
        self.terminated_because = None
        ident = desc.md.modelExchange.modelIdentifier
        try:
            if desc.fmi == 3:
                self.fmu = FMU3Model(guid=desc.md.instantiationToken, modelIdentifier=ident,
                                     unzipDirectory=self.unzipdir, instanceName=role)
                self.fmu.instantiate(loggingOn=False, logMessage=self._log3)
            else:
                self.fmu = FMU2Model(guid=desc.md.guid, modelIdentifier=ident,
                                     unzipDirectory=self.unzipdir, instanceName=role)
                self._callbacks = self._make_callbacks()
                self.fmu.instantiate(callbacks=self._callbacks, loggingOn=False)
        except Exception as e:
            self._release()
            raise CosimError(f"{role} FMU {desc.model_identifier}: cannot instantiate for Model Exchange: {e}"
                             + self._log_tail()) from e
        self.nx = desc.md.numberOfContinuousStates
        self.nz = desc.md.numberOfEventIndicators
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.z = np.zeros(self.nz)
        self._px = self.x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pdx = self.dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pz = self.z.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.next_event = None

    # -- the Model Exchange calls, checked ------------------------------------
    def get_derivatives(self, pdx, nx):
        f = self.fmu
        fn = f.getContinuousStateDerivatives if self.desc.fmi == 3 else f.getDerivatives
        self.call("get derivatives", fn, pdx, nx)

    def states(self) -> np.ndarray:
        self.call("get continuous states", self.fmu.getContinuousStates, self._px, self.nx)
        return self.x.copy()

    def nominals(self) -> np.ndarray:
        out = np.zeros(self.nx)
        p = out.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.call("get nominals", self.fmu.getNominalsOfContinuousStates, p, self.nx)
        return out

    def derivatives_at(self, t: float, x: np.ndarray) -> np.ndarray:
        self.set_time(t)
        self.set_states(x)
        self.get_derivatives(self._pdx, self.nx)
        return self.dx.copy()

    def indicators_at(self, t: float, x: np.ndarray) -> np.ndarray:
        self.set_time(t)
        self.set_states(x)
        self.call("get event indicators", self.fmu.getEventIndicators, self._pz, self.nz)
        return self.z.copy()

    def set_time(self, t: float):
        self.time = t
        self.call(f"setTime({t:.6g})", self.fmu.setTime, t)

    def set_states(self, x: np.ndarray):
        self.x[:] = x
        self.call("set continuous states", self.fmu.setContinuousStates, self._px, self.nx)

    def completed_step(self) -> bool:
        """fmi2CompletedIntegratorStep: True if the plant asks to terminate."""
        if not self.desc.md.modelExchange.needsCompletedIntegratorStep:
            return False
        _, terminate = self.call("completedIntegratorStep", self.fmu.completedIntegratorStep)
        return bool(terminate)

    def event_update(self) -> bool:
        """The event iteration (in Event Mode); True if the plant asks to terminate."""
        update = self.fmu.updateDiscreteStates if self.desc.fmi == 3 else self.fmu.newDiscreteStates
        while True:
            needed, terminate, _, _, defined, t_next = self.call("event update", update)
            self.next_event = t_next if defined else None
            if terminate:
                return True
            if not needed:
                return False

    def enter_event_mode(self):
        self.call("enterEventMode", self.fmu.enterEventMode)

    def enter_continuous_time_mode(self):
        self.call("enterContinuousTimeMode", self.fmu.enterContinuousTimeMode)

    def end(self, t: float, why: str):
        self.terminated_because = why
        raise CosimError(f"{self.role} FMU {self.desc.model_identifier} asked to terminate the simulation at "
                         f"t={t:.6g} s ({why})" + self._log_tail(12))


# Dormand-Prince 5(4): the Butcher tableau
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
_B5 = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
_B4 = np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])


class Dopri:
    """Our variable-step solver: Dormand-Prince 5(4) with error-per-step control (module doc)."""

    def __init__(self, plant: ModelExchangeInstance, rtol: float, h0: float = 1e-3):
        self.plant, self.rtol, self.h = plant, rtol, h0
        self.atol = rtol * plant.nominals()
        self.steps = self.rejected = 0

    def _try(self, t, x, h):
        p = self.plant
        k = np.empty((7, len(x)))
        k[0] = p.derivatives_at(t, x)
        for i in range(1, 7):
            k[i] = p.derivatives_at(t + _C[i] * h, x + h * (np.array(_A[i]) @ k[:i]))
        x5 = x + h * (_B5 @ k)
        err = h * ((_B5 - _B4) @ k)
        scale = self.atol + self.rtol * np.maximum(np.abs(x), np.abs(x5))
        return x5, float(np.sqrt(np.mean((err / scale) ** 2)))

    def advance(self, t: float, t_end: float) -> float:
        """Integrates from t to t_end (or to the first state event before it); returns the
        time reached, the plant placed there."""
        p = self.plant
        x = p.states()
        z = p.indicators_at(t, x) if p.nz else None
        while t < t_end - 1e-12 * max(1.0, abs(t_end)):
            h = min(self.h, t_end - t)
            x_new, e = self._try(t, x, h)
            if not np.isfinite(e) or e > 1.0:
                self.rejected += 1
                self.h = h * max(0.2, 0.9 * (e if np.isfinite(e) else 1e6) ** -0.2)
                if self.h < 1e-12:
                    raise CosimError(f"step size underflow at t={t:.6g} s")
                continue
            t_new = t + h if h < t_end - t else t_end
            if p.nz:
                z_new = p.indicators_at(t_new, x_new)
                if np.any(np.sign(z_new) != np.sign(z)):
                    t_new, x_new = self._locate(t, x, z, h)
                    p.set_time(t_new)
                    p.set_states(x_new)
                    self.steps += 1
                    return t_new
                z = z_new
            t, x = t_new, x_new
            p.set_time(t)
            p.set_states(x)
            self.steps += 1
            if p.completed_step():
                p.end(t, "fmi2CompletedIntegratorStep: terminateSimulation")
            self.h = h * min(5.0, 0.9 * max(e, 1e-10) ** -0.2)
        return t

    def _locate(self, t, x, z, h):
        """The first sign change of an indicator within the step from (t, x) of length h, by
        bisection of the step (each trial a fresh Dormand-Prince step from t)."""
        lo, hi = 0.0, h
        x_hi = None
        while hi - lo > 1e-10:
            mid = 0.5 * (lo + hi)
            x_mid, _ = self._try(t, x, mid)
            if np.any(np.sign(self.plant.indicators_at(t + mid, x_mid)) != np.sign(z)):
                hi, x_hi = mid, x_mid
            else:
                lo = mid
        if x_hi is None:
            x_hi, _ = self._try(t, x, hi)
        return t + hi, x_hi


class CVode:
    """fmpy's CVode wrapper over the plant (module doc)."""

    class _NoInput:
        @staticmethod
        def apply(*_args, **_kw):
            pass

    def __init__(self, plant: ModelExchangeInstance, rtol: float, t0: float, max_step: float):
        from fmpy.sundials import CVodeSolver

        f = plant.fmu
        self.plant = plant
        self.solver = CVodeSolver(
            nx=plant.nx, nz=plant.nz, get_x=f.getContinuousStates, set_x=f.setContinuousStates,
            get_dx=plant.get_derivatives, get_z=f.getEventIndicators,
            get_nominals=f.getNominalsOfContinuousStates, set_time=f.setTime, input=self._NoInput,
            startTime=t0, maxStep=max_step, relativeTolerance=rtol, maxNumSteps=100000)

    def advance(self, t: float, t_end: float) -> float:
        p = self.plant
        while t < t_end - 1e-12 * max(1.0, abs(t_end)):
            state_event, _, t = self.solver.step(t, t_end)
            p.set_time(t)
            if p.completed_step():
                p.end(t, "fmi2CompletedIntegratorStep: terminateSimulation")
            if state_event:
                return t
        return t

    def reset(self, t: float):
        self.solver.reset(t)


def run_model_exchange(plant_fmu, controller_fmu, duration: float, step: float | None = None, *,
                       solver: str = "dopri", rtol: float = 1e-6, start_time: float = 0.0,
                       plant_params: dict | None = None, ctrl_params: dict | None = None,
                       meta: dict | None = None) -> Result:
    """The closed loop of the module doc over [start_time, start_time + duration]."""
    if solver not in SOLVERS:
        raise CosimError(f"solver must be one of {SOLVERS}, not {solver!r}")
    coupling = Coupling(str(plant_fmu), str(controller_fmu))
    plant_d, ctrl_d = coupling.plant, coupling.controller
    plant_params, ctrl_params = dict(plant_params or {}), dict(ctrl_params or {})
    coupling.check_parameters(plant_params, ctrl_params)
    step = step or ctrl_d.default_step or plant_d.default_step
    n = steps(duration, step)
    rec = Recording(coupling, n)
    plant = ctrl = None
    stats = {}
    try:
        plant = ModelExchangeInstance(plant_d, "plant")
        ctrl = Instance(ctrl_d, "controller")
        initialize(plant, ctrl, plant_params, ctrl_params, start_time)
        t = start_time
        # the initial event iteration: the plant is in Event Mode after initialization
        if plant.event_update():
            plant.end(t, "initial event update")
        P_out, C_out, C_in, P_in = rec.ports(plant, ctrl)
        integrator = None
        for k in range(n):
            y = P_out.get()
            C_in.set(y[rec.i_to_ctrl])
            ctrl.do_step(t, step)
            u = C_out.get()
            P_in.set(u[rec.i_to_plant])
            if plant.event_update():
                plant.end(t, "event update after the inputs")
            rec.record(k, t, y, u)
            t_end = start_time + (k + 1) * step
            plant.enter_continuous_time_mode()
            if integrator is None:
                integrator = (Dopri(plant, rtol) if solver == "dopri"
                              else CVode(plant, rtol, t, max_step=step))
            elif solver == "cvode":
                integrator.reset(t)
            while True:
                stop = t_end
                if plant.next_event is not None and plant.next_event < stop - 1e-12:
                    stop = plant.next_event
                t = integrator.advance(t, stop)
                plant.enter_event_mode()
                if plant.event_update():
                    plant.end(t, "event update")
                if t >= t_end - 1e-9 * max(1.0, abs(t_end)):
                    break
                plant.enter_continuous_time_mode()
                if solver == "cvode":
                    integrator.reset(t)
            t = t_end
            plant.set_time(t)
        rec.record(n, t, P_out.get(), C_out.get())
        if solver == "dopri":
            stats = {"steps": integrator.steps, "rejected": integrator.rejected}
        warnings = {"plant": plant.warnings, "controller": ctrl.warnings}
    finally:
        for inst in (ctrl, plant):
            if inst is not None:
                inst.close()
    info = dict(meta or {})
    info.update(master="gauss-seidel", plant_interface="ModelExchange", solver=solver, rtol=rtol, step=step,
                duration=duration, start_time=start_time, plant_fmu=str(plant_fmu),
                controller_fmu=str(controller_fmu), plant_params=plant_params, ctrl_params=ctrl_params,
                fmu_warnings=warnings, solver_stats=stats)
    return rec.result(info)


def run_scenario_model_exchange(sc, *, solver: str = "dopri", rtol: float = 1e-6, fmu_dir=None,
                                plant_fmu=None, controller_fmu=None) -> Result:
    """A `scenario.Scenario` (Gauss-Seidel) with the plant as a Model Exchange FMU."""
    from dataclasses import asdict

    from .scenario import find_fmu, resolve

    if sc.master != "gauss-seidel":
        raise CosimError("the Model Exchange runner couples by Gauss-Seidel only")
    plant_fmu = plant_fmu or find_fmu("rdmv_plant", fmu_dir)
    controller_fmu = controller_fmu or find_fmu(f"rdmv_{sc.controller}", fmu_dir)
    pp, cp, settings = resolve(sc, Coupling(str(plant_fmu), str(controller_fmu)))
    meta = {"scenario": asdict(sc), "label": sc.label(), **settings}
    return run_model_exchange(plant_fmu, controller_fmu, sc.duration, sc.step, solver=solver, rtol=rtol,
                              plant_params=pp, ctrl_params=cp, meta=meta)
