"""The rosdep keys of every package.xml resolve on this Debian 12 machine: the ROS keys through
Debian's own rosdep rules (python3-rosdep2 ships them; no network needed) to apt packages that
apt can install, the python3-* keys to the Debian package of the same name (what rosdep's
python.yaml maps them to on Debian), and the *-pip keys to a pin of requirements-robot.txt."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import test_package_deps as deps  # noqa: E402  (the package.xml reader of the PC suite)

DEBIAN_RULES = "/usr/share/python3-rosdep2/debian.yaml"


def declared_keys():
    keys = set()
    for pkg in deps.PACKAGES:
        runtime, test, build = deps.declared(pkg)
        keys |= runtime | test | build
    return keys - set(deps.PACKAGES)


def apt_candidates(packages):
    """{package: candidate version or None} from one `apt-cache policy` call."""
    out = subprocess.run(["apt-cache", "policy"] + sorted(set(packages)), stdout=subprocess.PIPE,
                         universal_newlines=True).stdout
    found, current = {p: None for p in packages}, None
    for line in out.splitlines():
        if line and not line.startswith(" ") and line.endswith(":"):
            current = line[:-1].split(":")[0]  # "python3-smbus:" or "python3-smbus:amd64:"
        elif line.strip().startswith("Candidate:") and current in found:
            value = line.split(":", 1)[1].strip()
            found[current] = None if value == "(none)" else value
    return found


@pytest.fixture(scope="module")
def rosdep_env(tmp_path_factory):
    """rosdep with only Debian's own rules, its cache in a temp dir (no ~/.ros, no network)."""
    assert os.path.isfile(DEBIAN_RULES), "python3-rosdep2 is not installed"
    tmp = tmp_path_factory.mktemp("rosdep")
    sources = tmp / "sources.list.d"
    sources.mkdir()
    (sources / "10-debian.list").write_text("yaml file://%s\n" % DEBIAN_RULES)
    index = tmp / "index-v4.yaml"
    index.write_text("%YAML 1.1\n---\ndistributions: {}\ntype: index\nversion: 4\n")
    env = dict(os.environ, ROSDEP_SOURCE_PATH=str(sources), ROS_HOME=str(tmp / "home"),
               ROSDISTRO_INDEX_URL="file://%s" % index)
    subprocess.run(["rosdep", "update"], env=env, check=True, stdout=subprocess.PIPE,
                   stderr=subprocess.STDOUT, timeout=120)
    return env


def test_ros_keys_resolve_to_installable_debian_packages(rosdep_env):
    ros_keys = sorted(k for k in declared_keys() if not k.startswith("python3-")
                      and k not in deps.SOURCE_ONLY_ROS_PACKAGES and k not in deps.SYSTEM_KEYS)
    assert {"rospy", "sensor_msgs", "rostest", "catkin"} <= set(ros_keys)
    proc = subprocess.run(["rosdep", "resolve"] + ros_keys, env=rosdep_env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert proc.returncode == 0, proc.stdout
    resolved, current = {}, None
    for line in proc.stdout.splitlines():
        if line.startswith("#ROSDEP["):
            current = line[len("#ROSDEP["):-1]
        elif line and not line.startswith("#"):
            resolved[current] = line.split()
    assert set(resolved) == set(ros_keys), set(ros_keys) - set(resolved)
    candidates = apt_candidates([p for pkgs in resolved.values() for p in pkgs])
    missing = {k: p for k, pkgs in resolved.items() for p in pkgs if candidates[p] is None}
    assert not missing, "rosdep resolves to packages apt cannot install: %s" % missing


def test_source_only_ros_packages_are_really_missing_from_debian(rosdep_env):
    # If Debian ever packages them, the install page's "clone it into src/" step can go.
    for key in deps.SOURCE_ONLY_ROS_PACKAGES:
        proc = subprocess.run(["rosdep", "resolve", key], env=rosdep_env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
        assert proc.returncode != 0, proc.stdout


def test_system_keys_are_debian_packages_of_that_name():
    # rosdep's base.yaml maps them to the Debian package of the same name.
    candidates = apt_candidates(deps.SYSTEM_KEYS)
    assert all(candidates.values()), candidates


def test_python_keys_map_to_installable_debian_packages_or_robot_pins():
    keys = sorted(k for k in declared_keys() if k.startswith("python3-"))
    assert "python3-serial" in keys and "python3-onnxruntime-pip" in keys
    with open(os.path.join(os.path.dirname(os.path.dirname(HERE)), "requirements-robot.txt")) as f:
        pins = {line.split("==")[0].strip().lower() for line in f if "==" in line}
    candidates = apt_candidates([k for k in keys if not k.endswith("-pip")])
    for key in keys:
        if key.endswith("-pip"):
            assert key[len("python3-"):-len("-pip")] in pins, key
        else:
            assert candidates[key], "%s: no Debian package of that name" % key
