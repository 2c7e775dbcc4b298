# robust_no_delay_hp.yaml with critics that also see the episode's model (the asymmetric
# actor-critic, env.critic_observation; sweeps/robust_privileged.yaml).
base: results/ablation/robust_no_delay_hp.yaml
name: robust-privileged-critic-hp
env:
  critic_observation: privileged
