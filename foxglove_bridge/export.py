"""``make mcap LOG=FILE.lcmlog [OUT=FILE.mcap]``: an LCM log as an MCAP file for Foxglove.

    python -m foxglove_bridge.export LOG.lcmlog [OUT.mcap] [--prefix MOLA] [--vehicle mola]

The same topics and schemas as the live bridge (:mod:`foxglove_bridge.scene`), stamped
with the log's own timestamps, and every LCM message kept as it was on
``/lcm/<CHANNEL>`` for lossless replay. Prints the messages per second it converted.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError

PROG = "foxglove_bridge.export"


def export(log_path: str | Path, out_path: str | Path, vehicle_name: str = "mola",
           prefix: str = "MOLA") -> dict:
    """Convert; returns counts per LCM channel, rejected ones and the wall time."""
    import foxglove
    import lcm

    from auvstack.vehicle import load_vehicle
    from foxglove_bridge.scene import Translator

    try:
        log = lcm.EventLog(str(log_path), "r")
    except OSError as err:
        raise ConfigError(f"cannot read LCM log ({err})", source=str(log_path)) from None
    context = foxglove.Context()
    t0 = time.perf_counter()
    counts: dict[str, int] = {}
    with foxglove.open_mcap(str(out_path), allow_overwrite=True, context=context):
        translator = Translator(context, load_vehicle(vehicle_name), prefix)
        last_ns = 0
        for event in log:
            last_ns = event.timestamp * 1000
            translator.handle(event.channel, event.data, last_ns)
            counts[event.channel] = counts.get(event.channel, 0) + 1
        translator.publish_stats(last_ns)
    log.close()
    return {"counts": counts, "rejected": dict(translator.rejected),
            "wall_s": time.perf_counter() - t0}


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("log", help="an LCM log (lcm-logger, make run-sim's runs/logs/*.lcmlog)")
    p.add_argument("out", nargs="?", default=None, help="the MCAP file (default: LOG.mcap)")
    p.add_argument("--prefix", default="MOLA", help="the vehicle's channel prefix")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    args = p.parse_args(argv)

    def body():
        log = Path(args.log)
        if not log.is_file():
            raise ConfigError("file not found", source=str(log))
        out = Path(args.out) if args.out else log.with_suffix(".mcap")
        report = export(log, out, args.vehicle, args.prefix)
        n = sum(report["counts"].values())
        rejected = sum(report["rejected"].values())
        print(f"{log} -> {out}: {n} LCM messages on {len(report['counts'])} channels in "
              f"{report['wall_s']:.2f} s ({n / max(report['wall_s'], 1e-9):.0f} messages/s); "
              f"{rejected} could not be decoded (kept raw)")
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
