"""Waypoint missions over LCM: a mission file (:mod:`mission_runner.mission_file`) flown
by publishing GOAL for each leg and watching NAV, POWER and CONTROLLER_STATUS
(:mod:`mission_runner.runner`)."""
