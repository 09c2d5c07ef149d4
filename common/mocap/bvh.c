/* bvh: the BVH reader and sampler (see bvh.h).
 *
 * The reader walks the buffer once, front to back, with a line counter: the
 * hierarchy token by token (an explicit stack of open nodes, no recursion, so
 * no input can exhaust the C stack), then the motion line by line. Every step
 * is constant work per byte, so reading is linear in the file's size whatever
 * the input. Tokens are separated by spaces, tabs, CR and LF; a CR LF pair or a
 * lone CR ends a line like LF does. Blank lines are allowed anywhere.
 */
#include "mocap/bvh.h"

#include "base/file.h"
#include "sim/fmath.h"
#include "base/mem.h"
#include "base/num.h"
#include "base/text.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* Bytes of a token quoted in a message. */
#define BVH_QUOTE_MAX 40

static const char *const bvh_channel_names[BVH_MAX_CHANNELS] = {
    "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

typedef struct BvhReader {
    const char *p, *end;
    int line;
    const char *source;
    Err *e;
} BvhReader;

typedef struct BvhToken {
    const char *s;
    size_t len;
    int line;
} BvhToken;

const char *bvh_channel_name(int channel)
{
    return channel >= 0 && channel < BVH_MAX_CHANNELS ? bvh_channel_names[channel] : "?";
}

static int bvh_fail(BvhReader *r, int line, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int bvh_fail(BvhReader *r, int line, int code, const char *fmt, ...)
{
    if (r->e) {
        char what[ERR_MSG_MAX];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(what, sizeof what, fmt, ap);
        va_end(ap);
        err_set(r->e, code, "%s:%d: %s", r->source, line, what);
    }
    return code;
}

/* The token in quotes for a message: cut at BVH_QUOTE_MAX bytes, anything but
 * printable ASCII shown as '?', so that no input can put control bytes in a
 * message. */
static const char *bvh_quote(const BvhToken *t, char buf[BVH_QUOTE_MAX + 8])
{
    if (!t->s)
        return "end of file";
    size_t n = t->len < BVH_QUOTE_MAX ? t->len : BVH_QUOTE_MAX;
    buf[0] = '"';
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)t->s[i];
        buf[i + 1] = c >= 0x20 && c < 0x7F ? (char)c : '?';
    }
    memcpy(buf + n + 1, t->len > n ? "...\"" : "\"", t->len > n ? 5 : 2);
    return buf;
}

static int bvh_token_is(const BvhToken *t, const char *word)
{
    size_t n = strlen(word);
    return t->s && t->len == n && memcmp(t->s, word, n) == 0;
}

static inline int bvh_is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}
static inline int bvh_is_space(char c)
{
    return bvh_is_blank(c) || c == '\r' || c == '\n';
}

/* Skips blanks on the current line (a CR that starts a CR LF pair is blank). */
static inline void bvh_skip_blanks(BvhReader *r)
{
    while (r->p < r->end &&
           (bvh_is_blank(*r->p) || (*r->p == '\r' && r->p + 1 < r->end && r->p[1] == '\n')))
        r->p++;
}

static inline int bvh_at_eol(const BvhReader *r)
{
    return r->p >= r->end || *r->p == '\n' || *r->p == '\r';
}

/* Consumes one line end (LF, CR LF or a lone CR) if there is one. */
static inline void bvh_next_line(BvhReader *r)
{
    if (r->p < r->end) {
        if (*r->p == '\r' && r->p + 1 < r->end && r->p[1] == '\n')
            r->p++;
        r->p++;
        r->line++;
    }
}

/* Skips blanks and line ends. */
static void bvh_skip_space(BvhReader *r)
{
    for (;;) {
        bvh_skip_blanks(r);
        if (r->p >= r->end || !bvh_at_eol(r))
            return;
        bvh_next_line(r);
    }
}

static void bvh_take(BvhReader *r, BvhToken *t)
{
    t->s = r->p;
    t->line = r->line;
    while (r->p < r->end && !bvh_is_space(*r->p))
        r->p++;
    t->len = (size_t)(r->p - t->s);
}

