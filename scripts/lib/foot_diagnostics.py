#!/usr/bin/python3
"""Why a foot-mounted walk's track is off: per PyShoe walk, from scripts/recordings.sh's output.

  foot_diagnostics.py OUT_DIR [DATA_DIR]

OUT_DIR is what scripts/recordings.sh wrote (OUT_DIR/traj/NAME.imupos.csv); DATA_DIR is
../shared/data (default: the IMUPOS_SHARED_DATA_DIR environment variable, else ../shared/data
next to the repository). Needs python3-numpy (as the plain strapdown does). Exit 3 when the
data are absent.

Per walk, one line each of:
  error    PyShoe's metric (mean 2-D error after the best rotation about z), and what is left of
           it once a global scale is fitted too (a stride-length error) or a heading drift linear
           in time is removed (a gyro-z bias): when neither helps, the error is per-stride noise.
  strides  the 2-D error of each stride (between the ends of consecutive estimated stances),
           along and across the true stride: mean (a systematic loss) and spread.
  stance   the estimated stances against the truth-tuned labels (scoring only): labelled
           stances with no estimated one, estimated ones with no label, how much earlier or later
           they start and end (median, s), and how far the truth moves during them (m).
  gyro     samples on a plateau at the axis's largest rate (3 or more in a row within 0.5 %: a
           saturated gyro), per axis, and the share of strides with one.
The labels are an oracle: used here to score, never by the estimator.
"""
import glob
import os
import sys

import numpy as np


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    a = np.genfromtxt(path, delimiter=",", skip_header=1)
    return {k: a[:, i] for i, k in enumerate(header)}


def spans(flags):
    """[start, end) index pairs of the runs of True."""
    e = np.diff(np.r_[0, flags.astype(int), 0])
    return list(zip(np.where(e == 1)[0], np.where(e == -1)[0]))


def best_yaw(e, t):
    c = (e * t).sum()
    s = (e[:, 0] * t[:, 1] - e[:, 1] * t[:, 0]).sum()
    y = np.arctan2(s, c)
    r = np.array([[np.cos(y), -np.sin(y)], [np.sin(y), np.cos(y)]])
    return e @ r.T


def rotate(e, angles):
    c, s = np.cos(angles), np.sin(angles)
    return np.c_[c * e[:, 0] - s * e[:, 1], s * e[:, 0] + c * e[:, 1]]


def plateau_samples(w):
    """Per axis: samples in runs of >= 3 within 0.5 % of the axis's largest |rate|."""
    out = []
    for i in range(3):
        a = np.abs(w[:, i])
        top = a >= 0.995 * a.max()
        out.append(sum(b - s for s, b in spans(top) if b - s >= 3))
    return out


def walk(name, traj, gt_path, imu_path):
    e, g, imu = load(traj), load(gt_path), load(imu_path)
    n = min(len(e["t_s"]), len(g["t_s"]))
    t = e["t_s"][:n]
    valid = e["valid"][:n] > 0
    still = (e["still"][:n] > 0) & valid
    label = [k for k in g if k.startswith("zv_")]
    zv = g[label[0]][:n] > 0 if label else np.zeros(n, bool)
    est = np.c_[e["px_m"], e["py_m"]][:n]
    tru = np.c_[g["px_m"], -g["py_m"]][:n]  # the truth's y is mirrored (data README)
    idx = np.where(valid)[0]
    if len(idx) < 10:
        print(f"{name}: never aligned")
        return
    ev, tv, tt = est[idx] - est[idx[0]], tru[idx] - tru[idx[0]], t[idx]
    er = best_yaw(ev, tv)
    base = np.linalg.norm(er - tv, axis=1).mean()
    k = (er * tv).sum() / (er * er).sum()
    scaled = np.linalg.norm(k * er - tv, axis=1).mean()
    drift = min((np.linalg.norm(best_yaw(rotate(ev, np.radians(d) * (tt - tt[0])), tv) - tv,
                                axis=1).mean(), d) for d in np.linspace(-2.0, 2.0, 81))
    print(f"{name} error {base:.3f} m | with a scale fitted {scaled:.3f} (x{k:.3f}) | "
          f"with a heading drift removed {drift[0]:.3f} ({drift[1]:+.2f} deg/s)")

    ends = [b - 1 for _, b in spans(still)]
    full = np.zeros((n, 2))
    full[idx] = er + tru[idx[0]]
    along, across = [], []
    for i0, i1 in zip(ends[:-1], ends[1:]):
        d_true = tru[i1] - tru[i0]
        length = np.linalg.norm(d_true)
        if length < 0.3:
            continue
        u = d_true / length
        r = (full[i1] - full[i0]) - d_true
        along.append(r @ u)
        across.append(r @ np.array([-u[1], u[0]]))
    if along:
        print(f"{name} strides {len(along)} | along {np.mean(along):+.3f} +- {np.std(along):.3f} m"
              f" | across {np.mean(across):+.3f} +- {np.std(across):.3f} m")

    if label:
        est_spans, lab_spans = spans(still), spans(zv & valid)
        missed = sum(1 for s, b in lab_spans if not still[s:b].any())
        false = sum(1 for s, b in est_spans if not zv[s:b].any())
        d_start, d_end, moved = [], [], []
        for s, b in est_spans:
            hit = [(x, y) for x, y in lab_spans if x < b and y > s]
            if not hit:
                continue
            d_start.append(t[s] - t[hit[0][0]])
            d_end.append(t[b - 1] - t[hit[-1][1] - 1])
            moved.append(np.linalg.norm(tru[b - 1] - tru[s]))
        if moved:
            print(f"{name} stance labelled {len(lab_spans)} missed {missed} | estimated "
                  f"{len(est_spans)} unlabelled {false} | start {np.median(d_start):+.3f} s, end "
                  f"{np.median(d_end):+.3f} s | truth moves {np.median(moved):.3f} m "
                  f"(p90 {np.percentile(moved, 90):.3f})")

    w = np.c_[imu["gx"], imu["gy"], imu["gz"]]
    plat = plateau_samples(w)
    top = np.zeros(len(w), bool)
    for i in range(3):
        a = np.abs(w[:, i])
        for s, b in spans(a >= 0.995 * a.max()):
            if b - s >= 3:
                top[s:b] = True
    strides = list(zip(ends[:-1], ends[1:]))
    clipped = sum(1 for i0, i1 in strides if top[i0:i1].any())
    print(f"{name} gyro plateau samples x/y/z {plat[0]}/{plat[1]}/{plat[2]} at "
          f"{'/'.join(f'{np.abs(w[:, i]).max():.2f}' for i in range(3))} rad/s | strides with one "
          f"{clipped}/{len(strides)}")


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    data = sys.argv[2] if len(sys.argv) > 2 else os.environ.get(
        "IMUPOS_SHARED_DATA_DIR", os.path.join(root, "..", "shared", "data"))
    gts = sorted(glob.glob(os.path.join(data, "pyshoe", "*_gt.csv")))
    if not gts:
        print(f"foot_diagnostics: no PyShoe walks in {data}: nothing to diagnose", file=sys.stderr)
        return 3
    for gt in gts:
        name = os.path.basename(gt)[: -len("_gt.csv")]
        traj = os.path.join(out, "traj", name + ".imupos.csv")
        if not os.path.exists(traj):
            print(f"{name}: {traj} not found")
            continue
        walk(name, traj, gt, gt[: -len("_gt.csv")] + "_imu.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
