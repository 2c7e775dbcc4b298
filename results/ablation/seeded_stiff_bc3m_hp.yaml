# Ablation (seeded stiff, bc 3 M): the seeded-stiff row with the pull to the demonstrations
# fading to 0 at 3 M env steps instead of 1 M; seeded by the attitude-stiff PID
# (config/pid_demo_hp.yaml, tools/pid_demonstrator.py) instead of the tuned one; README, "Ablation".
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-bc3m
net_arch: [256, 256]
demonstrations: {dagger_iterations: 8, bc_saturation_weight: null}
