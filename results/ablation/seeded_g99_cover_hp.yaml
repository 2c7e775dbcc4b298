# Ablation (seeded g99 cover): γ 0.99 and `cover` starts (the grid's attitudes: 44 % of its starts
# are 2-2.5 rad from level, 9 % of `wide`'s) — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-g99-cover
gamma: 0.99
env: {reward: tqc-hp, start_distribution: cover}
demonstrations: {demonstrator_twist_limit_scale: null}
