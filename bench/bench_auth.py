"""make bench-auth: what authentication costs per command (sign on send, verify on receipt)."""

from __future__ import annotations

import time

import auvlcm
import numpy as np

from auvstack import auth, messages


def per_message_us(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def main(n: int = 20_000) -> None:
    key = bytes(range(32))
    signer, verifier = auth.Signer(key), auth.Verifier(key)
    pwm = messages.pwm_msg(np.full(8, 1600.0))
    plain = per_message_us(pwm.encode, n)
    sign = per_message_us(lambda: signer.sign("MOLA.THRUSTER_PWM", pwm), n)
    signed = [signer.sign("MOLA.THRUSTER_PWM", pwm) for _ in range(n)]
    it = iter(signed)
    verify = per_message_us(lambda: verifier.verify(
        "MOLA.THRUSTER_PWM", auvlcm.signed_thruster_pwm_t.decode(next(it))), n)
    decode = per_message_us(lambda: auvlcm.thruster_pwm_t.decode(pwm.encode()), n)
    print(f"THRUSTER_PWM (8 thrusters), {n} messages: encode {plain:.1f} µs; "
          f"encode + sign {sign:.1f} µs; decode {decode:.1f} µs; decode + verify {verify:.1f} µs")
    print(f"authentication adds {sign - plain:.1f} µs on send and {verify - decode:.1f} µs on "
          f"receipt per command ({len(signed[0])} B signed vs {len(pwm.encode())} B plain)")


if __name__ == "__main__":
    main()
