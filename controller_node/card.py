"""A policy's robustness card: how the policy flew the robustness protocol
(``evaluation.robustness``: payload, each failed thruster, four currents, dead reckoning,
a ±15 % model, latency), recorded in the policy file's metadata under ``robustness_card``
by the ship command (``make ship-policy``, ``make card``; ``evaluation.card`` writes it).

Per case group the card holds the settled share of its worst case and the worst final
hold (the largest mean final position and attitude error of a case's settled episodes),
with the vehicle flown, the seeds and the command that produced it. It holds the policy's
Table II means on the vehicle's grid (the nominal case) beside the vehicle's tuned PID's,
and so whether the policy meets its objective's targets (:class:`Performance`). It also
holds the fingerprint of what flew (the weights and the residual base,
:func:`flight_fingerprint`): a card copied onto another policy does not vouch for it.

On dead reckoning, as on a vehicle, controller_node refuses a policy whose card is
missing, is for another vehicle or other weights, settles below :data:`PROVEN_SETTLED` in
any group, or misses its objective's targets against the PID (:func:`unproven_reason`);
``--allow-unproven`` flies it anyway with a warning. On ground truth (the simulator) it
flies anything.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

from auvstack.errors import ConfigError

#: The policy metadata key that holds the card
CARD_KEY = "robustness_card"
#: The settled share every case group must reach for a policy to fly on a vehicle
PROVEN_SETTLED = 0.99
#: A policy's objective, by the reward it was trained on (eq. 5 with Table I's weights)
OBJECTIVES = {"tqc-hp": "precision", "tqc-ea": "energy"}
#: The energy objective: at least this much less mean power than the tuned PID ...
ENERGY_SAVING = 0.25
#: ... with each axis's position RMSE at most this much above the PID's
POSITION_SLACK = 0.20
#: The Table II means a card holds for the policy and for the PID
PERFORMANCE_KEYS = ("rmse_x", "rmse_y", "rmse_z", "rmse_theta", "settling_time_s",
                    "mean_power_w")


def flight_fingerprint(policy) -> str:
    """16 hex digits of SHA-256 over what decides a policy's flight: its layers' weights
    and biases (as float64) and its residual base (``residual``), if any."""
    h = hashlib.sha256()
    for w, b in policy.layers:
        h.update(w.astype("<f8").tobytes())
        h.update(b.astype("<f8").tobytes())
    h.update(json.dumps(policy.metadata.get("residual"), sort_keys=True).encode())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class GroupResult:
    """One case group on the card: its worst case's settled share, and the worst hold."""

    group: str
    settled: float  # fraction of episodes settled in the group's worst case, 0..1
    worst_case: str  # that case's label
    hold_m: float  # largest mean final position error over the group's cases (settled)
    hold_rad: float  # the same for the attitude error; NaN where none settled

    def to_dict(self) -> dict:
        return {"group": self.group, "settled": self.settled, "worst_case": self.worst_case,
                "hold_m": self.hold_m, "hold_rad": self.hold_rad}


@dataclass(frozen=True)
class Performance:
    """The policy against the vehicle's tuned PID on the vehicle's grid (nominal model,
    ground truth, noise off; Table II's means). ``precision`` must beat the PID in z, θ
    and t_s; ``energy`` must draw at least :data:`ENERGY_SAVING` less mean power with each
    position RMSE within +:data:`POSITION_SLACK` of the PID's."""

    objective: str  # a value of OBJECTIVES
    policy: dict  # PERFORMANCE_KEYS -> the policy's mean
    pid: dict  # the same for the tuned PID

    def change(self, key: str) -> float:
        """The policy's relative change against the PID in ``key`` (−0.25: 25 % lower)."""
        return self.policy[key] / self.pid[key] - 1.0

    def pct(self, key: str) -> str:
        """:meth:`change` as the tables and refusals write it: ``-24.8 %``."""
        return f"{100 * self.change(key):+.1f} %"

    def misses(self) -> list[str]:
        """The targets missed, each with its measured change; empty if every one is met."""
        pct = self.pct
        if self.objective == "precision":
            return [f"{label} {pct(key)} (must be lower)" for key, label in
                    (("rmse_z", "z"), ("rmse_theta", "θ"), ("settling_time_s", "t_s"))
                    if not self.policy[key] < self.pid[key]]
        out = []
        if not self.change("mean_power_w") <= -ENERGY_SAVING:
            out.append(f"power {pct('mean_power_w')} (must be {-100 * ENERGY_SAVING:g} % "
                       f"or lower)")
        out += [f"{axis} RMSE {pct(f'rmse_{axis}')} (at most +{100 * POSITION_SLACK:g} %)"
                for axis in "xyz" if not self.change(f"rmse_{axis}") <= POSITION_SLACK]
        return out

    def to_dict(self) -> dict:
        return {"objective": self.objective, "policy": self.policy, "pid": self.pid}

    @classmethod
    def from_dict(cls, raw, fail) -> Performance:
        if not isinstance(raw, dict) or raw.get("objective") not in OBJECTIVES.values():
            fail("performance.objective", f"expected one of {', '.join(OBJECTIVES.values())}")
        tables = {}
        for who in ("policy", "pid"):
            table = raw.get(who)
            if not isinstance(table, dict):
                fail(f"performance.{who}", "missing or not a mapping")
            try:
                tables[who] = {k: float(table[k]) for k in PERFORMANCE_KEYS}
            except (KeyError, TypeError, ValueError) as err:
                fail(f"performance.{who}", f"needs {', '.join(PERFORMANCE_KEYS)} ({err})")
            if not all(v > 0 and math.isfinite(v) for v in tables[who].values()):
                fail(f"performance.{who}", "every mean must be finite and > 0")
        return cls(raw["objective"], tables["policy"], tables["pid"])