/* The next token on the current line; t->s is NULL when the line has no more. */
static void bvh_token_on_line(BvhReader *r, BvhToken *t)
{
    bvh_skip_blanks(r);
    if (bvh_at_eol(r)) {
        t->s = NULL;
        t->len = 0;
        t->line = r->line;
        return;
    }
    bvh_take(r, t);
}

/* The next token on any line; t->s is NULL at the end of the file. */
static void bvh_token(BvhReader *r, BvhToken *t)
{
    bvh_skip_space(r);
    if (r->p >= r->end) {
        t->s = NULL;
        t->len = 0;
        t->line = r->line;
        return;
    }
    bvh_take(r, t);
}

/* Nothing else may follow on the line of what was just read. */
static int bvh_expect_eol(BvhReader *r, const char *after)
{
    BvhToken t;
    bvh_token_on_line(r, &t);
    if (t.s) {
        char q[BVH_QUOTE_MAX + 8];
        return bvh_fail(r, t.line, ERR_INVALID, "expected the end of the line after %s, found %s",
                        after, bvh_quote(&t, q));
    }
    return ERR_OK;
}

/* A float filling a whole token on the current line. */
static int bvh_read_float(BvhReader *r, const char *what, float *out)
{
    BvhToken t;
    bvh_token_on_line(r, &t);
    char q[BVH_QUOTE_MAX + 8];
    if (!t.s)
        return bvh_fail(r, t.line, ERR_INVALID, "expected %s, found the end of the line", what);
    const char *stop;
    int rc = num_parse_float(t.s, t.s + t.len, out, &stop);
    if (rc == ERR_RANGE)
        return bvh_fail(r, t.line, ERR_RANGE, "%s: %s is beyond the range of a float", what,
                        bvh_quote(&t, q));
    if (rc || stop != t.s + t.len)
        return bvh_fail(r, t.line, ERR_INVALID, "expected %s (a number), found %s", what,
                        bvh_quote(&t, q));
    return ERR_OK;
}

/* A whole number of at most 9 digits on the current line, within [lo, hi]. */
static int bvh_read_count(BvhReader *r, const char *what, long lo, long hi, long *out)
{
    BvhToken t;
    bvh_token_on_line(r, &t);
    char q[BVH_QUOTE_MAX + 8];
    if (!t.s)
        return bvh_fail(r, t.line, ERR_INVALID, "expected %s, found the end of the line", what);
    long v = 0;
    size_t i = 0;
    for (; i < t.len && t.s[i] >= '0' && t.s[i] <= '9'; i++)
        v = v < 1000000000L ? v * 10 + (t.s[i] - '0') : v;
    if (i == 0 || i != t.len)
        return bvh_fail(r, t.line, ERR_INVALID, "expected %s (a whole number), found %s", what,
                        bvh_quote(&t, q));
    if (v < lo || v > hi)
        return bvh_fail(r, t.line, ERR_RANGE, "%s %s is outside [%ld, %ld]", what, bvh_quote(&t, q),
                        lo, hi);
    *out = v;
    return ERR_OK;
}

/* ---- The hierarchy ---- */

