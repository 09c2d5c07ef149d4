/* test_docs: the README and every page of docs/ hold to the repository and
 * the programs, so that what they show is what there is.
 *
 * - Every block fenced as ```sh is checked. One that holds a line starting
 *   with "$ " is a session, run and its outputs compared (below); one
 *   without is a recipe: `sh -n` must parse it and every build/bin/NAME it
 *   names must be a program CMake builds.
 * - Every relative link ([text](path), ![alt](path)) resolves: the file or
 *   folder exists in the repository, and an #anchor names a heading of the
 *   page it points into (GitHub's anchors: lower case, punctuation dropped,
 *   spaces as hyphens, a repeated heading's anchor numbered -1, -2, ...).
 * - Every repository path written in the text, in backquotes or bare
 *   (`client/render/win.c`, docs/replay.md), exists; a path with a glob or a
 *   placeholder in capitals (`tests/render/golden/NAME.png`) must match
 *   something; a source file named alone (`fm_local.c`) must be one.
 * - A page over 150 lines opens with a table of contents, and any page's
 *   table is its ## and ### headings.
 * - docs/architecture.md's table of targets is the one the CMakeLists.txt
 *   files define: every target, its folder, its kind and the project targets
 *   it links; its drawing of the parts has every target on one row and
 *   every link pointing down; and its table of headers holds for every
 *   #include of the source folders (GL only in client/render and client/ui,
 *   SQLite only in server/db, ...).
 * - docs/testing.md names every test ctest has in this build.
 * A page is read whole, whatever its size; one that cannot be (missing,
 * unreadable, a NUL byte in it) fails the test with its name and why.
 *
 * The convention of a session (docs/testing.md says the same):
 * - A block's fence may be indented (in a list item): the block's lines lose
 *   that much indentation. A "$ COMMAND" line is run by /bin/sh (a line
 *   ending in a backslash goes on on the next one); the lines after it, up
 *   to the next "$ " line or the end of the block, are its output: standard
 *   output and standard error together, as they arrive on one pipe.
 * - A line that is exactly "..." stands for any number of lines, none
 *   included; "..." inside a line stands for any run of characters.
 * - Every session of a page runs in one working folder, shared by the whole
 *   page in order (as a newcomer follows it), where build/bin holds the
 *   programs and data/ is a copy of the repository's; each page gets a fresh
 *   one. With no server of its own, a session has FIGHT_SERVER pointing where
 *   nothing listens.
 * - "$ build/bin/fightd ... &" starts a fresh fightd for the rest of its
 *   block: the real one, on a free port, with a new database and a new key
 *   folder (XDG_CONFIG_HOME); FIGHT_SERVER points at it. Its own output is
 *   not compared, and it is stopped at the block's end. In the outputs its
 *   address reads as the default, 127.0.0.1:7777, and the key folder as
 *   ~/.config.
 * - A command that runs longer than 60 seconds fails; exit statuses are not
 *   compared (an example may show a failure).
 */
#define _GNU_SOURCE /* glob's GLOB_BRACE, nftw */
#include "test_util.h"

#include "harness.h"
#include "base/mem.h"

#include <ctype.h>
#include <errno.h>
#include <ftw.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- pages, read whole ---- */

typedef struct Doc {
    char name[256]; /* as the repository names it: "README.md", "docs/bots.md" */
    char *text;     /* the file, its lines cut at their ends */
    char **line;
    int count;
} Doc;

/* Reads root/name whole into d. 0, or -1 with why in why. */
static int doc_load(Doc *d, const char *root, const char *name, char *why, size_t why_size)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "%s", name);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", root, name);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(why, why_size, "%s: cannot open it: %s", name, strerror(errno));
        return -1;
    }
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0)
        n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) {
        snprintf(why, why_size, "%s: cannot tell its size: %s", name, strerror(errno));
        fclose(f);
        return -1;
    }
    d->text = mem_alloc((size_t)n + 1);
    size_t got = fread(d->text, 1, (size_t)n, f);
    int bad = ferror(f);
    fclose(f);
    if (got != (size_t)n || bad) {
        snprintf(why, why_size, "%s: read %zu of its %ld bytes%s", name, got, n,
                 bad ? " (a read error)" : "");
        mem_free(d->text);
        d->text = NULL;
        return -1;
    }
    d->text[n] = '\0';
    const char *nul = memchr(d->text, '\0', (size_t)n);
    if (nul) {
        snprintf(why, why_size, "%s: a NUL byte at offset %ld: not text", name,
                 (long)(nul - d->text));
        mem_free(d->text);
        d->text = NULL;
        return -1;
    }
    int cap = 0;
    for (char *p = d->text; *p;) {
        if (d->count == cap) {
            cap = cap ? 2 * cap : 256;
            d->line = mem_realloc(d->line, (size_t)cap * sizeof *d->line);
        }
        d->line[d->count++] = p;
        char *eol = strchr(p, '\n');
        if (!eol)
            break;
        *eol = '\0';
        p = eol + 1;
    }
    return 0;
}

static void doc_free(Doc *d)
{
    mem_free(d->text);
    mem_free(d->line);
    memset(d, 0, sizeof *d);
}

/* The README and the pages of root/docs/, in that order (docs/ sorted). */
static int docs_load(const char *root, Doc **out)
{
    char pattern[1024];
    snprintf(pattern, sizeof pattern, "%s/docs/*.md", root);
    glob_t g;
    int rc = glob(pattern, 0, NULL, &g);
    if (rc != 0 && rc != GLOB_NOMATCH)
        fail_msg("cannot list %s", pattern);
    size_t n = (rc == 0 ? g.gl_pathc : 0) + 1;
    Doc *docs = mem_calloc(n, sizeof *docs);
    char why[1400];
    if (doc_load(&docs[0], root, "README.md", why, sizeof why))
        fail_msg("%s", why);
    size_t skip = strlen(root) + 1;
    for (size_t i = 1; i < n; i++)
        if (doc_load(&docs[i], root, g.gl_pathv[i - 1] + skip, why, sizeof why))
            fail_msg("%s", why);
    if (rc == 0)
        globfree(&g);
    *out = docs;
    return (int)n;
}

/* The spaces before a fence line's ``` (-1 when it is no fence). */
static int fence_indent(const char *line)
{
    int n = 0;
    while (line[n] == ' ')
        n++;
    return strncmp(line + n, "```", 3) == 0 ? n : -1;
}

/* Which lines of d are inside a fenced block (fences included): in[i]
 * (mem_alloc'd, mem_free it). */
static char *doc_fenced(const Doc *d)
{
    char *in = mem_alloc((size_t)d->count + 1);
    int open = 0;
    for (int i = 0; i < d->count; i++) {
        int fence = fence_indent(d->line[i]) >= 0;
        in[i] = (char)(open || fence);
        if (fence)
            open = !open;
    }
    return in;
}

/* ---- headings and their anchors ---- */

/* GitHub's anchor of a heading's text. */
static void anchor_of(const char *heading, char *out, size_t size)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)heading; *p && n + 1 < size; p++) {
        if (*p >= 0x80 || isalnum(*p) || *p == '-' || *p == '_')
            out[n++] = (char)(*p >= 'A' && *p <= 'Z' ? *p - 'A' + 'a' : *p);
        else if (*p == ' ')
            out[n++] = '-';
    }
    out[n] = '\0';
}

