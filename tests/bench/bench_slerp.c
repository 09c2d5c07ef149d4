/* bench_slerp: quaternion interpolation and Euler conversion, ours beside
 * cglm's on the same random unit pairs, with each one's maximum error against a
 * double-precision reference. */
#include "bench.h"

#include "quat_batch.h"

#include <cglm/cglm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct SlerpData {
    int n;
    Quat *a, *b, *out;
    float *t;
    Vec3 *euler;
} SlerpData;

static uint64_t bench_rng = 0x2545F4914F6CDD1Dull;

static double slerp_uniform(void)
{
    return bench_uniform(&bench_rng);
}

static Quat bench_random_quat(void)
{
    double u1 = slerp_uniform(), u2 = slerp_uniform(), u3 = slerp_uniform();
    double s1 = sqrt(1.0 - u1), s2 = sqrt(u1), tau = 6.283185307179586;
    return quat_normalize(quat_make((float)(s1 * sin(tau * u2)), (float)(s1 * cos(tau * u2)),
                                    (float)(s2 * sin(tau * u3)), (float)(s2 * cos(tau * u3))));
}

typedef enum SlerpKernel {
    K_SLERP,
    K_CGLM_SLERP,
    K_NLERP,
    K_CGLM_NLERP,
    K_SLERP_BATCH,
    K_NLERP_BATCH,
    K_EULER,
    K_CGLM_EULER
} SlerpKernel;

static void slerp_kernel(const SlerpData *d, SlerpKernel k)
{
    int n = d->n;
    Quat *restrict out = d->out;
    switch (k) {
    case K_SLERP:
        for (int i = 0; i < n; i++)
            out[i] = quat_slerp(d->a[i], d->b[i], d->t[i]);
        break;
    case K_CGLM_SLERP:
        for (int i = 0; i < n; i++)
            glm_quat_slerp((float *)&d->a[i], (float *)&d->b[i], d->t[i], (float *)&out[i]);
        break;
    case K_NLERP:
        for (int i = 0; i < n; i++)
            out[i] = quat_nlerp(d->a[i], d->b[i], d->t[i]);
        break;
    case K_CGLM_NLERP:
        for (int i = 0; i < n; i++)
            glm_quat_nlerp((float *)&d->a[i], (float *)&d->b[i], d->t[i], (float *)&out[i]);
        break;
    case K_SLERP_BATCH: quat_slerp_batch(d->a, d->b, 0.37f, out, n); break;
    case K_NLERP_BATCH: quat_nlerp_batch(d->a, d->b, 0.37f, out, n); break;
    case K_EULER:
        for (int i = 0; i < n; i++)
            out[i] = quat_from_euler_deg(d->euler[i]);
        break;
    case K_CGLM_EULER:
        /* cglm 0.8.8 has no Euler-to-quaternion: the three axis rotations
         * multiplied in our order (Rz * Ry * Rx). */
        for (int i = 0; i < n; i++) {
            const float r = GLM_PIf / 180.0f;
            versor qx, qy, qz, t;
            glm_quat(qx, d->euler[i].x * r, 1.0f, 0.0f, 0.0f);
            glm_quat(qy, d->euler[i].y * r, 0.0f, 1.0f, 0.0f);
            glm_quat(qz, d->euler[i].z * r, 0.0f, 0.0f, 1.0f);
            glm_quat_mul(qz, qy, t);
            glm_quat_mul(t, qx, (float *)&out[i]);
        }
        break;
    }
}

static double slerp_time_ns(Bench *b, const SlerpData *d, SlerpKernel k)
{
    double t[64];
    int runs = b->runs > 64 ? 64 : b->runs;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        slerp_kernel(d, k);
        t[r] = (bench_now_ns() - t0) / d->n;
        bench_consume(d->out, (size_t)d->n * sizeof(Quat));
    }
    return bench_median(t, runs);
}

