description: on the vehicle - no sim_node; the vehicle's own DVL, IMU and depth drivers (and the ESC bridge) publish the same channels
processes:
  - name: power
    command: ["{python}", "-m", "power_monitor", "--voltage", "16"]
    start_delay: 0.3
  - name: controller
    command: ["{python}", "-m", "controller_node", "--controller", "pid", "--clock", "wall", "--nav", "dead-reckoning"]
    respawn: true
  - name: logger
    command: ["lcm-logger", "-q", "-s", "--lcm-url={lcm_url}", "logs/hardware-%Y%m%d-%H%M%S.lcmlog"]
    lcm_args: false