typedef struct Heading {
    int level;        /* 1 for "#", 2 for "##", ... */
    const char *text; /* after the hashes and the space */
    char base[200];   /* GitHub's anchor of the text */
    char anchor[220]; /* the same, a repeat numbered -1, -2, ... */
} Heading;

/* The headings of d outside fenced blocks, into h[] (room for d->count). */
static int doc_headings(const Doc *d, Heading *h)
{
    char *in = doc_fenced(d);
    int n = 0;
    for (int i = 0; i < d->count; i++) {
        const char *l = d->line[i];
        int level = 0;
        while (l[level] == '#')
            level++;
        if (in[i] || level == 0 || l[level] != ' ')
            continue;
        char a[200];
        anchor_of(l + level + 1, a, sizeof a);
        int repeats = 0;
        for (int k = 0; k < n; k++)
            repeats += strcmp(h[k].base, a) == 0;
        snprintf(h[n].base, sizeof h[n].base, "%s", a);
        h[n].level = level;
        h[n].text = l + level + 1;
        if (repeats)
            snprintf(h[n].anchor, sizeof h[n].anchor, "%s-%d", a, repeats);
        else
            snprintf(h[n].anchor, sizeof h[n].anchor, "%s", a);
        n++;
    }
    mem_free(in);
    return n;
}

/* Whether d has a heading whose anchor is `anchor`. */
static int doc_has_anchor(const Doc *d, const char *anchor)
{
    Heading *h = mem_calloc((size_t)d->count + 1, sizeof *h);
    int n = doc_headings(d, h), found = 0;
    for (int i = 0; i < n && !found; i++)
        found = strcmp(h[i].anchor, anchor) == 0;
    mem_free(h);
    return found;
}

/* The table of contents a page's ## and ### headings make, a line each as
 * "- [Heading](#anchor)" (### indented by two), into toc[]; their count. */
static int doc_toc(const Doc *d, char **toc, int max)
{
    Heading *h = mem_calloc((size_t)d->count + 1, sizeof *h);
    int nh = doc_headings(d, h), n = 0;
    for (int i = 0; i < nh && n < max; i++) {
        if (h[i].level != 2 && h[i].level != 3)
            continue;
        size_t size = strlen(h[i].text) + sizeof h[i].anchor + 8;
        toc[n] = mem_alloc(size);
        snprintf(toc[n], size, "%s- [%s](#%s)", h[i].level == 3 ? "  " : "", h[i].text,
                 h[i].anchor);
        n++;
    }
    mem_free(h);
    return n;
}

/* A page over 150 lines opens with a table of contents between
 * "<!-- toc -->" and "<!-- /toc -->", and any page's table is its headings. */
static int doc_check_toc(const Doc *d)
{
    int from = -1, to = -1;
    for (int i = 0; i < d->count; i++) {
        if (strcmp(d->line[i], "<!-- toc -->") == 0 && from < 0)
            from = i;
        if (strcmp(d->line[i], "<!-- /toc -->") == 0 && to < 0)
            to = i;
    }
    if (from < 0 || to < from) {
        if (d->count <= 150)
            return 0;
        printf("%s: %d lines and no table of contents (<!-- toc --> ... <!-- /toc -->)\n", d->name,
               d->count);
        return 1;
    }
    char **toc = mem_calloc((size_t)d->count + 1, sizeof *toc);
    int n = doc_toc(d, toc, d->count), bad = n != to - from - 1;
    for (int i = 0; i < n && !bad; i++)
        bad = strcmp(toc[i], d->line[from + 1 + i]) != 0;
    if (bad) {
        printf("%s:%d: the table of contents is not the page's headings; it should read:\n",
               d->name, from + 1);
        for (int i = 0; i < n; i++)
            printf("%s\n", toc[i]);
    }
    for (int i = 0; i < n; i++)
        mem_free(toc[i]);
    mem_free(toc);
    return bad;
}

/* ---- links ---- */

/* "dir/x/../y" -> "dir/y", "./a" -> "a"; 0, or -1 when it leaves the root. */
static int path_normal(const char *in, char *out, size_t size)
{
    char tmp[2048];
    snprintf(tmp, sizeof tmp, "%s", in);
    char *part[64];
    int np = 0;
    for (char *s = strtok(tmp, "/"); s; s = strtok(NULL, "/")) {
        if (strcmp(s, ".") == 0)
            continue;
        if (strcmp(s, "..") == 0) {
            if (np == 0)
                return -1;
            np--;
            continue;
        }
        if (np == 64)
            return -1;
        part[np++] = s;
    }
    out[0] = '\0';
    for (int i = 0; i < np; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i ? "/" : "", part[i]);
    }
    return 0;
}

static const Doc *docs_find(const Doc *docs, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(docs[i].name, name) == 0)
            return &docs[i];
    return NULL;
}

/* Checks one link target written in page d at line (1-based). */
static int link_check(const char *root, const Doc *docs, int n, const Doc *d, int line,
                      const char *target)
{
    if (strncmp(target, "http://", 7) == 0 || strncmp(target, "https://", 8) == 0 ||
        strncmp(target, "mailto:", 7) == 0)
        return 0;
    char file[1024], anchor[256] = "";
    snprintf(file, sizeof file, "%s", target);
    char *hash = strchr(file, '#');
    if (hash) {
        snprintf(anchor, sizeof anchor, "%s", hash + 1);
        *hash = '\0';
    }
    char joined[2048], rel[1024];
    const char *slash = strrchr(d->name, '/');
    if (file[0] == '\0')
        snprintf(rel, sizeof rel, "%s", d->name);
    else {
        snprintf(joined, sizeof joined, "%.*s%s%s", slash ? (int)(slash - d->name) : 0, d->name,
                 slash ? "/" : "", file);
        if (path_normal(joined, rel, sizeof rel)) {
            printf("%s:%d: the link (%s) leads out of the repository\n", d->name, line, target);
            return 1;
        }
    }
    char full[2100];
    snprintf(full, sizeof full, "%s/%s", root, rel);
    struct stat st;
    if (stat(full, &st) != 0) {
        printf("%s:%d: the link (%s) leads nowhere: there is no %s\n", d->name, line, target, rel);
        return 1;
    }
    if (anchor[0]) {
        const Doc *to = docs_find(docs, n, rel);
        if (!to) {
            printf("%s:%d: the link (%s) has an anchor into %s, which is no page of the docs\n",
                   d->name, line, target, rel);
            return 1;
        }
        if (!doc_has_anchor(to, anchor)) {
            printf("%s:%d: the link (%s): %s has no heading whose anchor is #%s\n", d->name, line,
                   target, rel, anchor);
            return 1;
        }
    }
    return 0;
}

/* Every [text](target) and ![alt](target) of page d outside code. */
static int doc_check_links(const char *root, const Doc *docs, int n, const Doc *d, int *links)
{
    char *in = doc_fenced(d);
    int bad = 0;
    for (int i = 0; i < d->count; i++) {
        if (in[i])
            continue;
        int code = 0;
        for (const char *p = d->line[i]; *p; p++) {
            if (*p == '`') {
                code = !code;
                continue;
            }
            if (code || p[0] != ']' || p[1] != '(')
                continue;
            const char *end = strchr(p + 2, ')');
            if (!end)
                continue;
            char target[1024];
            snprintf(target, sizeof target, "%.*s", (int)(end - p - 2), p + 2);
            if (strchr(target, ' '))
                continue; /* not a link: "[x] (y z)" reads as prose */
            (*links)++;
            bad += link_check(root, docs, n, d, i + 1, target);
            p = end;
        }
    }
    mem_free(in);
    return bad;
}

