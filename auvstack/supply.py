"""The thrusters on a battery: T200 power at any supply voltage, and the batched step of the
6-DOF model with its battery.

The T200's electrical power at a supply voltage V between the fitted tables is linear in V
between the two shipped fits around it (``auvstack/data/t200/fits``, 12-20 V), as its
thrust is between the measured tables (:func:`auvstack.t200.supply_tables`)::

    P(pwm, V) = (1 − w) P_k(pwm) + w P_{k+1}(pwm),   V = (1 − w) V_k + w V_{k+1}

Below 12 V, where no fit is shipped, the 12 V fit holds (it over-states the power a sagging
pack draws: conservative for the energy). With its battery (:mod:`auvstack.battery`), the
thrusters draw P(pwm, v) at the pack's terminal voltage v, which itself sags with the draw,
v = OCV(z) − R_0 P(pwm, v)/v: a root in v, which is a quadratic's on each interval where
P is linear in v (:func:`loaded_terminal`, exact). One control step then integrates, with
the PWM held (a zero-order hold):

    the 6-DOF model at the supply v (``auvstack.dynamics.step``, Fossen 2021, eq. 10.5)
    z ← z − i Δt / Q                                   (coulomb counting, ``Battery``)

:class:`BatterySupply` is that step for a batch of N vehicles, each with its own pack;
:data:`NOMINAL` is the step without a battery, the vehicle file's ``supply_voltage``
exactly (the evaluation's protocol, and sim_node unless told ``--battery``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from auvstack import CONTROL_PERIOD_S
from auvstack.battery import Battery
from auvstack.errors import ConfigError
from auvstack.power import DEGREE, SCALE_US, shipped_fit
from auvstack.t200 import clamp_pwm, measured_tables, supply_weights
from auvstack.vehicle import Vehicle

if TYPE_CHECKING:  # the model (numba) loads where a step is taken, not in power_monitor
    from auvstack import dynamics

#: The voltages with a shipped power fit (``python -m power_monitor fit``).
FIT_VOLTAGES = (12, 14, 16, 18, 20)


@functools.lru_cache(maxsize=1)
def _stacked_fits() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(voltages, dead bands (V, 2), forward (V, 4), reverse (V, 4)) of the shipped fits."""
    fits = [shipped_fit(v) for v in FIT_VOLTAGES]
    return (np.array(FIT_VOLTAGES, dtype=float), np.array([f.dead_band for f in fits]),
            np.array([f.forward for f in fits]), np.array([f.reverse for f in fits]))


def _fit_watts(pwm: np.ndarray, k: np.ndarray) -> np.ndarray:
    """(N, n) the shipped fit k[i]'s watts per row i: ``auvstack.power.PowerFit.watts``,
    Σ c_j d^j in Horner's form."""
    _, band, fwd, rev = _stacked_fits()
    d_f = np.maximum(pwm - band[k, 1][:, None], 0.0) / SCALE_US
    d_r = np.maximum(band[k, 0][:, None] - pwm, 0.0) / SCALE_US
    p_f = np.zeros_like(d_f)
    p_r = np.zeros_like(d_r)
    for j in range(DEGREE - 1, -1, -1):
        p_f = (p_f + fwd[k, j][:, None]) * d_f
        p_r = (p_r + rev[k, j][:, None]) * d_r
    return np.maximum(p_f + p_r, 0.0)


@dataclass(frozen=True)
class SupplyPower:
    """T200 watts per thruster at each vehicle's own supply voltage (module docstring):
    ``mode`` 'polynomial' (the stack's power model) or 'table' (the measured tables,
    10-20 V, interpolated: the reference)."""

    mode: str = "polynomial"

    def __post_init__(self):
        if self.mode not in ("polynomial", "table"):
            raise ConfigError(f"power model mode '{self.mode}': use polynomial or table")

    def knots(self, pwm_us) -> tuple[np.ndarray, np.ndarray]:
        """The voltages V_k the power is interpolated between, and each row's total watts
        there (N, K): Σ_thrusters P(pwm, v) is ``np.interp(v, V_k, totals[i])`` (linear
        between them, held beyond), which :func:`loaded_terminal` solves exactly."""
        pwm = np.atleast_2d(clamp_pwm(pwm_us))
        if self.mode == "table":
            tables = measured_tables()
            totals = np.stack([np.interp(pwm, tables.pwm_us, row).sum(axis=1)
                               for row in tables.power_w], axis=1)
            return tables.voltages, totals
        grid = np.array(FIT_VOLTAGES, dtype=float)
        n = pwm.shape[0]
        totals = np.stack([_fit_watts(pwm, np.full(n, k)).sum(axis=1)
                           for k in range(len(grid))], axis=1)
        return grid, totals

    def watts(self, pwm_us, supply_voltage) -> np.ndarray:
        """(N, n) W for PWM (N, n) at supply voltages (N,) or a scalar."""
        pwm = np.atleast_2d(clamp_pwm(pwm_us))
        volts = np.broadcast_to(np.asarray(supply_voltage, dtype=float), (pwm.shape[0],))
        if self.mode == "table":
            tables = measured_tables()
            lo, hi, w = supply_weights(volts)
            rows = (1 - w)[:, None] * tables.power_w[lo] + w[:, None] * tables.power_w[hi]
            return np.stack([np.interp(p, tables.pwm_us, r)
                             for p, r in zip(pwm, rows, strict=True)])
        grid = np.array(FIT_VOLTAGES, dtype=float)
        v = np.clip(volts, grid[0], grid[-1])
        k = np.clip(np.searchsorted(grid, v, side="right") - 1, 0, len(grid) - 2)
        w = ((v - grid[k]) / (grid[k + 1] - grid[k]))[:, None]
        return (1 - w) * _fit_watts(pwm, k) + w * _fit_watts(pwm, k + 1)


