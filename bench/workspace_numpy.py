#!/usr/bin/python3
"""The reachable workspace as a lab would script it (issue 18, aim 1): vectorised NumPy fingertips
and scipy.spatial.ConvexHull (the same Qhull), voxel occupancy by np.unique, on one thread, timed
beside `foldhand workspace --threads 1` on the same hand, state, sample count and replicates.

    /usr/bin/python3 bench/workspace_numpy.py [--foldhand build/foldhand] [--hand F] [--state compliant]
                                     [--samples 262144] [--replicates 4] [--voxel-mm 2]

Needs Debian's python3-numpy and python3-scipy (not a test dependency: scripts/install-deps does
not install them). The hand comes from `foldhand hand show --json`, so any hand file works.
Prints the best of --repeat runs of each: NumPy's function time; foldhand's process wall time
(start-up, hand loading and JSON output included) and its own timing of the computation (the
line it prints on stderr, which covers what the NumPy timer covers); the ratios; and both sets of
volumes (different random draws: they agree within their standard errors, not bit for bit).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

# One thread for NumPy's BLAS as for foldhand (must precede the import).
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import numpy as np  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

DEG = np.pi / 180.0


def rpy_matrix(rpy_deg):
    """R = Rz(yaw) Ry(pitch) Rx(roll) (model/hand/hand-file.md)."""
    r, p, y = (a * DEG for a in rpy_deg)
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def chains(hand):
    frames = {f["name"]: f for f in hand["palm"]["frames"]}
    out = []
    for f in hand["fingers"]:
        fr = frames[f["frame"]]
        axis = np.array(f["base"]["axis"], float)
        out.append(
            dict(
                name=f["name"],
                side=fr["side"],
                closed=0.0 if fr["side"] == 0 else fr["abduction_min_deg"] * DEG,
                m=np.array(f["mount"]["position_mm"]) * 1e-3,
                M=rpy_matrix(f["mount"]["rpy_deg"]),
                k=axis / np.linalg.norm(axis),
                bmin=f["base"]["min_deg"] * DEG,
                bmax=f["base"]["max_deg"] * DEG,
                l=np.array([p["length_mm"] for p in f["phalanges"]]) * 1e-3,
                jmin=np.array([p["joint_min_deg"] for p in f["phalanges"]]) * DEG,
                jmax=np.array([p["joint_max_deg"] for p in f["phalanges"]]) * DEG,
            )
        )
    return out


def fingertips(c, u, state):
    """p = Rz(−side·φ)(m + M R_k(β) p_f(θ)) for the rows of u (Eq. 1, model/kinematics)."""
    n = len(c["l"])
    theta = np.cumsum(c["jmin"] + u[:, :n] * (c["jmax"] - c["jmin"]), axis=1)
    y = (c["l"] * np.cos(theta)).sum(axis=1)
    z = (c["l"] * np.sin(theta)).sum(axis=1)
    pf = np.stack([np.zeros_like(y), y, z], axis=1)
    if state == "fixed":
        beta = np.zeros(len(u))
    else:
        beta = c["bmin"] + u[:, n] * (c["bmax"] - c["bmin"])
    k = c["k"]
    cb, sb = np.cos(beta)[:, None], np.sin(beta)[:, None]
    pb = pf * cb + np.cross(k, pf) * sb + np.outer(pf @ k, k) * (1 - cb)  # Rodrigues
    pm = c["m"] + pb @ c["M"].T
    a = c["side"] * c["closed"]
    ca, sa = np.cos(a), np.sin(a)
    return np.stack([ca * pm[:, 0] + sa * pm[:, 1], -sa * pm[:, 0] + ca * pm[:, 1], pm[:, 2]], 1)


def voxel_keys(p, h):
    ijk = np.floor(p / h).astype(np.int64) + (1 << 20)
    return np.unique((ijk[:, 0] << 42) | (ijk[:, 1] << 21) | ijk[:, 2])


def hull(points):
    try:
        return ConvexHull(points)
    except Exception:  # flat set (fixed state: planar flexion)
        return None


def numpy_workspace(hand, state, samples, replicates, voxel_m, seed=1):
    rng = np.random.default_rng(seed)
    per_rep = samples // replicates
    cs = chains(hand)
    rep_verts = [[] for _ in range(replicates)]
    rep_vox = [[] for _ in range(replicates)]
    fingers = {}
    for c in cs:
        dims = len(c["l"]) + (0 if state == "fixed" else 1)
        verts, vox = [], []
        for r in range(replicates):
            p = fingertips(c, rng.random((per_rep, dims)), state)
            h = hull(p)
            v = p[h.vertices] if h is not None else p
            verts.append(v)
            rep_verts[r].append(v)
            keys = voxel_keys(p, voxel_m)
            vox.append(keys)
            rep_vox[r].append(keys)
        hv = np.concatenate(verts)
        h = hull(hv)
        fingers[c["name"]] = dict(
            hull_m3=h.volume if h is not None else 0.0,
            voxel_m3=len(np.unique(np.concatenate(vox))) * voxel_m**3,
        )
    reps, all_verts = [], []
    for r in range(replicates):
        h = ConvexHull(np.concatenate(rep_verts[r]))
        reps.append(h.volume)
        all_verts.append(h.points[h.vertices])
    hand_hull = ConvexHull(np.concatenate(all_verts)).volume
    hand_vox = len(np.unique(np.concatenate([np.concatenate(v) for v in rep_vox]))) * voxel_m**3
    se = np.std(reps, ddof=1) / np.sqrt(replicates) if replicates > 1 else 0.0
    return dict(fingers=fingers, hull_m3=hand_hull, hull_se_m3=se, voxel_m3=hand_vox)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--foldhand", default=os.path.join(os.path.dirname(__file__), "..", "build",
                                                        "foldhand"))
    ap.add_argument("--hand", help="hand file (the built-in default when omitted)")
    ap.add_argument("--state", default="compliant", choices=["fixed", "compliant"])
    ap.add_argument("--samples", type=int, default=1 << 18, help="per finger")
    ap.add_argument("--replicates", type=int, default=4)
    ap.add_argument("--voxel-mm", type=float, default=2.0)
    ap.add_argument("--repeat", type=int, default=1, help="timed runs of each (best is reported)")
    ap.add_argument("--threads", default="1,2",
                    help="foldhand thread counts, comma-separated (NumPy runs on one)")
    a = ap.parse_args()
    hand_args = ["--hand", a.hand] if a.hand else []
    hand = json.loads(subprocess.run([a.foldhand, "hand", "show", "--json"] + hand_args,
                                     check=True, capture_output=True, text=True).stdout)
    threads = [int(t) for t in a.threads.split(",")]

    def cmd(t):
        return [a.foldhand, "workspace", "--state", a.state, "--samples", str(a.samples),
                "--replicates", str(a.replicates), "--voxel-mm", str(a.voxel_mm), "--threads",
                str(t), "--sampler", "random", "--json"] + hand_args

    # foldhand's own timing line ("…, 0.123 s" on stderr): the reachable_workspace call alone,
    # what the NumPy timer covers too (sampling to volumes; no start-up, no hand loading, no
    # output).
    own = re.compile(r"samples per finger, ([0-9.]+) s")
    t_np, t_fh, t_in = [], {t: [] for t in threads}, {t: [] for t in threads}
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        res = numpy_workspace(hand, a.state, a.samples, a.replicates, a.voxel_mm * 1e-3)
        t_np.append(time.perf_counter() - t0)
        for t in threads:
            t0 = time.perf_counter()
            run = subprocess.run(cmd(t), check=True, capture_output=True, text=True)
            t_fh[t].append(time.perf_counter() - t0)
            out = run.stdout
            m = own.search(run.stderr)
            t_in[t].append(float(m.group(1)) if m else float("nan"))
    fh = json.loads(out)
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; {a.state}, "
          f"{len(hand['fingers'])} fingers, {a.samples} samples each, {a.replicates} replicates, "
          f"NumPy on 1 thread")
    print(f"numpy+scipy  {min(t_np):8.3f} s   hand hull {res['hull_m3'] * 1e6:.3f} "
          f"± {res['hull_se_m3'] * 1e6:.3f} cm3, voxel {res['voxel_m3'] * 1e6:.3f} cm3")
    print(f"foldhand hand hull {fh['hull_volume_m3'] * 1e6:.3f} "
          f"± {fh['hull_volume_se_m3'] * 1e6:.3f} cm3, voxel {fh['voxel_volume_m3'] * 1e6:.3f} cm3 "
          f"(best of {a.repeat}; wall: the whole process, start-up and output included; "
          f"in-process: the workspace computation, as timed for NumPy)")
    for t in threads:
        print(f"foldhand {t} thread{'s' if t > 1 else ' '} wall {min(t_fh[t]):7.3f} s   "
              f"ratio numpy/foldhand {min(t_np) / min(t_fh[t]):.2f}   in-process "
              f"{min(t_in[t]):7.3f} s   ratio {min(t_np) / min(t_in[t]):.2f}")
    if len(threads) > 1:
        t1, tn = threads[0], threads[-1]
        print(f"foldhand {tn} threads against {t1}: wall {min(t_fh[t1]) / min(t_fh[tn]):.2f}x, "
              f"in-process {min(t_in[t1]) / min(t_in[tn]):.2f}x")


if __name__ == "__main__":
    sys.exit(main())
