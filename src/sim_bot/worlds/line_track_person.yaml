# The yellow loop of line_track_yellow with a person beside it: the astronaut portrait as a
# 0.5 m poster standing 0.3 m right of the right-hand straight. The robot meets it after the
# first bend. The camera tilts 12 degrees down: the line stays in the lower image and the
# poster in the upper half.
name: line_track_person
description: yellow line loop with a person standing beside it (Looking For Something On The Line)
robot: jetbot
start: {x: 0.0, y: -0.75, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 12}
bounds: [-2.2, -1.6, 2.2, 1.6]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
lines:
  - {rounded_rect: {center: [0.0, 0.0], size: [2.5, 1.5], radius_m: 0.4}, width_m: 0.03, color: [0, 220, 255]}
walls:
  - {room: [-2.2, -1.6, 2.2, 1.6], height_m: 0.4, color: [215, 200, 170]}
targets:
  - {name: person, kind: person, photo: astronaut, height_m: 0.5, x: 1.55, y: 0.35, radius_m: 0.15}
