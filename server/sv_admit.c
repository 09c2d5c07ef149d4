/* sv_admit: limits, buckets and the address table (see sv_admit.h). */
#include "server/sv_admit.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

typedef struct SvLimitInfo {
    const char *name;
    size_t offset;
    int def, lo, hi;
    const char *what;
} SvLimitInfo;

#define SV_LIMIT(field, def, lo, hi, what)                                                         \
    {                                                                                              \
#field, offsetof(SvLimits, field), def, lo, hi, what                                       \
    }

static const SvLimitInfo sv_limit_info[] = {
    SV_LIMIT(per_address, 16, 1, 4095, "connections from one IPv4 address, handshakes included"),
    SV_LIMIT(handshake_ms, 3000, 100, 60000, "ENet's connect handshake must finish within this"),
    SV_LIMIT(hello_ms, 3000, 100, 60000, "a connection must say hello within this"),
    SV_LIMIT(login_ms, 10000, 100, 600000, "and register or log in within this of its hello"),
    SV_LIMIT(queue_kb, 256, 16, 65536, "KiB of replies that may wait to be sent to one connection"),
    SV_LIMIT(mute_ms, 1000, 0, 60000, "a connection over its --rate is ignored this long"),
    SV_LIMIT(strikes, 3, 1, 1000, "the strikes-th time over its rate it is dropped"),
    SV_LIMIT(ban_ms, 10000, 0, 3600000,
             "an address dropped for abuse may not reconnect for this long"),
    SV_LIMIT(register_burst, 10, 1, 100000, "registrations one address may make in a row"),
    SV_LIMIT(register_every_s, 60, 1, 86400, "then one more every this many seconds"),
    SV_LIMIT(register_global_per_min, 60, 1, 1000000, "registrations per minute, all addresses"),
    SV_LIMIT(log_per_s, 20, 0, 1000000,
             "log lines per second per address (bursts of 10 s); 0: every line"),
    SV_LIMIT(log_global_per_s, 200, 0, 1000000,
             "log lines per second in all (bursts of 5 s); 0: every line"),
    SV_LIMIT(peers, 128, 2, 1024, "connections and handshakes at once, from all addresses"),
    SV_LIMIT(forfeit_ms, 3000, 200, 60000, "a fighter whose inputs stop this long forfeits"),
};

#define SV_LIMIT_COUNT (sizeof sv_limit_info / sizeof sv_limit_info[0])

static int *sv_limit_field(SvLimits *l, const SvLimitInfo *info)
{
    return (int *)(void *)((char *)l + info->offset);
}

void sv_limits_default(SvLimits *l)
{
    memset(l, 0, sizeof *l);
    for (size_t i = 0; i < SV_LIMIT_COUNT; i++)
        *sv_limit_field(l, &sv_limit_info[i]) = sv_limit_info[i].def;
}

int sv_limits_set(SvLimits *l, const char *assignment, Err *e)
{
    const char *eq = strchr(assignment, '=');
    size_t n = eq ? (size_t)(eq - assignment) : strlen(assignment);
    const SvLimitInfo *info = NULL;
    for (size_t i = 0; i < SV_LIMIT_COUNT && !info; i++)
        if (strlen(sv_limit_info[i].name) == n &&
            strncmp(sv_limit_info[i].name, assignment, n) == 0)
            info = &sv_limit_info[i];
    if (!info)
        return err_set(e, ERR_NOTFOUND,
                       "--limit %s: no such limit (they are listed by fightd --help)", assignment);
    if (!eq)
        return err_set(e, ERR_RANGE, "--limit %s needs a value: %s=N", assignment, info->name);
    char *end = NULL;
    errno = 0;
    long v = strtol(eq + 1, &end, 10);
    if (end == eq + 1 || *end != '\0' || errno || v < info->lo || v > info->hi)
        return err_set(e, ERR_RANGE, "--limit %s: %s takes a whole number in %d .. %d, not \"%s\"",
                       assignment, info->name, info->lo, info->hi, eq + 1);
    *sv_limit_field(l, info) = (int)v;
    return ERR_OK;
}

void sv_limits_usage(FILE *out)
{
    for (size_t i = 0; i < SV_LIMIT_COUNT; i++) {
        const SvLimitInfo *info = &sv_limit_info[i];
        char range[48];
        snprintf(range, sizeof range, "%d (%d..%d)", info->def, info->lo, info->hi);
        fprintf(out, "  %-24s %-20s %s\n", info->name, range, info->what);
    }
}

/* ---- buckets ---- */

static double sv_bucket_level(const SvBucket *b, double rate, double cap, double now)
{
    if (b->at <= 0.0)
        return cap;
    double t = b->tokens + (now - b->at) * rate;
    return t > cap ? cap : t;
}

int sv_bucket_take(SvBucket *b, double rate, double cap, double now)
{
    b->tokens = sv_bucket_level(b, rate, cap, now);
    b->at = now;
    if (b->tokens < 1.0)
        return 0;
    b->tokens -= 1.0;
    return 1;
}

double sv_bucket_wait(const SvBucket *b, double rate, double cap, double now)
{
    double t = sv_bucket_level(b, rate, cap, now);
    return t >= 1.0 || rate <= 0.0 ? 0.0 : (1.0 - t) / rate;
}

/* ---- addresses ---- */

static size_t sv_addr_home(uint32_t ip)
{
    /* Fibonacci hashing: neighbouring addresses land far apart. */
    return (size_t)((ip * 2654435769u) >> 22) & (SV_ADDR_SLOTS - 1);
}

SvAddr *sv_addr_find(SvAddrTable *t, uint32_t ip)
{
    size_t home = sv_addr_home(ip);
    for (size_t k = 0; k < SV_ADDR_PROBE; k++) {
        SvAddr *a = &t->slot[(home + k) & (SV_ADDR_SLOTS - 1)];
        if (a->ip == ip && a->seen > 0.0)
            return a;
    }
    return NULL;
}

SvAddr *sv_addr_get(SvAddrTable *t, uint32_t ip, double now)
{
    SvAddr *a = sv_addr_find(t, ip);
    if (!a) {
        size_t home = sv_addr_home(ip);
        for (size_t k = 0; k < SV_ADDR_PROBE; k++) {
            SvAddr *c = &t->slot[(home + k) & (SV_ADDR_SLOTS - 1)];
            if (c->seen <= 0.0) {
                a = c;
                break;
            }
            /* A ban is worth keeping over an address merely seen earlier. */
            int c_banned = c->banned_until > now, a_banned = a && a->banned_until > now;
            if (!a || (a_banned && !c_banned) || (a_banned == c_banned && c->seen < a->seen))
                a = c;
        }
        memset(a, 0, sizeof *a);
        a->ip = ip;
    }
    a->seen = now > 0.0 ? now : 1e-9;
    return a;
}
