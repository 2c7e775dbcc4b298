# Ablation (seeded n8): an earlier TQC-HP, the recipe of train_tqc_hp.yaml
# with γ 0.98 (results/ablation/seeded_n8_hp_394k_*; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-n8
env: {reward: tqc-hp}
demonstrations: {demonstrator_twist_limit_scale: null}
