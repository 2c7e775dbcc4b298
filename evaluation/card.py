"""``make card``: write a policy's robustness card (:mod:`controller_node.card`) into its file,
and the docs' tables of the shipped policies' cards.

    python -m evaluation.card POLICY [POLICY ...] [--vehicle V] [--robustness FILE.json]
    python -m evaluation.card --all [--robustness FILE.json ...]
    python -m evaluation.card --tables [--check]

A POLICY is a shipped name (``tqc-hp``, ``tqc-hp-robust`` ...) for ``--vehicle`` or a
``.safetensors`` path. Without ``--robustness`` the robustness protocol
(``evaluation.robustness``, 20 cases of the vehicle's 729 grid, about 8 min per policy on
one core) flies the policy; with it, the card is taken from that output of ``make eval
ARGS=--robustness`` (``robustness.json``), matched to the policy by its flight fingerprint.
``--tables`` rewrites the blocks between ``<!-- cards:VEHICLE -->`` (or
``<!-- cards:summary -->``, every vehicle) and ``<!-- /cards -->`` in README.md and
docs/vehicle.md from the shipped policies' cards;
``--check`` only says whether they are current (exit 1 if not).
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np

from auvstack import REPO_ROOT
from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from controller_node.card import (
    CARD_KEY,
    ENERGY_SAVING,
    PERFORMANCE_KEYS,
    POSITION_SLACK,
    PROVEN_SETTLED,
    GroupResult,
    Performance,
    RobustnessCard,
    card_of,
    flight_fingerprint,
    objective_of,
)
from controller_node.controllers import POLICY_NAMES, shipped_policy_path
from controller_node.policy_export import MLPPolicy, restamp

#: the docs whose card tables ``--tables`` regenerates
CARD_DOCS = ("README.md", "docs/vehicle.md")
VEHICLES = ("mola", "bluerov2_heavy")
PROTOCOL_COMMAND = "python -m evaluation.card"
NOMINAL_CASE = "nominal"  # the robustness protocol's case on the vehicle's own model


def _plain(x):
    """A result's value as JSON holds it: a count an int, a (mean, std) its mean."""
    if isinstance(x, (str, int)):
        return x
    if isinstance(x, (list, tuple)):
        x = x[0]
    return int(x) if isinstance(x, np.integer) else float(x)


def robustness_record(by_name: dict[str, list[dict]], vehicle, command: str) -> dict:
    """``robustness.json``: each controller's per-case results (settled, episodes, final
    hold, Table II means), with the flight fingerprint and training seed of a policy."""
    from controller_node.controllers import load_controller

    controllers = {}
    for name, results in by_name.items():
        policy = getattr(load_controller(name, vehicle), "policy", None)
        controllers[name] = {
            "flight": None if policy is None else flight_fingerprint(policy),
            "seed": None if policy is None else policy.metadata.get("seed"),
            "cases": [{k: _plain(v) for k, v in r.items()}
                      for r in results]}
    return {"command": command, "vehicle": vehicle.identity(), "controllers": controllers}


def card_from_cases(results: list[dict], vehicle_identity: dict, flight: str, seeds: dict,
                    command: str, objective: str, pid: dict) -> RobustnessCard:
    """Reduce per-case results (``evaluation.robustness.fly_every_case``) to the card: per
    group the settled share of its worst case and the worst mean final hold; the nominal
    case's Table II means against the PID's (``pid``, :func:`pid_performance`)."""
    by_group: dict[str, list[dict]] = {}
    for r in results:
        by_group.setdefault(r["group"], []).append(r)
    groups = []
    for group, members in by_group.items():
        worst = min(members, key=lambda r: r["settled"] / r["episodes"])
        held = [r for r in members if r["settled"]]
        groups.append(GroupResult(
            group, worst["settled"] / worst["episodes"], worst["case"],
            max((float(r["final_m"]) for r in held), default=float("nan")),
            max((float(r["final_rad"]) for r in held), default=float("nan"))))
    nominal = next((r for r in results if r["case"] == NOMINAL_CASE), None)
    if nominal is None:
        raise ConfigError(f"the robustness results hold no '{NOMINAL_CASE}' case: the card "
                          f"needs its Table II means")
    performance = Performance(objective, {k: float(_plain(nominal[k])) for k in
                                          PERFORMANCE_KEYS}, pid)
    return RobustnessCard(vehicle_identity, flight, seeds, command, tuple(groups), performance)


