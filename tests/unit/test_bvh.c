/* test_bvh: the BVH reader and sampler.
 *
 * Independent references: assimp's BVH importer (its C API, on the same real
 * CMU files and on a file whose every joint has six channels), and a small
 * file whose world positions are worked out by hand in the comments below.
 * Every malformed case has its own test asserting the code and the line. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, CLOCK_THREAD_CPUTIME_ID */
#include "test_util.h"

#include "mocap/bvh.h"
#include "base/mem.h"
#include "quat_batch.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CMU(name) FIGHT_CMU_BVH_DIR "/" name
#define TEST_BVH(name) FIGHT_TEST_DATA_DIR "/bvh/" name

/* ---- Helpers ---- */

typedef struct Warnings {
    int count;
    char last[ERR_MSG_MAX];
} Warnings;

static void collect_warning(void *user, const char *message)
{
    Warnings *w = user;
    w->count++;
    snprintf(w->last, sizeof w->last, "%s", message);
}

static Warnings warnings;

/* Parses text from an exact-size heap copy with no terminating zero, so that
 * the sanitizer build catches any read past the end. */
static int parse_text(const char *text, Bvh *bvh, Err *e)
{
    size_t n = strlen(text);
    char *copy = mem_alloc(n);
    assert_non_null(copy);
    memcpy(copy, text, n);
    BvhWarn warn = {collect_warning, &warnings};
    memset(&warnings, 0, sizeof warnings);
    int rc = bvh_parse(bvh, copy, n, "t.bvh", &warn, e);
    mem_free(copy);
    return rc;
}

static Bvh *load(const char *path)
{
    Bvh *bvh = mem_alloc(sizeof *bvh);
    assert_non_null(bvh);
    Err e;
    BvhWarn warn = {collect_warning, &warnings};
    memset(&warnings, 0, sizeof warnings);
    if (bvh_load_file(bvh, path, &warn, &e))
        fail_msg("%s", e.msg);
    return bvh;
}

static void unload(Bvh *bvh)
{
    bvh_free(bvh);
    mem_free(bvh);
}

/* Asserts a parse failure with the code, "t.bvh:LINE: " and a fragment. */
static void expect_error(const char *text, int code, int line, const char *fragment)
{
    Bvh *bvh = mem_alloc(sizeof *bvh);
    assert_non_null(bvh);
    Err e;
    int rc = parse_text(text, bvh, &e);
    char prefix[32];
    snprintf(prefix, sizeof prefix, "t.bvh:%d: ", line);
    if (rc != code || strncmp(e.msg, prefix, strlen(prefix)) != 0 || !strstr(e.msg, fragment))
        fail_msg("got %s \"%s\", expected %s at line %d containing \"%s\"", err_name(rc), e.msg,
                 err_name(code), line, fragment);
    assert_int_equal(e.code, code);
    /* A failed parse leaves nothing behind. */
    assert_null(bvh->motion);
    assert_int_equal(bvh->joint_count, 0);
    bvh_free(bvh);
    mem_free(bvh);
}

static Vec3 world_pos(const Bvh *bvh, int frame, const char *name)
{
    BvhPose local, world;
    assert_int_equal(bvh_frame(bvh, frame, &local), ERR_OK);
    bvh_world(bvh, &local, &world);
    int n = bvh_find(bvh, name);
    if (n < 0)
        fail_msg("no node %s", name);
    return world.position[n];
}

/* A small valid file; its line numbers are what the malformed cases edit. */
static const char *const minimal = "HIERARCHY\n"                                  /* 1 */
                                   "ROOT Hips\n"                                  /* 2 */
                                   "{\n"                                          /* 3 */
                                   "  OFFSET 0 0 0\n"                             /* 4 */
                                   "  CHANNELS 3 Xposition Yposition Zposition\n" /* 5 */
                                   "  JOINT Head\n"                               /* 6 */
                                   "  {\n"                                        /* 7 */
                                   "    OFFSET 0 1 0\n"                           /* 8 */
                                   "    CHANNELS 1 Zrotation\n"                   /* 9 */
                                   "    End Site\n"                               /* 10 */
                                   "    {\n"                                      /* 11 */
                                   "      OFFSET 0 1 0\n"                         /* 12 */
                                   "    }\n"                                      /* 13 */
                                   "  }\n"                                        /* 14 */
                                   "}\n"                                          /* 15 */
                                   "MOTION\n"                                     /* 16 */
                                   "Frames: 2\n"                                  /* 17 */
                                   "Frame Time: 0.1\n"                            /* 18 */
                                   "1 2 3 4\n"                                    /* 19 */
                                   "5 6 7 8\n";                                   /* 20 */

/* minimal with line `line` (1-based) replaced by `with` (NULL: removed); a
 * static buffer, valid until the next call. */
static const char *edit_line(int line, const char *with)
{
    static char out[4096];
    size_t used = 0;
    const char *p = minimal;
    for (int n = 1; *p; n++) {
        const char *eol = strchr(p, '\n');
        size_t len = (size_t)(eol - p) + 1;
        const char *piece = n == line ? with : p;
        size_t plen = n == line ? (with ? strlen(with) : 0) : len;
        assert_true(used + plen < sizeof out);
        if (plen)
            memcpy(out + used, piece, plen);
        used += plen;
        p += len;
    }
    out[used] = '\0';
    return out;
}

/* minimal cut after its first `lines` lines. */
static const char *first_lines(int lines)
{
    static char out[4096];
    const char *p = minimal;
    for (int n = 0; n < lines; n++)
        p = strchr(p, '\n') + 1;
    memcpy(out, minimal, (size_t)(p - minimal));
    out[p - minimal] = '\0';
    return out;
}

/* ---- Valid files ---- */

