# classroom_sim.py: simulated robots on one master, each in its own namespace (/<name>/...).
# One web_video_server at the root lists every robot's streams: http://<pc>:<web_port>/
# A name starts with a letter and holds letters, digits and '_' ("r1", "team_a"); scenario is one
# of ftl, line_follow, line_follow_with_detection, lmite, tfinl; world is a sim_bot world name
# (sim_bot/worlds/<name>.yaml) or a path; args: more launch args of that scenario's launch file.
# Each robot costs CPU (rendering, and the detector for ftl): about 2 robots per 2 cores.
web_port: 8080
web_address: 0.0.0.0
robots:
  - name: r1
    scenario: ftl
    world: room_person_walk
  - name: r2
    scenario: line_follow
    world: line_track_yellow
  - name: r3
    scenario: line_follow
    world: line_track_red
    args: {line_color: red}