/* ---- repository paths in the text ---- */

/* The top-level entries a path in the text may start with. */
static const char *const tops[] = {"common/", "client/", "server/", "seal/",  "tests/",
                                   "data/",   "docs/",   "cmake/",  "run.sh", "CMakeLists.txt"};

static int path_char(char c)
{
    return c && (isalnum((unsigned char)c) || strchr("_./*{},-", c)); /* strchr finds NUL too */
}

/* Whether root/path exists (or as a glob, matches): literally, else with
 * each placeholder in capitals (NAME, ID, N) standing for anything. */
static int path_exists(const char *root, const char *path)
{
    char pattern[4200];
    snprintf(pattern, sizeof pattern, "%s/%s", root, path);
    glob_t g;
    if (glob(pattern, GLOB_BRACE | GLOB_NOCHECK, NULL, &g) == 0) {
        struct stat st;
        int ok = 1;
        for (size_t i = 0; i < g.gl_pathc && ok; i++)
            ok = stat(g.gl_pathv[i], &st) == 0;
        globfree(&g);
        if (ok)
            return 1;
    }
    char loose[2048];
    size_t n = 0;
    for (const char *p = path; *p && n + 2 < sizeof loose;) {
        size_t caps = 0;
        while (p[caps] && (isupper((unsigned char)p[caps]) || p[caps] == '_'))
            caps++;
        int word_start = p == path || !isalnum((unsigned char)p[-1]);
        if (caps >= 1 && word_start && !isalnum((unsigned char)p[caps]) &&
            !(caps == 1 && p[caps] == '_')) {
            loose[n++] = '*';
            p += caps;
        } else {
            loose[n++] = *p++;
        }
    }
    loose[n] = '\0';
    if (strcmp(loose, path) == 0)
        return 0;
    snprintf(pattern, sizeof pattern, "%s/%s", root, loose);
    int found = glob(pattern, GLOB_BRACE, NULL, &g) == 0;
    if (found)
        globfree(&g);
    return found;
}

/* The path at p (length len) if it is one the repository should hold. */
static int path_candidate(const char *p, size_t len, char *out, size_t size)
{
    while (len && (p[len - 1] == '.' || p[len - 1] == ','))
        len--; /* the sentence's full stop, a list's comma */
    if (len == 0 || len >= size)
        return 0;
    memcpy(out, p, len);
    out[len] = '\0';
    for (size_t i = 0; i < sizeof tops / sizeof tops[0]; i++) {
        size_t tl = strlen(tops[i]);
        if (strncmp(out, tops[i], tl) == 0 && (tops[i][tl - 1] == '/' || out[tl] == '\0'))
            return 1;
    }
    return 0;
}

/* A source file's name alone (`fm_local.c`, `harness.h`), copied into out. */
static int source_name(const char *p, size_t len, char *out, size_t size)
{
    if (len == 0 || len >= size || memchr(p, '/', len) || memchr(p, '*', len) ||
        memchr(p, '{', len))
        return 0;
    memcpy(out, p, len);
    out[len] = '\0';
    const char *dot = strrchr(out, '.');
    return dot && dot > out &&
           (strcmp(dot, ".c") == 0 || strcmp(dot, ".h") == 0 || strcmp(dot, ".cpp") == 0);
}

/* Whether a file of that name is anywhere under root's source folders, or
 * is a system header (a library's: `sqlite3.h`, `imgui.h`). */
static int source_exists(const char *root, const char *name)
{
    char pattern[1400];
    snprintf(pattern, sizeof pattern,
             "{%s/{common,client,server,seal,tests}{,/*,/*/*,/*/*/*},/usr/include{,/*}}/%s", root,
             name);
    glob_t g;
    int found = glob(pattern, GLOB_BRACE, NULL, &g) == 0;
    if (found)
        globfree(&g);
    return found;
}

/* Every repository path of page d outside fenced blocks: in backquotes (the
 * whole span) or bare in the prose. */
static int doc_check_paths(const char *root, const Doc *d, int *paths)
{
    char *in = doc_fenced(d);
    int bad = 0;
    for (int i = 0; i < d->count; i++) {
        if (in[i])
            continue;
        const char *l = d->line[i];
        for (const char *p = l; *p;) {
            char path[1024];
            size_t len = 0;
            if (*p == '`') {
                const char *end = strchr(p + 1, '`');
                if (!end)
                    break;
                len = (size_t)(end - p - 1);
                int plain = 1;
                for (size_t k = 0; k < len; k++)
                    plain &= path_char(p[1 + k]);
                if (plain && path_candidate(p + 1, len, path, sizeof path)) {
                    (*paths)++;
                    if (!path_exists(root, path)) {
                        printf("%s:%d: `%s` names no file of the repository\n", d->name, i + 1,
                               path);
                        bad++;
                    }
                } else if (plain && source_name(p + 1, len, path, sizeof path)) {
                    (*paths)++;
                    if (!source_exists(root, path)) {
                        printf("%s:%d: `%s` is no source file of the repository\n", d->name, i + 1,
                               path);
                        bad++;
                    }
                }
                p = end + 1;
                continue;
            }
            int word_start = p == l || !(path_char(p[-1]) || p[-1] == '`');
            while (path_char(p[len]))
                len++;
            if (word_start && len && p[len] != '`' && p[len] != ']' && p[len] != '(' &&
                !(p > l && (p[-1] == '(' || p[-1] == '[')) &&
                path_candidate(p, len, path, sizeof path)) {
                (*paths)++;
                if (!path_exists(root, path)) {
                    printf("%s:%d: %s names no file of the repository\n", d->name, i + 1, path);
                    bad++;
                }
            }
            p += len ? len : 1;
        }
    }
    mem_free(in);
    return bad;
}

/* ---- the CMake targets ---- */

typedef struct Target {
    char name[64];
    char folder[128]; /* where its CMakeLists.txt is, "" for the root */
    char kind[16];    /* library, interface, executable */
    char links[24][64];
    int nlinks;
} Target;

typedef struct Targets {
    Target t[96];
    int count;
    char root[512];
    /* target_link_libraries as written, resolved once every target is known */
    struct {
        char name[64];
        char deps[48][64];
        int n;
    } tll[96];
    int ntll;
} Targets;

static Targets *walking; /* nftw's callback has no context */

static const char *cm_token(const char *p, char *out, size_t size)
{
    while (*p && (isspace((unsigned char)*p) || *p == '"'))
        p++;
    size_t n = 0;
    while (*p && !isspace((unsigned char)*p) && *p != ')' && *p != '"') {
        if (n + 1 < size)
            out[n++] = *p;
        p++;
    }
    out[n] = '\0';
    return p;
}

