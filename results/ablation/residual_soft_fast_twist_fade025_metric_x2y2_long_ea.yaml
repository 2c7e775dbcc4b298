# results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_ea.yaml trained for the
# whole hour the budget allows: three runs side by side for 60 min, each on 2/3 of a core,
# about 2.5 times the env steps of six runs for 50 min (its return was still rising)
# (sweeps/residual_soft_twist_fade025_metric_x2y2_long_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_ea.yaml
name: residual-soft-fast-twist-fade025-metric-x2y2-long-ea
max_wall_time_s: 3600
