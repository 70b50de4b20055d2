# Look Me In The Eyes rostest world: face_close's portrait (Grace Hopper, 0.6 m poster, face at
# ~0.45 m height, 0.7 m ahead), which on /sim_bot/start_motion steps 0.2 m to the robot's left,
# stands still, steps 0.4 m to the right, stands still, then walks straight away until the face
# is too small to be seen.
name: lmite_steps
description: a face 0.7 m ahead that steps left, then right, then walks away (LMITE rostest)
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -10}
bounds: [-1.5, -3.0, 12.0, 3.0]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.5, -3.0, 12.0, 3.0], height_m: 2.5, color: [215, 200, 170]}
targets:
  - name: person
    kind: person
    photo: grace_hopper
    height_m: 0.6
    x: 0.7
    y: 0.0
    radius_m: 0.15
    motion:
      start: manual
      waypoints:
        - [0.7, 0.2, 0.2, 4.0]     # step left: 0.2 m at 0.2 m/s (1 s), stand 4 s
        - [0.7, -0.2, 0.2, 4.0]    # step right: 0.4 m at 0.2 m/s (2 s), stand 4 s
        - [10.0, -0.2, 3.0]        # walk away (3.1 s)
