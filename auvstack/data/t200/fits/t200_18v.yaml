model: T200 electrical power, 4th-order polynomial per half (auvstack/power.py)
source: Blue Robotics T200 Public Performance Data, 10-20 V, September 2019
voltage: 18.0
dead_band_us:
- 1472.0
- 1528.0
dead_band_treatment: P = 0 W inside; each half fitted from its edge with no constant
  term and non-negative coefficients
scale_us: 100.0
forward_coefficients:
- 3.473108885234393
- 19.100391785362604
- 4.465876926484941
- 0.0
reverse_coefficients:
- 4.2585313122964115
- 18.559890215590965
- 4.5177557462194775
- 0.07644250315516131
fit_report:
  points: 201
  rmse_w: 2.682425018913695
  max_error_w: 12.018622444406105
  max_error_at_pwm_us: 1100.0