static void slerp_ref_nlerp(const double a[4], const double b[4], double t, double out[4])
{
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], s = d < 0 ? -1.0 : 1.0;
    double len = 0.0;
    for (int k = 0; k < 4; k++) {
        out[k] = (1.0 - t) * a[k] + t * s * b[k];
        len += out[k] * out[k];
    }
    for (int k = 0; k < 4; k++)
        out[k] /= sqrt(len);
}

/* Largest component error (up to sign) of out[] against the double reference;
 * only_where_cglm_is_right skips |dot| >= 0.999, where cglm falls apart. */
static double slerp_max_err(const SlerpData *d, int nlerp, float fixed_t, int skip_near)
{
    double worst = 0.0;
    for (int i = 0; i < d->n; i++) {
        double a[4] = {d->a[i].x, d->a[i].y, d->a[i].z, d->a[i].w};
        double bb[4] = {d->b[i].x, d->b[i].y, d->b[i].z, d->b[i].w};
        if (skip_near && fabs(a[0] * bb[0] + a[1] * bb[1] + a[2] * bb[2] + a[3] * bb[3]) >= 0.999)
            continue;
        double t = fixed_t >= 0.0f ? fixed_t : d->t[i], ref[4];
        if (nlerp)
            slerp_ref_nlerp(a, bb, t, ref);
        else
            quat_slerp_ref(a, bb, t, ref);
        const float *o = &d->out[i].x;
        double dot = ref[0] * o[0] + ref[1] * o[1] + ref[2] * o[2] + ref[3] * o[3];
        double s = dot < 0 ? -1.0 : 1.0, e = 0.0;
        for (int k = 0; k < 4; k++)
            e = fmax(e, fabs(o[k] - s * ref[k]));
        worst = fmax(worst, e);
    }
    return worst;
}

static double euler_max_err(const SlerpData *d)
{
    double worst = 0.0;
    for (int i = 0; i < d->n; i++) {
        double r = 3.14159265358979323846 / 360.0;
        double hx = d->euler[i].x * r, hy = d->euler[i].y * r, hz = d->euler[i].z * r;
        double sx = sin(hx), cx = cos(hx), sy = sin(hy), cy = cos(hy), sz = sin(hz), cz = cos(hz);
        double ref[4] = {cz * cy * sx - sz * sy * cx, cz * sy * cx + sz * cy * sx,
                         sz * cy * cx - cz * sy * sx, cz * cy * cx + sz * sy * sx};
        const float *o = &d->out[i].x;
        double dot = ref[0] * o[0] + ref[1] * o[1] + ref[2] * o[2] + ref[3] * o[3];
        double s = dot < 0 ? -1.0 : 1.0;
        for (int k = 0; k < 4; k++)
            worst = fmax(worst, fabs(o[k] - s * ref[k]));
    }
    return worst;
}