static void test_minimal_parses(void **state)
{
    (void)state;
    Bvh bvh;
    Err e;
    assert_int_equal(parse_text(minimal, &bvh, &e), ERR_OK);
    assert_int_equal(bvh.joint_count, 3);
    assert_int_equal(bvh.end_site_count, 1);
    assert_string_equal(bvh.joint[2].name, "Head_End");
    assert_int_equal(bvh.joint[2].parent, 1);
    assert_int_equal(bvh.channel_count, 4);
    assert_int_equal(bvh.frame_count, 2);
    assert_float_near(bvh.frame_time, 0.1f, 0.0);
    assert_float_near(bvh.motion[7], 8.0f, 0.0);
    assert_int_equal(bvh.joint[1].first_channel, 3);
    assert_int_equal(bvh.joint[2].first_channel, 4); /* an End Site: after the last column */
    assert_int_equal(bvh.joint[1].line, 6);
    assert_int_equal(warnings.count, 0);
    bvh_free(&bvh);
    assert_null(bvh.motion);
}

/* hand.bvh, worked out by hand (R = the channels' rotations in listed order):
 *   Root at its position channels, which replace OFFSET (1 2 3); Arm 10 along
 *   the root's X; Hand 5 along the arm's Y, its Yposition replacing that 5;
 *   the End Site 2 along the hand's Z.
 * frame 0: nothing turns, Root at (100, 0, 0): Arm (110, 0, 0), Hand
 *   (110, 5, 0), end (110, 5, 2).
 * frame 1: Root Rz(90) at 0. Arm = Rz90 (10,0,0) = (0,10,0), turned Rz90 Ry90.
 *   Hand offset (0,3,0): Ry90 keeps it, Rz90 makes it (-3,0,0): Hand (-3,10,0).
 *   End: Rx90 (0,0,2) = (0,-2,0), Ry90 keeps it, Rz90 gives (2,0,0): (-1,10,0).
 * frame 2: Root Rz(0) Rx(90) Ry(90) (Zrotation Xrotation Yrotation). Arm:
 *   Ry90 (10,0,0) = (0,0,-10), Rx90 gives (0,10,0). Hand: Ry90 (0,5,0) =
 *   (0,5,0), Rx90 gives (0,0,5): (0,10,5). End: Ry90 (0,0,2) = (2,0,0), Rx90
 *   keeps it: (2,10,5). (The other order, Ry Rx, would put the arm at
 *   (0,0,-10).)
 * frame 3: Arm Rz(90) Ry(90) (Zrotation Yrotation Xrotation). Arm (10,0,0);
 *   Hand: Rz90 Ry90 (0,5,0) = Rz90 (0,5,0) = (-5,0,0): (5,0,0). End: Ry90
 *   (0,0,2) = (2,0,0), Rz90 gives (0,2,0): (5,2,0). */
static void test_hand_computed(void **state)
{
    (void)state;
    Bvh *bvh = load(TEST_BVH("hand.bvh"));
    assert_int_equal(bvh->frame_count, 4);
    assert_int_equal(bvh->channel_count, 11);
    const double eps = 2e-5;
    assert_vec3_near(world_pos(bvh, 0, "Root"), 100, 0, 0, eps);
    assert_vec3_near(world_pos(bvh, 0, "Arm"), 110, 0, 0, eps);
    assert_vec3_near(world_pos(bvh, 0, "Hand"), 110, 5, 0, eps);
    assert_vec3_near(world_pos(bvh, 0, "Hand_End"), 110, 5, 2, eps);
    assert_vec3_near(world_pos(bvh, 1, "Root"), 0, 0, 0, eps);
    assert_vec3_near(world_pos(bvh, 1, "Arm"), 0, 10, 0, eps);
    assert_vec3_near(world_pos(bvh, 1, "Hand"), -3, 10, 0, eps);
    assert_vec3_near(world_pos(bvh, 1, "Hand_End"), -1, 10, 0, eps);
    assert_vec3_near(world_pos(bvh, 2, "Arm"), 0, 10, 0, eps);
    assert_vec3_near(world_pos(bvh, 2, "Hand"), 0, 10, 5, eps);
    assert_vec3_near(world_pos(bvh, 2, "Hand_End"), 2, 10, 5, eps);
    assert_vec3_near(world_pos(bvh, 3, "Arm"), 10, 0, 0, eps);
    assert_vec3_near(world_pos(bvh, 3, "Hand"), 5, 0, 0, eps);
    assert_vec3_near(world_pos(bvh, 3, "Hand_End"), 5, 2, 0, eps);
    BvhPose local;
    assert_int_equal(bvh_frame(bvh, 4, &local), ERR_RANGE);
    assert_int_equal(bvh_frame(bvh, -1, &local), ERR_RANGE);
    unload(bvh);
}

/* The same take written with CR LF, tabs, runs of spaces, scientific notation
 * and a byte order mark reads to the same bits. */
