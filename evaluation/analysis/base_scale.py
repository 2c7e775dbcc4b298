"""Residual policies flown on their base PID at another ν_max scale, without training again.

    python evaluation/analysis/base_scale.py --factor 0.74/0.75 --out DIR POLICY.safetensors [...]

Each POLICY is a residual policy (:mod:`controller_node.residual`); its file records the
base PID it was trained on, ν_max scale applied. The copy written to DIR flies the same
network on that base with the outer loop's output limit ν_max × FACTOR
(:meth:`controller_node.pid.PIDGains.with_twist_limit`; a graded limit's schedule scales
with it), the tensors unchanged. FACTOR is relative to what the policy was trained on:
``0.74/0.75`` takes a policy trained on the base at ν_max × 0.75 to × 0.74. The base's own
scale is the family's lever along the power-accuracy front; this asks whether a trained
policy slides along the front with its base. Prints the ``make front`` command that flies
the copies beside that family.
"""

from __future__ import annotations

import sys
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from controller_node.pid import MAX_TWIST_LIMIT_SCALE
from controller_node.policy_export import MLPPolicy, restamp


def parse_factor(text: str) -> float:
    """``A`` or ``A/B``, a ratio of ν_max scales, in (0, MAX_TWIST_LIMIT_SCALE]."""
    top, sep, bottom = text.partition("/")
    try:
        factor = float(top) / float(bottom) if sep else float(top)
    except (ValueError, ZeroDivisionError):
        factor = float("nan")
    if not 0 < factor <= MAX_TWIST_LIMIT_SCALE:
        raise ConfigError(f"--factor '{text}': give a ν_max ratio in "
                          f"(0, {MAX_TWIST_LIMIT_SCALE:g}], e.g. 0.74/0.75")
    return factor


def label(policy_path: Path) -> str:
    """A sweep trial's file is ``TRIAL/policy.safetensors``: its trial names it."""
    return policy_path.parent.name if policy_path.stem == "policy" else policy_path.stem


def rescaled(policy_path: Path, factor: float, out_dir: Path) -> Path:
    """The copy of ``policy_path`` under ``out_dir`` whose base flies ν_max × ``factor``."""
    policy = MLPPolicy.load(policy_path)
    if policy.residual is None:
        raise ConfigError(f"{policy_path}: not a residual policy, it has no base PID to "
                          f"scale (controller_node.residual)")
    metadata = dict(policy.metadata,
                    residual=policy.residual.with_base_twist_limit(factor).to_dict())
    trial = label(policy_path)
    metadata["name"] = f"{metadata.get('name', trial)} base ν_max ×{factor:.4g}"
    return restamp(policy_path, out_dir / f"{trial}.safetensors", metadata)


def main(argv: list[str]) -> int:
    p = OneLineArgumentParser(prog="base_scale.py", description=__doc__.splitlines()[0])
    p.add_argument("policies", nargs="+", help="residual policy .safetensors files")
    p.add_argument("--factor", required=True,
                   help="ν_max × FACTOR of the base each was trained on (A or A/B)")
    p.add_argument("--out", required=True, help="folder for the copies (under runs/)")
    args = p.parse_args(argv)
    factor = parse_factor(args.factor)
    written = [rescaled(Path(f), factor, Path(args.out)) for f in args.policies]
    for path in written:
        print(f"base_scale.py: wrote {path}")
    print(f'make front ARGS="--family-allocation min-power --policies '
          f'{",".join(str(w) for w in written)} --out {args.out}/front"')
    return 0


if __name__ == "__main__":
    sys.exit(run_main("base_scale.py", lambda: main(sys.argv[1:])))
