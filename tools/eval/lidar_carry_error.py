#!/usr/bin/python3
"""How well a first-order carry models a late LiDAR odometry, on a dataset's truth.

For each pair of consecutive LiDAR stamps (t_a, t_b) and an offset δt (a pose stamped t was taken
at t − δt), the truth's relative pose between t_a − δt and t_b − δt is compared with the one the
first-order carry of the LiDAR time-offset factor predicts from the states at the stamps: each end
R_k Exp(−ω̄ δt), p_k − v_k δt, with one rate for both ends, ω̄ = Log(R_a⁻¹ R_b)/(t_b − t_a).
Printed: the body rate at each scan's true instant minus ω̄, the relative rotation error, and the
relative translation error per increment divided by its duration (a velocity, body axes), also
with only the rotation or only the position carried to first order (the other taken from the truth).
The IMU carry (lidar_time_offset_factor.h) is exact on the truth by construction.

  lidar_carry_error.py --dataset D [--offset 0.04]
"""
import argparse
import bisect
import math


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qconj(a):
    return (-a[0], -a[1], -a[2], a[3])


def qrot(q, v):
    return qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qconj(q))[:3]


def qexp(w):
    th = math.sqrt(sum(x * x for x in w))
    if th < 1e-12:
        return (w[0] / 2, w[1] / 2, w[2] / 2, 1.0)
    s = math.sin(th / 2) / th
    return (w[0] * s, w[1] * s, w[2] * s, math.cos(th / 2))


def qlog(q):
    if q[3] < 0:
        q = tuple(-x for x in q)
    n = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    if n < 1e-12:
        return (2 * q[0], 2 * q[1], 2 * q[2])
    th = 2 * math.atan2(n, q[3])
    return tuple(x / n * th for x in q[:3])


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--offset", type=float, default=0.04, help="δt [s]")
    a = ap.parse_args()
    td = a.offset
    T, P, Q = [], [], []
    for line in open(a.dataset + "/truth.tum"):
        if line[0] == "#":
            continue
        f = line.split()
        T.append(float(f[0]))
        P.append(tuple(map(float, f[1:4])))
        Q.append(tuple(map(float, f[4:8])))
    V, W = [], []
    for line in open(a.dataset + "/truth_velocity.csv"):
        if line[0] == "t":
            continue
        f = line.split(",")
        V.append(tuple(map(float, f[1:4])))  # world
        W.append(tuple(map(float, f[7:10])))  # body rate

    def at(t):  # linear in position, velocity, rate; normalised linear blend of the quaternion
        i = max(0, min(bisect.bisect_right(T, t) - 1, len(T) - 2))
        u = (t - T[i]) / (T[i + 1] - T[i])
        lin = lambda A: tuple(A[i][j] * (1 - u) + A[i + 1][j] * u for j in range(3))
        q0, q1 = Q[i], Q[i + 1]
        if sum(x * y for x, y in zip(q0, q1)) < 0:
            q1 = tuple(-x for x in q1)
        q = tuple(q0[j] * (1 - u) + q1[j] * u for j in range(4))
        n = math.sqrt(sum(x * x for x in q))
        return lin(P), tuple(x / n for x in q), lin(V), lin(W)

    def rel(qa, pa, qb, pb):
        return qmul(qconj(qa), qb), qrot(qconj(qa), tuple(pb[j] - pa[j] for j in range(3)))

    stamps = [float(l.split()[0]) for l in open(a.dataset + "/lidar_odometry.tum") if l[0] != "#"]
    rows = []
    for ta, tb in zip(stamps[:-1], stamps[1:]):
        if ta - T[0] < 1.0:  # the standstill at the start
            continue
        dt = tb - ta
        pa, qa, va, _ = at(ta)
        pb, qb, vb, _ = at(tb)
        wbar = tuple(x / dt for x in qlog(qmul(qconj(qa), qb)))
        pa_t, qa_t, _, wa_t = at(ta - td)
        pb_t, qb_t, _, _ = at(tb - td)
        back = qexp(tuple(-x * td for x in wbar))
        qa_m, qb_m = qmul(qa, back), qmul(qb, back)
        pa_m = tuple(pa[j] - va[j] * td for j in range(3))
        pb_m = tuple(pb[j] - vb[j] * td for j in range(3))
        dq_t, dp_t = rel(qa_t, pa_t, qb_t, pb_t)
        dq_m, dp_m = rel(qa_m, pa_m, qb_m, pb_m)
        _, dp_r = rel(qa_m, pa_t, qb_m, pb_t)  # first-order rotation, true positions
        _, dp_p = rel(qa_t, pa_m, qb_t, pb_m)  # true rotation, first-order positions
        rows.append(([wa_t[j] - wbar[j] for j in range(3)], qlog(qmul(qconj(dq_t), dq_m)),
                     [(dp_m[j] - dp_t[j]) / dt for j in range(3)], [(dp_r[j] - dp_t[j]) / dt for j in range(3)],
                     [(dp_p[j] - dp_t[j]) / dt for j in range(3)]))
    print("increments %d, offset %.3f s" % (len(rows), td))
    for j, ax in enumerate("xyz"):
        print("body rate %s at the scan's instant minus the increment's mean: rms %.3f rad/s, max %.3f" % (
            ax, rms([r[0][j] for r in rows]), max(abs(r[0][j]) for r in rows)))
    for j, ax in enumerate("xyz"):
        print("relative rotation error %s: rms %.2f mrad" % (ax, 1e3 * rms([r[1][j] for r in rows])))
    for j, ax in enumerate("xyz"):
        print("relative translation error / interval, body %s: rms %.4f m/s (rotation first-order only %.4f, "
              "position first-order only %.4f)" % (ax, rms([r[2][j] for r in rows]), rms([r[3][j] for r in rows]),
                                                    rms([r[4][j] for r in rows])))


if __name__ == "__main__":
    main()
