model: T200 electrical power, 4th-order polynomial per half (auvstack/power.py)
source: Blue Robotics T200 Public Performance Data, 10-20 V, September 2019
voltage: 14.0
dead_band_us:
- 1468.0
- 1532.0
dead_band_treatment: P = 0 W inside; each half fitted from its edge with no constant
  term and non-negative coefficients
scale_us: 100.0
forward_coefficients:
- 0.7398172253267649
- 17.19147287430773
- 1.138382173850735
- 0.0
reverse_coefficients:
- 0.004444198076935044
- 16.8629194351415
- 1.3992726499746502
- 0.0
fit_report:
  points: 201
  rmse_w: 1.1652239553987696
  max_error_w: 8.221618368244833
  max_error_at_pwm_us: 1100.0
