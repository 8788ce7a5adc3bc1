#!/usr/bin/python3
"""Contact sheet: tile a series of PNG snapshots (render_scene.py or
render_snapshots.py output) into one image, evenly sampled, each labelled
with its file's step/time."""
import argparse
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def step_of(f):
    nums = re.findall(r"\d+", os.path.basename(f))
    return int(nums[-1]) if nums else 0


def contact_sheet(files, out, n=12, cols=None, dt=None, title="", t0=0.0):
    files = sorted(files, key=step_of)
    if len(files) > n:
        idx = sorted({int(round(i * (len(files) - 1) / (n - 1.0))) for i in range(n)})
        files = [files[i] for i in idx]
    imgs = [mpimg.imread(f) for f in files]
    h, w = imgs[0].shape[:2]
    if cols is None:
        # tall images side by side, wide images stacked
        cols = len(imgs) if h > 2 * w else (1 if w > 3 * h else int(math.ceil(math.sqrt(len(imgs)))))
        cols = max(1, min(cols, len(imgs)))
    rows = int(math.ceil(len(imgs) / float(cols)))
    scale = 6.0 / max(h, w)
    fig, axs = plt.subplots(rows, cols, figsize=(max(2, cols * w * scale * 1.05),
                                                 max(2, rows * h * scale * 1.05 + 0.4)),
                            squeeze=False)
    for k, ax in enumerate(axs.ravel()):
        ax.axis("off")
        if k < len(imgs):
            ax.imshow(imgs[k])
            st = step_of(files[k])
            ax.set_title(("t = %.3g s" % round(st * dt - t0, 12)) if dt
                         else os.path.basename(files[k]), fontsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return files


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("dir", help="directory with snapshot_*.png")
    ap.add_argument("-o", "--output", default=None, help="default <dir>/contact_sheet.png")
    ap.add_argument("-n", type=int, default=12, help="at most N snapshots (12)")
    ap.add_argument("--cols", type=int, default=None, help="columns (default automatic)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step for labels")
    ap.add_argument("--t0", type=float, default=0.0,
                    help="time subtracted from step x dt in the labels: settleTime puts "
                    "them on the fluid's clock (0 when the gas starts)")
    ap.add_argument("--title", default="", help="title")
    a = ap.parse_args(argv)
    files = [f for f in glob.glob(os.path.join(a.dir, "snapshot_*.png"))]
    if not files:
        print("no snapshot_*.png in %s" % a.dir, file=sys.stderr)
        return 1
    out = a.output or os.path.join(a.dir, "contact_sheet.png")
    used = contact_sheet(files, out, a.n, a.cols, a.dt, a.title, a.t0)
    print("contact sheet of %d snapshots: %s" % (len(used), out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
