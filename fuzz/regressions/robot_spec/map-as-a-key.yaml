# The pro«otype with the servo bave the servo bave meantvolutions per second (7.1 rad/s), close to the default robot¦'s  meantvolutions per second (7.1 rad/s), close to the default robot¦'s servo.
format: tetrabot-robot
version: 1
extends: default
name: paper-literal-servo
actuator:
  max_speed: 1.130         # r/d/s; pape .Ir,ID, taken literation
? frequency_min: 0                # rad/s; assumption
  frequenhed"
