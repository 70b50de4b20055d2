# A closed line track (rounded rectangle 2.5 m x 1.5 m, corner radius 0.4 m, 3 cm wide) painted
# yellow on a light warm-grey textured floor, in a 4.4 m x 3.2 m room. The robot starts on the line,
# at the middle of the bottom straight, driving east (counter-clockwise round the loop).
# Line colour BGR [0, 220, 255] lies inside the line_follow HSV range for "yellow"; the floor lies outside
# every line colour's range.
name: line_track_yellow
description: closed yellow line loop for Follow The Line
robot: jetbot
start: {x: 0.0, y: -0.75, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 25}   # tilted down so the line fills the lower image
bounds: [-2.2, -1.6, 2.2, 1.6]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
lines:
  - {rounded_rect: {center: [0.0, 0.0], size: [2.5, 1.5], radius_m: 0.4}, width_m: 0.03, color: [0, 220, 255]}
walls:
  - {room: [-2.2, -1.6, 2.2, 1.6], height_m: 0.4, color: [215, 200, 170]}