/* Adds a node named name[0..len) under parent and reads the "{" after it. */
static int bvh_open_node(BvhReader *r, Bvh *b, int parent, int end_site, const BvhToken *name,
                         int line)
{
    char q[BVH_QUOTE_MAX + 8];
    if (b->joint_count >= BVH_MAX_JOINTS)
        return bvh_fail(r, line, ERR_LIMIT, "more than %d nodes (ROOT, JOINTs and End Sites)",
                        BVH_MAX_JOINTS);
    BvhJoint *j = &b->joint[b->joint_count];
    memset(j, 0, sizeof *j);
    j->parent = parent;
    j->end_site = end_site;
    j->line = line;
    j->first_channel = b->channel_count; /* where its channels, if any, begin */
    if (end_site) {
        /* The parent's name has room for the suffix (see the name check below). */
        size_t n = strlen(b->joint[parent].name);
        memcpy(j->name, b->joint[parent].name, n);
        memcpy(j->name + n, BVH_END_SUFFIX, sizeof BVH_END_SUFFIX);
    } else {
        const size_t max = BVH_NAME_MAX - 1 - (sizeof BVH_END_SUFFIX - 1);
        if (!name->s || bvh_token_is(name, "{"))
            return bvh_fail(r, line, ERR_INVALID, "expected a name after %s on its line, found %s",
                            parent < 0 ? "ROOT" : "JOINT", name->s ? "{" : "none");
        if (name->len > max)
            return bvh_fail(r, line, ERR_LIMIT, "the name %s is longer than %zu bytes",
                            bvh_quote(name, q), max);
        size_t bad;
        int control = 0;
        for (size_t i = 0; i < name->len; i++)
            control |= (unsigned char)name->s[i] < 0x20 || name->s[i] == 0x7F;
        if (control || !text_is_utf8(name->s, name->len, &bad))
            return bvh_fail(r, line, ERR_INVALID, "the name %s is not printable UTF-8 text",
                            bvh_quote(name, q));
        memcpy(j->name, name->s, name->len);
        j->name[name->len] = '\0';
        int rc = bvh_expect_eol(r, "the joint's name");
        if (rc)
            return rc;
    }
    /* Names select joints on the command line: one node, one name. */
    for (int i = 0; i < b->joint_count; i++)
        if (strcmp(b->joint[i].name, j->name) == 0)
            return bvh_fail(r, line, ERR_INVALID, "the name \"%s\" is already used by line %d",
                            j->name, b->joint[i].line);
    BvhToken brace;
    bvh_token(r, &brace);
    if (!bvh_token_is(&brace, "{"))
        return bvh_fail(r, brace.line, ERR_INVALID, "expected { to open %s%s, found %s",
                        end_site ? "the End Site of " : "",
                        end_site ? b->joint[parent].name : j->name, bvh_quote(&brace, q));
    int rc = bvh_expect_eol(r, "{");
    if (rc)
        return rc;
    if (end_site)
        b->end_site_count++;
    return b->joint_count++;
}

static int bvh_read_offset(BvhReader *r, BvhJoint *j)
{
    float v[3];
    static const char *const what[3] = {"the OFFSET's x", "the OFFSET's y", "the OFFSET's z"};
    for (int k = 0; k < 3; k++) {
        int rc = bvh_read_float(r, what[k], &v[k]);
        if (rc)
            return rc;
    }
    j->offset = vec3_make(v[0], v[1], v[2]);
    return bvh_expect_eol(r, "the OFFSET's three numbers");
}

static int bvh_read_channels(BvhReader *r, Bvh *b, BvhJoint *j, int line)
{
    long count;
    int rc = bvh_read_count(r, "the channel count", 0, BVH_MAX_CHANNELS, &count);
    if (rc)
        return rc;
    int seen = 0;
    for (long k = 0;; k++) {
        BvhToken t;
        bvh_token_on_line(r, &t);
        if (!t.s) {
            if (k < count)
                return bvh_fail(r, line, ERR_INVALID,
                                "CHANNELS %ld lists %ld channel names on its line", count, k);
            break;
        }
        char q[BVH_QUOTE_MAX + 8];
        int c = 0;
        while (c < BVH_MAX_CHANNELS && !bvh_token_is(&t, bvh_channel_names[c]))
            c++;
        if (k >= count) {
            long extra = k;
            while (t.s) {
                extra++;
                bvh_token_on_line(r, &t);
            }
            return bvh_fail(r, line, ERR_INVALID,
                            "CHANNELS %ld lists %ld channel names on its line", count, extra);
        }
        if (c == BVH_MAX_CHANNELS)
            return bvh_fail(r, line, ERR_INVALID,
                            "expected a channel name (Xposition, Yposition, Zposition, "
                            "Xrotation, Yrotation, Zrotation), found %s",
                            bvh_quote(&t, q));
        if (seen & (1 << c))
            return bvh_fail(r, line, ERR_INVALID, "%s is listed twice", bvh_channel_names[c]);
        seen |= 1 << c;
        j->channel[k] = (unsigned char)c;
    }
    j->channel_count = (int)count;
    j->first_channel = b->channel_count;
    b->channel_count += (int)count;
    return ERR_OK;
}

