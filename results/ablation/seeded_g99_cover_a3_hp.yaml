# Ablation (seeded g99 cover a3): γ 0.99, `cover` starts and the actor at 0.3× the critics'
# learning rate instead of 0.1× — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-g99-cover-a3
gamma: 0.99
demonstrations: {actor_learning_rate_scale: 0.3, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp, start_distribution: cover}
