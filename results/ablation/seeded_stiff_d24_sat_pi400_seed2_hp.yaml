# Ablation (seed): the shipped TQC-HP's recipe (train_tqc_hp.yaml =
# results/ablation/seeded_stiff_d24_sat_pi400_hp.yaml) with seed 2 instead of 1, to see whether
# beating the PID in z, θ and t_s holds for another seed.
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d24-sat-pi400-seed2
seed: 2
