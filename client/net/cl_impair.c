/* cl_impair: the test-only delay line and its dice (see cl_impair.h). */
#include "net/cl_impair.h"

#include "net/proto.h"

#include <string.h>

int cl_impair_active(const ClImpair *imp)
{
    return imp->loss_pct > 0 || imp->latency_ms > 0;
}

/* xorshift64*: the same stream for the same seed on every machine. */
static uint64_t cl_impair_next(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 0x2545F4914F6CDD1Dull;
}

int cl_impair_decide(const ClImpair *imp, uint64_t *rng, ClLine *line, int channel, double now,
                     double *due)
{
    double delay = imp->latency_ms * 1e-3;
    if (channel == PROTO_CHANNEL_TICK) {
        if (imp->loss_pct > 0 && (int)(cl_impair_next(rng) % 100u) < imp->loss_pct) {
            line->dropped++;
            return 0;
        }
        if (imp->jitter_ms > 0) {
            int span = 2 * imp->jitter_ms + 1;
            int j = (int)(cl_impair_next(rng) % (uint64_t)span) - imp->jitter_ms;
            delay += j * 1e-3;
        }
    }
    *due = now + (delay > 0.0 ? delay : 0.0);
    return 1;
}

int cl_line_hold(ClLine *line, ENetPacket *packet, int channel, double due)
{
    if (line->count == CL_LINE_MAX)
        return -1;
    ClLineItem *it = &line->item[line->count++];
    it->packet = packet;
    it->channel = (uint8_t)channel;
    it->due = due;
    line->held++;
    return 0;
}

ENetPacket *cl_line_take(ClLine *line, double now, int *channel)
{
    /* The oldest due one. The reliable channel's items all wait the same
     * latency, so among them the first held is also the first due: their
     * order holds. */
    for (int i = 0; i < line->count; i++) {
        if (line->item[i].due > now)
            continue;
        ENetPacket *pk = line->item[i].packet;
        *channel = line->item[i].channel;
        memmove(&line->item[i], &line->item[i + 1],
                (size_t)(line->count - i - 1) * sizeof line->item[0]);
        line->count--;
        return pk;
    }
    return NULL;
}

double cl_line_next_due(const ClLine *line)
{
    double next = 1e300;
    for (int i = 0; i < line->count; i++)
        if (line->item[i].due < next)
            next = line->item[i].due;
    return next;
}

void cl_line_clear(ClLine *line)
{
    for (int i = 0; i < line->count; i++)
        enet_packet_destroy(line->item[i].packet);
    line->count = 0;
}
