# robust_tuned_demo_ea.yaml with critics that also see the episode's model (the asymmetric
# actor-critic, env.critic_observation; sweeps/robust_privileged.yaml).
base: results/ablation/robust_tuned_demo_ea.yaml
name: robust-privileged-critic-ea
env:
  critic_observation: privileged