class BatteryState(NamedTuple):
    """The packs of a batch of N vehicles: state of charge z (N,), and the terminal voltage
    (V), current (A) and load (W) of the step just integrated (of its last part, with an
    actuation delay)."""

    state_of_charge: np.ndarray
    voltage: np.ndarray
    current: np.ndarray
    power: np.ndarray


def at_rest(battery: Battery, state_of_charge) -> BatteryState:
    """Packs at ``state_of_charge`` (N,) with no load: v = OCV, no current."""
    z = np.array(np.atleast_1d(np.asarray(state_of_charge, dtype=float)))
    return BatteryState(z, battery.open_circuit_voltage(z), np.zeros(z.shape), np.zeros(z.shape))


def drained(battery: Battery, state: BatteryState, load_w, dt_s: float) -> BatteryState:
    """The packs after a load of ``load_w`` (N,) W held for ``dt_s``: the terminal under it
    (P = v i, v = OCV − R_0 i) and coulomb counting, z ← z − i Δt / Q. The load that does
    not depend on the pack's voltage: thrusters on a regulated bus, or a measured draw."""
    terminal = battery.terminal(state.state_of_charge, load_w)
    z = battery.discharged(state.state_of_charge, terminal.current, dt_s)
    return BatteryState(z, terminal.voltage, terminal.current, terminal.power)


def loaded_terminal(battery: Battery, soc, pwm_us, power: SupplyPower):
    """The terminal (``battery.Terminal``) and the thrusters' total watts (N,) when they run
    on the pack at ``soc``: the root of v = OCV − R_0 P(v)/v, exactly. Between two of the
    power model's voltages P(v) = a + b v (``SupplyPower.knots``), so there
    v² − (OCV − R_0 b) v + R_0 a = 0, whose larger root is the stable one; v − OCV + R_0 P/v
    rises monotonically in v, so one segment holds the root. A load beyond the pack's
    maximum power gets that maximum (``Battery.terminal``)."""
    soc = np.atleast_1d(np.asarray(soc, dtype=float))
    volts, totals = power.knots(pwm_us)
    ocv = np.atleast_1d(battery.open_circuit_voltage(soc))
    r0 = battery.internal_resistance_ohm
    edges = np.concatenate([[-np.inf], volts, [np.inf]])
    v = np.full(ocv.shape, np.nan)
    for j in range(len(edges) - 1):
        if j == 0 or j == len(volts):  # below the first, beyond the last: P held
            b = np.zeros(ocv.shape)
            a = totals[:, 0] if j == 0 else totals[:, -1]
        else:
            b = (totals[:, j] - totals[:, j - 1]) / (volts[j] - volts[j - 1])
            a = totals[:, j - 1] - b * volts[j - 1]
        half = 0.5 * (ocv - r0 * b)
        disc = half ** 2 - r0 * a
        with np.errstate(invalid="ignore"):
            root = half + np.sqrt(disc)
        inside = (disc >= 0) & (root >= edges[j]) & (root <= edges[j + 1]) & np.isnan(v)
        v = np.where(inside, root, v)
    v = np.where(np.isnan(v), 0.5 * ocv, v)  # beyond the maximum power: held at it
    k = np.clip(np.searchsorted(volts, v, side="right") - 1, 0, len(volts) - 2)
    w = np.clip((v - volts[k]) / (volts[k + 1] - volts[k]), 0.0, 1.0)
    rows = np.arange(len(v))
    load = (1 - w) * totals[rows, k] + w * totals[rows, k + 1]
    return battery.terminal(soc, load), load


