"""The lab's SB3 algorithms: TQC, SAC and TD3 through SB3's extension point, ``train()``.

Each class here is the library's own algorithm with one override of ``train()``:

- it counts the gradient steps taken (``gradient_steps_done``, saved with the model),
  which meta.json records;
- for TQC and SAC, with a ``regulariser`` set (:func:`learning.demonstrations.
  regularise_actor`), the actor learns under it: while ``regulariser.frozen`` its
  parameters take no gradient, so the actor's optimizer leaves them (and its own
  moments) as they are; afterwards the regulariser's hooks run around every step of
  the actor's optimizer (``torch.optim.Optimizer.register_step_pre_hook``).

The regulariser holds the demonstration pairs, so it is left out of the saved model; a
resumed run sets it again from the run folder's ``demonstrations.npz``.

``PrivilegedCriticTQCPolicy`` and ``PrivilegedCriticSACPolicy`` are the asymmetric
actor-critic of Pinto et al. 2018: the environment's observation is the policy's followed
by entries only the critics see (``learning.env.privileged_observation``); the actor reads
the first ``actor_obs_dim`` of them, so the exported actor is the runtime's as ever.
"""

from __future__ import annotations

import torch as th
from gymnasium import spaces
from sb3_contrib import TQC
from sb3_contrib.tqc.policies import TQCPolicy
from stable_baselines3 import SAC, TD3
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.sac.policies import SACPolicy


class PolicyObservation(BaseFeaturesExtractor):
    """The policy's part of the environment's observation: its first ``features_dim``
    entries (no weights)."""

    def __init__(self, observation_space: spaces.Box, features_dim: int):
        if not 0 < features_dim <= observation_space.shape[0]:
            raise ValueError(f"actor_obs_dim {features_dim} must be in 1..."
                             f"{observation_space.shape[0]} (the observation's size)")
        super().__init__(observation_space, features_dim)

    def forward(self, observations: th.Tensor) -> th.Tensor:
        return observations[..., :self.features_dim]


class PrivilegedCritic:
    """Policy mixin: the actor sees the first ``actor_obs_dim`` entries, the critics all."""

    def __init__(self, *args, actor_obs_dim: int, **kwargs):
        self.actor_obs_dim = int(actor_obs_dim)  # before super(): _build makes the actor
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor=None):
        return super().make_actor(PolicyObservation(self.observation_space, self.actor_obs_dim))

    def _get_constructor_parameters(self) -> dict:
        return {**super()._get_constructor_parameters(), "actor_obs_dim": self.actor_obs_dim}


class PrivilegedCriticTQCPolicy(PrivilegedCritic, TQCPolicy):
    """sb3-contrib's TQC policy with the critics' own observation entries."""


class PrivilegedCriticSACPolicy(PrivilegedCritic, SACPolicy):
    """SB3's SAC policy with the critics' own observation entries."""


class CountedTrain:
    """Mixin: ``gradient_steps_done``, the gradient steps ``train()`` has taken."""

    gradient_steps_done: int = 0

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        super().train(gradient_steps, batch_size)
        self.gradient_steps_done += gradient_steps


class DemoRegularised(CountedTrain):
    """Mixin: the actor learns under ``regulariser`` (an ActorRegulariser), if set."""

    regulariser = None

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "regulariser"]

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        reg = self.regulariser
        if reg is None:
            return super().train(gradient_steps, batch_size)
        if reg.frozen(self.num_timesteps):
            self.actor.requires_grad_(False)  # no gradient: the optimizer skips them
            try:
                return super().train(gradient_steps, batch_size)
            finally:
                self.actor.requires_grad_(True)
        optimizer = self.actor.optimizer
        handles = (optimizer.register_step_pre_hook(
                       lambda opt, args, kwargs: reg.before_step(opt, self.num_timesteps)),
                   optimizer.register_step_post_hook(
                       lambda opt, args, kwargs: reg.after_step(opt)))
        try:
            return super().train(gradient_steps, batch_size)
        finally:
            for handle in handles:
                handle.remove()


class LabTQC(DemoRegularised, TQC):
    """sb3-contrib's TQC (Kuznetsov et al. 2020) with the lab's ``train()``."""


class LabSAC(DemoRegularised, SAC):
    """SB3's SAC with the lab's ``train()``."""


class LabTD3(CountedTrain, TD3):
    """SB3's TD3, counting its gradient steps."""


ALGORITHMS = {"tqc": LabTQC, "sac": LabSAC, "td3": LabTD3}


def algorithm(name: str):
    """The class of a config's ``algo`` (tqc, sac or td3)."""
    return ALGORITHMS[name]


def load_model(algo: str, path, **kwargs):
    """A saved SB3 model of the config's ``algo`` (``kwargs`` go to SB3's ``load``).

    A model trained with ``n_steps`` > 1 is saved with SB3's ``NStepReplayBuffer`` and
    its ``n_steps`` and γ in ``replay_buffer_kwargs``; loading it, SB3 warns that
    ``n_steps`` "is ignored because a custom replay_buffer_class was passed", which is
    not so: the saved kwargs keep the n-step targets. That one warning is silenced here
    so that ``--resume`` and ``--ship-checkpoint`` do not report a lost setting."""
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"`n_steps=\d+` is ignored because a custom",
                                category=UserWarning)
        return algorithm(algo).load(path, **kwargs)