static int bvh_read_hierarchy(BvhReader *r, Bvh *b)
{
    char q[BVH_QUOTE_MAX + 8];
    BvhToken t;
    bvh_token(r, &t);
    if (!bvh_token_is(&t, "HIERARCHY"))
        return bvh_fail(r, t.line, ERR_INVALID, "expected HIERARCHY at the start, found %s",
                        bvh_quote(&t, q));
    int rc = bvh_expect_eol(r, "HIERARCHY");
    if (rc)
        return rc;
    bvh_token(r, &t);
    if (!bvh_token_is(&t, "ROOT"))
        return bvh_fail(r, t.line, ERR_INVALID, "expected ROOT after HIERARCHY, found %s",
                        bvh_quote(&t, q));
    /* Per open node: what it has read so far. */
    enum { SEEN_OFFSET = 1, SEEN_CHANNELS = 2, SEEN_END_SITE = 4 };
    int stack[BVH_MAX_JOINTS], seen[BVH_MAX_JOINTS];
    int depth = 0;
    BvhToken name;
    int line = t.line;
    bvh_token_on_line(r, &name);
    int node = bvh_open_node(r, b, -1, 0, &name, line);
    if (node < 0)
        return node;
    stack[depth] = node;
    seen[depth++] = 0;
    while (depth > 0) {
        int cur = stack[depth - 1];
        BvhJoint *j = &b->joint[cur];
        const char *kind = j->end_site ? "End Site of" : (j->parent < 0 ? "ROOT" : "JOINT");
        const char *who = j->end_site ? b->joint[j->parent].name : j->name;
        int need = j->end_site ? SEEN_OFFSET : SEEN_OFFSET | SEEN_CHANNELS;
        bvh_token(r, &t);
        if (!t.s)
            return bvh_fail(r, t.line, ERR_INVALID,
                            "the file ends inside %s %s (line %d): expected }", kind, who, j->line);
        if (bvh_token_is(&t, "OFFSET")) {
            if (seen[depth - 1] & SEEN_OFFSET)
                return bvh_fail(r, t.line, ERR_INVALID, "a second OFFSET in %s %s", kind, who);
            if ((rc = bvh_read_offset(r, j)))
                return rc;
            seen[depth - 1] |= SEEN_OFFSET;
        } else if (bvh_token_is(&t, "CHANNELS") && !j->end_site) {
            if (seen[depth - 1] & SEEN_CHANNELS)
                return bvh_fail(r, t.line, ERR_INVALID, "a second CHANNELS in %s %s", kind, who);
            if ((rc = bvh_read_channels(r, b, j, t.line)))
                return rc;
            seen[depth - 1] |= SEEN_CHANNELS;
        } else if ((bvh_token_is(&t, "JOINT") || bvh_token_is(&t, "End")) && !j->end_site) {
            int end_site = bvh_token_is(&t, "End");
            line = t.line;
            if ((seen[depth - 1] & need) != need)
                return bvh_fail(r, line, ERR_INVALID, "expected %s in %s %s before its children",
                                (seen[depth - 1] & SEEN_OFFSET) ? "CHANNELS" : "OFFSET", kind, who);
            bvh_token_on_line(r, &name);
            if (end_site) {
                if (!bvh_token_is(&name, "Site"))
                    return bvh_fail(r, line, ERR_INVALID,
                                    "expected \"End Site\", found \"End\" "
                                    "and %s",
                                    bvh_quote(&name, q));
                if (seen[depth - 1] & SEEN_END_SITE)
                    return bvh_fail(r, line, ERR_INVALID, "a second End Site in %s %s", kind, who);
                seen[depth - 1] |= SEEN_END_SITE;
                if ((rc = bvh_expect_eol(r, "End Site")))
                    return rc;
            }
            node = bvh_open_node(r, b, cur, end_site, &name, line);
            if (node < 0)
                return node;
            stack[depth] = node;
            seen[depth++] = 0;
        } else if (bvh_token_is(&t, "}")) {
            if ((seen[depth - 1] & need) != need)
                return bvh_fail(r, t.line, ERR_INVALID, "expected %s in %s %s before }",
                                (seen[depth - 1] & SEEN_OFFSET) ? "CHANNELS" : "OFFSET", kind, who);
            if ((rc = bvh_expect_eol(r, "}")))
                return rc;
            depth--;
        } else if (bvh_token_is(&t, "MOTION")) {
            return bvh_fail(r, t.line, ERR_INVALID,
                            "expected } to close %s %s (line %d) before MOTION", kind, who,
                            j->line);
        } else {
            return bvh_fail(r, t.line, ERR_INVALID, "expected %s or } in %s %s, found %s",
                            j->end_site ? "OFFSET" : "OFFSET, CHANNELS, JOINT, End Site", kind, who,
                            bvh_quote(&t, q));
        }
    }
    return ERR_OK;
}

