# The shipped TQC-HP recipe over three seeds (about 1 h per seed; two at a time on a
# 2-core machine halve each one's steps per hour: run it on a cluster, RAY_ADDRESS=...).
name: seeds-tqc-hp
base: learning/config/train_tqc_hp.yaml
seeds: [1, 2, 3]
protocols: [grid, goals]
cpus_per_trial: 1