static void test_spacing_and_notation(void **state)
{
    (void)state;
    size_t len;
    char *plain = test_file_text(TEST_BVH("hand.bvh"), &len);
    char *odd = mem_alloc(len * 8 + 16);
    assert_non_null(odd);
    size_t n = 0;
    memcpy(odd, "\xEF\xBB\xBF", 3);
    n = 3;
    int column = 0;
    for (size_t i = 0; i < len; i++) {
        char c = plain[i];
        if (c == '\n') {
            memcpy(odd + n, " \t\r\n", 4);
            n += 4;
            column = 0;
        } else if (c == ' ' || c == '\t') {
            const char *gap = column++ % 2 ? "\t \t" : "   ";
            memcpy(odd + n, gap, 3);
            n += 3;
        } else if (c == '9' && i + 1 < len && plain[i + 1] == '0') {
            memcpy(odd + n, "9.0e+1", 6); /* 90 */
            n += 6;
            i++;
        } else if (c == '5' && i > 0 && plain[i - 1] == ' ' &&
                   (i + 1 == len || plain[i + 1] == '\n' || plain[i + 1] == ' ')) {
            memcpy(odd + n, "50E-1", 5); /* 5 */
            n += 5;
        } else {
            odd[n++] = c;
        }
    }
    Bvh a, b;
    Err e;
    assert_int_equal(bvh_parse(&a, plain, len, "plain", NULL, &e), ERR_OK);
    if (bvh_parse(&b, odd, n, "odd", NULL, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(a.joint_count, b.joint_count);
    assert_int_equal(a.channel_count, b.channel_count);
    assert_int_equal(a.frame_count, b.frame_count);
    assert_memory_equal(a.motion, b.motion,
                        sizeof(float) * (size_t)(a.frame_count * a.channel_count));
    for (int i = 0; i < a.joint_count; i++) {
        assert_string_equal(a.joint[i].name, b.joint[i].name);
        assert_memory_equal(&a.joint[i].offset, &b.joint[i].offset, sizeof(Vec3));
    }
    bvh_free(&a);
    bvh_free(&b);
    mem_free(plain);
    mem_free(odd);
}

static void test_lone_cr_and_blank_lines(void **state)
{
    (void)state;
    Bvh bvh;
    Err e;
    char text[1024];
    /* Lone CRs end lines (old Mac files); blank lines between frames and at
     * the end are fine and warn of nothing. */
    size_t n = 0;
    for (const char *p = minimal; *p; p++)
        text[n++] = *p == '\n' ? '\r' : *p;
    text[n] = '\0';
    assert_int_equal(parse_text(text, &bvh, &e), ERR_OK);
    assert_int_equal(bvh.frame_count, 2);
    bvh_free(&bvh);
    assert_int_equal(parse_text(edit_line(19, "\n\n1 2 3 4\n\n"), &bvh, &e), ERR_OK);
    assert_float_near(bvh.motion[4], 5.0f, 0.0);
    bvh_free(&bvh);
    char trailing[1024];
    snprintf(trailing, sizeof trailing, "%s\n  \t\n\n", minimal);
    assert_int_equal(parse_text(trailing, &bvh, &e), ERR_OK);
    assert_int_equal(warnings.count, 0);
    bvh_free(&bvh);
}

static void test_extra_lines_warn(void **state)
{
    (void)state;
    Bvh bvh;
    Err e;
    char text[1024];
    snprintf(text, sizeof text, "%s9 9 9 9\n\nnot even numbers\n", minimal);
    assert_int_equal(parse_text(text, &bvh, &e), ERR_OK);
    assert_int_equal(bvh.frame_count, 2);
    assert_int_equal(warnings.count, 1);
    assert_string_equal(warnings.last, "t.bvh:21: ignoring 2 lines after the 2 frames declared");
    bvh_free(&bvh);
    /* Boxing_Toes.bvh carries one such line. */
    Bvh *box = load(CMU("Boxing_Toes.bvh"));
    assert_int_equal(warnings.count, 1);
    assert_non_null(strstr(warnings.last, "Boxing_Toes.bvh:3199: ignoring 1 line after"));
    unload(box);
}

static void test_channels_any_count_and_order(void **state)
{
    (void)state;
    Bvh bvh;
    Err e;
    /* No channels on the root, positions on a joint, two rotations. */
    const char *text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
                       "JOINT B\n{\nOFFSET 1 0 0\nCHANNELS 3 Yrotation Zposition Xrotation\n}\n}\n"
                       "MOTION\nFrames: 1\nFrame Time: 1\n90 7 0\n";
    assert_int_equal(parse_text(text, &bvh, &e), ERR_OK);
    assert_int_equal(bvh.channel_count, 3);
    assert_int_equal(bvh.joint[0].channel_count, 0);
    assert_int_equal(bvh.joint[1].channel[1], BVH_ZPOSITION);
    /* B's translation is (1, 0, 7): OFFSET with z replaced. */
    assert_vec3_near(world_pos(&bvh, 0, "B"), 1, 0, 7, 1e-6);
    bvh_free(&bvh);
}

/* ---- Malformed files: each its own test ---- */

static void test_err_truncated_hierarchy(void **state)
{
    (void)state;
    expect_error(first_lines(9), ERR_INVALID, 10, "the file ends inside JOINT Head (line 6)");
    expect_error(first_lines(2), ERR_INVALID, 3, "expected { to open Hips, found end of file");
}

static void test_err_truncated_motion_header(void **state)
{
    (void)state;
    expect_error(first_lines(16), ERR_INVALID, 17, "expected \"Frames:\" after MOTION");
    expect_error(first_lines(17), ERR_INVALID, 18, "expected \"Frame Time:\"");
}

static void test_err_truncated_frame_line(void **state)
{
    (void)state;
    expect_error(edit_line(20, "5 6"), ERR_INVALID, 20, "frame 1: expected 4 values, found 2");
}

static void test_err_fewer_frames_than_declared(void **state)
{
    (void)state;
    expect_error(first_lines(19), ERR_INVALID, 20,
                 "the file ends after 1 frame lines; Frames: (line 17) declares 2");
    expect_error(edit_line(17, "Frames: 3\n"), ERR_INVALID, 21,
                 "the file ends after 2 frame lines; Frames: (line 17) declares 3");
}

static void test_err_lying_frame_count_allocates_nothing(void **state)
{
    (void)state;
    /* Nine million frames declared, two given: refused without a 144 MB
     * allocation (mem_fail_after makes any allocation fail). */
    mem_fail_after(2); /* expect_error's Bvh and its copy of the text */
    expect_error(edit_line(17, "Frames: 9000000\n"), ERR_INVALID, 21,
                 "the file ends after 2 frame lines; Frames: (line 17) declares 9000000");
    mem_fail_after(-1);
}

static void test_err_channel_count_disagrees(void **state)
{
    (void)state;
    expect_error(edit_line(5, "  CHANNELS 3 Xposition Yposition\n"), ERR_INVALID, 5,
                 "CHANNELS 3 lists 2 channel names");
    expect_error(edit_line(9, "    CHANNELS 1 Zrotation Xrotation Yrotation\n"), ERR_INVALID, 9,
                 "CHANNELS 1 lists 3 channel names");
    expect_error(edit_line(9, "    CHANNELS 1 Wrotation\n"), ERR_INVALID, 9,
                 "expected a channel name");
    expect_error(edit_line(5, "  CHANNELS 3 Xposition Xposition Zposition\n"), ERR_INVALID, 5,
                 "Xposition is listed twice");
    expect_error(edit_line(5, "  CHANNELS three Xposition\n"), ERR_INVALID, 5,
                 "expected the channel count (a whole number)");
}

static void test_err_value_not_a_number(void **state)
{
    (void)state;
    expect_error(edit_line(19, "1 2 x 4\n"), ERR_INVALID, 19,
                 "frame 0: value 3 (Hips.Zposition) \"x\" is not a number");
    expect_error(edit_line(20, "5 6 7 8.0.1\n"), ERR_INVALID, 20,
                 "value 4 (Head.Zrotation) \"8.0.1\" is not a number");
    const char *bad[] = {"nan", "inf", "0x10", "1e", "--1", ".", "1,5", "+", "1e+", "\x01"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char line[64];
        snprintf(line, sizeof line, "1 %s 3 4\n", bad[i]);
        expect_error(edit_line(19, line), ERR_INVALID, 19, "value 2 (Hips.Yposition)");
    }
    expect_error(edit_line(4, "  OFFSET 0 zero 0\n"), ERR_INVALID, 4,
                 "expected the OFFSET's y (a number), found \"zero\"");
    expect_error(edit_line(18, "Frame Time: fast\n"), ERR_INVALID, 18,
                 "expected the frame time (a number)");
}

static void test_err_value_beyond_float(void **state)
{
    (void)state;
    expect_error(edit_line(19, "1 2 3 1e39\n"), ERR_RANGE, 19,
                 "value 4 (Head.Zrotation) \"1e39\" is beyond the range of a float");
    expect_error(edit_line(8, "    OFFSET 0 -4e38 0\n"), ERR_RANGE, 8, "beyond the range");
}

static void test_err_frame_values_count(void **state)
{
    (void)state;
    expect_error(edit_line(19, "1 2 3\n"), ERR_INVALID, 19, "frame 0: expected 4 values, found 3");
    expect_error(edit_line(20, "5 6 7 8 9 10\n"), ERR_INVALID, 20,
                 "frame 1: expected 4 values, found 6");
    /* A frame may not continue on the next line. */
    expect_error(edit_line(19, "1 2\n3 4\n"), ERR_INVALID, 19, "expected 4 values, found 2");
}

static void test_err_missing_brace(void **state)
{
    (void)state;
    expect_error(edit_line(3, NULL), ERR_INVALID, 3, "expected { to open Hips, found \"OFFSET\"");
    expect_error(edit_line(11, NULL), ERR_INVALID, 11,
                 "expected { to open the End Site of Head, found \"OFFSET\"");
    expect_error(edit_line(14, NULL), ERR_INVALID, 15,
                 "expected } to close ROOT Hips (line 2) before MOTION");
    expect_error(edit_line(15, "}\n}\n"), ERR_INVALID, 16,
                 "expected MOTION after the hierarchy, found \"}\"");
}

static void test_err_unknown_keyword(void **state)
{
    (void)state;
    expect_error(edit_line(6, "  JIONT Head\n"), ERR_INVALID, 6,
                 "expected OFFSET, CHANNELS, JOINT, End Site or } in ROOT Hips, found \"JIONT\"");
    expect_error(edit_line(10, "    End Sight\n"), ERR_INVALID, 10,
                 "expected \"End Site\", found \"End\" and \"Sight\"");
    expect_error(edit_line(12, "      CHANNELS 0\n"), ERR_INVALID, 12,
                 "expected OFFSET or } in End Site of Head, found \"CHANNELS\"");
    expect_error(edit_line(1, "HIERARCHIE\n"), ERR_INVALID, 1, "expected HIERARCHY at the start");
    expect_error(edit_line(2, "JOINT Hips\n"), ERR_INVALID, 2, "expected ROOT after HIERARCHY");
    expect_error(edit_line(16, "MOTIONS\n"), ERR_INVALID, 16, "expected MOTION");
    expect_error(edit_line(4, "  OFFSET 0 0 0 0\n"), ERR_INVALID, 4,
                 "expected the end of the line after the OFFSET's three numbers, found \"0\"");
    expect_error(edit_line(4, "  OFFSET 0 0\n"), ERR_INVALID, 4,
                 "expected the OFFSET's z, found the end of the line");
    expect_error(edit_line(15, "}\nROOT Other\n"), ERR_INVALID, 16,
                 "found \"ROOT\" (only one ROOT is supported)");
    expect_error("", ERR_INVALID, 1, "expected HIERARCHY at the start, found end of file");
}

static void test_err_structure(void **state)
{
    (void)state;
    expect_error(edit_line(5, NULL), ERR_INVALID, 5,
                 "expected CHANNELS in ROOT Hips before its children");
    expect_error(edit_line(4, "  CHANNELS 0\n"), ERR_INVALID, 5, "a second CHANNELS in ROOT Hips");
    expect_error(edit_line(12, NULL), ERR_INVALID, 12,
                 "expected OFFSET in End Site of Head before }");
    expect_error(edit_line(13, "    }\n    End Site\n    {\n    OFFSET 0 0 0\n    }\n"),
                 ERR_INVALID, 14, "a second End Site in JOINT Head");
    expect_error(edit_line(6, "  JOINT Hips\n"), ERR_INVALID, 6,
                 "the name \"Hips\" is already used by line 2");
    expect_error(edit_line(6, "  JOINT Head {\n"), ERR_INVALID, 6,
                 "expected the end of the line after the joint's name, found \"{\"");
    expect_error(edit_line(6, "  JOINT\n"), ERR_INVALID, 6, "expected a name after JOINT");
    expect_error(edit_line(6, "  JOINT "
                              "A_name_of_sixty_bytes_which_is_more_than_the_fifty_nine_allowed\n"),
                 ERR_LIMIT, 6, "is longer than 59 bytes");
    expect_error(edit_line(6, "  JOINT Bad\xff\n"), ERR_INVALID, 6, "is not printable UTF-8");
    /* No channels anywhere: no motion to read. */
    const char *still = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
                        "MOTION\nFrames: 1\nFrame Time: 1\n\n";
    expect_error(still, ERR_INVALID, 7, "no node has channels");
}

static void test_err_nul_bytes(void **state)
{
    (void)state;
    /* A NUL inside the text: strlen-based helpers cannot carry it, so parse
     * an explicit buffer. */
    char text[1024];
    size_t n = strlen(minimal);
    memcpy(text, minimal, n);
    text[strstr(minimal, "5 6 7 8") - minimal + 2] = '\0'; /* "5 \0 7 8" */
    Bvh bvh;
    Err e;
    assert_int_equal(bvh_parse(&bvh, text, n, "t.bvh", NULL, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "t.bvh:20: frame 1: value 2 (Hips.Yposition) \"?\" is not"));
    memcpy(text, minimal, n);
    text[strstr(minimal, "JOINT") - minimal + 1] = '\0';
    assert_int_equal(bvh_parse(&bvh, text, n, "t.bvh", NULL, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "t.bvh:6: expected OFFSET, CHANNELS"));
}

static void test_err_too_many_joints(void **state)
{
    (void)state;
    /* A flat ROOT with 300 leaf joints: the 256th node is the last allowed. */
    size_t cap = 64 * 1024, n = 0;
    char *text = mem_alloc(cap);
    assert_non_null(text);
    n += (size_t)snprintf(text + n, cap - n,
                          "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n");
    int line = 6;
    for (int j = 1; j < 300; j++, line += 5)
        n += (size_t)snprintf(text + n, cap - n, "JOINT J%d\n{\nOFFSET 1 0 0\nCHANNELS 0\n}\n", j);
    snprintf(text + n, cap - n, "}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n");
    /* Node 256 (index) is JOINT J256, declared on line 6 + 5 * 255. */
    expect_error(text, ERR_LIMIT, 6 + 5 * 255, "more than 256 nodes");
    mem_free(text);
}

static void test_err_absurd_counts(void **state)
{
    (void)state;
    expect_error(edit_line(17, "Frames: 0\n"), ERR_RANGE, 17,
                 "Frames: \"0\" is outside [1, 10000000]");
    expect_error(edit_line(17, "Frames: 99999999999\n"), ERR_RANGE, 17, "is outside [1, 10000000]");
    expect_error(edit_line(17, "Frames: -3\n"), ERR_INVALID, 17, "(a whole number), found \"-3\"");
    expect_error(edit_line(17, "Frames: 2.5\n"), ERR_INVALID, 17,
                 "(a whole number), found \"2.5\"");
    expect_error(edit_line(17, "Frames:\n"), ERR_INVALID, 17, "expected Frames:, found the end");
    expect_error(edit_line(5, "  CHANNELS 7 Xposition\n"), ERR_RANGE, 5,
                 "the channel count \"7\" is outside [0, 6]");
    expect_error(edit_line(5, "  CHANNELS 4294967299\n"), ERR_RANGE, 5, "is outside [0, 6]");
    expect_error(edit_line(18, "Frame Time: 0\n"), ERR_RANGE, 18,
                 "Frame Time: 0 s is outside (0, 60]");
    expect_error(edit_line(18, "Frame Time: -0.1\n"), ERR_RANGE, 18, "is outside (0, 60]");
    expect_error(edit_line(18, "Frame Time: 3600\n"), ERR_RANGE, 18, "is outside (0, 60]");
    /* 10 million frames of 7 channels: more values than BVH_MAX_VALUES. */
    const char *wide = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n"
                       "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                       "JOINT B\n{\nOFFSET 1 0 0\nCHANNELS 1 Xrotation\n}\n}\n"
                       "MOTION\nFrames: 10000000\nFrame Time: 1\n0 0 0 0 0 0 0\n";
    expect_error(wide, ERR_LIMIT, 13,
                 "10000000 frames of 7 channels are more than 67108864 values");
}

/* ---- Linear time ---- */

/* Fills buf with head, then `body` repeated until `size` bytes, then tail. */
static size_t build_input(char *buf, size_t size, const char *head, const char *body,
                          const char *tail)
{
    size_t n = strlen(head), b = strlen(body), t = strlen(tail);
    memcpy(buf, head, n);
    while (n + b + t <= size) {
        memcpy(buf + n, body, b);
        n += b;
    }
    memcpy(buf + n, tail, t);
    return n + t;
}

/* The parser's own work, as the CPU time of this thread: a busy machine
 * pauses a thread at will, and wall-clock time would count the pauses (an
 * 8 ms parse on a loaded machine took 33 times the 0.25 ms one: a scheduler's
 * verdict, not the parser's). The best of five runs. */
static double parse_seconds(const char *text, size_t len)
{
    double best = 1e30;
    for (int run = 0; run < 5; run++) {
        struct timespec a, b;
        Bvh bvh;
        Err e;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
        bvh_parse(&bvh, text, len, "big", NULL, &e);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
        bvh_free(&bvh);
        double s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
        best = s < best ? s : best;
    }
    return best;
}

/* Inputs shaped to trip a reader into quadratic work (a frame line of a
 * million values, a million lines after the frames, one huge number, one huge
 * name, a long CHANNELS line) take eight times the work at eight times the
 * size, give or take noise: far from the 64 of a quadratic. */
static void test_parse_is_linear(void **state)
{
    (void)state;
    const char *head = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n"
                       "MOTION\nFrames: 1\nFrame Time: 1\n";
    struct {
        const char *head, *body, *tail;
    } shapes[] = {
        {head, "1 ", "\n"},                 /* too many values, counted once */
        {head, "", ""},                     /* (filled below: lines after the frames) */
        {head, "1", "\n"},                  /* one number too long */
        {"HIERARCHY\nROOT ", "N", "\n{\n"}, /* one name too long */
        {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0", " Xrotation", "\n"},
    };
    shapes[1].head = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n"
                     "MOTION\nFrames: 1\nFrame Time: 1\n0\n";
    shapes[1].body = "x\n";
    const size_t small = 1 << 18, big = 8 * small;
    char *buf = mem_alloc(big + 256);
    assert_non_null(buf);
    for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        size_t n = build_input(buf, small, shapes[k].head, shapes[k].body, shapes[k].tail);
        double t_small = parse_seconds(buf, n);
        n = build_input(buf, big, shapes[k].head, shapes[k].body, shapes[k].tail);
        double t_big = parse_seconds(buf, n);
        if (t_big > 30.0 * t_small + 2e-4) {
            mem_free(buf);
            fail_msg("shape %zu: %.3g s of CPU at %zu bytes, %.3g s at %zu", k, t_small, small,
                     t_big, big);
        }
        printf("shape %zu: %.3g s of CPU at %zu bytes, %.3g s at %zu (%.1f times)\n", k, t_small,
               small, t_big, big, t_big / t_small);
    }
    mem_free(buf);
}

/* ---- Real files, against assimp ---- */

/* World positions of every node by assimp's reading: its node tree with each
 * node's animation keys at the frame. */
typedef struct RefWorld {
    int count;
    char name[BVH_MAX_JOINTS][BVH_NAME_MAX];
    double pos[BVH_MAX_JOINTS][3];
} RefWorld;

static void ref_mul(const double a[16], const double b[16], double out[16])
{
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a[r * 4 + k] * b[k * 4 + c];
            out[r * 4 + c] = s;
        }
}

