#!/usr/bin/python3
"""Headless check of the 3-D viewer: under Xvfb, kneesim-view
draws one frame of a short CMC run's results folder and grabs the screen; the
picture must not be blank, and the femoral cartilage (drawn magenta, a colour
nothing else in the scene has: viewer/include/kneesim/KneeScene.h) must be
where the camera framing puts it.

Framing (ViewerWindow.h): the camera looks at the centre of the cartilage
mesh's bounding box from 0.3 m with a 45 deg vertical field of view, so the
mesh's centre projects to the window's centre and its ~7 cm width
(models/knee/FEMUR_MESH.md) spans about 0.07 / (2 * 0.3 * tan 22.5 deg) = 28 %
of the window height (21 % of the 4:3 window's width); seen obliquely from the
front-lateral side its box in the picture is 15-40 % of the window each way.

Processes are started from argument vectors (no shell). Exit 77 (CTest SKIP)
when Xvfb, xwd or convert is missing.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

XVFB = shutil.which("Xvfb") or "/usr/bin/Xvfb"
NEEDED = [XVFB, "/usr/bin/xwd", "/usr/bin/convert"]


def start_xvfb():
    """Xvfb on a free display it picks itself (-displayfd), black root window."""
    r, w = os.pipe()
    proc = subprocess.Popen([XVFB, "-displayfd", str(w), "-screen", "0", "1024x768x24", "-nolisten", "tcp", "-br"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    data = b""
    deadline = time.time() + 10
    while not data.endswith(b"\n") and time.time() < deadline:
        chunk = os.read(r, 16)
        if not chunk:
            break
        data += chunk
    os.close(r)
    if not data.strip():
        proc.kill()
        sys.exit("Xvfb did not report a display number")
    return proc, ":" + data.decode().strip()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cmc", required=True)
    ap.add_argument("--view", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    missing = [p for p in NEEDED if not os.path.exists(p)]
    if missing:
        print("SKIP: missing " + ", ".join(missing) + " (Debian: xvfb, x11-apps, imagemagick)")
        return 77
    import numpy as np
    import matplotlib.image as mpimg

    os.makedirs(args.work, exist_ok=True)
    run_dir = os.path.join(args.work, "run")
    png = os.path.join(args.work, "snapshot.png")
    if os.path.exists(png):
        os.remove(png)
    subprocess.run([args.cmc, "--duration", "0.05", "--no-plots", "--out", run_dir], check=True,
                   stdout=subprocess.DEVNULL)
    xvfb, display = start_xvfb()
    try:
        env = dict(os.environ, DISPLAY=display)
        r = subprocess.run([args.view, run_dir, "--snapshot", png, "--time", "0.03", "--grab-delay", "3"],
                           env=env, capture_output=True, text=True, timeout=60)
        print(r.stdout + r.stderr)
        if r.returncode != 0:
            sys.exit("kneesim-view exited %d" % r.returncode)
    finally:
        xvfb.terminate()
        xvfb.wait(10)
    img = (mpimg.imread(png)[:, :, :3] * 255).astype(int)
    R, G, B = img[:, :, 0], img[:, :, 1], img[:, :, 2]
    # The window: everything that is not the black root window.
    ys, xs = np.nonzero(img.sum(axis=2) > 30)
    assert xs.size > 0, "the screen is black: no window was drawn"
    x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
    ww, wh = x1 - x0 + 1, y1 - y0 + 1
    print("window: x %d-%d, y %d-%d (%d x %d)" % (x0, x1, y0, y1, ww, wh))
    assert ww >= 300 and wh >= 200, "the window is too small"
    win = img[y0:y1 + 1, x0:x1 + 1]
    colours = np.unique(win.reshape(-1, 3) // 16, axis=0).shape[0]
    print("distinct colours (4-bit bins) in the window: %d" % colours)
    assert colours >= 20, "the window is blank (a single background colour)"
    magenta = (R > 140) & (B > 140) & (G < 90) & (np.abs(R - B) < 70)
    ys, xs = np.nonzero(magenta[y0:y1 + 1, x0:x1 + 1])
    assert xs.size > 500, "no cartilage (magenta) in the picture: %d pixels" % xs.size
    cx, cy = (xs.min() + xs.max()) / 2 / ww, (ys.min() + ys.max()) / 2 / wh
    fw, fh = (xs.max() - xs.min() + 1) / ww, (ys.max() - ys.min() + 1) / wh
    print("cartilage: %d pixels, box centre (%.3f, %.3f) of the window, size %.3f x %.3f" % (xs.size, cx, cy, fw, fh))
    assert abs(cx - 0.5) < 0.1 and abs(cy - 0.5) < 0.1, "the cartilage is not at the window's centre"
    assert 0.15 <= fw <= 0.40 and 0.15 <= fh <= 0.40, "the cartilage is not framed at the expected size"
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
