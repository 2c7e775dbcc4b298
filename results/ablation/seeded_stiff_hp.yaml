# Ablation (seeded stiff): the γ 0.99 TQC-HP recipe seeded by the attitude-stiff PID
# (config/pid_demo_hp.yaml, tools/pid_demonstrator.py) instead of the tuned one; README, "Ablation".
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff
net_arch: [256, 256]
demonstrations: {dagger_iterations: 8, bc_weight_until_env_steps: 1000000, bc_saturation_weight: null}
