# Ablation: behaviour cloning of the PID's own flights only (no DAgger); the policy after 16 env steps (actor frozen) is the clone.
base: learning/config/train_tqc_ea.yaml
name: hp-bc-only
demonstrations: {dagger_iterations: 0, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
