# web_video_server parameters (loaded by launch/web_video_server.launch; args there override).
port: 8080                 # TCP port; 0 = any free port (the bound one is written to ~bound_port)
address: 0.0.0.0           # listen address: 0.0.0.0 = every network interface, 127.0.0.1 = this machine only
snapshot_timeout_s: 5.0    # /snapshot waits this long for a first image, s (then 503)
send_timeout_s: 15.0       # a client that accepts no data for this long is dropped, s
max_unsent_bytes: 32768    # a new frame is sent only when fewer bytes wait in the socket (no backlog)
linger_s: 10.0             # a topic stays subscribed this long after its last viewer left, s
