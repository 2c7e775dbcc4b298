"""power_monitor: T200 PWM -> electrical watts (4th-order fit) and energy integration."""
