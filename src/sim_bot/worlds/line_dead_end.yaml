# A yellow line that ends: 1.5 m straight east, a left bend of radius 0.4 m, 0.7 m north, end.
# Beyond the end there is only floor; a line follower must stop when the line is lost.
name: line_dead_end
description: yellow line with a dead end (the follower must stop)
robot: jetbot
start: {x: -1.3, y: -0.7, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 25}
bounds: [-2.2, -1.6, 2.2, 1.6]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
lines:
  - {points: [[-1.4, -0.7], [0.4, -0.7], [0.4, 0.4]], corner_radius_m: 0.4, width_m: 0.03, color: [0, 220, 255]}
walls:
  - {room: [-2.2, -1.6, 2.2, 1.6], height_m: 0.4, color: [215, 200, 170]}