/* The targets and links one CMakeLists.txt defines by name. */
static void cmake_read(Targets *ts, const char *path)
{
    char *text = test_file_text(path, NULL);
    for (char *c = text; *c; c++) /* comments out, so a name in one is no call */
        if (*c == '#')
            while (*c && *c != '\n')
                *c++ = ' ';
    const char *rel = path + strlen(ts->root) + 1;
    char folder[128] = "";
    size_t fl = strlen(rel) - strlen("CMakeLists.txt");
    if (fl > 0 && fl < sizeof folder) { /* "common/sim/" without its slash */
        memcpy(folder, rel, fl - 1);
        folder[fl - 1] = '\0';
    }
    static const char *const adds[] = {"add_library(", "add_executable("};
    for (int a = 0; a < 2; a++)
        for (const char *p = strstr(text, adds[a]); p; p = strstr(p + 1, adds[a])) {
            if (p > text && (isalnum((unsigned char)p[-1]) || p[-1] == '_'))
                continue;
            char name[64], next[64];
            const char *q = cm_token(p + strlen(adds[a]), name, sizeof name);
            cm_token(q, next, sizeof next);
            if (name[0] == '$' || ts->count == 96)
                continue;
            Target *t = &ts->t[ts->count++];
            memset(t, 0, sizeof *t);
            snprintf(t->name, sizeof t->name, "%s", name);
            snprintf(t->folder, sizeof t->folder, "%s", folder);
            snprintf(t->kind, sizeof t->kind, "%s",
                     a                                ? "executable"
                     : strcmp(next, "INTERFACE") == 0 ? "interface"
                                                      : "library");
        }
    for (const char *p = strstr(text, "target_link_libraries("); p;
         p = strstr(p + 1, "target_link_libraries(")) {
        char name[64], tok[64];
        const char *q = cm_token(p + strlen("target_link_libraries("), name, sizeof name);
        if (name[0] == '$' || ts->ntll == 96)
            continue;
        int k = ts->ntll++;
        snprintf(ts->tll[k].name, sizeof ts->tll[k].name, "%s", name);
        ts->tll[k].n = 0;
        while (*q && *q != ')') {
            q = cm_token(q, tok, sizeof tok);
            if (tok[0] && ts->tll[k].n < 48)
                snprintf(ts->tll[k].deps[ts->tll[k].n++], 64, "%s", tok);
            while (*q && isspace((unsigned char)*q))
                q++;
        }
    }
    mem_free(text);
}

static int cmake_visit(const char *path, const struct stat *st, int type, struct FTW *ftw)
{
    (void)st;
    const char *rel = path + strlen(walking->root);
    if (*rel == '/')
        rel++;
    const char *base = path + ftw->base;
    if (type == FTW_D && ftw->level == 1 && (base[0] == '.' || strncmp(base, "build", 5) == 0))
        return FTW_SKIP_SUBTREE;
    /* tests/ holds test programs and fixtures; of it, only the benchmark is a part */
    if (type == FTW_D && strncmp(rel, "tests/", 6) == 0 && strcmp(rel, "tests/bench") != 0)
        return FTW_SKIP_SUBTREE;
    if (type == FTW_F && strcmp(base, "CMakeLists.txt") == 0 &&
        strcmp(rel, "tests/CMakeLists.txt") != 0)
        cmake_read(walking, path);
    return FTW_CONTINUE;
}

static Target *targets_find(Targets *ts, const char *name)
{
    for (int i = 0; i < ts->count; i++)
        if (strcmp(ts->t[i].name, name) == 0)
            return &ts->t[i];
    return NULL;
}

/* Every target the project's CMakeLists.txt files define by name, with the
 * project targets each links (tests/ but tests/bench left out). */
static void cmake_targets(const char *root, Targets *ts)
{
    memset(ts, 0, sizeof *ts);
    snprintf(ts->root, sizeof ts->root, "%s", root);
    walking = ts;
    if (nftw(root, cmake_visit, 16, FTW_ACTIONRETVAL | FTW_PHYS) != 0)
        fail_msg("cannot walk %s", root);
    for (int k = 0; k < ts->ntll; k++) {
        Target *t = targets_find(ts, ts->tll[k].name);
        if (!t)
            continue;
        for (int j = 0; j < ts->tll[k].n; j++)
            if (targets_find(ts, ts->tll[k].deps[j]) && t->nlinks < 24)
                snprintf(t->links[t->nlinks++], 64, "%s", ts->tll[k].deps[j]);
    }
}

/* The backquoted names of a table cell, sorted, joined with spaces. */
static void cell_names(const char *from, const char *to, char *out, size_t size)
{
    char names[32][64];
    int n = 0;
    for (const char *p = from; p < to && n < 32; p++) {
        if (*p != '`')
            continue;
        const char *end = memchr(p + 1, '`', (size_t)(to - p - 1));
        if (!end)
            break;
        snprintf(names[n++], 64, "%.*s", (int)(end - p - 1), p + 1);
        p = end;
    }
    qsort(names, (size_t)n, sizeof names[0], (int (*)(const void *, const void *))strcmp);
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i ? " " : "", names[i]);
    }
}

static void target_links(const Target *t, char *out, size_t size)
{
    char cell[2048] = "";
    for (int i = 0; i < t->nlinks; i++) {
        size_t used = strlen(cell);
        snprintf(cell + used, sizeof cell - used, "`%s`", t->links[i]);
    }
    cell_names(cell, cell + strlen(cell), out, size);
}

/* The line of d that starts with head (-1 when none). */
static int doc_line_starting(const Doc *d, const char *head)
{
    for (int i = 0; i < d->count; i++)
        if (strncmp(d->line[i], head, strlen(head)) == 0)
            return i;
    return -1;
}

/* docs/architecture.md's table (| `target` | folder | kind | links | ...)
 * against CMake's targets: the same names, folders, kinds and links. */
static int architecture_check(const Doc *d, Targets *ts)
{
    static const char head[] = "| target | folder | kind | links |";
    int at = doc_line_starting(d, head);
    if (at < 0) {
        printf("%s: no table of targets (a line starting \"%s\")\n", d->name, head);
        return 1;
    }
    int bad = 0;
    char *listed = mem_calloc((size_t)ts->count + 1, 1);
    for (int i = at + 2; i < d->count && d->line[i][0] == '|'; i++) {
        const char *c[6];
        int nc = 0;
        for (const char *p = d->line[i]; *p && nc < 6; p++)
            if (*p == '|')
                c[nc++] = p;
        if (nc < 5) {
            printf("%s:%d: a row of the table of targets needs four cells\n", d->name, i + 1);
            bad++;
            continue;
        }
        char name[256], folder[256], kind[64], links[2048];
        cell_names(c[0] + 1, c[1], name, sizeof name);
        snprintf(folder, sizeof folder, "%.*s", (int)(c[2] - c[1] - 1), c[1] + 1);
        snprintf(kind, sizeof kind, "%.*s", (int)(c[3] - c[2] - 1), c[2] + 1);
        cell_names(c[3] + 1, c[4], links, sizeof links);
        for (char *s = folder; *s; s++)
            if (*s == '`')
                *s = ' ';
        char f[256], k[64];
        if (sscanf(folder, " %255s", f) != 1)
            f[0] = '\0';
        if (sscanf(kind, " %63s", k) != 1)
            k[0] = '\0';
        if (strcmp(f, "(root)") == 0 || strcmp(f, "/") == 0)
            f[0] = '\0';
        size_t fl = strlen(f);
        if (fl && f[fl - 1] == '/')
            f[fl - 1] = '\0';
        Target *t = targets_find(ts, name);
        if (!t) {
            printf("%s:%d: `%s` is no target of the CMakeLists.txt files\n", d->name, i + 1, name);
            bad++;
            continue;
        }
        listed[t - ts->t] = 1;
        char want[2048];
        target_links(t, want, sizeof want);
        if (strcmp(f, t->folder) != 0) {
            printf("%s:%d: `%s` is in %s/, not %s/\n", d->name, i + 1, name,
                   t->folder[0] ? t->folder : "the root", f);
            bad++;
        }
        if (strcmp(k, t->kind) != 0) {
            printf("%s:%d: `%s` is a CMake %s, not \"%s\"\n", d->name, i + 1, name, t->kind, k);
            bad++;
        }
        if (strcmp(links, want) != 0) {
            printf("%s:%d: `%s` links [%s] in its CMakeLists.txt; the table says [%s]\n", d->name,
                   i + 1, name, want, links);
            bad++;
        }
    }
    for (int i = 0; i < ts->count; i++)
        if (!listed[i]) {
            printf("%s: the table of targets has no row for `%s` (%s/CMakeLists.txt)\n", d->name,
                   ts->t[i].name, ts->t[i].folder[0] ? ts->t[i].folder : ".");
            bad++;
        }
    mem_free(listed);
    return bad;
}

