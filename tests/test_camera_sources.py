"""camera_publish.sources: the CSI pipeline string, flips, frame checks, file sources and retries."""
import threading
import time

import cv2
import numpy as np
import pytest

from camera_publish.sources import (JETBOT_LIBRARY_DEFAULTS, Backoff, CaptureLoop,
                                    ImageFileSource, OpenCvSource, SourceError, apply_flip,
                                    jetbot_pipeline, jetson_host_camera_pipeline, make_source,
                                    mjpeg_tcp_server_pipeline, shape_frame,
                                    tcp_mjpeg_client_pipeline, to_bgr)
from morbot_common.testing import quadrant_pattern


def run_loop(loop, seconds):
    thread = threading.Thread(target=loop.run, daemon=True)
    thread.start()
    time.sleep(seconds)
    loop.stop_event.set()
    thread.join(5.0)
    assert not thread.is_alive(), "the capture loop must stop when asked"


def test_jetbot_pipeline_asks_the_csi_camera_for_the_requested_size_rate_and_flip():
    pipe = jetbot_pipeline(width=640, height=480, fps=30, flip=2)
    assert pipe.startswith("nvarguscamerasrc sensor-id=0 ! ")
    assert "video/x-raw(memory:NVMM), width=(int)1640, height=(int)1232" in pipe
    assert "framerate=(fraction)30/1" in pipe
    assert "nvvidconv flip-method=2 ! " in pipe
    assert "video/x-raw, width=(int)640, height=(int)480, format=(string)BGRx" in pipe
    assert "format=(string)BGR ! appsink" in pipe
    # One buffer, newest kept: a slow node never reads a stale queue.
    assert pipe.endswith("appsink drop=true max-buffers=1 sync=false")
    other = jetbot_pipeline(width=320, height=240, fps=21, flip=0, sensor_id=1,
                            capture_width=3264, capture_height=2464)
    assert "sensor-id=1" in other and "width=(int)3264, height=(int)2464" in other
    assert "framerate=(fraction)21/1" in other and "width=(int)320, height=(int)240" in other


def test_jetbot_pipeline_with_the_jetbot_librarys_camera_settings():
    # jetbot.Camera(width=224, height=224, fps=21, capture_width=816, capture_height=616).
    pipe = jetbot_pipeline(**JETBOT_LIBRARY_DEFAULTS)
    assert ("video/x-raw(memory:NVMM), width=(int)816, height=(int)616, format=(string)NV12, "
            "framerate=(fraction)21/1 ! nvvidconv flip-method=0 ! "
            "video/x-raw, width=(int)224, height=(int)224, format=(string)BGRx") in pipe
    for flip in range(8):
        assert pipe.replace("flip-method=0", "flip-method=%d" % flip) == jetbot_pipeline(
            **dict(JETBOT_LIBRARY_DEFAULTS, flip=flip))


def test_jetson_container_camera_pipelines_host_and_container_side():
    host = jetson_host_camera_pipeline(port=5001, width=320, height=240, fps=30, flip=2)
    # The CSI part is jetbot_pipeline's, with nvvidconv converting straight to the encoder's I420.
    assert host.startswith(jetbot_pipeline(320, 240, 30, 2).split(" ! videoconvert")[0]
                           .replace("BGRx", "I420"))
    assert "! jpegenc quality=85 ! multipartmux boundary=frame ! " in host
    assert host.endswith("tcpserversink host=127.0.0.1 port=5001 sync=false")
    client = tcp_mjpeg_client_pipeline(5001)
    assert client.startswith("tcpclientsrc host=127.0.0.1 port=5001 ! multipartdemux ! jpegdec")
    assert client.endswith("format=(string)BGR ! appsink drop=true max-buffers=1 sync=false")
    assert mjpeg_tcp_server_pipeline("videotestsrc", 9, quality=50).startswith(
        "videotestsrc ! videoconvert ! video/x-raw, format=(string)I420 ! jpegenc quality=50 ! ")
    for bad in (dict(port=0), dict(port=70000)):
        with pytest.raises(ValueError):
            tcp_mjpeg_client_pipeline(**bad)
        with pytest.raises(ValueError):
            jetson_host_camera_pipeline(**bad)
    with pytest.raises(ValueError):
        mjpeg_tcp_server_pipeline("videotestsrc", 5000, quality=0)


