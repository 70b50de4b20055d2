"""Photos and textures the simulator draws, all loaded offline from installed packages.

Photos (people billboards), BGR uint8:
  * ``astronaut``   skimage.data.astronaut(): NASA photo (Eileen Collins), head and torso;
                    public domain (NASA, no known copyright restrictions).
  * ``cameraman``   skimage.data.camera(): a man standing with a camera on a tripod, grayscale
                    (CC0 per scikit-image's data README), returned as 3 equal channels.
  * ``grace_hopper`` matplotlib's mpl-data/sample_data/grace_hopper.jpg: US Navy portrait of
                    Rear Admiral Grace Hopper (public domain, work of the US government).
  * any other value is read as an image file path (relative paths: from the world file's
    folder, then from sim_bot/worlds/).
Textures (grayscale, CC0, scikit-image): ``gravel``, ``grass``, ``brick``.
"""
import os

import cv2
import numpy as np

_PHOTO_CACHE = {}
_TEXTURE_CACHE = {}

PHOTO_NAMES = ("astronaut", "cameraman", "grace_hopper")
TEXTURE_NAMES = ("gravel", "grass", "brick")


def _grace_hopper_path():
    import matplotlib
    return os.path.join(matplotlib.get_data_path(), "sample_data", "grace_hopper.jpg")


def load_photo(name, base_dir=None):
    """A photo by name (see module doc) or path, as a BGR uint8 array; raises ValueError.

    base_dir: a folder or a list of folders where relative paths are looked up, in order."""
    if isinstance(base_dir, (list, tuple)):
        base_dir = tuple(base_dir)
    key = (name, base_dir)
    if key in _PHOTO_CACHE:
        return _PHOTO_CACHE[key]
    if name == "astronaut":
        import skimage.data
        img = cv2.cvtColor(skimage.data.astronaut(), cv2.COLOR_RGB2BGR)
    elif name in ("cameraman", "camera"):
        import skimage.data
        img = cv2.cvtColor(skimage.data.camera(), cv2.COLOR_GRAY2BGR)
    elif name == "grace_hopper":
        img = cv2.imread(_grace_hopper_path(), cv2.IMREAD_COLOR)
    else:
        folders = base_dir if isinstance(base_dir, tuple) else (base_dir,)
        candidates = [name] if os.path.isabs(name) or base_dir is None else \
            [os.path.join(d, name) for d in folders if d]
        img = None
        for path in candidates:
            if os.path.isfile(path):
                img = cv2.imread(path, cv2.IMREAD_COLOR)
                break
    if img is None or img.size == 0:
        raise ValueError("cannot load photo %r (known names: %s, or an image file)"
                         % (name, ", ".join(PHOTO_NAMES)))
    img = np.ascontiguousarray(img)
    _PHOTO_CACHE[key] = img
    return img


def load_texture(name):
    """A grayscale texture as float32, zero mean and unit standard deviation; None for 'none'."""
    if name in (None, "", "none", False):
        return None
    if name in _TEXTURE_CACHE:
        return _TEXTURE_CACHE[name]
    if name not in TEXTURE_NAMES:
        raise ValueError("unknown texture %r (known: %s, none)" % (name, ", ".join(TEXTURE_NAMES)))
    import skimage.data
    tex = getattr(skimage.data, name)().astype(np.float32)
    if tex.ndim == 3:
        tex = tex.mean(axis=2)
    tex = (tex - tex.mean()) / max(float(tex.std()), 1e-6)
    _TEXTURE_CACHE[name] = tex
    return tex
