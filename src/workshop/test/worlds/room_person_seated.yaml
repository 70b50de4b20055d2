# Follow the Leader up close, a seated person: only their upper body shows (the astronaut photo,
# head and torso, 0.8 m tall, standing on a 0.45 m seat; the chair and legs are not drawn),
# 2.4 m ahead and 0.5 m to the left. From the camera, 10 cm above the floor and looking 6
# degrees up, their head leaves the frame at about 2 m while the box is still smaller than the
# desired size. On /sim_bot/start_motion the chair rolls at 0.3 m/s to 1.1 m ahead of the
# robot's resting place and 0.3 m to its right. Used by ftl_sim_up_close_seated.test.
name: room_person_seated
description: open room, a seated person (upper body) whose chair rolls closer on start_motion
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -6}
bounds: [-1.0, -2.5, 5.0, 2.5]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.0, -2.5, 5.0, 2.5], height_m: 2.5, color: [215, 200, 170]}
targets:
  - name: person
    kind: person
    photo: astronaut
    height_m: 0.8
    elevation_m: 0.45
    x: 2.4
    y: 0.5
    radius_m: 0.3
    motion: {start: manual, speed_mps: 0.3, waypoints: [[1.5, -0.2]]}
