# The robot profile's detectnet: loaded after config/detectnet.yaml, holding only what differs.
# Why these values, and what they were measured against: README.md, "Robot configuration";
# `make bench` prints both configurations side by side.
model_name: nanodet-int8  # NanoDet-g at 320x256 in int8: 0.99 of the default's 2.09 GMAC in int8 arithmetic, ~1/4 of its time; same close and mid range persons
threads: 0                # every core but one for the network (1 on a 2-core PC, 3 on a Jetson Nano or a Raspberry Pi 4), kept on those cores: the camera, the driver and ROS keep the first core