_PID_PERFORMANCE: dict[str, dict] = {}  # vehicle fingerprint -> the PID's means


def pid_performance(vehicle) -> dict:
    """The vehicle's tuned PID's Table II means on its grid: the robustness protocol's
    nominal case, flown once per vehicle file (a couple of seconds)."""
    from evaluation.robustness import cases, fly
    from power_monitor.model import PowerModel

    key = vehicle.identity()["fingerprint"]
    if key not in _PID_PERFORMANCE:
        nominal = next(c for c in cases(vehicle) if c.label == NOMINAL_CASE)
        r = fly(nominal, "pid", PowerModel(vehicle.supply_voltage), vehicle)
        _PID_PERFORMANCE[key] = {k: float(_plain(r[k])) for k in PERFORMANCE_KEYS}
    return dict(_PID_PERFORMANCE[key])


def protocol_seeds(policy: MLPPolicy) -> dict:
    from evaluation.robustness import DEAD_RECKONING_SEED, RANDOMISED_SEED

    return {"training": policy.metadata.get("seed"), "randomised_model": RANDOMISED_SEED,
            "sensor_noise": DEAD_RECKONING_SEED}


def card_from_protocol(path: Path, vehicle, say=print) -> RobustnessCard:
    """Fly the robustness protocol with the policy file ``path`` and make its card."""
    from evaluation.robustness import fly_every_case

    policy = MLPPolicy.load(path)
    objective = objective_of(policy)
    results = fly_every_case(str(path), vehicle, lambda line: say(f"{path.parent.name}: {line}"))
    shown = path.relative_to(REPO_ROOT) if path.is_relative_to(REPO_ROOT) else path
    command = f"{PROTOCOL_COMMAND} {shown} --vehicle {vehicle.name.lower()}"
    return card_from_cases(results, vehicle.identity(), flight_fingerprint(policy),
                           protocol_seeds(policy), command, objective, pid_performance(vehicle))


def card_from_record(path: Path, record: dict, source: str, vehicle) -> RobustnessCard | None:
    """The card of the policy file ``path`` from a ``robustness.json`` record, None if the
    record holds no controller that flew this policy (its flight fingerprint)."""
    policy = MLPPolicy.load(path)
    flight = flight_fingerprint(policy)
    for entry in record.get("controllers", {}).values():
        if entry.get("flight") == flight:
            return card_from_cases(entry["cases"], record["vehicle"], flight,
                                   protocol_seeds(policy), record["command"],
                                   objective_of(policy), pid_performance(vehicle))
    return None


def write_card(path: Path, card: RobustnessCard) -> None:
    """Write ``card`` into the policy file ``path`` (its safetensors record) and the
    ``meta.json`` beside it, if there is one."""
    policy = MLPPolicy.load(path)
    meta = {**policy.metadata, CARD_KEY: card.to_dict()}
    restamp(path, path, meta)
    meta_json = path.parent / "meta.json"
    if meta_json.is_file():
        on_disk = json.loads(meta_json.read_text())
        meta_json.write_text(json.dumps({**on_disk, CARD_KEY: card.to_dict()}, indent=2,
                                        sort_keys=True))


def load_records(paths: list[str]) -> list[tuple[str, dict]]:
    records = []
    for p in paths:
        try:
            records.append((p, json.loads(Path(p).read_text())))
        except FileNotFoundError:
            raise ConfigError("robustness output not found (make eval ARGS=--robustness "
                              "writes robustness.json)", source=p) from None
        except json.JSONDecodeError as err:
            raise ConfigError(f"not JSON ({err})", source=p) from None
    return records