/* docs/architecture.md's drawing of the parts (the first fenced block after
 * "## The parts"): rows numbered from the bottom, each target on one row,
 * every link pointing to a lower row. */
static int layers_check(const Doc *d, Targets *ts)
{
    int at = doc_line_starting(d, "## The parts");
    while (at >= 0 && at < d->count && fence_indent(d->line[at]) < 0)
        at++;
    if (at < 0 || at >= d->count) {
        printf("%s: no drawing of the parts (a fenced block after \"## The parts\")\n", d->name);
        return 1;
    }
    int *row = mem_calloc((size_t)ts->count + 1, sizeof *row), bad = 0, current = 0;
    for (int i = at + 1; i < d->count && fence_indent(d->line[i]) < 0; i++) {
        char line[1024];
        snprintf(line, sizeof line, "%s", d->line[i]);
        char *save = NULL;
        for (char *w = strtok_r(line, " \t,()", &save); w; w = strtok_r(NULL, " \t,()", &save)) {
            if (w == line + strspn(line, " ") && isdigit((unsigned char)*w)) {
                current = atoi(w);
                continue;
            }
            if (strncmp(w, "fight", 5) != 0 || strchr(w, '/') || strchr(w, ':'))
                continue;
            Target *t = targets_find(ts, w);
            if (!t) {
                printf("%s:%d: the drawing names `%s`, no target of the CMakeLists.txt files\n",
                       d->name, i + 1, w);
                bad++;
            } else if (row[t - ts->t]) {
                printf("%s:%d: the drawing has `%s` twice\n", d->name, i + 1, w);
                bad++;
            } else if (current <= 0) {
                printf("%s:%d: `%s` is on no numbered row\n", d->name, i + 1, w);
                bad++;
            } else {
                row[t - ts->t] = current;
            }
        }
    }
    for (int i = 0; i < ts->count; i++) {
        if (!row[i]) {
            printf("%s: the drawing of the parts has no `%s`\n", d->name, ts->t[i].name);
            bad++;
            continue;
        }
        for (int k = 0; k < ts->t[i].nlinks; k++) {
            Target *dep = targets_find(ts, ts->t[i].links[k]);
            if (row[dep - ts->t] && row[dep - ts->t] >= row[i]) {
                printf("%s: `%s` (row %d) links `%s` (row %d): a row links only rows below it\n",
                       d->name, ts->t[i].name, row[i], dep->name, row[dep - ts->t]);
                bad++;
            }
        }
    }
    mem_free(row);
    return bad;
}

/* ---- which header may be included where ---- */

typedef struct IncludeRule {
    char header[128];  /* a prefix: "sqlite3.h", "unicode/" */
    char where[8][64]; /* the folders it may be included under */
    int nwhere;
} IncludeRule;

typedef struct IncludeCheck {
    IncludeRule rule[32];
    int count;
    char root[512];
    int files, bad;
} IncludeCheck;

static IncludeCheck *checking; /* nftw's callback has no context */

/* The table under "| header | only under |" of page d. */
static int include_rules(const Doc *d, IncludeCheck *ic)
{
    int at = doc_line_starting(d, "| header | only under |");
    if (at < 0)
        return -1;
    for (int i = at + 2; i < d->count && d->line[i][0] == '|' && ic->count < 32; i++) {
        IncludeRule *r = &ic->rule[ic->count];
        memset(r, 0, sizeof *r);
        const char *c1 = strchr(d->line[i] + 1, '|');
        if (!c1)
            continue;
        cell_names(d->line[i] + 1, c1, r->header, sizeof r->header);
        char where[512];
        const char *c2 = strchr(c1 + 1, '|');
        snprintf(where, sizeof where, "%.*s", c2 ? (int)(c2 - c1 - 1) : 0, c1 + 1);
        for (char *s = strtok(where, " "); s && r->nwhere < 8; s = strtok(NULL, " "))
            snprintf(r->where[r->nwhere++], 64, "%s", s);
        if (r->header[0])
            ic->count++;
    }
    return 0;
}

static int include_visit(const char *path, const struct stat *st, int type, struct FTW *ftw)
{
    (void)st;
    const char *base = path + ftw->base, *dot = strrchr(base, '.');
    if (type != FTW_F || !dot || (strcmp(dot, ".c") && strcmp(dot, ".h") && strcmp(dot, ".cpp")))
        return FTW_CONTINUE;
    IncludeCheck *ic = checking;
    const char *rel = path + strlen(ic->root) + 1;
    char *text = test_file_text(path, NULL);
    ic->files++;
    int line = 1;
    for (const char *p = text; *p; line++) {
        const char *eol = strchr(p, '\n');
        const char *q = p;
        while (*q == ' ' || *q == '\t')
            q++;
        if (strncmp(q, "#include", 8) == 0) {
            q += 8;
            while (*q == ' ' || *q == '\t')
                q++;
            if (*q == '<' || *q == '"')
                q++;
            for (int k = 0; k < ic->count; k++) {
                const IncludeRule *r = &ic->rule[k];
                if (strncmp(q, r->header, strlen(r->header)) != 0)
                    continue;
                int allowed = 0;
                for (int w = 0; w < r->nwhere; w++) {
                    size_t wl = strlen(r->where[w]);
                    allowed |= strncmp(rel, r->where[w], wl) == 0 && rel[wl] == '/';
                }
                if (!allowed) {
                    char where[600] = "";
                    for (int w = 0; w < r->nwhere; w++) {
                        size_t used = strlen(where);
                        snprintf(where + used, sizeof where - used, " %s/", r->where[w]);
                    }
                    printf("%s:%d: includes %s, which docs/architecture.md allows only under%s\n",
                           rel, line, r->header, where);
                    ic->bad++;
                }
            }
        }
        if (!eol)
            break;
        p = eol + 1;
    }
    mem_free(text);
    return FTW_CONTINUE;
}

/* Every #include under the source folders of root, held to the rules. */
static int includes_check(const char *root, IncludeCheck *ic, int *files)
{
    static const char *const folders[] = {"common", "client", "server", "seal"};
    snprintf(ic->root, sizeof ic->root, "%s", root);
    checking = ic;
    for (size_t i = 0; i < sizeof folders / sizeof folders[0]; i++) {
        char dir[1024];
        snprintf(dir, sizeof dir, "%s/%s", root, folders[i]);
        struct stat st;
        if (stat(dir, &st) == 0 && nftw(dir, include_visit, 16, FTW_PHYS) != 0)
            fail_msg("cannot walk %s", dir);
    }
    *files = ic->files;
    return ic->bad;
}

/* ---- the sessions ---- */

static char workdir[600], config[700], script[700], outfile[700];
static int failures;

