/* fuzz_bvh: libFuzzer harness for the BVH reader and the number reader.
 *
 * Any input must be refused with a located message or read into a skeleton
 * that keeps the reader's promises: parents before children, unique names,
 * channel columns that tile the frame, finite values, and poses that can be
 * sampled anywhere. The same bytes also go to num_parse_float, whose every
 * accepted number must be strtof's, bit for bit. */
#include "mocap/bvh.h"
#include "base/mem.h"
#include "base/num.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void fuzz_check_bvh(const Bvh *b)
{
    if (b->joint_count < 1 || b->joint_count > BVH_MAX_JOINTS || b->frame_count < 1 ||
        b->channel_count < 1 || !b->motion || !(b->frame_time > 0.0f))
        abort();
    int columns = 0, end_sites = 0;
    for (int i = 0; i < b->joint_count; i++) {
        const BvhJoint *j = &b->joint[i];
        if (j->parent >= i || (i > 0 && j->parent < 0) || (i == 0 && j->parent != -1))
            abort();
        if (j->end_site && (j->channel_count || b->joint[j->parent].end_site))
            abort();
        end_sites += j->end_site;
        if (j->first_channel != columns || j->channel_count > BVH_MAX_CHANNELS)
            abort();
        columns += j->channel_count;
        if (!j->name[0] || bvh_find(b, j->name) != i)
            abort();
    }
    if (columns != b->channel_count || end_sites != b->end_site_count)
        abort();
    size_t values = (size_t)b->frame_count * (size_t)b->channel_count;
    for (size_t k = 0; k < values; k++)
        if (!(b->motion[k] - b->motion[k] == 0.0f)) /* finite */
            abort();
    static BvhPose local, world;
    if (bvh_frame(b, b->frame_count - 1, &local) != ERR_OK)
        abort();
    bvh_world(b, &local, &world);
    bvh_at_time(b, bvh_duration(b) * 0.37, &local);
    bvh_world(b, &local, &world);
}

static void fuzz_check_number(const uint8_t *data, size_t size)
{
    const char *s = (const char *)data;
    float ours;
    const char *stop;
    if (num_parse_float(s, s + size, &ours, &stop) != ERR_OK)
        return;
    /* strtof on exactly the accepted text (a valid decimal) must agree. */
    char buf[NUM_TEXT_MAX + 1];
    size_t n = (size_t)(stop - s);
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end;
    float ref = strtof(buf, &end);
    if ((size_t)(end - buf) != n || memcmp(&ours, &ref, sizeof ours) != 0)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static Bvh bvh;
    Err e;
    if (bvh_parse(&bvh, (const char *)data, size, "fuzz", NULL, &e) == ERR_OK) {
        fuzz_check_bvh(&bvh);
        bvh_free(&bvh);
    } else if (strncmp(e.msg, "fuzz:", 5) != 0 || bvh.motion || bvh.joint_count) {
        abort(); /* every refusal says where, and leaves nothing behind */
    }
    if (mem_live() != 0)
        abort();
    fuzz_check_number(data, size);
    return 0;
}
