/* anim_attack: `fight-anim attack`, an attack file's validation and stats. */
#include "anim/anim.h"

#include "io/attack.h"
#include "base/file.h"
#include "io/json.h"
#include "base/mem.h"

#include <string.h>

static int anim_load_rig(const char *path, Rig *rig)
{
    Err e;
    int rc = path ? rig_load_file(rig, path, &e) : rig_load_builtin(rig, &e);
    if (rc)
        fprintf(stderr, "fight-anim: %s\n", e.msg);
    return rc;
}

/* An attack from path, or from standard input for "-" (named "stdin" in
 * messages: "stdin:6: end.hand.x = 410 is outside [-90, 90]"). */
static int anim_load_attack(const Rig *rig, const char *path, Attack *out, Err *e)
{
    if (strcmp(path, "-") != 0)
        return attack_load_file(rig, path, out, e);
    char *text;
    size_t len;
    int rc = file_read_stream(stdin, "stdin", JSON_MAX_TEXT, &text, &len, e);
    if (rc)
        return rc;
    rc = attack_parse(rig, text, len, "stdin", out, e);
    mem_free(text);
    return rc;
}

static int anim_run_attack(int argc, char **argv)
{
    const char *file = NULL, *after = NULL, *rig_path = NULL;
    int print_attack = 0;
    for (int i = 0; i < argc; i++) {
        int is_after = strcmp(argv[i], "--after") == 0, is_rig = strcmp(argv[i], "--rig") == 0;
        if (is_after || is_rig) {
            if (i + 1 >= argc) {
                fprintf(stderr, "fight-anim attack: %s needs a file\n", argv[i]);
                return 2;
            }
            *(is_after ? &after : &rig_path) = argv[++i];
        } else if (strcmp(argv[i], "--normalized") == 0) {
            print_attack = 1;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "fight-anim attack: unknown option \"%s\"\n", argv[i]);
            return 2;
        } else if (!file) {
            file = argv[i];
        } else {
            fprintf(stderr, "fight-anim attack: one FILE only (\"%s\" is extra)\n", argv[i]);
            return 2;
        }
    }
    if (!file) {
        fprintf(stderr, "fight-anim attack: FILE is missing (see --help)\n");
        return 2;
    }
    if (after && strcmp(file, "-") == 0 && strcmp(after, "-") == 0) {
        fprintf(stderr, "fight-anim attack: FILE and --after cannot both be standard input\n");
        return 2;
    }
    Rig rig;
    if (anim_load_rig(rig_path, &rig))
        return 1;
    Attack attack, prev;
    Err e;
    if (anim_load_attack(&rig, file, &attack, &e)) {
        fprintf(stderr, "fight-anim: %s\n", e.msg);
        return 1;
    }
    if (after && anim_load_attack(&rig, after, &prev, &e)) {
        fprintf(stderr, "fight-anim: %s\n", e.msg);
        return 1;
    }
    AttackStats stats;
    attack_stats(&rig, &attack, after ? &prev.end : NULL, &stats);
    char *text = print_attack ? attack_to_json(&attack) : attack_stats_to_json(&stats);
    if (!text) {
        fprintf(stderr, "fight-anim: out of memory\n");
        return 1;
    }
    /* The attack's file form ends with its newline; the stats line does not. */
    fputs(text, stdout);
    if (!print_attack)
        fputc('\n', stdout);
    mem_free(text);
    return fflush(stdout) == 0 ? 0 : 1;
}

const AnimCommand anim_cmd_attack = {
    "attack", "validate an attack file and print its derived stats",
    "usage: fight-anim attack FILE [--after PREV] [--rig RIG] [--normalized]\n\n"
    "Validates FILE (fight-attack/1 JSON; - reads standard input) against the rig's\n"
    "joint limits and the format's rules, and prints its stats as one JSON object:\n"
    "  startup_ticks, active_ticks, recovery_ticks (60 Hz ticks),\n"
    "  reach_m (farthest blade tip from the shoulder), peak_tip_speed_mps,\n"
    "  damage (against a standing opponent at the standard distance), and\n"
    "  contact (\"upper_arm\", \"lower_arm\", \"hand\", \"torso\", \"head\" or null),\n"
    "  contact_tick, contact_speed_mps. They come from the combat code: the attack\n"
    "  played in a match against a dummy standing idle at rest.\n"
    "An invalid file prints the problem with file:line and key path, exit status 1.\n\n"
    "  --after PREV   startup measured from PREV's end pose (a chain), not from rest\n"
    "  --rig RIG      use another rig file instead of the built-in data/rig/arm.json\n"
    "  --normalized   print the attack itself, re-serialised, instead of its stats\n",
    anim_run_attack};