/* Does line match pattern, in which "..." stands for any run of characters? */
static int line_matches(const char *pattern, const char *line)
{
    const char *dots = strstr(pattern, "...");
    if (!dots)
        return strcmp(pattern, line) == 0;
    size_t head = (size_t)(dots - pattern);
    if (strncmp(pattern, line, head) != 0)
        return 0;
    const char *rest = dots + 3;
    for (const char *at = line + head;; at++) {
        if (line_matches(rest, at))
            return 1;
        if (!*at)
            return 0;
    }
}

/* Do the lines have[0..nh) match want[0..nw), where a "..." line stands for
 * any number of lines? */
static int lines_match(char **want, int nw, char **have, int nh)
{
    if (nw == 0)
        return nh == 0;
    if (strcmp(want[0], "...") == 0) {
        for (int skip = 0; skip <= nh; skip++)
            if (lines_match(want + 1, nw - 1, have + skip, nh - skip))
                return 1;
        return 0;
    }
    return nh > 0 && line_matches(want[0], have[0]) &&
           lines_match(want + 1, nw - 1, have + 1, nh - 1);
}

/* text with every `from` replaced by `to` (mem_alloc'd). */
static char *replace_all(char *text, const char *from, const char *to)
{
    size_t fl = strlen(from), tl = strlen(to), n = 0;
    if (fl == 0)
        return text;
    for (const char *p = strstr(text, from); p; p = strstr(p + fl, from))
        n++;
    char *out = mem_alloc(strlen(text) + n * tl + 1), *o = out;
    const char *s = text;
    for (const char *p = strstr(s, from); p; p = strstr(s, from)) {
        memcpy(o, s, (size_t)(p - s));
        o += p - s;
        memcpy(o, to, tl);
        o += tl;
        s = p + fl;
    }
    strcpy(o, s);
    mem_free(text);
    return out;
}

/* Runs a command of a session in the working folder; its output, whole. */
static char *run_command(const Doc *d, int line, const char *command, const char *server)
{
    test_write_file(script, command);
    char *cmd = mem_alloc(strlen(command) + 4096);
    sprintf(cmd,
            "cd '%s' && FIGHT_SERVER='%s' XDG_CONFIG_HOME='%s' timeout 60 sh '%s' >'%s' 2>&1 "
            "</dev/null; test $? -ne 124",
            workdir, server, config, script, outfile);
    int status = system(cmd);
    mem_free(cmd);
    if (status != 0) {
        printf("%s:%d: \"%s\" did not finish within 60 s\n", d->name, line, command);
        failures++;
    }
    return test_file_text(outfile, NULL);
}

/* Makes a fresh key folder for a session's server. */
static void fresh_config(int serial)
{
    snprintf(config, sizeof config, "%s-config-%d", workdir, serial);
    char cmd[1600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -m 700 '%s'", config, config);
    assert_int_equal(system(cmd), 0);
}

/* Runs the session from line `first` (the one after the fence) to before
 * `end` (the closing fence), its lines already unindented. */
static void run_session(Doc *d, int first, int end)
{
    Harness h;
    int serving = 0;
    char server[64] = "127.0.0.1:9";
    for (int i = first; i < end;) {
        if (strncmp(d->line[i], "$ ", 2) != 0) {
            printf("%s:%d: output with no command before it: \"%s\"\n", d->name, i + 1, d->line[i]);
            failures++;
            i++;
            continue;
        }
        int at = i;
        size_t size = 1;
        for (int k = i; k < end; k++)
            size += strlen(d->line[k]) + 1;
        char *command = mem_alloc(size);
        command[0] = '\0';
        for (const char *l = d->line[i] + 2;; l = d->line[i]) {
            size_t len = strlen(l);
            strcat(command, l);
            strcat(command, "\n");
            i++;
            if (len == 0 || l[len - 1] != '\\' || i >= end)
                break;
        }
        int want_start = i;
        while (i < end && strncmp(d->line[i], "$ ", 2) != 0)
            i++;
        /* A fightd in the background: the test's own, fresh. */
        if (strncmp(command, "build/bin/fightd", 16) == 0 && strstr(command, "&")) {
            if (serving)
                harness_stop(&h);
            char db[512], name[300];
            snprintf(name, sizeof name, "docs-%s-%d.db", strrchr(workdir, '-') + 1, at + 1);
            if (harness_start(&h, harness_db_path(db, sizeof db, name), NULL))
                fail_msg("%s:%d: fightd did not start", d->name, at + 1);
            serving = 1;
            snprintf(server, sizeof server, "%s", h.server);
            fresh_config(at + 1);
            mem_free(command);
            continue;
        }
        char *got = run_command(d, at + 1, command, server);
        got = replace_all(got, server, "127.0.0.1:7777");
        got = replace_all(got, config, "~/.config");
        int nh = 0, cap = 1;
        for (const char *p = got; *p; p++)
            cap += *p == '\n';
        char **have = mem_calloc((size_t)cap, sizeof *have);
        for (char *p = got; *p && nh < cap;) {
            have[nh++] = p;
            char *eol = strchr(p, '\n');
            if (!eol)
                break;
            *eol = '\0';
            p = eol + 1;
        }
        if (!lines_match(d->line + want_start, i - want_start, have, nh)) {
            failures++;
            printf("%s:%d: the output of\n  %.*s\ndoes not match. The page shows:\n", d->name,
                   at + 1, (int)strlen(command) - 1, command);
            for (int k = want_start; k < i; k++)
                printf("  | %s\n", d->line[k]);
            printf("and the program printed:\n");
            for (int k = 0; k < nh; k++)
                printf("  | %s\n", have[k]);
        }
        mem_free(have);
        mem_free(got);
        mem_free(command);
    }
    if (serving && harness_stop(&h) != 0) {
        printf("%s:%d: the session's fightd did not stop cleanly\n", d->name, first);
        failures++;
    }
}

/* A recipe (a ```sh block without "$ "): sh must parse it, and each
 * build/bin/NAME it runs must be a program CMake builds. */
static void check_recipe(const Doc *d, int first, int end, Targets *ts)
{
    size_t size = 1;
    for (int k = first; k < end; k++)
        size += strlen(d->line[k]) + 1;
    char *text = mem_alloc(size);
    text[0] = '\0';
    for (int k = first; k < end; k++) {
        strcat(text, d->line[k]);
        strcat(text, "\n");
    }
    test_write_file(script, text);
    char cmd[1600];
    snprintf(cmd, sizeof cmd, "sh -n '%s' >'%s' 2>&1", script, outfile);
    if (system(cmd) != 0) {
        char *why = test_file_text(outfile, NULL);
        printf("%s:%d: the shell cannot parse this block: %s", d->name, first, why);
        mem_free(why);
        failures++;
    }
    for (const char *p = strstr(text, "build/bin/"); p; p = strstr(p + 1, "build/bin/")) {
        char name[64];
        size_t n = 0;
        for (const char *q = p + 10;
             (isalnum((unsigned char)*q) || *q == '-' || *q == '_') && n + 1 < sizeof name; q++)
            name[n++] = *q;
        name[n] = '\0';
        Target *t = targets_find(ts, name);
        if (!t || strcmp(t->kind, "executable") != 0) {
            printf("%s:%d: build/bin/%s is no program of the build\n", d->name, first, name);
            failures++;
        }
    }
    mem_free(text);
}

/* Every ```sh block of d: sessions run, recipes parsed. */
static void doc_blocks(Doc *d, Targets *ts, int *sessions, int *commands, int *recipes)
{
    char base[300];
    snprintf(base, sizeof base, "docs-%s",
             strchr(d->name, '/') ? strchr(d->name, '/') + 1 : d->name);
    test_tmp_path(workdir, sizeof workdir, base);
    snprintf(script, sizeof script, "%s.sh", workdir);
    snprintf(outfile, sizeof outfile, "%s.out", workdir);
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && mkdir -p '%s/build' && ln -s '%s' '%s/build/bin' && "
             "cp -R '%s' '%s/data'",
             workdir, workdir, FIGHT_BIN_DIR, workdir, FIGHT_DATA_DIR, workdir);
    assert_int_equal(system(cmd), 0);
    fresh_config(0);
    for (int i = 0; i < d->count;) {
        int indent = fence_indent(d->line[i]);
        if (indent < 0) {
            i++;
            continue;
        }
        int sh = strcmp(d->line[i] + indent, "```sh") == 0, first = i + 1, end = first;
        while (end < d->count && fence_indent(d->line[end]) < 0)
            end++;
        if (end == d->count) {
            printf("%s:%d: a fenced block that never ends\n", d->name, i + 1);
            failures++;
        }
        if (sh) {
            for (int k = first; k < end; k++) {
                int n = 0;
                while (n < indent && d->line[k][n] == ' ')
                    n++;
                d->line[k] += n;
            }
            int n_cmd = 0;
            for (int k = first; k < end; k++)
                n_cmd += strncmp(d->line[k], "$ ", 2) == 0;
            if (n_cmd) {
                (*sessions)++;
                *commands += n_cmd;
                run_session(d, first, end);
            } else {
                (*recipes)++;
                check_recipe(d, first, end, ts);
            }
        }
        i = end + 1;
    }
}

