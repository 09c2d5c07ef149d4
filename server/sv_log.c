/* sv_log: escaping and metering of fightd's log lines (see sv_log.h). */
#define _POSIX_C_SOURCE 200809L
#include "server/sv_log.h"

#include "base/text.h"

#include <string.h>
#include <time.h>

void sv_log_init(SvLog *log, FILE *out, int per_address_per_s, int global_per_s)
{
    memset(log, 0, sizeof *log);
    log->out = out ? out : stderr;
    log->rate = (double)per_address_per_s;
    log->global_rate = (double)global_per_s;
}

static void sv_log_write(SvLog *log, const char *peer, const char *text)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    char when[32];
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
    text_escape(text, strlen(text), log->escaped, sizeof log->escaped);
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
    size_t len;
    while ((len = sv_queue_take(&log->queue, log->taken, sizeof log->taken)) > 0) {
        fwrite(log->taken, 1, len, log->out);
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
    /* A rate of 0 meters nothing. The address's token is only spent when the
     * global bucket lets the line out. */
    SvAddr *metered = log->rate > 0.0 ? addr : NULL;
    double addr_cap = log->rate * SV_LOG_ADDR_BURST_S;
    if (metered && sv_bucket_wait(&metered->log, log->rate, addr_cap, now) > 0.0) {
        metered->log_lost++;
        log->lost++;
        return 0;
    }
    if (log->global_rate > 0.0 &&
        !sv_bucket_take(&log->global, log->global_rate, log->global_rate * SV_LOG_GLOBAL_BURST_S,
                        now)) {
        if (addr)
            addr->log_lost++;
        log->lost++;
        return 0;
    }
    if (metered)
        sv_bucket_take(&metered->log, log->rate, addr_cap, now);
    sv_log_write(log, peer, text);
    return 1;
}

void sv_log_notice(SvLog *log, const char *peer, const char *text)
{
    sv_log_write(log, peer, text);
}
