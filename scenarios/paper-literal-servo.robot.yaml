# The prototype with the servo bounds exactly as the paper prints them
# (section II.D: "speed of rotation bounded at 1.130 rad/s and its acceleration
# smoothed"). With so slow a servo the robot cannot excite its resonance and
# does not move; kept so that this can be checked. 1.130 may have meant
# revolutions per second (7.1 rad/s), close to the default robot's servo.
format: tetrabot-robot
version: 1
extends: default
name: paper-literal-servo
actuator:
  max_speed: 1.130         # rad/s; paper, II.D, taken literally
  max_acceleration: 50.0   # rad/s^2; assumption: "smoothed"