static const struct aiNodeAnim *ref_channel(const struct aiAnimation *anim, const char *name)
{
    for (unsigned i = 0; i < anim->mNumChannels; i++)
        if (strcmp(anim->mChannels[i]->mNodeName.data, name) == 0)
            return anim->mChannels[i];
    return NULL;
}

static void ref_node(const struct aiAnimation *anim, const struct aiNode *node,
                     const double parent[16], unsigned frame, RefWorld *out)
{
    double local[16], world[16];
    const struct aiNodeAnim *ch = ref_channel(anim, node->mName.data);
    if (ch) {
        unsigned pk = frame < ch->mNumPositionKeys ? frame : ch->mNumPositionKeys - 1;
        unsigned rk = frame < ch->mNumRotationKeys ? frame : ch->mNumRotationKeys - 1;
        struct aiQuaternion q = ch->mRotationKeys[rk].mValue;
        struct aiVector3D t = ch->mPositionKeys[pk].mValue;
        double w = q.w, x = q.x, y = q.y, z = q.z;
        double m[16] = {1 - 2 * (y * y + z * z),
                        2 * (x * y - w * z),
                        2 * (x * z + w * y),
                        t.x,
                        2 * (x * y + w * z),
                        1 - 2 * (x * x + z * z),
                        2 * (y * z - w * x),
                        t.y,
                        2 * (x * z - w * y),
                        2 * (y * z + w * x),
                        1 - 2 * (x * x + y * y),
                        t.z,
                        0,
                        0,
                        0,
                        1};
        memcpy(local, m, sizeof m);
    } else {
        const struct aiMatrix4x4 *t = &node->mTransformation;
        double m[16] = {t->a1, t->a2, t->a3, t->a4, t->b1, t->b2, t->b3, t->b4,
                        t->c1, t->c2, t->c3, t->c4, t->d1, t->d2, t->d3, t->d4};
        memcpy(local, m, sizeof m);
    }
    ref_mul(parent, local, world);
    assert_true(out->count < BVH_MAX_JOINTS);
    /* assimp names an End Site "EndSite_<parent>"; we name it "<parent>_End". */
    const char *name = node->mName.data;
    if (strncmp(name, "EndSite_", 8) == 0)
        snprintf(out->name[out->count], BVH_NAME_MAX, "%.40s_End", name + 8);
    else
        snprintf(out->name[out->count], BVH_NAME_MAX, "%.*s", BVH_NAME_MAX - 1, name);
    out->pos[out->count][0] = world[3];
    out->pos[out->count][1] = world[7];
    out->pos[out->count][2] = world[11];
    out->count++;
    for (unsigned i = 0; i < node->mNumChildren; i++)
        ref_node(anim, node->mChildren[i], world, frame, out);
}

