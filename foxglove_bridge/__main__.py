"""python -m foxglove_bridge: serve the vehicle's LCM channels to Foxglove over WebSocket.

Subscribes to every channel of ``--prefix`` and serves Foxglove's WebSocket protocol on
``ws://HOST:PORT`` (default localhost:8765): open it in Foxglove with "Open connection"
-> "Foxglove WebSocket", and load ``foxglove_bridge/layout.json`` for the 3D view, the
error and power plots and the controller status. The topics are listed in
:mod:`foxglove_bridge.scene`. Garbage on any LCM channel is counted (``/bridge``) and
skipped; clients come and go without touching the LCM side.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time

from auvstack.cli import OneLineArgumentParser, add_lcm_arguments, run_main
from auvstack.errors import ConfigError

PROG = "foxglove_bridge"
STATS_PERIOD_S = 1.0


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    add_lcm_arguments(p)
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8765, help="WebSocket port (default 8765)")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    args = p.parse_args(argv)

    def body():
        import foxglove

        from auvstack import lcmio
        from auvstack.vehicle import load_vehicle
        from foxglove_bridge.scene import Translator

        if not 0 <= args.port <= 65535:
            raise ConfigError(f"--port {args.port}: expected 0-65535")
        vehicle = load_vehicle(args.vehicle)
        lc = lcmio.open_lcm(args.lcm_url, PROG)
        context = foxglove.Context()
        try:
            server = foxglove.start_server(name=f"{vehicle.name} ({args.prefix})",
                                           host=args.host, port=args.port, context=context)
        except Exception as err:  # the port in use, a bad address: one line
            raise ConfigError(f"cannot serve on {args.host}:{args.port}: {err}") from None
        translator = Translator(context, vehicle, args.prefix)
        lcmio.subscribe(lc, f"{args.prefix}\\..*",
                        lambda ch, data: translator.handle(ch, data, time.time_ns()))
        running = [True]

        def stop(signum, frame):
            running[0] = False

        signal.signal(signal.SIGTERM, stop)
        signal.signal(signal.SIGINT, stop)
        sys.stderr.write(f"{PROG}: {args.prefix}.* -> ws://{args.host}:{server.port}\n")
        sys.stderr.flush()
        next_stats = time.monotonic()
        while running[0]:
            lcmio.handle(lc, 100)
            if time.monotonic() >= next_stats:
                translator.publish_stats(time.time_ns())
                next_stats += STATS_PERIOD_S
        server.stop()
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
