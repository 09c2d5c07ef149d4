/* script_file: loading a bot script (see script_file.h). */
#include "io/script_file.h"

#include "base/file.h"
#include "base/mem.h"

int script_load_file(const char *path, ScriptProgram *out, Err *e)
{
    char *text;
    size_t len;
    int rc = file_read(path, SCRIPT_MAX_TEXT, &text, &len, e);
    if (rc)
        return rc;
    rc = script_compile(text, len, path, out, e);
    mem_free(text);
    return rc;
}
