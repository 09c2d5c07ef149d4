/* sv_log: escaping and metering of fightd's log lines (see sv_log.h). */
#define _POSIX_C_SOURCE 200809L
#include "sv_log.h"

#include "text.h"

#include <string.h>
#include <time.h>
#include <unicode/uchar.h>

void sv_log_init(SvLog *log, FILE *out, int per_address_per_s, int global_per_s)
{
    memset(log, 0, sizeof *log);
    log->out = out ? out : stderr;
    log->rate = (double)per_address_per_s;
    log->global_rate = (double)global_per_s;
}

/* Code points that are printable in UTF-8 but change how a terminal or an
 * editor shows the text around them, or do not show at all (ICU's
 * default-ignorable ones: "bob" and "bob" + U+200B would print alike). */
static int sv_log_hidden(unsigned cp)
{
    return (cp >= 0x80 && cp <= 0x9F) || cp == 0x061C || cp == 0x200E || cp == 0x200F ||
           (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069) || cp == 0x2028 ||
           cp == 0x2029 || u_hasBinaryProperty((UChar32)cp, UCHAR_DEFAULT_IGNORABLE_CODE_POINT);
}

/* The byte count of the UTF-8 sequence a lead byte starts (1 for ASCII, 0 for a
 * byte that cannot start one). */
static size_t sv_log_seq_len(unsigned char c)
{
    return c < 0x80                 ? 1
           : c >= 0xC2 && c <= 0xDF ? 2
           : c >= 0xE0 && c <= 0xEF ? 3
           : c >= 0xF0 && c <= 0xF4 ? 4
                                    : 0;
}

size_t sv_log_escape(const char *in, size_t len, char *out, size_t cap)
{
    static const char hex[] = "0123456789ABCDEF";
    const unsigned char *s = (const unsigned char *)in;
    size_t o = 0;
    if (cap == 0)
        return 0;
    for (size_t i = 0; i < len;) {
        char piece[16];
        size_t n = 0, used = 1;
        size_t seq = sv_log_seq_len(s[i]);
        if (s[i] == '\\') {
            piece[n++] = '\\';
            piece[n++] = '\\';
        } else if (s[i] >= 0x20 && s[i] < 0x7F) {
            piece[n++] = (char)s[i];
        } else if (seq > 1 && i + seq <= len && text_is_utf8(in + i, seq, NULL)) {
            unsigned cp = s[i] & (0x7Fu >> seq);
            for (size_t k = 1; k < seq; k++)
                cp = (cp << 6) | (s[i + k] & 0x3Fu);
            if (sv_log_hidden(cp))
                n = (size_t)snprintf(piece, sizeof piece, "\\u{%X}", cp);
            else
                memcpy(piece, in + i, n = seq);
            used = seq;
        } else {
            piece[n++] = '\\';
            piece[n++] = 'x';
            piece[n++] = hex[s[i] >> 4];
            piece[n++] = hex[s[i] & 0x0F];
        }
        if (o + n + 4 > cap) { /* room for "..." and the terminator */
            if (o + 4 <= cap) {
                memcpy(out + o, "...", 3);
                o += 3;
            }
            break;
        }
        memcpy(out + o, piece, n);
        o += n;
        i += used;
    }
    out[o] = '\0';
    return o;
}

static void sv_log_write(SvLog *log, const char *peer, const char *text)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    char when[32];
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
    sv_log_escape(text, strlen(text), log->escaped, sizeof log->escaped);
    int n = snprintf(log->line, sizeof log->line, "%s.%03ldZ %s %s\n", when, ts.tv_nsec / 1000000L,
                     peer ? peer : "-", log->escaped);
    size_t len = n < 0 ? 0 : (size_t)n < sizeof log->line ? (size_t)n : sizeof log->line - 1;
    if (log->writing) {
        if (sv_queue_try_put(&log->queue, log->line, len, NULL, 0) != 0) {
            log->lost++; /* the writer is behind: told in the next summary */
            return;
        }
    } else {
        fwrite(log->line, 1, len, log->out);
        fflush(log->out);
    }
    log->written++;
}

static void *sv_log_writer(void *arg)
{
    SvLog *log = arg;
    static char line[SV_LOG_ESCAPED_MAX + 96];
    size_t len;
    while ((len = sv_queue_take(&log->queue, line, sizeof line)) > 0) {
        fwrite(line, 1, len, log->out);
        /* The lines waiting go out together; a pause flushes them. */
        if (sv_queue_count(&log->queue) == 0)
            fflush(log->out);
    }
    fflush(log->out);
    return NULL;
}

int sv_log_start_writer(SvLog *log, Err *e)
{
    int rc = sv_queue_init(&log->queue, SV_LOG_QUEUE_BYTES, 0, e);
    if (rc)
        return rc;
    if ((rc = pthread_create(&log->writer, NULL, sv_log_writer, log))) {
        sv_queue_free(&log->queue);
        return err_set(e, ERR_INTERNAL, "cannot start the log's writer: %s", strerror(rc));
    }
    log->writing = 1;
    return ERR_OK;
}

void sv_log_stop_writer(SvLog *log)
{
    if (!log->writing)
        return;
    sv_queue_close(&log->queue);
    pthread_join(log->writer, NULL);
    sv_queue_free(&log->queue);
    log->writing = 0;
}

int sv_log_line(SvLog *log, SvAddr *addr, const char *peer, const char *text, double now)
{
    /* The address's token is only spent when the global bucket lets the line out. */
    double addr_cap = log->rate * SV_LOG_ADDR_BURST_S;
    if (addr && sv_bucket_wait(&addr->log, log->rate, addr_cap, now) > 0.0) {
        addr->log_lost++;
        log->lost++;
        return 0;
    }
    if (!sv_bucket_take(&log->global, log->global_rate, log->global_rate * SV_LOG_GLOBAL_BURST_S,
                        now)) {
        if (addr)
            addr->log_lost++;
        log->lost++;
        return 0;
    }
    if (addr)
        sv_bucket_take(&addr->log, log->rate, addr_cap, now);
    sv_log_write(log, peer, text);
    return 1;
}

void sv_log_notice(SvLog *log, const char *peer, const char *text)
{
    sv_log_write(log, peer, text);
}
