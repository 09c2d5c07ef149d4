/* sv_log: fightd's log. One line per event, "2024-01-31T12:00:00.123Z PEER
 * text", flushed as it is written.
 *
 * Escaping, in one place: a line's text is escaped as a whole (text_escape,
 * text.h) before it is written, so no string a peer chose (a hello's software
 * name, a player's or an attack's name, anything an error quotes) can end the
 * line, forge another one, or reach a terminal as a control sequence.
 *
 * Volume: a line is written only if the bucket it is charged to (its peer's
 * address, see sv_admit) and the global bucket both hold a token; otherwise it
 * is counted as suppressed; a rate of 0 (fightd --limit log_per_s=0,
 * log_global_per_s=0) meters nothing. Notices (start, stop, signals) are never
 * suppressed. The caller writes the summary of what was suppressed
 * (sv_log_notice) from the counts kept here.
 *
 * Writing: a thread that must not wait for a disk (fightd's network thread:
 * appending to a file can wait for the file system's journal while another
 * thread fsyncs, ~100 ms) starts the log's writer (sv_log_start_writer): each
 * line is then made in full by the caller and handed to the writer thread
 * through a queue; a full queue loses the line (counted as suppressed, in the
 * next summary). Without a writer, lines are written at once. Only one thread
 * calls the functions below.
 */
#ifndef FIGHT_SV_LOG_H
#define FIGHT_SV_LOG_H

#include "base/err.h"
#include "server/sv_admit.h"
#include "server/sv_queue.h"

#include <pthread.h>

#include <stddef.h>
#include <stdio.h>

#define SV_LOG_TEXT_MAX (ERR_MSG_MAX + 256)
/* The worst case of escaping: every byte as \xNN. */
#define SV_LOG_ESCAPED_MAX (4 * SV_LOG_TEXT_MAX + 1)

typedef struct SvLog {
    FILE *out;
    double rate, global_rate; /* lines per second per address, and in all */
    SvBucket global;
    long lost;    /* lines suppressed since the last summary */
    long written; /* lines written, ever */
    char text[SV_LOG_TEXT_MAX];
    char escaped[SV_LOG_ESCAPED_MAX];
    char line[SV_LOG_ESCAPED_MAX + 96]; /* a whole line, time and peer included */
    char taken[SV_LOG_ESCAPED_MAX + 96]; /* the writer thread's: a line off the queue */
    int writing;                        /* the writer thread runs */
    SvQueue queue;                      /* lines for it */
    pthread_t writer;
} SvLog;

#define SV_LOG_QUEUE_BYTES (1u << 20)

void sv_log_init(SvLog *log, FILE *out, int per_address_per_s, int global_per_s);

/* Writes one line about peer ("-" when NULL) charged to addr's bucket (NULL:
 * the global one only). 1 if it was written, 0 if it was suppressed. */
int sv_log_line(SvLog *log, SvAddr *addr, const char *peer, const char *text, double now);
/* Writes one line that no limit suppresses. */
void sv_log_notice(SvLog *log, const char *peer, const char *text);

/* Starts the writer thread; stop writes what it holds and ends it. */
int sv_log_start_writer(SvLog *log, Err *e);
void sv_log_stop_writer(SvLog *log);

#endif