static void slerp_run(Bench *b)
{
    SlerpData d;
    d.n = b->quick ? 100000 : 10000000;
    d.a = bench_alloc((size_t)d.n * sizeof(Quat));
    d.b = bench_alloc((size_t)d.n * sizeof(Quat));
    d.out = bench_alloc((size_t)d.n * sizeof(Quat));
    d.t = bench_alloc((size_t)d.n * sizeof(float));
    d.euler = bench_alloc((size_t)d.n * sizeof(Vec3));
    for (int i = 0; i < d.n; i++) {
        d.a[i] = bench_random_quat();
        d.b[i] = bench_random_quat();
        d.t[i] = (float)slerp_uniform();
        d.euler[i] = vec3_make((float)(slerp_uniform() * 720.0 - 360.0),
                               (float)(slerp_uniform() * 720.0 - 360.0),
                               (float)(slerp_uniform() * 720.0 - 360.0));
    }
    bench_note(b, "%d random unit pairs, random t per pair, one thread, median of %d runs", d.n,
               b->runs);

    double ns = slerp_time_ns(b, &d, K_SLERP);
    double err = slerp_max_err(&d, 0, -1.0f, 0);
    double ns_cglm = slerp_time_ns(b, &d, K_CGLM_SLERP);
    double err_cglm_all = slerp_max_err(&d, 0, -1.0f, 0);
    double err_cglm = slerp_max_err(&d, 0, -1.0f, 1);
    bench_add(b, "slerp_ns", ns, "ns", "quat_slerp, per pair");
    bench_add(b, "cglm_slerp_ns", ns_cglm, "ns", "cglm 0.8.8 glm_quat_slerp, same pairs");
    bench_add(b, "slerp_speedup", ns_cglm / ns, "x", "cglm time / our time");
    bench_add(b, "slerp_max_err", err, "", "ours vs double reference, all pairs");
    bench_add(b, "cglm_slerp_max_err", err_cglm, "", "cglm vs double reference, |dot| < 0.999");
    bench_add(b, "cglm_slerp_max_err_all", err_cglm_all, "",
              "cglm vs double reference, all pairs (wrong near dot -1)");

    double ns_batch = slerp_time_ns(b, &d, K_SLERP_BATCH);
    double err_batch = slerp_max_err(&d, 0, 0.37f, 0);
    bench_add(b, "slerp_batch_ns", ns_batch, "ns", "quat_slerp_batch, per quaternion");
    bench_add(b, "slerp_batch_max_err", err_batch, "", "batch vs double reference");

    double ns_n = slerp_time_ns(b, &d, K_NLERP);
    double err_n = slerp_max_err(&d, 1, -1.0f, 0);
    double ns_n_cglm = slerp_time_ns(b, &d, K_CGLM_NLERP);
    double err_n_cglm = slerp_max_err(&d, 1, -1.0f, 0);
    double ns_n_batch = slerp_time_ns(b, &d, K_NLERP_BATCH);
    bench_add(b, "nlerp_ns", ns_n, "ns", "quat_nlerp, per pair");
    bench_add(b, "cglm_nlerp_ns", ns_n_cglm, "ns", "cglm glm_quat_nlerp, same pairs");
    bench_add(b, "nlerp_batch_ns", ns_n_batch, "ns", "quat_nlerp_batch, per quaternion");
    bench_add(b, "nlerp_max_err", err_n, "", "ours vs double nlerp");
    bench_add(b, "cglm_nlerp_max_err", err_n_cglm, "", "cglm vs double nlerp");

    double ns_e = slerp_time_ns(b, &d, K_EULER);
    double err_e = euler_max_err(&d);
    double ns_e_cglm = slerp_time_ns(b, &d, K_CGLM_EULER);
    double err_e_cglm = euler_max_err(&d);
    bench_add(b, "euler2quat_ns", ns_e, "ns", "quat_from_euler_deg (deterministic polynomials)");
    bench_add(b, "cglm_euler2quat_ns", ns_e_cglm, "ns", "cglm: 3 x glm_quat + 2 x glm_quat_mul");
    bench_add(b, "euler2quat_max_err", err_e, "", "ours vs double reference");
    bench_add(b, "cglm_euler2quat_max_err", err_e_cglm, "", "cglm vs double reference");

    /* What the machine can stream: these loops read 36 and write 16 bytes a pair. */
    double bw = bench_copy_bandwidth_gbps(b, b->quick ? (8u << 20) : (256u << 20));
    bench_add(b, "slerp_mem_bw_gbps", bw, "GB/s", "streaming copy, this machine");
    bench_add(b, "slerp_bound_ns", 52.0 / bw, "ns", "52 bytes a pair at that bandwidth");

    bench_free(d.a);
    bench_free(d.b);
    bench_free(d.out);
    bench_free(d.t);
    bench_free(d.euler);
}

const BenchGroup bench_group_slerp = {
    "slerp", "quaternion slerp, nlerp, Euler to quaternion vs cglm", slerp_run};
