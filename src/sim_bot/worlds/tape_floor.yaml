# Strips of tape across the floor (5 cm blue, 3 cm yellow): they do not end the floor. 5 m x 3 m
# room with cream walls; the robot starts at the west end facing east.
name: tape_floor
description: tape strips across the floor of a room
robot: jetbot
start: {x: -1.9, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20, hfov_deg: 62}
bounds: [-2.5, -1.5, 2.5, 1.5]
floor: {color: [150, 155, 160], texture: gravel, texture_contrast: 0.08}
lines:
  - {points: [[-1.2, -1.5], [-1.2, 1.5]], width_m: 0.05, color: [160, 90, 30]}
  - {points: [[0.2, -1.5], [0.6, 1.5]], width_m: 0.03, color: [40, 200, 230]}
walls:
  - {room: [-2.5, -1.5, 2.5, 1.5], height_m: 0.5, color: [215, 200, 170]}
