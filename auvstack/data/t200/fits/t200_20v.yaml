model: T200 electrical power, 4th-order polynomial per half (auvstack/power.py)
source: Blue Robotics T200 Public Performance Data, 10-20 V, September 2019
voltage: 20.0
dead_band_us:
- 1476.0
- 1528.0
dead_band_treatment: P = 0 W inside; each half fitted from its edge with no constant
  term and non-negative coefficients
scale_us: 100.0
forward_coefficients:
- 0.0
- 25.044529801073708
- 5.458538137494468
- 0.0
reverse_coefficients:
- 0.0
- 22.233327992076546
- 6.152810500883037
- 0.023064102374242147
fit_report:
  points: 201
  rmse_w: 2.8226753660128874
  max_error_w: 7.231984673766618
  max_error_at_pwm_us: 1244.0