class BatterySupply:
    """The thrusters of N vehicles on their packs: :meth:`step` advances the 6-DOF model at
    each pack's terminal voltage and the packs by the current drawn (module docstring).

    It holds the packs' :class:`BatteryState` (``state``), so that a shell swaps
    ``dynamics.step`` for :meth:`step`; :func:`powered_step` is the same step, pure."""

    def __init__(self, battery: Battery, n: int = 1, state_of_charge=1.0,
                 power: SupplyPower | None = None):
        self.battery = battery
        self.power = power or SupplyPower()
        self.n = n
        self.reset(state_of_charge)

    @classmethod
    def for_vehicle(cls, vehicle: Vehicle, n: int = 1, state_of_charge=1.0) -> BatterySupply:
        """The vehicle file's battery; a ConfigError naming the file when it has none."""
        if vehicle.battery is None:
            raise ConfigError("no battery block: a battery cannot be modelled",
                              source=vehicle.source)
        return cls(vehicle.battery, n, state_of_charge)

    def reset(self, state_of_charge=1.0) -> None:
        """Packs at ``state_of_charge`` (scalar or (N,)), at rest: v = OCV, no current."""
        self.state = at_rest(self.battery, np.broadcast_to(
            np.asarray(state_of_charge, dtype=float), (self.n,)))

    @property
    def supply_voltage(self) -> np.ndarray:
        """(N,) the voltage the thrusters see now (``dynamics.derivative``'s supply)."""
        return self.state.voltage

    def reading(self, i: int = 0) -> tuple[float, float, float]:
        """Vehicle i's pack as a battery monitor reads it: (V, A, state of charge 0-1), the
        arguments of :func:`battery_message`."""
        s = self.state
        return float(s.voltage[i]), float(s.current[i]), float(s.state_of_charge[i])

    def step(self, sim_state: dynamics.SimState, pwm_us, params: dynamics.Params,
             dt: float = CONTROL_PERIOD_S, substeps: int | None = None,
             pwm_before=None, delay_s=None) -> dynamics.SimState:
        """``dynamics.step``'s arguments and result; the packs advance with it."""
        sim_state, self.state = powered_step(sim_state, self.state, pwm_us, params,
                                             self.battery, self.power, dt, substeps,
                                             pwm_before, delay_s)
        return sim_state


class _Nominal:
    """The step without a battery: ``dynamics.step`` at the vehicle file's supply voltage."""

    supply_voltage = None  # dynamics.derivative's default: the vehicle file's

    @staticmethod
    def reset(state_of_charge=1.0) -> None:
        """Nothing to recharge."""

    @staticmethod
    def step(sim_state, pwm_us, params, dt=CONTROL_PERIOD_S, substeps=None, pwm_before=None,
             delay_s=None):
        from auvstack import dynamics

        return dynamics.step(sim_state, pwm_us, params, dt,
                             dynamics.DEFAULT_SUBSTEPS if substeps is None else substeps,
                             pwm_before, delay_s)


#: The supply of a vehicle without a modelled battery (what sim_node flies by default).
NOMINAL = _Nominal()


def powered_step(sim_state: dynamics.SimState, battery_state: BatteryState, pwm_us,
                 params: dynamics.Params, battery: Battery, power: SupplyPower,
                 dt: float = CONTROL_PERIOD_S, substeps: int | None = None,
                 pwm_before=None, delay_s=None
                 ) -> tuple[dynamics.SimState, BatteryState]:
    """One step of N vehicles on their packs (module docstring): the supply voltage of each
    part of the step is the pack's terminal voltage under that part's PWM; with an actuation
    delay (``dynamics.step``) ``pwm_before`` holds for the first ``delay_s``;
    ``substeps``: ``dynamics.DEFAULT_SUBSTEPS`` unless given."""
    from auvstack import dynamics

    substeps = dynamics.DEFAULT_SUBSTEPS if substeps is None else substeps
    pwm = np.asarray(pwm_us, dtype=float)
    if delay_s is None:
        parts = [(pwm, dt)]
    else:
        delay = float(delay_s)
        if pwm_before is None:
            raise ValueError(f"an actuation delay needs pwm_before of shape {pwm.shape}")
        parts = [(np.asarray(pwm_before, dtype=float), delay), (pwm, dt - delay)]
    z = battery_state.state_of_charge
    terminal = load = None
    for part_pwm, part_dt in parts:
        terminal, load = loaded_terminal(battery, z, part_pwm, power)
        if part_dt > 0.0:
            sim_state = dynamics.step(sim_state, part_pwm, params, part_dt, substeps,
                                      supply_voltage=terminal.voltage)
            z = battery.discharged(z, terminal.current, part_dt)
    return sim_state, BatteryState(z, terminal.voltage, terminal.current, load)


def battery_message(voltage: float, current_a: float, state_of_charge: float):
    """The CoMPAS Lab's ``senlcm.battery_t`` as this stack fills it (docs/interface.md):
    voltage in V, current in mA (discharge positive), charge the state of charge in percent
    (0-100), as the ArduSub bridge fills it from ``BATTERY_STATUS``; temperature not
    modelled (NaN)."""
    from compas_lcmtypes import senlcm

    msg = senlcm.battery_t()
    msg.voltage = float(voltage)
    msg.current = float(current_a) * 1000.0
    msg.charge = float(state_of_charge) * 100.0
    msg.temperature = float("nan")
    return msg