/* ---- the tests ---- */

static void test_samples(void **state)
{
    (void)state;
    Doc *docs;
    int n = docs_load(FIGHT_SOURCE_DIR, &docs);
    static Targets ts;
    cmake_targets(FIGHT_SOURCE_DIR, &ts);
    int sessions = 0, commands = 0, recipes = 0;
    for (int i = 0; i < n; i++) {
        int before = failures;
        doc_blocks(&docs[i], &ts, &sessions, &commands, &recipes);
        printf("%s: %d lines%s\n", docs[i].name, docs[i].count,
               failures > before ? ", with mismatches" : "");
    }
    printf("docs: %d pages, %d sessions, %d commands, %d recipes, %d mismatches\n", n, sessions,
           commands, recipes, failures);
    for (int i = 0; i < n; i++)
        doc_free(&docs[i]);
    mem_free(docs);
    assert_true(sessions >= 5);
    assert_int_equal(failures, 0);
}

static void test_links_and_paths(void **state)
{
    (void)state;
    Doc *docs;
    int n = docs_load(FIGHT_SOURCE_DIR, &docs);
    int bad = 0, links = 0, paths = 0;
    for (int i = 0; i < n; i++) {
        bad += doc_check_links(FIGHT_SOURCE_DIR, docs, n, &docs[i], &links);
        bad += doc_check_paths(FIGHT_SOURCE_DIR, &docs[i], &paths);
        bad += doc_check_toc(&docs[i]);
    }
    printf("docs: %d pages, %d links and %d paths checked, %d wrong\n", n, links, paths, bad);
    for (int i = 0; i < n; i++)
        doc_free(&docs[i]);
    mem_free(docs);
    assert_true(links >= 50);
    assert_true(paths >= 100);
    assert_int_equal(bad, 0);
}

static void test_architecture(void **state)
{
    (void)state;
    static Targets ts;
    cmake_targets(FIGHT_SOURCE_DIR, &ts);
    printf("CMake: %d targets:", ts.count);
    for (int i = 0; i < ts.count; i++)
        printf(" %s", ts.t[i].name);
    printf("\n");
    assert_true(targets_find(&ts, "fight_sim") && targets_find(&ts, "fightd"));
    Doc d;
    char why[1400];
    if (doc_load(&d, FIGHT_SOURCE_DIR, "docs/architecture.md", why, sizeof why))
        fail_msg("%s", why);
    int bad = architecture_check(&d, &ts) + layers_check(&d, &ts);
    static IncludeCheck ic;
    if (include_rules(&d, &ic))
        fail_msg("docs/architecture.md has no table \"| header | only under |\"");
    int files = 0;
    bad += includes_check(FIGHT_SOURCE_DIR, &ic, &files);
    printf("docs/architecture.md: %d include rules over %d source files\n", ic.count, files);
    doc_free(&d);
    assert_true(ic.count >= 5);
    assert_true(files >= 100);
    assert_int_equal(bad, 0);
}

/* docs/testing.md names every test of this build's ctest. */
static void test_testing_lists_every_test(void **state)
{
    (void)state;
    Doc d;
    char why[1400];
    if (doc_load(&d, FIGHT_SOURCE_DIR, "docs/testing.md", why, sizeof why))
        fail_msg("%s", why);
    doc_free(&d);
    test_tmp_path(outfile, sizeof outfile, "docs-ctest");
    char cmd[1600];
    snprintf(cmd, sizeof cmd, "'%s' --test-dir '%s' -N >'%s' 2>&1", FIGHT_CTEST, FIGHT_BUILD_DIR,
             outfile);
    assert_int_equal(system(cmd), 0);
    char *list = test_file_text(outfile, NULL);
    char *text = test_file_text(FIGHT_SOURCE_DIR "/docs/testing.md", NULL);
    int tests = 0, missing = 0;
    for (const char *p = strstr(list, "Test"); p; p = strstr(p + 1, "Test")) {
        char name[128];
        if (sscanf(p, "Test #%*d: %127s", name) != 1)
            continue;
        tests++;
        char quoted[140];
        snprintf(quoted, sizeof quoted, "`%s`", name);
        if (!strstr(text, quoted)) {
            printf("docs/testing.md does not name the test `%s`\n", name);
            missing++;
        }
    }
    printf("ctest: %d tests, %d not in docs/testing.md\n", tests, missing);
    mem_free(list);
    mem_free(text);
    assert_true(tests >= 40);
    assert_int_equal(missing, 0);
}

/* The checks themselves, on a small tree made to break each of them once:
 * what they must find. */