static const struct aiScene *ref_import(const char *path)
{
    const struct aiScene *scene = aiImportFile(path, 0);
    if (!scene || scene->mNumAnimations != 1)
        fail_msg("assimp cannot read %s: %s", path, aiGetErrorString());
    return scene;
}

/* Compares every node's world position at a frame; returns the largest
 * difference relative to the take's size (its largest coordinate). */
static double compare_frame(const Bvh *bvh, const struct aiScene *scene, int frame)
{
    static RefWorld ref;
    ref.count = 0;
    const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    ref_node(scene->mAnimations[0], scene->mRootNode, identity, (unsigned)frame, &ref);
    assert_int_equal(ref.count, bvh->joint_count);
    BvhPose local, world;
    assert_int_equal(bvh_frame(bvh, frame, &local), ERR_OK);
    bvh_world(bvh, &local, &world);
    double worst = 0.0, size = 1.0;
    for (int i = 0; i < ref.count; i++)
        for (int k = 0; k < 3; k++)
            size = fmax(size, fabs(ref.pos[i][k]));
    for (int i = 0; i < ref.count; i++) {
        int n = bvh_find(bvh, ref.name[i]);
        if (n < 0)
            fail_msg("assimp's node %s is not ours", ref.name[i]);
        const float *ours = &world.position[n].x;
        for (int k = 0; k < 3; k++)
            worst = fmax(worst, fabs((double)ours[k] - ref.pos[i][k]) / size);
    }
    return worst;
}