/* ---- The motion ---- */

/* "Hips.Zrotation" for column c of a frame, for messages. */
static const char *bvh_column_name(const Bvh *b, int c, char buf[BVH_NAME_MAX + 16])
{
    for (int i = 0; i < b->joint_count; i++) {
        const BvhJoint *j = &b->joint[i];
        if (c >= j->first_channel && c < j->first_channel + j->channel_count) {
            snprintf(buf, BVH_NAME_MAX + 16, "%s.%s", j->name,
                     bvh_channel_names[j->channel[c - j->first_channel]]);
            return buf;
        }
    }
    return "?";
}

/* Reads one frame line's values into row (exactly b->channel_count of them). */
static int bvh_read_frame_line(BvhReader *r, const Bvh *b, int frame, float *row)
{
    int n = b->channel_count;
    int line = r->line;
    for (int c = 0; c < n; c++) {
        bvh_skip_blanks(r);
        if (bvh_at_eol(r))
            return bvh_fail(r, line, ERR_INVALID, "frame %d: expected %d values, found %d", frame,
                            n, c);
        const char *stop;
        int rc = num_parse_float(r->p, r->end, &row[c], &stop);
        if (rc || (stop < r->end && !bvh_is_space(*stop))) {
            BvhToken t;
            bvh_take(r, &t);
            char q[BVH_QUOTE_MAX + 8], col[BVH_NAME_MAX + 16];
            return bvh_fail(r, line, rc == ERR_RANGE ? ERR_RANGE : ERR_INVALID,
                            "frame %d: value %d (%s) %s is %s", frame, c + 1,
                            bvh_column_name(b, c, col), bvh_quote(&t, q),
                            rc == ERR_RANGE ? "beyond the range of a float" : "not a number");
        }
        r->p = stop;
    }
    bvh_skip_blanks(r);
    if (!bvh_at_eol(r)) {
        int extra = n;
        BvhToken t;
        for (bvh_token_on_line(r, &t); t.s; bvh_token_on_line(r, &t))
            extra++;
        return bvh_fail(r, line, ERR_INVALID, "frame %d: expected %d values, found %d", frame, n,
                        extra);
    }
    bvh_next_line(r);
    return ERR_OK;
}

