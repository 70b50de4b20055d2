# Installs the ROS-free Python package src/sim_bot (catkin_python_setup); do not run directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["sim_bot"], package_dir={"": "src"}))