static void check_against_assimp(const char *path, int joints, int end_sites, int channels,
                                 int frames, float frame_time)
{
    Bvh *bvh = load(path);
    const struct aiScene *scene = ref_import(path);
    const struct aiAnimation *anim = scene->mAnimations[0];
    /* The figures the file declares, and assimp's reading of them. */
    assert_int_equal(bvh->joint_count - bvh->end_site_count, joints);
    assert_int_equal(bvh->end_site_count, end_sites);
    assert_int_equal(bvh->channel_count, channels);
    assert_int_equal(bvh->frame_count, frames);
    assert_float_near(bvh->frame_time, frame_time, 0.0);
    assert_int_equal((int)anim->mNumChannels, joints);
    assert_float_near(anim->mDuration + 1.0, frames, 0.0);
    assert_float_near(1.0 / anim->mTicksPerSecond, frame_time, 1e-9);
    assert_float_near(bvh_duration(bvh), (double)(frames - 1) * (double)frame_time, 1e-9);
    int probe[] = {0, 1, frames / 3, frames / 2, frames - 2, frames - 1};
    for (size_t k = 0; k < sizeof probe / sizeof probe[0]; k++) {
        double d = compare_frame(bvh, scene, probe[k]);
        if (d > 1e-5)
            fail_msg("%s frame %d: off assimp by %g (relative)", path, probe[k], d);
    }
    aiReleaseImport(scene);
    unload(bvh);
}

