# Ablation (seeded g99 b512): the shipped TQC-HP recipe (γ 0.99) with batch 512 instead of 256
# (less gradient noise at the hold, fewer steps in the hour) — README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-g99-b512
batch_size: 512
gamma: 0.99
env: {reward: tqc-hp}
demonstrations: {demonstrator_twist_limit_scale: null}