def test_the_jetson_scripts_and_launch_file_use_the_same_pipelines():
    import os
    import subprocess

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, WIDTH="320", HEIGHT="240", FPS="21", FLIP="6", PORT="5002")
    printed = subprocess.run([os.path.join(root, "tools", "jetson", "host_camera.sh"), "--print"],
                             env=env, stdout=subprocess.PIPE, universal_newlines=True,
                             check=True).stdout.strip()
    assert printed == jetson_host_camera_pipeline(port=5002, width=320, height=240, fps=21, flip=6)
    source, _ = make_source("mjpeg_tcp", url="tcp://127.0.0.1:5002")
    assert source.target == tcp_mjpeg_client_pipeline(5002)
    # With no url (the scenario launch files: camera_type:=mjpeg_tcp), the host script's port.
    assert make_source("mjpeg_tcp")[0].target == tcp_mjpeg_client_pipeline(5000)
    assert make_source("mjpeg_tcp", url="192.168.1.5:6000")[0].target == \
        tcp_mjpeg_client_pipeline(6000, "192.168.1.5")
    for bad in ("tcp://host:port", "tcp://127.0.0.1:0"):
        with pytest.raises(ValueError):
            make_source("mjpeg_tcp", url=bad)


@pytest.mark.parametrize("kwargs", [dict(flip=8), dict(flip=-1), dict(width=0), dict(fps=0)])
def test_jetbot_pipeline_rejects_impossible_settings(kwargs):
    with pytest.raises(ValueError):
        jetbot_pipeline(**kwargs)


@pytest.mark.parametrize("code, reference", [
    (0, lambda f: f),
    (1, lambda f: cv2.rotate(f, cv2.ROTATE_90_COUNTERCLOCKWISE)),
    (2, lambda f: cv2.rotate(f, cv2.ROTATE_180)),
    (3, lambda f: cv2.rotate(f, cv2.ROTATE_90_CLOCKWISE)),
    (4, lambda f: cv2.flip(f, 1)),
    (5, lambda f: cv2.rotate(cv2.transpose(f), cv2.ROTATE_180)),
    (6, lambda f: cv2.flip(f, 0)),
    (7, lambda f: cv2.transpose(f)),
])
def test_software_flip_matches_nvvidconv_flip_methods(code, reference):
    frame = np.random.default_rng(code).integers(0, 255, (6, 9, 3), dtype=np.uint8)
    assert np.array_equal(apply_flip(frame, code), reference(frame))


@pytest.mark.parametrize("garbage", [None, np.zeros((0, 0, 3), np.uint8), np.zeros((4, 4, 3), np.float32),
                                     np.zeros((4, 4, 2), np.uint8), np.zeros((4,), np.uint8), "frame"])
def test_garbage_frames_are_refused(garbage):
    assert to_bgr(garbage) is None


def test_grey_and_bgra_frames_become_bgr():
    grey = np.full((3, 4), 77, np.uint8)
    assert to_bgr(grey).shape == (3, 4, 3) and int(to_bgr(grey)[1, 1, 2]) == 77
    bgra = np.dstack([quadrant_pattern(8, 6), np.zeros((6, 8), np.uint8)])
    assert np.array_equal(to_bgr(bgra), quadrant_pattern(8, 6))


def test_shape_frame_resizes_to_the_requested_size_keeping_the_picture():
    out = shape_frame(quadrant_pattern(160, 120), 320, 240)
    assert out.shape == (240, 320, 3)
    assert tuple(out[60, 80]) == (0, 0, 255) and tuple(out[60, 240]) == (0, 255, 0)
    assert tuple(out[180, 80]) == (255, 0, 0) and tuple(out[180, 240]) == (255, 255, 255)
    assert shape_frame(quadrant_pattern(160, 120), 0, 0).shape == (120, 160, 3)  # 0 = source size


def test_backoff_doubles_up_to_its_cap_and_resets():
    b = Backoff(initial_s=0.5, max_s=5.0)
    assert [b.next_delay_s() for _ in range(6)] == [0.5, 1.0, 2.0, 4.0, 5.0, 5.0]
    b.reset()
    assert b.next_delay_s() == 0.5


def test_unknown_camera_type_and_missing_file_parameter_are_clear_errors():
    with pytest.raises(ValueError, match="unknown camera_type 'kinect'"):
        make_source("kinect")
    with pytest.raises(ValueError, match="needs the parameter file"):
        make_source("file", path="")
    with pytest.raises(ValueError, match="needs the parameter url"):
        make_source("url")


def test_missing_webcam_error_names_the_device():
    source, _ = make_source("webcam", device="/dev/video97")
    with pytest.raises(SourceError, match="/dev/video97"):
        source.open()
    source, _ = make_source("webcam", device="96")
    with pytest.raises(SourceError, match="/dev/video96"):
        source.open()


