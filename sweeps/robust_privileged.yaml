# Critics that see the episode's model (results/ablation/robust_privileged_critic_*.yaml)
# for the robust TQC-HP trained without delay and the robust TQC-EA, each evaluated on the
# grid, the goal protocol and every robustness case (results/sweeps/robust-privileged.md).
name: robust-privileged
base: [results/ablation/robust_privileged_critic_hp.yaml,
       results/ablation/robust_privileged_critic_ea.yaml]
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
