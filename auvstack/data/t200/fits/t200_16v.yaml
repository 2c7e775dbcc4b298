model: T200 electrical power, 4th-order polynomial per half (auvstack/power.py)
source: Blue Robotics T200 Public Performance Data, 10-20 V, September 2019
voltage: 16.0
dead_band_us:
- 1472.0
- 1528.0
dead_band_treatment: P = 0 W inside; each half fitted from its edge with no constant
  term and non-negative coefficients
scale_us: 100.0
forward_coefficients:
- 0.8671418137066956
- 20.64827045058045
- 1.7546379757533188
- 0.06510782957880522
reverse_coefficients:
- 2.383690898162052
- 17.022915805984876
- 2.990377703909794
- 0.006559307348658469
fit_report:
  points: 201
  rmse_w: 1.7946893580896528
  max_error_w: 10.86123049273641
  max_error_at_pwm_us: 1100.0