def card_for(path: Path, vehicle, records: list[tuple[str, dict]], say=print) -> RobustnessCard:
    """The card from the first record that flew this policy; the protocol, flown now, when
    no record was given. A record given that lacks it is an error (flying 8 min silently
    instead would hide a stale file)."""
    if not records:
        return card_from_protocol(path, vehicle, say)
    for source, record in records:
        card = card_from_record(path, record, source, vehicle)
        if card is not None:
            return card
    raise ConfigError(f"no controller in {', '.join(s for s, _ in records)} flew this policy "
                      f"(flight {flight_fingerprint(MLPPolicy.load(path))}): run make eval "
                      f"ARGS=--robustness with it", source=str(path))


def shipped_policies() -> list[tuple[str, str, Path]]:
    """(vehicle, name, path) of every shipped policy."""
    return [(v, n, shipped_policy_path(n, v)) for v in VEHICLES for n in POLICY_NAMES
            if shipped_policy_path(n, v).is_file()]


def against_pid(card: RobustnessCard) -> str:
    """The card's objective and its measured changes against the PID, in one cell."""
    perf = card.performance
    pct = perf.pct
    if perf.objective == "precision":
        figures = f"z {pct('rmse_z')}, θ {pct('rmse_theta')}, t_s {pct('settling_time_s')}"
    else:
        figures = (f"power {pct('mean_power_w')}, RMSE x / y / z {pct('rmse_x')} / "
                   f"{pct('rmse_y')} / {pct('rmse_z')}")
    return f"{perf.objective}: {figures}{'' if not perf.misses() else ' (short)'}"


def verdict(card: RobustnessCard | None) -> str:
    """Whether controller_node flies the policy on dead reckoning, and if not, in brief why."""
    if card is None:
        return "refused: no card"
    unsettled = card.unsettled()
    if unsettled is not None:
        return f"refused: {100 * unsettled.settled:.1f} % in {unsettled.worst_case}"
    return "refused: short of its targets" if card.performance.misses() else "flies"


CARDS_RULE = (f"a policy below {100 * PROVEN_SETTLED:g} % settled in any case group's worst "
              f"case, or short of its objective's targets against the vehicle's tuned PID on "
              f"its grid (precision: lower z and θ RMSE and t_s; energy: ≥ "
              f"{100 * ENERGY_SAVING:g} % less power with each position RMSE within "
              f"+{100 * POSITION_SLACK:g} %), is refused on dead reckoning, as on a vehicle")


def cards_table(vehicle_name: str) -> str:
    """The markdown table of a vehicle's shipped policies' cards: settled share per group
    (worst case), worst final hold, the targets against the PID, and whether
    controller_node flies it on a vehicle."""
    rows = [(n, card_of(MLPPolicy.load(p))) for v, n, p in shipped_policies()
            if v == vehicle_name]
    groups = list(dict.fromkeys(g.group for _, c in rows if c for g in c.groups))
    lines = ["| policy | " + " | ".join(groups)
             + " | worst hold (m / rad) | against the PID | on a vehicle |",
             "|---|" + "---|" * (len(groups) + 3)]
    for name, card in rows:
        if card is None:
            lines.append(f"| `{name}` | " + " | ".join("–" for _ in groups)
                         + f" | – | – | {verdict(card)} |")
            continue
        by = {g.group: g for g in card.groups}
        cells = [f"{100 * by[g].settled:.1f} %" if g in by else "–" for g in groups]
        hold_m, hold_rad = card.worst_hold()
        lines.append(f"| `{name}` | " + " | ".join(cells) + f" | {hold_m:.3f} / "
                     f"{hold_rad:.3f} | {against_pid(card)} | {verdict(card)} |")
    return (f"Settled share of each group's worst case, from the policies' robustness cards "
            f"(`make cards` regenerates this table); {CARDS_RULE}:\n\n"
            + "\n".join(lines) + "\n")


