# The robot profile of this workspace on Debian 12 (arm64), for a Jetson Nano whose JetPack 4
# (Ubuntu 18.04) cannot install ROS Noetic natively. Build and run it with
# tools/jetson/run_container.sh (docs/install_jetbot.md); the host's serial port, I2C bus and
# camera stream (tools/jetson/host_camera.sh) are passed in at run time.
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
WORKDIR /workspace
COPY . /workspace
# One command, the same as on a Debian 12 robot: apt packages, .venv-robot, catkin build.
RUN rm -rf build build-robot devel devel-robot .venv .venv-robot .stamps \
    && apt-get update -q \
    && tools/setup.sh --robot \
    && rm -rf /var/lib/apt/lists/*
CMD ["bash", "-c", "source tools/env.sh robot && exec bash"]
