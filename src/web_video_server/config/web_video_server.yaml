# web_video_server parameters (loaded by launch/web_video_server.launch; args there override).
port: 8080                 # TCP port; 0 = any free port (the bound one is written to ~bound_port)
address: 0.0.0.0           # listen address: 0.0.0.0 = every network interface, 127.0.0.1 = this machine only
snapshot_timeout_s: 5.0    # /snapshot waits this long for a first image, s (then 503; 404 if the topic is not listed)
send_timeout_s: 15.0       # a viewer that accepts no data for this long is dropped, s
max_unsent_bytes: 32768    # a new frame is sent only when fewer bytes wait in the socket (no backlog)
linger_s: 10.0             # a topic stays subscribed this long after its last viewer left, s
header_timeout_s: 10.0     # a client must send its whole request (line, headers, body) within this, s
max_body_bytes: 65536      # largest POST body (pages like /tune), bytes; larger -> 413
max_connections: 1024      # open sockets at most; at the cap the oldest one still sending its request is closed
max_clients: 64            # streams at most (viewers, incl. those waiting for a topic); more -> 503
max_pipelines: 16          # different streams (topic x type x size x quality) encoded at once; more -> 503
token_file: ""             # file holding the access token for pages that change the robot; "" = a new
                           # token in $ROS_HOME/web_video_server/access_token when not bound to loopback
