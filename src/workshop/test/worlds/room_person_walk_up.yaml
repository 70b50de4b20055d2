# Follow the Leader up close, a standing person: the room_person room (the cameraman photo, 1.6 m
# tall) with the person 2.5 m ahead and 0.35 m to the left; the robot comes to rest about 0.1 m
# ahead of its start, facing them. On /sim_bot/start_motion they walk at 0.5 m/s to 1.4 m in
# front of that resting place, slow down to 0.25 m/s for the last 0.7 m, stand 0.7 m from it for
# 2 s and walk back home the same way. Their head leaves the camera's view at about 2 m (the
# camera is 10 cm above the floor); at 0.7 m it sees only the hem of their coat, left of the
# billboard's centre. Used by ftl_sim_up_close_walk.test.
name: room_person_walk_up
description: open room, a person who walks up to the robot and back on start_motion
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -6}
bounds: [-3.0, -2.5, 5.0, 2.5]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-3.0, -2.5, 5.0, 2.5], height_m: 2.5, color: [215, 200, 170]}
targets:
  - name: person
    kind: person
    photo: cameraman
    height_m: 1.6
    x: 2.5
    y: 0.35
    radius_m: 0.175
    motion: {start: manual, speed_mps: 0.5, waypoints: [[1.49, 0.14], [0.8, 0.0, 0.25, 2.0], [1.49, 0.14, 0.25], [2.5, 0.35]]}