def objective_of(policy) -> str:
    """The policy's objective by its training reward (``config.env.reward``)."""
    reward = (policy.metadata.get("config") or {}).get("env", {}).get("reward")
    if reward not in OBJECTIVES:
        raise ConfigError(f"config.env.reward: {reward!r} names no objective (expected one "
                          f"of {', '.join(OBJECTIVES)})", source=policy.source)
    return OBJECTIVES[reward]


@dataclass(frozen=True)
class RobustnessCard:
    vehicle: dict  # the vehicle's identity (name, fingerprint) the protocol flew
    flight: str  # flight_fingerprint of the policy that flew it
    seeds: dict  # name -> seed: the training seed and the protocol's own
    command: str  # the command that produced the evaluation
    groups: tuple[GroupResult, ...]
    performance: Performance

    def weakest(self) -> GroupResult:
        return min(self.groups, key=lambda g: g.settled)

    def worst_hold(self) -> tuple[float, float]:
        """The largest hold over the groups: (m, rad)."""
        return (max(g.hold_m for g in self.groups), max(g.hold_rad for g in self.groups))

    def unsettled(self) -> GroupResult | None:
        """The weakest group if it settles below :data:`PROVEN_SETTLED`, else None."""
        worst = self.weakest()
        return worst if worst.settled < PROVEN_SETTLED else None

    def shortfall(self) -> str | None:
        """None if the card proves its policy (every group settled at least
        :data:`PROVEN_SETTLED`, every target of its objective met); otherwise why not, in
        a few words naming the worst case or the targets missed."""
        worst = self.unsettled()
        if worst is not None:
            return (f"settles {100 * worst.settled:.1f} % in '{worst.worst_case}' "
                    f"({worst.group}), below {100 * PROVEN_SETTLED:g} %")
        misses = self.performance.misses()
        if misses:
            return (f"misses its {self.performance.objective} targets against the PID: "
                    + ", ".join(misses))
        return None

    def proven(self) -> bool:
        return self.shortfall() is None

    def to_dict(self) -> dict:
        return {"vehicle": self.vehicle, "flight": self.flight, "seeds": self.seeds,
                "command": self.command, "groups": [g.to_dict() for g in self.groups],
                "performance": self.performance.to_dict()}

    @classmethod
    def from_dict(cls, raw, source: str) -> RobustnessCard:
        """The card in a policy's metadata; a ConfigError naming ``source`` and the field
        for anything malformed."""
        def fail(field: str, why: str):
            raise ConfigError(f"{CARD_KEY}.{field}: {why}", source=source)

        if not isinstance(raw, dict):
            fail("", "must be a mapping")
        for key, kind in (("vehicle", dict), ("flight", str), ("seeds", dict),
                          ("command", str), ("groups", list)):
            if not isinstance(raw.get(key), kind):
                fail(key, f"missing or not a {kind.__name__}")
        if not raw["groups"]:
            fail("groups", "empty")
        groups = []
        for i, g in enumerate(raw["groups"]):
            if not isinstance(g, dict):
                fail(f"groups[{i}]", "must be a mapping")
            try:
                result = GroupResult(str(g["group"]), float(g["settled"]),
                                     str(g["worst_case"]), float(g["hold_m"]),
                                     float(g["hold_rad"]))
            except (KeyError, TypeError, ValueError) as err:
                fail(f"groups[{i}]", f"needs group, settled, worst_case, hold_m, hold_rad "
                                     f"({err})")
            if not 0.0 <= result.settled <= 1.0 or math.isnan(result.settled):
                fail(f"groups[{i}].settled", f"{g['settled']} is not a share in [0, 1]")
            groups.append(result)
        return cls(raw["vehicle"], raw["flight"], raw["seeds"], raw["command"], tuple(groups),
                   Performance.from_dict(raw.get("performance"), fail))


def card_of(policy) -> RobustnessCard | None:
    """The policy's card, None if it has none (ConfigError if it is malformed)."""
    raw = policy.metadata.get(CARD_KEY)
    return None if raw is None else RobustnessCard.from_dict(raw, policy.source)


def unproven_reason(policy, vehicle) -> str | None:
    """None if the policy's card proves it on ``vehicle`` (:meth:`RobustnessCard.shortfall`,
    the card's vehicle and flight this policy's); otherwise one line that says why, naming
    the worst case or the targets missed."""
    card = card_of(policy)
    if card is None:
        return "it has no robustness card (make card writes one)"
    if card.vehicle.get("fingerprint") != vehicle.identity()["fingerprint"]:
        return (f"its robustness card is for {card.vehicle.get('name', '?')} "
                f"({card.vehicle.get('fingerprint', '?')}), not {vehicle.name}")
    if card.flight != flight_fingerprint(policy):
        return "its robustness card was written for other weights (make card rewrites it)"
    shortfall = card.shortfall()
    return None if shortfall is None else f"its robustness card {shortfall}"
