# A lawnmower survey of a 10 x 10 m area at 4 m, then 6 m depth: legs heading north,
# east, south and west, and one depth change. Fly it with
#   make run-mission MISSION=missions/survey.yaml [CONTROLLER=pid|tqc-hp|tqc-ea] [ARGS=--lockstep]
name: survey
start: {position: [0, 0, 4], yaw_deg: 0}
defaults: {tolerance_m: 0.3, tolerance_rad: 0.2, hold_s: 3, timeout_s: 60, on_timeout: abort}
waypoints:
  - {position: [10, 0, 4], yaw_deg: 0}      # north
  - {position: [10, 5, 4], yaw_deg: 90}     # east
  - {position: [0, 5, 4], yaw_deg: 180}     # south
  - {position: [0, 10, 4], yaw_deg: 90}     # east
  - {position: [10, 10, 4], yaw_deg: 0}     # north
  - {position: [10, 10, 6], yaw_deg: 0}     # down 2 m
  - {position: [10, 0, 6], yaw_deg: -90}    # west
  - {position: [0, 0, 6], yaw_deg: 180}     # south
  - {position: [0, 0, 4], yaw_deg: 0, hold_s: 5}   # up, home
