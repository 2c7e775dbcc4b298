# train_tqc_ea_robust.yaml with critics that also see the episode's model (the asymmetric
# actor-critic, env.critic_observation; sweeps/robust_privileged.yaml).
base: learning/config/train_tqc_ea_robust.yaml
name: robust-privileged-critic-ea
env:
  critic_observation: privileged
