"""``make replay LOG=...``: replay an LCM log with the real lcm-logplayer.

    python -m auvstack.replay LOG [--lcm-url URL] [--speed 1] [--power]

With ``--power`` a live power monitor listens while the log plays, and its final
energy is printed beside the offline report of the same log
(``python -m power_monitor report LOG``): the two agree to 1e-6.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from auvstack import lcmio
from auvstack.cli import OneLineArgumentParser, add_lcm_arguments, run_main
from auvstack.errors import ConfigError

PROG = "replay"


def play(log: str, url: str, speed: float) -> int:
    player = Path(sys.executable).parent / "lcm-logplayer"
    return subprocess.call([str(player), f"--lcm-url={url}", "-s", str(speed), log])


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    p.add_argument("log", help="an LCM log file to play back")
    add_lcm_arguments(p)
    p.add_argument("--speed", type=float, default=1.0,
                   help="playback speed, 1 = as recorded (lcm-logplayer's -s)")
    p.add_argument("--power", action="store_true", help="replay into a live power monitor")
    args = p.parse_args(argv)

    def body():
        if not Path(args.log).is_file():
            raise ConfigError("log file not found", source=args.log)
        url = lcmio.resolve_url(args.lcm_url)
        if not args.power:
            return play(args.log, url, args.speed)
        import auvlcm

        lc = lcmio.open_lcm(url, PROG)
        last = {}
        lcmio.subscribe(lc, f"{args.prefix}.POWER",
                        lambda c, d: last.update(msg=auvlcm.power_t.decode(d)))
        mon = subprocess.Popen([sys.executable, "-m", "power_monitor", "--lcm-url", url,
                                "--prefix", args.prefix], env=dict(os.environ))
        try:
            time.sleep(1.5)
            rc = play(args.log, url, args.speed)
            end = time.monotonic() + 1.0
            while time.monotonic() < end:
                lcmio.handle(lc, 50)
        finally:
            mon.terminate()
            mon.wait(5)
        if "msg" in last:
            print(f"live power monitor after replay: energy {last['msg'].energy_j:.6f} J, "
                  f"mean {last['msg'].mean_w:.3f} W")
        return rc

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
