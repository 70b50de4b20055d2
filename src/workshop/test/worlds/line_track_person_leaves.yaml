# line_track_person (sim_bot/worlds) with a person who walks away on /sim_bot/start_motion:
# the astronaut poster stands 0.3 m right of the right-hand straight, then walks past the
# robot's right side to the bottom-right corner of the room, out of the camera's view from
# wherever the robot stopped for it, and stays there. Used by line_follow_with_detection_resume.test.
name: line_track_person_leaves
description: yellow line loop, a person beside it who leaves on start_motion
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
  - name: person
    kind: person
    photo: astronaut
    height_m: 0.5
    x: 1.55
    y: 0.35
    radius_m: 0.15
    motion: {start: manual, speed_mps: 0.6, waypoints: [[1.95, -1.35]]}