static void test_cmu_01_01(void **state)
{
    (void)state;
    check_against_assimp(CMU("01_01.bvh"), 31, 7, 96, 2752, 0.0083333f);
}

static void test_cmu_01_03(void **state)
{
    (void)state;
    check_against_assimp(CMU("01_03.bvh"), 31, 7, 96, 4511, 0.0083333f);
}

static void test_cmu_boxing(void **state)
{
    (void)state;
    check_against_assimp(CMU("Boxing_Toes.bvh"), 21, 5, 66, 3069, 0.01f);
}

/* Every joint with six channels and a non-zero OFFSET: the position channels
 * replace the OFFSET, as assimp reads them (adding would double each bone). */
static void test_six_channels_replace_offset(void **state)
{
    (void)state;
    check_against_assimp(TEST_BVH("six.bvh"), 4, 2, 24, 3, 0.04f);
    Bvh *bvh = load(TEST_BVH("six.bvh"));
    /* Frame 0 repeats the OFFSETs in the channels: the rest pose. */
    assert_vec3_near(world_pos(bvh, 0, "Head_End"), 3.5, 132, -1, 1e-5);
    unload(bvh);
}

static void test_memory_buffer_equals_file(void **state)
{
    (void)state;
    size_t len;
    char *text = test_file_text(CMU("01_03.bvh"), &len);
    Bvh *mem = mem_alloc(sizeof *mem);
    Err e;
    assert_int_equal(bvh_parse(mem, text, len, "01_03", NULL, &e), ERR_OK);
    Bvh *file = load(CMU("01_03.bvh"));
    assert_int_equal(mem->frame_count, file->frame_count);
    assert_memory_equal(mem->motion, file->motion,
                        sizeof(float) * (size_t)file->frame_count * (size_t)file->channel_count);
    /* Spot values read off the file itself: the last frame's last number. */
    size_t end = len;
    while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r' || text[end - 1] == ' '))
        end--;
    size_t start = end;
    while (start > 0 && text[start - 1] != ' ')
        start--;
    char last[32];
    snprintf(last, sizeof last, "%.*s", (int)(end - start), text + start);
    float expect = strtof(last, NULL);
    assert_true(mem->motion[(size_t)mem->frame_count * (size_t)mem->channel_count - 1] == expect);
    unload(file);
    bvh_free(mem);
    mem_free(mem);
    mem_free(text);
}

/* The whole file is checked: a bad value on the very last line of a real take
 * is found, with its line. */
static void test_whole_file_checked(void **state)
{
    (void)state;
    size_t len;
    char *text = test_file_text(CMU("01_03.bvh"), &len);
    int lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += text[i] == '\n';
    size_t last = len - 1;
    while (last > 0 && text[last - 1] != '\n')
        last--;
    text[last] = 'x'; /* the first value of the last frame */
    Bvh bvh;
    Err e;
    assert_int_equal(bvh_parse(&bvh, text, len, "01_03.bvh", NULL, &e), ERR_INVALID);
    char where[64];
    snprintf(where, sizeof where, "01_03.bvh:%d: frame 4510: value 1 (Hips.Xposition)", lines);
    if (!strstr(e.msg, where))
        fail_msg("%s", e.msg);
    /* And cut anywhere, the file is refused rather than read short. */
    for (size_t cut = len / 7; cut + 1000 < len; cut += len / 7) {
        assert_int_not_equal(bvh_parse(&bvh, text, cut, "cut", NULL, &e), ERR_OK);
        assert_non_null(strstr(e.msg, "cut:"));
    }
    mem_free(text);
}