def cards_summary() -> str:
    """The README's table: one row per shipped policy of either vehicle, its weakest case
    group, worst final hold, the targets against the PID and whether controller_node flies
    it on a vehicle."""
    lines = ["| vehicle | policy | weakest group: settled | worst hold (m / rad) | "
             "against the PID | on a vehicle |", "|---|---|---|---|---|---|"]
    for vehicle_name, name, path in shipped_policies():
        card = card_of(MLPPolicy.load(path))
        if card is None:
            lines.append(f"| {vehicle_name} | `{name}` | – | – | – | {verdict(card)} |")
            continue
        weakest = card.weakest()
        hold_m, hold_rad = card.worst_hold()
        where = "every group" if weakest.settled == 1.0 else weakest.group
        lines.append(f"| {vehicle_name} | `{name}` | {where}: "
                     f"{100 * weakest.settled:.1f} % | {hold_m:.3f} / {hold_rad:.3f} | "
                     f"{against_pid(card)} | {'flies' if card.proven() else 'refused'} |")
    return (f"From the policies' robustness cards (`make cards` regenerates this table): "
            f"{CARDS_RULE}.\n\n" + "\n".join(lines) + "\n")


def card_block(name: str) -> str:
    """A card block's table: ``summary`` (every vehicle) or one vehicle's, per group."""
    return cards_summary() if name == "summary" else cards_table(name)


BLOCK = re.compile(r"(<!-- cards:(\w+) -->\n)(.*?)(<!-- /cards -->)", re.S)


def rewrite_tables(check: bool) -> list[str]:
    """Rewrite (or with ``check`` compare) every card block in :data:`CARD_DOCS`; returns
    the files that changed (or would)."""
    stale = []
    for doc in CARD_DOCS:
        path = REPO_ROOT / doc
        text = path.read_text()
        new = BLOCK.sub(lambda m: m.group(1) + card_block(m.group(2)) + m.group(4), text)
        if new != text:
            stale.append(doc)
            if not check:
                path.write_text(new)
    return stale


def resolve(spec: str, vehicle_name: str) -> Path:
    """A shipped policy's name for the vehicle, or a policy path (a folder holding
    ``policy.safetensors`` will do)."""
    if spec in POLICY_NAMES:
        return shipped_policy_path(spec, vehicle_name)
    path = Path(spec)
    if path.is_dir():
        path = path / "policy.safetensors"
    if path.suffix != ".safetensors":
        raise ConfigError(f"'{spec}': give a shipped name ({', '.join(POLICY_NAMES)}) or a "
                          f".safetensors policy")
    return path.resolve()


def build_parser() -> OneLineArgumentParser:
    p = OneLineArgumentParser(prog="evaluation.card", description=__doc__)
    p.add_argument("policies", nargs="*", help="shipped names or .safetensors paths")
    p.add_argument("--vehicle", default="mola", help="the vehicle of shipped names")
    p.add_argument("--all", action="store_true", help="every shipped policy, both vehicles")
    p.add_argument("--robustness", action="append", default=[], metavar="FILE.json",
                   help="take the cards from this make eval ARGS=--robustness output "
                        "(repeatable) instead of flying the protocol")
    p.add_argument("--tables", action="store_true",
                   help="rewrite the card tables in README.md and docs/vehicle.md")
    p.add_argument("--check", action="store_true", help="with --tables: only compare")
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)

    def body():
        from auvstack.vehicle import load_vehicle

        if not (args.policies or args.all or args.tables):
            raise ConfigError("give POLICY names or paths, --all, or --tables")
        records = load_records(args.robustness)
        targets = [(v, p) for v, _, p in shipped_policies()] if args.all else \
            [(args.vehicle, resolve(s, load_vehicle(args.vehicle).name)) for s in args.policies]
        for vehicle_key, path in targets:
            vehicle = load_vehicle(vehicle_key)
            card = card_for(path, vehicle, records)
            write_card(path, card)
            weakest = card.weakest()
            shortfall = card.shortfall()
            print(f"card: {path.parent.name}: "
                  f"{'proven' if shortfall is None else 'unproven: ' + shortfall}; weakest "
                  f"{weakest.group} {100 * weakest.settled:.1f} % ({weakest.worst_case}); "
                  f"{against_pid(card)}")
        if args.tables:
            stale = rewrite_tables(args.check)
            if args.check and stale:
                print(f"card tables out of date in {', '.join(stale)}: run make cards")
                return 1
            print(f"card tables: {'rewrote ' + ', '.join(stale) if stale else 'current'}")
        return 0

    return run_main("evaluation.card", body)


if __name__ == "__main__":
    sys.exit(main())