def test_image_file_is_repeated_at_the_frame_rate_and_resized(tmp_path):
    path = str(tmp_path / "pattern.png")
    cv2.imwrite(path, quadrant_pattern(160, 120))
    frames, logs = [], []
    source, _ = make_source("file", path=path)
    assert isinstance(source, ImageFileSource)
    loop = CaptureLoop(source, lambda f, t: frames.append((f, t)), lambda lvl, txt: logs.append(lvl),
                       fps=20, width=320, height=240)
    run_loop(loop, 1.0)
    assert 14 <= len(frames) <= 24, len(frames)
    frame, _ = frames[-1]
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    assert tuple(frame[60, 80]) == (0, 0, 255) and tuple(frame[180, 240]) == (255, 255, 255)
    stamps = [t for _, t in frames]
    assert all(b > a for a, b in zip(stamps, stamps[1:])), "stamps are capture times"
    assert logs == ["info"]


def test_video_file_loops_at_its_end(tmp_path):
    path = str(tmp_path / "clip.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 30, (64, 48))
    assert writer.isOpened()
    for i in range(5):
        writer.write(np.full((48, 64, 3), 40 * i + 20, np.uint8))  # frame i has brightness 40i+20
    writer.release()
    levels = []
    source, _ = make_source("file", path=path)
    assert isinstance(source, OpenCvSource) and source.paced
    loop = CaptureLoop(source, lambda f, t: levels.append(int(round(f.mean()))), lambda *a: None,
                       fps=40, width=64, height=48)
    run_loop(loop, 0.6)
    assert len(levels) >= 12
    index = [int(round((v - 20) / 40.0)) for v in levels]
    assert index[:10] == [0, 1, 2, 3, 4, 0, 1, 2, 3, 4]
    assert loop.reopens == 0


def test_missing_file_logs_one_error_retries_with_backoff_then_streams_when_it_appears(tmp_path):
    path = str(tmp_path / "later.png")
    frames, logs = [], []
    source, _ = make_source("file", path=path)
    loop = CaptureLoop(source, lambda f, t: frames.append(f), lambda lvl, txt: logs.append((lvl, txt)),
                       fps=20, width=160, height=120, backoff=Backoff(0.05, 0.2))
    thread = threading.Thread(target=loop.run, daemon=True)
    thread.start()
    time.sleep(1.2)
    # Backoff 0.05, 0.1, 0.2, 0.2, ...: about 7 attempts in 1.2 s, not thousands.
    assert 4 <= loop.open_failures <= 10, loop.open_failures
    errors = [txt for lvl, txt in logs if lvl == "error"]
    assert len(errors) == 1 and path in errors[0]
    assert frames == []
    cv2.imwrite(path, quadrant_pattern(160, 120))
    time.sleep(0.8)
    loop.stop_event.set()
    thread.join(5.0)
    assert len(frames) >= 5
    assert ("info", "opened image file %s" % path) in logs


def test_a_source_that_stops_delivering_is_reopened(tmp_path):
    """A real video file that vanishes mid-run (no loop): read fails, the loop reopens it."""
    path = str(tmp_path / "clip.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 30, (32, 24))
    for i in range(3):
        writer.write(np.full((24, 32, 3), 100, np.uint8))
    writer.release()
    frames, logs = [], []
    source = OpenCvSource(path, "video file %s" % path, loop=False, paced=True)
    loop = CaptureLoop(source, lambda f, t: frames.append(f), lambda lvl, txt: logs.append((lvl, txt)),
                       fps=30, width=32, height=24, backoff=Backoff(0.05, 0.1))
    run_loop(loop, 1.0)
    # Each pass plays 3 frames, fails 3 reads, reopens: several passes in a second.
    assert loop.reopens >= 2
    assert len(frames) >= 6 and all(f.shape == (24, 32, 3) for f in frames)
    assert any("stopped delivering frames; reopening" in txt for lvl, txt in logs if lvl == "warn")


def test_a_live_source_faster_than_fps_is_thinned_to_the_requested_rate(tmp_path):
    """A looping video read unpaced delivers frames as fast as it can, like a fast camera."""
    path = str(tmp_path / "fast.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 30, (64, 48))
    for i in range(10):
        writer.write(np.full((48, 64, 3), 10 * i, np.uint8))
    writer.release()
    stamps = []
    source = OpenCvSource(path, "fast camera", loop=True, paced=False)
    loop = CaptureLoop(source, lambda f, t: stamps.append(t), lambda *a: None, fps=20, width=64, height=48)
    run_loop(loop, 1.5)
    rate_hz = (len(stamps) - 1) / (stamps[-1] - stamps[0])
    assert abs(rate_hz - 20.0) < 2.0, rate_hz