/* ---- Sampling between frames ---- */

static void test_time_midway_is_slerp(void **state)
{
    (void)state;
    Bvh *bvh = load(CMU("01_03.bvh"));
    TestRng rng;
    test_rng_seed(&rng, 0xB7A);
    for (int trial = 0; trial < 40; trial++) {
        int i = (int)(test_rng_next(&rng) % (uint64_t)(bvh->frame_count - 1));
        float u = trial < 20 ? 0.5f : test_rng_float(&rng, 0.0f, 1.0f);
        double t = ((double)i + (double)u) * (double)bvh->frame_time;
        BvhPose a, b, mid;
        bvh_frame(bvh, i, &a);
        bvh_frame(bvh, i + 1, &b);
        bvh_at_time(bvh, t, &mid);
        for (int n = 0; n < bvh->joint_count; n++) {
            double qa[4] = {a.rotation[n].x, a.rotation[n].y, a.rotation[n].z, a.rotation[n].w};
            double qb[4] = {b.rotation[n].x, b.rotation[n].y, b.rotation[n].z, b.rotation[n].w};
            double ref[4];
            quat_slerp_ref(qa, qb, u, ref);
            Quat r = quat_make((float)ref[0], (float)ref[1], (float)ref[2], (float)ref[3]);
            assert_float_near(test_quat_diff(mid.rotation[n], r), 0.0, 2e-6);
            Vec3 p = vec3_lerp(a.position[n], b.position[n], u);
            assert_float_near(mid.position[n].x, p.x, 1e-4 * (1 + fabsf(p.x)));
            assert_float_near(mid.position[n].y, p.y, 1e-4 * (1 + fabsf(p.y)));
            assert_float_near(mid.position[n].z, p.z, 1e-4 * (1 + fabsf(p.z)));
        }
    }
    unload(bvh);
}

static void test_time_hand_computed(void **state)
{
    (void)state;
    Bvh *bvh = load(TEST_BVH("hand.bvh"));
    /* Halfway from frame 0 to 1 (0.25 s): Root halfway from (100,0,0) to 0 and
     * halfway through its turn, Rz(45). */
    BvhPose local, world;
    bvh_at_time(bvh, 0.25, &local);
    bvh_world(bvh, &local, &world);
    assert_vec3_near(world.position[0], 50, 0, 0, 1e-5);
    Quat rz45 = quat_from_axis_angle(vec3_make(0, 0, 1), 3.14159265f / 4.0f);
    assert_float_near(test_quat_diff(world.rotation[0], rz45), 0.0, 1e-6);
    /* The Arm 10 along the root's X: (50 + 10 cos 45, 10 sin 45, 0). */
    assert_vec3_near(world.position[1], 50 + 7.0710678, 7.0710678, 0, 1e-4);
    /* On a frame exactly, and clamped at both ends. */
    BvhPose frame;
    bvh_frame(bvh, 2, &frame);
    bvh_at_time(bvh, 1.0, &local);
    assert_memory_equal(&local, &frame, sizeof(Vec3) * 4);
    bvh_frame(bvh, 0, &frame);
    bvh_at_time(bvh, -3.0, &local);
    assert_memory_equal(&local.rotation[0], &frame.rotation[0], sizeof(Quat) * 4);
    bvh_at_time(bvh, nan(""), &local);
    assert_memory_equal(&local.rotation[0], &frame.rotation[0], sizeof(Quat) * 4);
    bvh_frame(bvh, 3, &frame);
    bvh_at_time(bvh, 1e9, &local);
    assert_memory_equal(&local.rotation[0], &frame.rotation[0], sizeof(Quat) * 4);
    assert_float_near(bvh_duration(bvh), 1.5, 1e-9);
    unload(bvh);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_minimal_parses),
        cmocka_unit_test(test_hand_computed),
        cmocka_unit_test(test_spacing_and_notation),
        cmocka_unit_test(test_lone_cr_and_blank_lines),
        cmocka_unit_test(test_extra_lines_warn),
        cmocka_unit_test(test_channels_any_count_and_order),
        cmocka_unit_test(test_err_truncated_hierarchy),
        cmocka_unit_test(test_err_truncated_motion_header),
        cmocka_unit_test(test_err_truncated_frame_line),
        cmocka_unit_test(test_err_fewer_frames_than_declared),
        cmocka_unit_test(test_err_lying_frame_count_allocates_nothing),
        cmocka_unit_test(test_err_channel_count_disagrees),
        cmocka_unit_test(test_err_value_not_a_number),
        cmocka_unit_test(test_err_value_beyond_float),
        cmocka_unit_test(test_err_frame_values_count),
        cmocka_unit_test(test_err_missing_brace),
        cmocka_unit_test(test_err_unknown_keyword),
        cmocka_unit_test(test_err_structure),
        cmocka_unit_test(test_err_nul_bytes),
        cmocka_unit_test(test_err_too_many_joints),
        cmocka_unit_test(test_err_absurd_counts),
        cmocka_unit_test(test_parse_is_linear),
        cmocka_unit_test(test_cmu_01_01),
        cmocka_unit_test(test_cmu_01_03),
        cmocka_unit_test(test_cmu_boxing),
        cmocka_unit_test(test_six_channels_replace_offset),
        cmocka_unit_test(test_memory_buffer_equals_file),
        cmocka_unit_test(test_whole_file_checked),
        cmocka_unit_test(test_time_midway_is_slerp),
        cmocka_unit_test(test_time_hand_computed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
