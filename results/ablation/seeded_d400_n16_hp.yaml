# Ablation (seeded d400-n16): the shipped TQC-HP recipe with the BC weight reaching 0 at 400 k env
# steps and 16-step TD targets — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-d400-n16
n_steps: 16
demonstrations: {bc_weight_until_env_steps: 400000, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