static void test_the_checks_fail(void **state)
{
    (void)state;
    char root[600], cmd[8192];
    test_tmp_path(root, sizeof root, "docs-broken");
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && mkdir -p '%s/docs' '%s/common/sim' && "
             "printf 'x' > '%s/common/sim/a.c' && "
             "printf '# Top\\n\\n## Two words\\n\\n## Two words\\n\\n"
             "[ok](docs/b.md) [ok](docs/b.md#the-b) [ok](#two-words-1) [ok](common/sim)\\n"
             "[bad](docs/c.md) [bad](docs/b.md#nothing) [bad](#two-words-2) [bad](../x)\\n"
             "`common/sim/a.c` `common/sim/*.c` `common/sim/NAME.c` ok, and `common/sim/b.c` "
             "not, nor common/x/y.h; `a.c` is, `cl_win.c` "
             "not.\\n```\\n`common/in/a/block.c`\\n```\\n' > '%s/README.md' && "
             "printf '# The B\\n\\n[ok](../README.md#top) [bad](../README.md#bottom)\\n' "
             "> '%s/docs/b.md' && printf 'a\\0b' > '%s/docs/nul.md'",
             root, root, root, root, root, root, root);
    assert_int_equal(system(cmd), 0);
    Doc d[2];
    char why[1400];
    assert_int_equal(doc_load(&d[0], root, "README.md", why, sizeof why), 0);
    assert_int_equal(doc_load(&d[1], root, "docs/b.md", why, sizeof why), 0);
    int links = 0, paths = 0;
    assert_int_equal(doc_check_links(root, d, 2, &d[0], &links), 4);
    assert_int_equal(links, 8);
    assert_int_equal(doc_check_links(root, d, 2, &d[1], &links), 1);
    assert_int_equal(doc_check_paths(root, &d[0], &paths), 3);
    assert_int_equal(paths, 7);
    /* Tables of contents: short pages need none; one must be the headings. */
    assert_int_equal(doc_check_toc(&d[0]), 0);
    snprintf(cmd, sizeof cmd,
             "printf '# T\\n<!-- toc -->\\n- [A](#a)\\n  - [B b](#b-b)\\n<!-- /toc -->\\n"
             "## A\\n### B b\\n' > '%s/docs/toc.md' && "
             "printf '# T\\n<!-- toc -->\\n- [A](#a)\\n<!-- /toc -->\\n## A\\n## C\\n' "
             "> '%s/docs/toc2.md' && seq 200 > '%s/docs/long.md'",
             root, root, root);
    assert_int_equal(system(cmd), 0);
    Doc toc;
    assert_int_equal(doc_load(&toc, root, "docs/toc.md", why, sizeof why), 0);
    assert_int_equal(doc_check_toc(&toc), 0);
    doc_free(&toc);
    assert_int_equal(doc_load(&toc, root, "docs/toc2.md", why, sizeof why), 0);
    assert_int_equal(doc_check_toc(&toc), 1);
    doc_free(&toc);
    assert_int_equal(doc_load(&toc, root, "docs/long.md", why, sizeof why), 0);
    assert_int_equal(doc_check_toc(&toc), 1);
    doc_free(&toc);
    /* A page it cannot read whole is named, never cut short. */
    Doc e;
    assert_int_equal(doc_load(&e, root, "docs/nul.md", why, sizeof why), -1);
    assert_non_null(strstr(why, "docs/nul.md: a NUL byte at offset 1"));
    assert_int_equal(doc_load(&e, root, "docs/none.md", why, sizeof why), -1);
    assert_non_null(strstr(why, "docs/none.md: cannot open it"));
    /* The architecture table: a target missing, one that is none, wrong links. */
    snprintf(
        cmd, sizeof cmd,
        "printf 'add_library(fight_a STATIC a.c)\\nadd_library(fight_b STATIC b.c)\\n"
        "target_link_libraries(fight_b PUBLIC fight_a m) # add_library(fight_c)\\n' "
        "> '%s/common/sim/CMakeLists.txt' && "
        "printf '| target | folder | kind | links | what |\\n| --- | --- | --- | --- | --- |\\n"
        "| `fight_b` | common/sim | library | | b |\\n| `fight_z` | common/sim | library | | z "
        "|\\n' "
        "> '%s/docs/architecture.md'",
        root, root);
    assert_int_equal(system(cmd), 0);
    static Targets ts;
    cmake_targets(root, &ts);
    assert_int_equal(ts.count, 2);
    Doc a;
    assert_int_equal(doc_load(&a, root, "docs/architecture.md", why, sizeof why), 0);
    assert_int_equal(architecture_check(&a, &ts), 3);
    doc_free(&a);
    /* The drawing: a name that is no target, a link pointing up. */
    snprintf(cmd, sizeof cmd,
             "printf '## The parts\\n\\n```\\n 2  fight_a  fight_q (x)\\n 1  fight_b\\n```\\n' "
             "> '%s/docs/parts.md'",
             root);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(doc_load(&a, root, "docs/parts.md", why, sizeof why), 0);
    assert_int_equal(layers_check(&a, &ts), 2);
    doc_free(&a);
    /* The include rules: GL in common/ and SQLite in client/ found, the
     * allowed ones not. */
    snprintf(
        cmd, sizeof cmd,
        "mkdir -p '%s/client/render' '%s/client/net' && "
        "printf '#include <sqlite3.h>\\n  #include \"base/err.h\"\\n' > '%s/client/net/n.c' && "
        "printf '#include <epoxy/gl.h>\\n' > '%s/client/render/r.c' && "
        "printf '#include <epoxy/gl.h>\\n#include <GLFW/glfw3.h>\\n' > '%s/common/sim/s.h' && "
        "printf '| header | only under |\\n| --- | --- |\\n| `epoxy/gl.h` | client/render |\\n"
        "| `sqlite3.h` | server/db |\\n' > '%s/docs/rules.md'",
        root, root, root, root, root, root);
    assert_int_equal(system(cmd), 0);
    static IncludeCheck ic;
    Doc rules;
    assert_int_equal(doc_load(&rules, root, "docs/rules.md", why, sizeof why), 0);
    assert_int_equal(include_rules(&rules, &ic), 0);
    assert_int_equal(ic.count, 2);
    int files = 0;
    assert_int_equal(includes_check(root, &ic, &files), 2);
    assert_int_equal(files, 4);
    doc_free(&rules);
    doc_free(&d[0]);
    doc_free(&d[1]);
}

/* The matcher itself: what "..." may and may not stand for; and anchors. */
static void test_matcher(void **state)
{
    (void)state;
    assert_true(line_matches("abc", "abc"));
    assert_false(line_matches("abc", "abcd"));
    assert_true(line_matches("a...d", "abcd"));
    assert_true(line_matches("a...d", "ad"));
    assert_false(line_matches("a...d", "abc"));
    assert_true(line_matches("{\"x\":1,...,\"y\":2,...}", "{\"x\":1,\"q\":3,\"y\":2,\"z\":0}"));
    assert_false(line_matches("{\"x\":1,...,\"y\":2,...}", "{\"x\":1,\"y\":3}"));
    char l1[] = "one", l2[] = "two", l3[] = "three", dots[] = "...";
    char *have[3] = {l1, l2, l3};
    char *w1[2] = {l1, dots}, *w2[3] = {dots, l2, dots}, *w3[2] = {l1, l3}, *w4[2] = {dots, l1};
    assert_true(lines_match(w1, 2, have, 3));
    assert_true(lines_match(w2, 3, have, 3));
    assert_false(lines_match(w3, 2, have, 3));
    assert_false(lines_match(w4, 2, have, 3));
    assert_true(lines_match(w4 + 1, 1, have, 1));
    char *w5[1] = {dots};
    assert_true(lines_match(w5, 1, have, 0));
    char a[200];
    anchor_of("fight-anim import-bvh: retargeting an arm", a, sizeof a);
    assert_string_equal(a, "fight-anim-import-bvh-retargeting-an-arm");
    anchor_of("How an attack's stats are derived", a, sizeof a);
    assert_string_equal(a, "how-an-attacks-stats-are-derived");
    anchor_of("A server's matches: the Matches window (F7)", a, sizeof a);
    assert_string_equal(a, "a-servers-matches-the-matches-window-f7");
    anchor_of("`fight_sim` and RULES_TICK_HZ", a, sizeof a);
    assert_string_equal(a, "fight_sim-and-rules_tick_hz");
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matcher),
        cmocka_unit_test(test_the_checks_fail),
        cmocka_unit_test(test_links_and_paths),
        cmocka_unit_test(test_architecture),
        cmocka_unit_test(test_testing_lists_every_test),
        cmocka_unit_test(test_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
