model: T200 electrical power, 4th-order polynomial per half (auvstack/power.py)
source: Blue Robotics T200 Public Performance Data, 10-20 V, September 2019
voltage: 12.0
dead_band_us:
- 1464.0
- 1536.0
dead_band_treatment: P = 0 W inside; each half fitted from its edge with no constant
  term and non-negative coefficients
scale_us: 100.0
forward_coefficients:
- 0.0
- 14.098819543109684
- 0.46347953336645853
- 0.0
reverse_coefficients:
- 0.0
- 13.357241769810718
- 0.7219085959712588
- 0.0
fit_report:
  points: 201
  rmse_w: 0.9784433613653208
  max_error_w: 7.414711038062194
  max_error_at_pwm_us: 1100.0