static int bvh_read_motion(BvhReader *r, Bvh *b, const BvhWarn *warn)
{
    char q[BVH_QUOTE_MAX + 8];
    BvhToken t;
    bvh_token(r, &t);
    if (!bvh_token_is(&t, "MOTION"))
        return bvh_fail(r, t.line, ERR_INVALID, "expected MOTION after the hierarchy, found %s%s",
                        bvh_quote(&t, q),
                        bvh_token_is(&t, "ROOT") ? " (only one ROOT is supported)" : "");
    int rc;
    if ((rc = bvh_expect_eol(r, "MOTION")))
        return rc;
    if (b->channel_count == 0)
        return bvh_fail(r, t.line, ERR_INVALID, "no node has channels: there is no motion");
    bvh_token(r, &t);
    if (!bvh_token_is(&t, "Frames:"))
        return bvh_fail(r, t.line, ERR_INVALID, "expected \"Frames:\" after MOTION, found %s",
                        bvh_quote(&t, q));
    long frames;
    if ((rc = bvh_read_count(r, "Frames:", 1, BVH_MAX_FRAMES, &frames)) ||
        (rc = bvh_expect_eol(r, "the frame count")))
        return rc;
    int frames_line = t.line;
    uint64_t values = (uint64_t)frames * (uint64_t)b->channel_count;
    if (values > BVH_MAX_VALUES)
        return bvh_fail(r, t.line, ERR_LIMIT, "%ld frames of %d channels are more than %u values",
                        frames, b->channel_count, BVH_MAX_VALUES);
    BvhToken t2;
    bvh_token(r, &t);
    bvh_token_on_line(r, &t2);
    if (!bvh_token_is(&t, "Frame") || !bvh_token_is(&t2, "Time:"))
        return bvh_fail(r, t.line, ERR_INVALID, "expected \"Frame Time:\" after Frames, found %s",
                        bvh_quote(&t, q));
    float frame_time;
    if ((rc = bvh_read_float(r, "the frame time", &frame_time)) ||
        (rc = bvh_expect_eol(r, "the frame time")))
        return rc;
    if (!(frame_time > 0.0f) || frame_time > BVH_MAX_FRAME_TIME_S)
        return bvh_fail(r, t.line, ERR_RANGE, "Frame Time: %g s is outside (0, %g]",
                        (double)frame_time, (double)BVH_MAX_FRAME_TIME_S);
    bvh_next_line(r);
    b->frame_count = (int)frames;
    b->frame_time = frame_time;
    /* Each value takes at least two bytes (a digit and a separator) but the
     * last: a count the rest of the file cannot hold is read without storing,
     * so a lying header costs no memory and still gets its precise message. */
    size_t left = (size_t)(r->end - r->p);
    float scratch[BVH_MAX_JOINTS * BVH_MAX_CHANNELS];
    if (values <= left / 2 + 1) {
        b->motion = mem_alloc((size_t)values * sizeof(float));
        if (!b->motion)
            return bvh_fail(r, frames_line, ERR_NOMEM, "out of memory for %ld frames", frames);
    }
    for (int f = 0; f < b->frame_count; f++) {
        bvh_skip_space(r);
        if (r->p >= r->end)
            return bvh_fail(r, r->line, ERR_INVALID,
                            "the file ends after %d frame lines; Frames: (line %d) declares %d", f,
                            frames_line, b->frame_count);
        float *row = b->motion ? b->motion + (size_t)f * (size_t)b->channel_count : scratch;
        if ((rc = bvh_read_frame_line(r, b, f, row)))
            return rc;
    }
    if (!b->motion) /* more frames than bytes cannot have been read */
        return bvh_fail(r, frames_line, ERR_INTERNAL, "frame count check failed");
    bvh_skip_space(r);
    if (r->p < r->end) {
        int first = r->line, count = 0;
        while (r->p < r->end) {
            count++;
            while (!bvh_at_eol(r))
                r->p++;
            bvh_skip_space(r);
        }
        if (warn && warn->fn) {
            char msg[ERR_MSG_MAX];
            snprintf(msg, sizeof msg, "%s:%d: ignoring %d line%s after the %d frames declared",
                     r->source, first, count, count == 1 ? "" : "s", b->frame_count);
            warn->fn(warn->user, msg);
        }
    }
    return ERR_OK;
}

int bvh_parse(Bvh *bvh, const char *text, size_t len, const char *source, const BvhWarn *warn,
              Err *e)
{
    memset(bvh, 0, sizeof *bvh);
    err_clear(e);
    if (!text)
        text = "", len = 0;
    BvhReader r = {text, text + len, 1, source ? source : "bvh", e};
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        r.p += 3; /* a UTF-8 byte order mark, as some Windows tools write */
    int rc = bvh_read_hierarchy(&r, bvh);
    if (rc == ERR_OK)
        rc = bvh_read_motion(&r, bvh, warn);
    if (rc != ERR_OK) {
        bvh_free(bvh);
        if (e && !e->msg[0])
            err_set(e, rc, "%s: unreadable", r.source);
        return rc;
    }
    return ERR_OK;
}

int bvh_load_file(Bvh *bvh, const char *path, const BvhWarn *warn, Err *e)
{
    memset(bvh, 0, sizeof *bvh);
    char *text;
    size_t len;
    int rc = file_read(path, BVH_MAX_FILE_BYTES, &text, &len, e);
    if (rc)
        return rc;
    rc = bvh_parse(bvh, text, len, path, warn, e);
    mem_free(text);
    return rc;
}

void bvh_free(Bvh *bvh)
{
    mem_free(bvh->motion);
    memset(bvh, 0, sizeof *bvh);
}

int bvh_find(const Bvh *bvh, const char *name)
{
    for (int i = 0; i < bvh->joint_count; i++)
        if (strcmp(bvh->joint[i].name, name) == 0)
            return i;
    return ERR_NOTFOUND;
}

double bvh_duration(const Bvh *bvh)
{
    return bvh->frame_count > 1 ? (double)(bvh->frame_count - 1) * (double)bvh->frame_time : 0.0;
}

/* ---- Sampling ---- */

void bvh_rest(const Bvh *bvh, BvhPose *local)
{
    for (int i = 0; i < bvh->joint_count; i++) {
        local->position[i] = bvh->joint[i].offset;
        local->rotation[i] = quat_identity();
    }
}

/* The rotation of one angle in degrees about a coordinate axis, from the
 * half-angle's sine and cosine (fmath's exact degree reduction). */
static Quat bvh_axis_rotation(int axis, float deg)
{
    float s, c;
    fm_sincos_deg(0.5f * deg, &s, &c);
    return quat_make(axis == 0 ? s : 0.0f, axis == 1 ? s : 0.0f, axis == 2 ? s : 0.0f, c);
}

int bvh_frame(const Bvh *bvh, int frame, BvhPose *local)
{
    bvh_rest(bvh, local);
    if (frame < 0 || frame >= bvh->frame_count || !bvh->motion)
        return ERR_RANGE;
    const float *row = bvh->motion + (size_t)frame * (size_t)bvh->channel_count;
    for (int i = 0; i < bvh->joint_count; i++) {
        const BvhJoint *j = &bvh->joint[i];
        const float *v = row + j->first_channel;
        Vec3 t = j->offset;
        Quat q = quat_identity();
        for (int k = 0; k < j->channel_count; k++) {
            switch (j->channel[k]) {
            case BVH_XPOSITION: t.x = v[k]; break;
            case BVH_YPOSITION: t.y = v[k]; break;
            case BVH_ZPOSITION: t.z = v[k]; break;
            default: q = quat_mul(q, bvh_axis_rotation(j->channel[k] - BVH_XROTATION, v[k]));
            }
        }
        local->position[i] = t;
        local->rotation[i] = q;
    }
    return ERR_OK;
}

void bvh_at_time(const Bvh *bvh, double t, BvhPose *local)
{
    double last = (double)(bvh->frame_count > 0 ? bvh->frame_count - 1 : 0);
    double f = t / (double)bvh->frame_time;
    f = f > 0.0 ? (f < last ? f : last) : 0.0; /* NaN fails f > 0 */
    int i = (int)f;
    float u = (float)(f - (double)i);
    bvh_frame(bvh, i, local);
    if (u <= 0.0f || i + 1 >= bvh->frame_count)
        return;
    BvhPose next;
    bvh_frame(bvh, i + 1, &next);
    for (int n = 0; n < bvh->joint_count; n++) {
        local->position[n] = vec3_lerp(local->position[n], next.position[n], u);
        local->rotation[n] = quat_slerp(local->rotation[n], next.rotation[n], u);
    }
}

void bvh_world(const Bvh *bvh, const BvhPose *local, BvhPose *world)
{
    for (int i = 0; i < bvh->joint_count; i++) {
        int p = bvh->joint[i].parent;
        if (p < 0) {
            world->position[i] = local->position[i];
            world->rotation[i] = local->rotation[i];
        } else {
            world->position[i] =
                vec3_add(world->position[p], quat_rotate(world->rotation[p], local->position[i]));
            world->rotation[i] = quat_mul(world->rotation[p], local->rotation[i]);
        }
    }
}
